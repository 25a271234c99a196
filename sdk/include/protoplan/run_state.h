#pragma once

/// @file
/// RunState: everything that changes during one run of a SceneModel — time, body poses and
/// velocities, per-robot generalised coordinates and guiding-path progress, the contacts of
/// the last step, and the run's random number generator. One RunState per run (per thread);
/// it is plain data that the engine copies to keep the previous step (and restores when it
/// backtracks, the generator's state included).
///
/// Who writes what: the host creates it (bodies at their initial poses, robots sized to the
/// model, the Rng seeded), owns time, step, the obstacles' states, the guiding-path fields and
/// the suspended pairs; the dynamics writes the robot bodies' states and q, qd, points; hard
/// constraints correct the robot bodies' states (and points) during relaxation and append the
/// contacts they resolve. Not thread-safe.

#include "protoplan/geometry.h"
#include "protoplan/rng.h"

#include <cstdint>
#include <vector>

namespace protoplan::sdk {

/// Kinematic state of one body: mesh-frame pose, velocity of the centre of mass and angular
/// velocity, all in world coordinates (m/s, rad/s).
/// Obstacles' velocities are set by the host from their scripts (the backward difference over
/// the step; zero at the start).
struct BodyState {
    Pose pose;                            ///< mesh-frame pose in the world
    Vec3 linearVelocity = Vec3::Zero();   ///< of the centre of mass, world frame, m/s
    Vec3 angularVelocity = Vec3::Zero();  ///< world axes, rad/s
};

/// Sets `b`'s velocities to those of its motion from `before` to `b.pose` over h seconds (the
/// centre of mass `centerOfMass`, mesh frame, and the turn, taken the short way round), as
/// position-based corrections do; nothing when h <= 0.
void setVelocityFromMotion(BodyState& b, const Vec3& centerOfMass, const Pose& before, double h);

/// A contact between two bodies: `point` in the world, `normal` a unit vector pointing from
/// body A towards body B, `depth` the penetration depth (m, >= 0).
/// Plain data, reported by collision worlds (CollisionResult::contacts) and recorded in
/// RunState::contacts.
struct Contact {
    int bodyA = -1;               ///< index into SceneModel::bodies
    int bodyB = -1;               ///< index into SceneModel::bodies
    Vec3 point = Vec3::Zero();    ///< world frame, m
    Vec3 normal = Vec3::UnitZ();  ///< unit, world frame, from A towards B
    double depth = 0;             ///< penetration depth, m, >= 0
};

/// A guiding path for a robot's reference body: milestones in the world frame, in order; the
/// last one is the goal position.
/// Produced by a Sampler (SamplerResult::path); the host keeps it in RobotState::guide.
struct GuidingPath {
    std::vector<Vec3> milestones;  ///< world frame, m, in the order they are followed
    /// Empty, or one orientation per milestone (of the reference frame, world): a path of poses,
    /// such as a screw motion. A milestone then counts as passed only when the reference frame
    /// is also within simulation.milestone_angle_tolerance of its orientation, and milestones
    /// are passed in order only (a later one with the same pose one turn on is not the same).
    std::vector<Quat> orientations;
    bool oriented() const { return !orientations.empty(); }  ///< true when the path is one of poses (see `orientations`)
    /// Empty, or one configuration per milestone: a path in the robot's joint space (from a
    /// sampler that plans the joints, such as "ompl"), which joint-space path following tracks.
    /// Each holds one position per Robot::joints entry in the joints' own coordinates (as
    /// Joint::lower/upper and goals: a URDF's), a fixed joint's 0; `milestones` are the
    /// reference frame's positions at those configurations.
    std::vector<std::vector<double>> configurations;
    /// True when the path is one of configurations (see `configurations`).
    bool jointSpace() const { return !configurations.empty(); }
};

/// Per-robot state. `q` / `qd` are generalised coordinates owned by the dynamics provider
/// (empty for rigid robots, whose state is their BodyState); `points` are owned by
/// dynamics that simulate point sets (deformable robots). The fields from `guide` on are the
/// host's (its goal tracking); components read them.
struct RobotState {
    /// Generalised positions (rad or m) and velocities (rad/s or m/s); for a robot in reduced
    /// coordinates one per Robot::joints entry, measured from each joint's initialPosition.
    std::vector<double> q, qd;
    /// Simulated points, world frame, m; for a deformable robot the first ones are its mesh's
    /// vertices (RobotProperties::deformable).
    std::vector<Vec3> points;
    GuidingPath guide;           ///< the sampler's path the soft constraints follow
    int milestone = 0;           ///< index of the milestone currently pursued
    Vec3 target = Vec3::Zero();  ///< position of that milestone
    Pose goal;                   ///< the goal pose now (it moves when attached to a body)
    bool reached = false;        ///< the goal was reached (and held for Goal::holdTime)
    double withinSince = -1;  ///< time since which the goal tolerance holds, -1: not within it
    double pathLength = 0;  ///< distance travelled by the reference frame so far, m
};

/// The whole state of one run (see the file comment for who writes which part).
struct RunState {
    double time = 0;         ///< simulated time, s
    std::int64_t step = 0;   ///< number of completed steps
    std::vector<BodyState> bodies;   ///< one per SceneModel::bodies
    std::vector<RobotState> robots;  ///< one per SceneModel::robots
    /// Contacts resolved during the last step, appended by the dynamics and the hard
    /// constraints; the host drops the step before's once the dynamics has stepped, so the soft
    /// forces of a step see the contacts of the step before it.
    std::vector<Contact> contacts;
    /// SceneModel::initialContactPairs not yet separated (exempt from non-penetration).
    std::vector<std::pair<int, int>> suspendedPairs;
    Rng rng;  ///< the run's only source of randomness, seeded from the study (or --seed)

    /// Every body's pose, indexed like SceneModel::bodies.
    std::vector<Pose> poses() const;
    /// The same into `out`, reusing its storage (for per-step code).
    void copyPoses(std::vector<Pose>& out) const;
};

}  // namespace protoplan::sdk
