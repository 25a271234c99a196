#pragma once

/// @file
/// RunState: everything that changes during one run of a SceneModel — time, body poses and
/// velocities, per-robot generalised coordinates and guiding-path progress, the contacts of
/// the last step, and the run's random number generator. One RunState per run (per thread);
/// it is plain data that the engine copies to keep the previous step.

#include "protoplan/geometry.h"
#include "protoplan/rng.h"

#include <cstdint>
#include <vector>

namespace protoplan::sdk {

/// Kinematic state of one body: mesh-frame pose, velocity of the centre of mass and angular
/// velocity, all in world coordinates (m/s, rad/s).
struct BodyState {
    Pose pose;
    Vec3 linearVelocity = Vec3::Zero();
    Vec3 angularVelocity = Vec3::Zero();
};

/// Sets `b`'s velocities to those of its motion from `before` to `b.pose` over h seconds (the
/// centre of mass `centerOfMass`, mesh frame, and the turn), as position-based corrections do;
/// nothing when h <= 0.
void setVelocityFromMotion(BodyState& b, const Vec3& centerOfMass, const Pose& before, double h);

/// A contact between two bodies: `point` in the world, `normal` a unit vector pointing from
/// body A towards body B, `depth` the penetration depth (m, >= 0).
struct Contact {
    int bodyA = -1;
    int bodyB = -1;
    Vec3 point = Vec3::Zero();
    Vec3 normal = Vec3::UnitZ();
    double depth = 0;
};

/// A guiding path for a robot's reference body: milestones in the world frame, in order; the
/// last one is the goal position.
struct GuidingPath {
    std::vector<Vec3> milestones;
};

/// Per-robot state. `q` / `qd` are generalised coordinates owned by the dynamics provider
/// (empty for rigid robots, whose state is their BodyState); `points` are owned by
/// dynamics that simulate point sets (deformable robots).
struct RobotState {
    std::vector<double> q, qd;
    std::vector<Vec3> points;
    GuidingPath guide;
    int milestone = 0;          ///< index of the milestone currently pursued
    Vec3 target = Vec3::Zero();  ///< position of that milestone
    Pose goal;                   ///< the goal pose now (it moves when attached to a body)
    bool reached = false;
    double withinSince = -1;  ///< time since which the goal tolerance holds, -1: not within it
    double pathLength = 0;  ///< distance travelled by the reference body so far, m
};

struct RunState {
    double time = 0;         ///< simulated time, s
    std::int64_t step = 0;   ///< number of completed steps
    std::vector<BodyState> bodies;   ///< one per SceneModel::bodies
    std::vector<RobotState> robots;  ///< one per SceneModel::robots
    std::vector<Contact> contacts;   ///< contacts resolved during the last step
    /// SceneModel::initialContactPairs not yet separated (exempt from non-penetration).
    std::vector<std::pair<int, int>> suspendedPairs;
    Rng rng;

    /// Every body's pose, indexed like SceneModel::bodies.
    std::vector<Pose> poses() const;
    /// The same into `out`, reusing its storage (for per-step code).
    void copyPoses(std::vector<Pose>& out) const;
};

}  // namespace protoplan::sdk
