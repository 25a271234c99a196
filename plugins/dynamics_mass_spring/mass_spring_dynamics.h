#pragma once

// The dynamics provider "mass_spring" for robots of type "deformable" (SPEC §4). Each deformable
// robot is one body whose mesh is the rest shape; create() builds a mass-spring model from it
// (mass_spring_model.h) with the robot's options, and the per-run dynamics steps every robot's
// MassSpringSimulator once per host step.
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

#include "mass_spring_simulator.h"

#include "protoplan/diagnostics.h"
#include "protoplan/dynamics.h"

#include <optional>

namespace protoplan::plugins::dynamics_mass_spring {

/// Per-robot settings from robot.options.
struct RobotSettings {
    ModelOptions model;
    double volumeTolerance = 0.02;  ///< < 0: volume constraint off
    double surfaceTension = 0;      ///< 0: bending constraint off
    bool materialLimits = true;
};

/// The keys robot.options of a deformable robot may have (see README.md).
std::vector<sdk::ParamSpec> robotOptionSpecs();

/// Checks `options` against robotOptionSpecs() and their relations (a lattice needs a spacing,
/// the neighbourhood is 6, 18 or 26); errors at JSON pointers below `pointer`, naming `owner`.
/// `bodyMass` is the total mass when options have no "total_mass". Nothing on an error.
std::optional<RobotSettings> parseRobotOptions(const nlohmann::json& options, double bodyMass,
                                               const std::string& pointer, const std::string& owner,
                                               sdk::Diagnostics& diag);

/// Settings of the provider (the study's dynamics parameters).
struct MassSpringSettings {
    Vec3 gravity = Vec3::Zero();
    double linearDamping = 0;
    int iterations = 4;
    double friction = 0;
    double contactMargin = 0;
    double sheetHalfThickness = 1e-3;
    double maxSpeed = 0;
    bool contacts = true;
};

class MassSpringDynamics final : public sdk::Dynamics {
public:
    struct Robot {
        int robot = -1;  ///< index into SceneModel::robots
        int body = -1;   ///< its body
        MassSpringSimulator sim;
        std::vector<int> obstacleBodies;  ///< body index of each of sim.obstacles()
        StepReport last;                  ///< of the last step
    };

    MassSpringDynamics(const sdk::SceneModel& model, std::vector<Robot> robots, const MassSpringSettings& settings);
    void initialize(sdk::RunState& state) override;
    void step(sdk::RunState& state, const sdk::ForceField& forces, double h) override;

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
};

class MassSpringDynamicsProvider final : public sdk::DynamicsProvider {
public:
    sdk::ProviderInfo info() const override;
    std::vector<std::string> robotTypes() const override { return {"deformable"}; }
    std::unique_ptr<sdk::Dynamics> create(const sdk::SceneModel& model, const sdk::ParamValues& params,
                                          sdk::Diagnostics& diag) const override;
};

}  // namespace protoplan::plugins::dynamics_mass_spring
