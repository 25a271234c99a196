#pragma once

// Time stepping of one mass-spring robot (SPEC §4): M x'' + C x' + K x = F_external, integrated
// with semi-implicit (symplectic) Euler,
//
//     v_{n+1} = v_n + h M^-1 F(x_n, v_n),    x_{n+1} = x_n + h v_{n+1},
//
// which is the seed's "semi-implicit Verlet": eliminating v gives Störmer's position Verlet,
// x_{n+1} = 2 x_n - x_{n-1} + h^2 M^-1 F, with the stored velocity the backward difference
// (x_{n+1} - x_n) / h (the half-step velocity of velocity Verlet). Positions are second-order
// accurate, the method is symplectic (bounded energy error for conservative forces) and it needs
// one force evaluation per step. Stable for h < 2 / omega_max of the stiffest spring mode.
//
// MassSpringSimulator is the core's reference simulator of one robot: after the unconstrained
// step (integrate(), all the "mass_spring" dynamics does) its step() projects the position-level
// constraints (mass_spring_constraints.h) `iterations` times in the order bending, material
// limits, volume, non-penetration, so non-penetration, the hard one, is always applied last;
// points the constraints moved get the velocity of their corrected motion (v += (x_projected -
// x_predicted) / h, as in position-based dynamics), then contact points lose their approach
// velocity (and, with friction, tangential velocity). In a run the same constraints are the
// hard-constraint plugins of deformable_constraints.h, relaxed by the host's solver.
//
// Also: the soft forces of SPEC §4 as force functions (goal seeking, path following on the
// centroid; obstacle avoidance per point) and the distribution of a body wrench over the points.

#include "mass_spring_constraints.h"
#include "mass_spring_model.h"

#include "protoplan/geometry.h"

#include <span>
#include <vector>

namespace protoplan::plugins::dynamics_mass_spring {

/// Adds the spring and dashpot forces at positions x, velocities v to f (one per point).
void addSpringForces(const MassSpringModel& m, std::span<const Vec3> x, std::span<const Vec3> v, std::span<Vec3> f);

/// Rigid-body view of the points: mass-weighted centroid, velocity of the centroid (momentum /
/// mass) and angular velocity I^-1 L about the centroid (zero where I is singular).
struct RigidSummary {
    Vec3 centroid = Vec3::Zero();
    Vec3 velocity = Vec3::Zero();
    Vec3 angularVelocity = Vec3::Zero();
    sdk::Mat3 inertia = sdk::Mat3::Zero();  ///< about the centroid, world axes, kg m^2
};
RigidSummary summarize(const MassSpringModel& m, std::span<const Vec3> x, std::span<const Vec3> v);

/// Adds to f the per-point forces that a rigid body with these points would feel from `w` (force
/// at the centroid, torque about it): f_i = m_i (F / M + alpha x r_i), alpha = I^-1 torque, r_i =
/// x_i - centroid. They sum to F and their moment about the centroid is the torque (when I is
/// invertible; a torque about an axis of zero inertia, such as a straight line of points' own
/// axis, is dropped). A pure force is thus a uniform acceleration: it moves, never deforms.
void addWrench(const MassSpringModel& m, std::span<const Vec3> x, const sdk::Wrench& w, std::span<Vec3> f);

/// Goal seeking on the centroid: a = stiffness (goal - c) - damping v_c, capped at
/// maxAcceleration (0: no cap), applied to every point as m_i a (moves without deforming).
struct CentroidGains {
    double stiffness = 10;       ///< 1/s^2
    double damping = 5;          ///< 1/s
    double maxAcceleration = 0;  ///< m/s^2, 0 = none
};
void addGoalSeeking(const MassSpringModel& m, std::span<const Vec3> x, std::span<const Vec3> v, const Vec3& goal,
                    const CentroidGains& g, std::span<Vec3> f);

/// Path following on the centroid: towards the closest point of the polyline `path` (lateral,
/// gains.stiffness), plus a speed `speed` (m/s) along the path's direction there (its error
/// damped by gains.damping); capped at gains.maxAcceleration; applied as m_i a. Near the last
/// point it becomes goal seeking to it. Nothing for an empty path.
void addPathFollowing(const MassSpringModel& m, std::span<const Vec3> x, std::span<const Vec3> v,
                      std::span<const Vec3> path, double speed, const CentroidGains& g, std::span<Vec3> f);

/// Obstacle avoidance per point: a point closer than `range` to an obstacle is pushed away from
/// it with m_i * accel * (1 - d / range) along the outward normal (an acceleration `accel`,
/// m/s^2, at contact, fading to 0 at `range`).
void addObstacleAvoidance(const MassSpringModel& m, std::span<const Vec3> x, const ObstacleSet& obstacles,
                          double range, double accel, std::span<Vec3> f);

struct SimulationOptions {
    Vec3 gravity = Vec3::Zero();  ///< m/s^2, on every point
    double linearDamping = 0;     ///< 1/s: force -c m_i v_i on every point (air drag)
    double volumeTolerance = -1;  ///< eps of |V - V0| <= eps V0; < 0: no volume constraint
    double surfaceTension = 0;    ///< bending constraint stiffness per iteration in [0, 1], 0: off
    bool materialLimits = true;   ///< enforce the springs' stress limits
    int materialSweeps = 50;      ///< Gauss-Seidel sweeps per projection at most
    int iterations = 4;           ///< constraint projection rounds per step (>= 1)
    double friction = 0;          ///< Coulomb coefficient at contacts
    double maxSpeed = 0;          ///< cap on a point's speed after the force update, m/s; 0: none
};

struct PointState {
    std::vector<Vec3> x;  ///< world positions, m
    std::vector<Vec3> v;  ///< world velocities, m/s
};

/// What one step did.
struct StepReport {
    double volumeError = 0;     ///< |V - V0| / V0 after the step (0 without triangles)
    double maxStressRatio = 0;  ///< max stress / limit after the step
    double bendingError = 0;    ///< largest hinge angle error before the last bending sweep, rad
    double penetration = 0;     ///< deepest point inside an obstacle before projection, m
    int contacts = 0;           ///< points in contact
};

class MassSpringSimulator {
public:
    explicit MassSpringSimulator(MassSpringModel model, SimulationOptions options = {});

    const MassSpringModel& model() const { return model_; }
    const SimulationOptions& options() const { return options_; }
    SimulationOptions& options() { return options_; }
    PointState& state() { return state_; }
    const PointState& state() const { return state_; }
    ObstacleSet& obstacles() { return obstacles_; }
    const ObstacleSet& obstacles() const { return obstacles_; }

    /// Points at `pose` applied to the rest positions (scaled by `scale`), at rest.
    void place(const sdk::Pose& pose, double scale = 1.0);

    /// The unconstrained part of a step of h seconds (what the "mass_spring" dynamics does):
    /// spring and dashpot forces, gravity, linear damping and `external` (empty, or one force
    /// per point), one kick-drift of semi-implicit Euler, speeds capped at maxSpeed. No
    /// constraint is projected.
    void integrate(std::span<const Vec3> external, double h);
    /// One step of h seconds with per-point external forces (`external` empty, or one per point):
    /// integrate(), then the constraint projections and contact response of the options (the
    /// core's reference simulator; the plugin does these as hard constraints instead).
    StepReport step(std::span<const Vec3> external, double h);

    /// Contacts of the last step, one per (point, obstacle).
    const std::vector<ObstacleSet::Contact>& contacts() const { return contacts_; }

    double kineticEnergy() const;
    double elasticEnergy() const;
    /// Gravitational potential -sum m_i g.x_i, J.
    double potentialEnergy() const;

private:
    MassSpringModel model_;
    SimulationOptions options_;
    PointState state_;
    ObstacleSet obstacles_;
    std::vector<Vec3> force_, predicted_, vPredicted_;
    std::vector<ObstacleSet::Contact> contacts_, raw_;
};

}  // namespace protoplan::plugins::dynamics_mass_spring
