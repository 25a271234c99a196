#pragma once

// The dynamics provider "mass_spring" for robots of type "deformable" (SPEC §4). Each deformable
// robot is one body whose mesh is the rest shape; create() builds a mass-spring model from it
// (buildDeformableRobot(), mass_spring_robot.h) with the robot's options, and every host step
// integrates each robot's points once: springs, dashpots, gravity, linear damping, the host's
// wrench spread over the points, the max_speed cap. It projects no constraint: volume, surface
// tension, material limits and non-penetration are the hard constraints of
// deformable_constraints.h, relaxed by the host's solver after the step.
//
// RunState contract, per deformable robot r with body b (see README.md):
//  - state.robots[r].points: the simulated points, world coordinates; the first N_s are the
//    body mesh's vertices in the mesh's vertex order, lattice points (if any) follow;
//  - state.robots[r].qd: their velocities, flattened (x0, y0, z0, x1, ...), 3 per point;
//  - state.robots[r].q: empty;
//  - state.bodies[b].pose: position = the points' mass-weighted centroid, orientation identity;
//    linearVelocity = the centroid's velocity, angularVelocity = I^-1 L about the centroid.
//  The points are the state; the body pose is derived from them and is overwritten each step.
//  The host must draw and collide the mesh deformed to the points (vertex i at points[i]).
//
// Soft forces: the host's ForceField gives one wrench per body (force at the body's centre of
// mass, i.e. the centroid here, torque about it); it is spread over the points as a rigid body
// would feel it (addWrench(): f_i = m_i (F / M + alpha x r_i), alpha = I^-1 torque).

#include "mass_spring_robot.h"
#include "mass_spring_simulator.h"

#include "protoplan/diagnostics.h"
#include "protoplan/dynamics.h"
#include "protoplan/phase_timing.h"
#include "protoplan/step_values.h"

#include <optional>

namespace protoplan::plugins::dynamics_mass_spring {

/// Settings of the provider (the study's dynamics parameters).
struct MassSpringSettings {
    Vec3 gravity = Vec3::Zero();
    double linearDamping = 0;
    double maxSpeed = 0;
};

/// The dynamics of every deformable robot of a model. PhaseTiming: "integration", the wall time
/// of step() less the host's ForceField evaluation. StepValues, per robot <name>:
/// "elastic_energy.<name>" (J, sum of k (l - L)^2 / 2 over all springs), "kinetic_energy.<name>"
/// (J), "volume_change.<name>" ((V - V0) / V0 of the surface) and "max_strain.<name>" (largest
/// |l - L| / L of any spring), of the state after the host's relaxation.
class MassSpringDynamics final : public sdk::Dynamics, public sdk::PhaseTiming, public sdk::StepValues {
public:
    struct Robot {
        int robot = -1;  ///< index into SceneModel::robots
        int body = -1;   ///< its body
        MassSpringSimulator sim;  ///< its model and scratch state; only integrate() is used
    };

    MassSpringDynamics(const sdk::SceneModel& model, std::vector<Robot> robots, const MassSpringSettings& settings);
protected:
    void doInitialize(sdk::RunState& state) override;
    void doStep(sdk::RunState& state, const sdk::ForceField& forces, double h) override;

public:
    std::vector<std::pair<std::string, double>> phaseSeconds() const override { return {{"integration", integration_}}; }
    std::vector<sdk::StepValue> stepValues(const sdk::RunState& state) const override;

    const std::vector<Robot>& robots() const { return robots_; }
    /// The entry of robots() for SceneModel robot r, or null.
    const Robot* find(int r) const;

    /// Builds the simulators for every deformable robot of `model` (errors go to `diag`).
    static std::vector<Robot> buildRobots(const sdk::SceneModel& model, const MassSpringSettings& settings,
                                          sdk::Diagnostics& diag);

private:
    void load(const sdk::RunState& state, Robot& r) const;
    void store(sdk::RunState& state, const Robot& r) const;

    const sdk::SceneModel& model_;
    std::vector<Robot> robots_;
    MassSpringSettings settings_;
    std::vector<sdk::Wrench> wrenches_;
    std::vector<Vec3> external_;
    double integration_ = 0;  ///< s
};

class MassSpringDynamicsProvider final : public sdk::DynamicsProvider {
public:
    sdk::ProviderInfo info() const override;
    std::vector<std::string> robotTypes() const override { return {"deformable"}; }
    std::unique_ptr<sdk::Dynamics> create(const sdk::SceneModel& model, const sdk::ParamValues& params,
                                          sdk::Diagnostics& diag) const override;
};

}  // namespace protoplan::plugins::dynamics_mass_spring
