#pragma once

/// @file
/// SceneModel: a study compiled once into immutable data — bodies with their geometry and
/// mass properties, robots with start and goal, joints, obstacle motion scripts, the
/// constraint and component specifications and the simulation settings. Everything that
/// changes during a run lives in RunState (protoplan/run_state.h). A SceneModel is never
/// modified after compilation; all its members may be read from any thread.
///
/// Frames: every body has a *mesh frame*, the frame its mesh vertices are given in. Poses
/// in the model and in the run state are mesh-frame poses in the world. The centre of mass
/// and the inertia tensor are given in the mesh frame.
///
/// Ownership: the host's study compiler builds the model (robot builders contribute robots,
/// bodies and joints through RobotBuild) and owns it for the whole command; every component
/// receives it by const reference and may keep that reference for its own life. Indices
/// (bodies, robots, joints) are positions in the model's vectors and are stable.

#include "protoplan/geometry.h"
#include "protoplan/mesh.h"
#include "protoplan/params.h"

#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace protoplan::sdk {

/// One keyframe of an obstacle script: the mesh-frame pose at `time` (s from run start).
struct Keyframe {
    double time = 0;  ///< s from the run's start
    Pose pose;        ///< the body's mesh-frame pose in the world at that time
};

/// How an obstacle moves. The engine samples a script only at the current simulated time;
/// no component may look ahead (the planner reacts to current poses only).
struct MotionScript {
    /// Static: the body stays at its initial pose; Keyframes: `keyframes`; Velocity: constant
    /// `linearVelocity` and `angularVelocity` from the initial pose.
    enum class Type { Static, Keyframes, Velocity };
    /// How a pose between two keyframes is found (see `interpolation`).
    enum class Interpolation { Linear, Step, Smooth };

    Type type = Type::Static;  ///< which of the fields below apply
    /// Keyframes: times strictly increasing; before the first the first pose holds, after
    /// the last the last pose holds unless `loop` is set.
    std::vector<Keyframe> keyframes;
    /// Linear: lerp/slerp; Step: hold each keyframe; Smooth: smoothstep-eased lerp/slerp.
    Interpolation interpolation = Interpolation::Linear;
    /// Velocity: constant linear velocity of the mesh-frame origin (m/s, world) and angular
    /// velocity about that origin (rad/s, world axes):
    Vec3 linearVelocity = Vec3::Zero();
    Vec3 angularVelocity = Vec3::Zero();
    /// Keyframes: repeat with the period of the last keyframe time (when it is > 0). Velocity:
    /// when `loop` is set and `period` > 0, restart from the initial pose every `period`
    /// seconds (a conveyor's loop); the study compiler sets `loop` exactly when the study gives
    /// a period > 0 ("period": 0 means never). Keyframes ignore `period`.
    bool loop = false;
    double period = 0;  ///< s

    /// True for Type::Static (the engine then never samples it).
    bool isStatic() const { return type == Type::Static; }
    /// The mesh-frame pose at simulated time `t` (s, t >= 0) for a body starting at `initial`.
    /// Keyframes replace `initial` (it is used only when the list is empty).
    Pose sample(const Pose& initial, double t) const;
};

/// A robot's body (simulated by the dynamics) or an obstacle (kinematic: placed by its script).
enum class BodyRole { Robot, Obstacle };

/// Surface appearance beyond the colour: a Blinn-Phong highlight.
struct Material {
    float specular = 0.18f;  ///< highlight strength in [0, 1]
    float shininess = 32;    ///< highlight exponent in [1, 512]: higher is smaller and sharper
};

/// A named part of a body's surface (the bonnet of a car, a door): the triangles whose centroid
/// lies in `box` and whose outward normal is within `maxAngle` of `facing`, all in the body's
/// mesh frame. Samplers lay paths over it; analyses measure what reached it.
struct SurfaceRegion {
    std::string name;  ///< unique on its body (Body::findRegion); named by samplers and outputs
    /// Centroids must lie in it (inclusive), mesh frame; the default holds everything.
    Aabb box{Vec3::Constant(-std::numeric_limits<double>::infinity()), Vec3::Constant(std::numeric_limits<double>::infinity())};
    Vec3 facing = Vec3::UnitZ();  ///< unit
    double maxAngle = M_PI;       ///< rad; pi: any orientation
};

/// Indices of the triangles of `mesh` in `region` (mesh frame), in mesh order; degenerate
/// (zero-area) triangles are never in a region.
std::vector<int> regionTriangles(const Mesh& mesh, const SurfaceRegion& region);

/// A rigid body (or, for deformable robots, the rest shape of one). Mass properties are in the
/// mesh frame: `centerOfMass` is a point of the mesh frame, `inertia` is about the centre of
/// mass with mesh-frame axes.
struct Body {
    std::string name;  ///< unique among all bodies of the study (robots' and obstacles')
    BodyRole role = BodyRole::Obstacle;  ///< robot body or obstacle
    int robot = -1;  ///< index into SceneModel::robots, -1 for obstacles
    /// Collision geometry in the mesh frame; never null in a compiled model, possibly empty (a
    /// link that is only a frame). Shared, immutable: bodies may share one mesh (a chain's
    /// links), which point queries and caches exploit.
    std::shared_ptr<const Mesh> mesh;
    std::shared_ptr<const Mesh> visualMesh;  ///< drawn instead of `mesh` when set (a URDF's visuals)
    std::string meshFile;  ///< as the study names it
    std::string meshHash;  ///< contentHash() of the mesh
    bool closed = false;   ///< isClosed(mesh): containment and volume are meaningful
    /// Mesh-frame pose in the world at t = 0 (a robot body: in its start configuration).
    Pose initialPose;
    bool solid = true;  ///< false: permeable, never in a collision pair
    /// A closed mesh whose inside is free space (a vessel, a room): only its surface counts, so a
    /// body wholly inside it is not in collision with it (obstacle.hollow). Solid by default.
    bool hollow = false;
    double mass = 1;    ///< kg; 0 for obstacles (kinematic)
    /// Mesh frame, m; for an obstacle the volume centroid (closed mesh) or the box centre.
    Vec3 centerOfMass = Vec3::Zero();
    Mat3 inertia = Mat3::Identity();  ///< kg m^2 about the centre of mass, mesh-frame axes
    MotionScript motion;  ///< obstacles only
    std::array<float, 4> color{0.7f, 0.7f, 0.7f, 1.0f};  ///< linear RGBA in [0, 1]; alpha is the opacity
    Material material;       ///< how the renderer shades it (colour aside)
    Aabb localBounds;        ///< of the mesh, mesh frame
    double featureSize = 0;  ///< smallestExtent(mesh), m
    double boundingRadius = 0;  ///< of the mesh about the centre of mass, m
    std::vector<SurfaceRegion> regions;  ///< named parts of its surface
    /// The region of that name, null if none (points into `regions`).
    const SurfaceRegion* findRegion(const std::string& name) const {
        for (const auto& r : regions)
            if (r.name == name) return &r;
        return nullptr;
    }
};

/// Fixed: no motion; Revolute: a turn about `axis` (may be limited); Continuous: an unlimited
/// turn; Prismatic: a slide along `axis` (may be limited); Ball: any turn about the origin.
enum class JointType { Fixed, Revolute, Continuous, Prismatic, Ball };

/// A joint between two bodies (parent -1 = world). `origin` is the joint frame in the
/// parent's mesh frame at zero joint position; `axis` is a unit vector in the joint frame.
struct Joint {
    std::string name;                   ///< as its description (a URDF) or the study names it
    JointType type = JointType::Fixed;  ///< how the child may move
    int parent = -1;  ///< index into SceneModel::bodies, -1: the world
    int child = -1;   ///< index into SceneModel::bodies (a robot body)
    Pose origin;      ///< the joint frame in the parent's mesh frame (see above)
    Vec3 axis = Vec3::UnitZ();  ///< unit, joint frame (Revolute, Continuous, Prismatic)
    bool limited = false;       ///< `lower` and `upper` apply (Revolute and Prismatic only)
    double lower = 0, upper = 0;  ///< rad or m
    /// The joint's position (rad or m) in the bodies' initial poses; positions are measured
    /// from there, so limits and goals are in the joint's own coordinates (a URDF's).
    double initialPosition = 0;
    /// A joint that follows another (a URDF `<mimic>`): its position is always mimicMultiplier
    /// times joint `mimic`'s plus mimicOffset (rad or m), so it is no degree of freedom of its
    /// own. `mimic` indexes SceneModel::joints (in a SceneDescription, its `joints`); -1: the
    /// joint is independent.
    int mimic = -1;
    double mimicMultiplier = 1;  ///< see `mimic`
    double mimicOffset = 0;      ///< see `mimic`, rad or m
    /// The largest speed the description allows (a URDF `<limit velocity>`), rad/s or m/s; 0:
    /// none given. Samplers and path following may use it to time a joint-space path.
    double maxVelocity = 0;
};

/// A robot's goal: a pose of its reference frame (position and, optionally, orientation), or a
/// joint configuration, or both; it may ride on a moving body.
struct Goal {
    Vec3 position = Vec3::Zero();  ///< world, at t = 0 (where an attached goal starts)
    bool hasOrientation = false;   ///< the orientation below is part of the goal
    Quat orientation = Quat::Identity();  ///< of the reference frame, world, at t = 0
    double positionTolerance = 1e-3;    ///< m
    double orientationTolerance = 0.05;  ///< rad
    /// Joint-space goal: (index into SceneModel::joints, position); reached when every joint is
    /// within `jointTolerance` of it. The pose above is then the configuration's end-effector pose.
    std::vector<std::pair<int, double>> configuration;
    double jointTolerance = 0.01;  ///< rad or m
    /// A body the goal moves with (-1: the world); `local` is the goal pose in its frame
    /// (its mesh frame). The engine moves RobotState::goal with the body every step:
    int attachedTo = -1;
    Pose local;
    /// The goal counts as reached only after the reference frame stayed within tolerance this
    /// long, s.
    double holdTime = 0;
    /// The goal is the guiding path's last milestone, whatever the sampler lays out (a path to
    /// follow, such as paint strokes, rather than a place to reach); `position` is then unused.
    bool endOfPath = false;
};

/// A named frame fixed on a body (a URDF link on the body its fixed joints were lumped into).
struct Frame {
    std::string name;  ///< the link's name (Robot::findFrame)
    int body = -1;     ///< index into SceneModel::bodies
    Pose pose;  ///< in the body's frame
};

/// What the robot's kind declares about it (its RobotBuilderProvider sets these): what the
/// host's loop, metrics and `verify` need to know, so that they never compare kind names.
struct RobotProperties {
    /// The dynamics keeps the robot's joints as its own coordinates — RobotState::q holds one
    /// position per entry of Robot::joints, from each joint's initialPosition — and resolves the
    /// robot's contacts and joint limits itself: no `joints` / `joint_limits` constraint holds
    /// them, the limit metric reads q, and `verify` moves its links between recorded states
    /// through the interpolated joint positions (a chain).
    bool reducedCoordinates = false;
    /// The first body is free (no joint to the world; Robot::joints has one entry fewer than
    /// Robot::bodies): `verify` moves each link rigidly between recorded states (a cable).
    bool freeBase = false;
    /// The robot is one body whose mesh is its rest shape and whose vertices the dynamics
    /// simulates as the first points of RobotState::points (world frame). The host writes them
    /// into the collision world after every step, records them with every state and `verify`
    /// re-checks them.
    bool deformable = false;
    /// How a chain lies at the end of a run (support, unsupported spans, bends: SPEC §2's path
    /// quality) is measured: each body is a link whose axis runs along its mesh frame's x axis
    /// from 0 to `linkLength`, a cylinder of `linkRadius`.
    bool routeMetrics = false;
    double linkLength = 0;  ///< m
    double linkRadius = 0;  ///< m
    /// The point-system relaxation (SPEC §1) shares a displacement of the reference body among
    /// this many bodies, since their points weigh alike: soft constraints scale pulls on the
    /// reference body by it (SceneModel::pullMass, pullScale). 1 for robots whose dynamics
    /// moves their bodies itself; an arm of point-constraint joints sets its body count.
    double pullScale = 1;
};

/// A robot: the bodies it is made of, its start and goal, and the user's waypoints.
struct Robot {
    std::string name;  ///< the study entry's "name"
    /// The kind of dynamics it needs ("rigid", "articulated", "chain", "deformable"): the
    /// study's dynamics provider must list it in DynamicsProvider::robotTypes().
    std::string type;
    RobotProperties properties;  ///< what its kind declares (set by its builder)
    std::vector<int> bodies;     ///< indices into SceneModel::bodies, consecutive, in build order
    int referenceBody = -1;  ///< body whose frame the goal and waypoints refer to
    /// The reference frame in the reference body's frame (an end effector on its link);
    /// identity for a rigid robot.
    Pose referenceFrame;
    /// The reference frame's world pose when its body is at `bodyPose`.
    Pose reference(const Pose& bodyPose) const { return bodyPose * referenceFrame; }
    /// Indices into SceneModel::joints of the joints between this robot's bodies (and of its
    /// base), in the order of its description.
    std::vector<int> joints;
    /// Pairs of its own bodies that are not joined to each other are collision pairs.
    bool selfCollision = false;
    /// Its links as frames (articulated robots); empty for a rigid robot.
    std::vector<Frame> frames;
    /// The frame of that name, null if none (points into `frames`).
    const Frame* findFrame(const std::string& name) const {
        for (const auto& f : frames)
            if (f.name == name) return &f;
        return nullptr;
    }
    /// The reference body's mesh-frame pose in the world at t = 0 (reference(start) is the
    /// reference frame's).
    Pose start;
    Goal goal;  ///< where it should get to
    std::vector<Vec3> waypoints;  ///< user waypoints for the reference body, world frame
    /// Empty, or one per waypoint: the turn of the reference frame from the previous waypoint
    /// (the start for the first) to this one — about `axis` (world, unit) by `angle` rad, which
    /// may exceed pi (a screw winds several turns); a zero axis keeps the orientation.
    struct Turn {
        Vec3 axis = Vec3::Zero();  ///< world, unit; zero: no turn
        double angle = 0;          ///< rad, may exceed pi
    };
    std::vector<Turn> waypointTurns;  ///< see Turn: empty, or one per waypoint
    /// Settings of its kind for its dynamics, as its builder writes them (a chain's link count
    /// and free base, a deformable robot's model and material); read by the dynamics provider.
    nlohmann::json options = nlohmann::json::object();
};

/// A component the study names: provider kind, name and validated parameters. The kind is
/// implied by the SceneModel member that holds it.
struct ComponentSpec {
    std::string name;     ///< the provider's name ("fcl", "gauss_seidel")
    ParamValues params;   ///< validated against the provider's parameters, defaults filled in
    std::string pointer;  ///< where in the study it was named
};

/// One entry of the study's "constraints" list (or one the scene implies: see
/// SceneModel::constraints).
struct ConstraintSpec {
    std::string type;     ///< the constraint provider's name ("goal_attraction")
    ParamValues params;   ///< validated, defaults filled in; without the "type" key
    std::string pointer;  ///< the entry ("/constraints/3"); "/scene/joints" for an implied one
};

/// The study's "simulation" section, validated (the loop's own settings, which plugins never
/// see, are the host's: app::EngineSettings).
struct SimulationSettings {
    double timeStep = 0.002;     ///< h, s
    std::int64_t maxSteps = 100000;  ///< the run fails at this many steps (`run --max-steps` overrides it)
    /// Stuck when the closest approach of a robot to its current target has not improved by
    /// `stuckProgress` metres within `stuckSteps` steps (a study's stuck_time in simulated
    /// seconds, rounded up to whole steps; 2 s by default).
    std::int64_t stuckSteps = 1000;
    double stuckProgress = 1e-4;  ///< m
    /// A waypoint counts as passed when the reference body is within this distance, m.
    double milestoneTolerance = 2e-3;
    /// ... and, on a guiding path of poses (GuidingPath::orientations), within this angle of its
    /// orientation, rad.
    double milestoneAngleTolerance = 0.05;
    /// ... and, on a guiding path in joint space (GuidingPath::configurations), the largest joint
    /// error within which a milestone's configuration counts as passed (rad or m); the stuck
    /// test then measures that error (rad or m) instead of the reference body's distance.
    double milestoneJointTolerance = 0.05;
    /// Steps between recorded trajectory states (1 = every step).
    std::int64_t recordEvery = 1;
};

/// The compiled study (see the file comment).
struct SceneModel {
    std::string name;         ///< the study's "name"
    std::string studyFile;    ///< path as given on the command line
    std::string studyDir;     ///< directory relative files were resolved against (absolute)
    std::string studySha256;  ///< of the study file's bytes
    std::uint64_t seed = 0;   ///< the study's "seed" (`run --seed` overrides it for a run)

    /// Every body: the robots' bodies first (entry by entry, in build order), then the obstacles.
    std::vector<Body> bodies;
    std::vector<Robot> robots;  ///< in the order of the study's scene.robots
    /// Every joint: the robots' (in build order), then the study's scene.joints.
    std::vector<Joint> joints;
    /// Pairs of body indices (first < second) that must never interpenetrate: every pair of
    /// solid bodies with at least one robot body, minus pairs joined by a joint, pairs of one
    /// robot's own bodies unless Robot::selfCollision, the study's allow_contact pairs and the
    /// builders' RobotBuild::allowedPairs.
    std::vector<std::pair<int, int>> collisionPairs;
    /// Collision pairs that may be in contact at the start (an interference fit as authored):
    /// they may separate but never deepen — exempt while their interpenetration stays within
    /// `initialContactTolerance` of what it was at the start, enforced from the first recorded
    /// state at which they are apart.
    std::vector<std::pair<int, int>> initialContactPairs;
    /// How much an initially interpenetrating pair's interpenetration (its deepest contact) may
    /// grow while it is exempt, m (scene.initial_contact_tolerance).
    double initialContactTolerance = 1e-5;

    /// The study's constraints in order, then the ones the scene implies when the study does
    /// not list them: "joints" (for joints not kept by a reduced-coordinates dynamics) and
    /// "joint_limits" (when such a joint is limited).
    std::vector<ConstraintSpec> constraints;
    /// The study's components (sampler "waypoints" when it names none):
    ComponentSpec dynamics, collision, solver, sampler;
    SimulationSettings simulation;  ///< the study's "simulation" section

    /// Index of the body / robot of that name, -1 if none:
    int findBody(const std::string& name) const;
    int findRobot(const std::string& name) const;
    /// Every body's pose at t = 0 (robots at their start, obstacles at their initial pose).
    std::vector<Pose> initialPoses() const;
    /// Collision pairs that involve `body`.
    std::vector<std::pair<int, int>> pairsOf(int body) const;
    /// Total triangle count of all bodies (a mesh shared by several bodies counts for each).
    std::size_t triangleCount() const;
    /// The mass soft constraints scale a pull on a robot's reference body by, so that the body
    /// takes about the acceleration asked for, kg: the robot's total mass, or, when its
    /// RobotProperties::pullScale is not 1, the reference body's mass times that scale (an arm
    /// whose relaxation shares a displacement of one link among all the links it drags).
    /// `robot` must be a valid index (not checked).
    double pullMass(int robot) const;
    /// RobotProperties::pullScale: what torques on the reference body are scaled by.
    double pullScale(int robot) const;
    /// The angle of a revolute or continuous joint in `poses` (one per body): the joint's
    /// initialPosition plus the child's turn about the joint axis relative to the parent since
    /// t = 0 (the bodies' initial poses), wrapped to [-pi, pi], rad. The type is not checked.
    double jointAngle(const Joint& joint, const std::vector<Pose>& poses) const;
    /// The position of any joint in `poses`: jointAngle() for revolute and continuous joints,
    /// the child's slide along the axis (m) for prismatic ones, both from the joint's
    /// initialPosition; 0 for ball and fixed joints.
    double jointPosition(const Joint& joint, const std::vector<Pose>& poses) const;
    /// How far a limited revolute or prismatic joint is outside its limits in `poses` (rad or
    /// m), signed: position - upper above them, position - lower below them, 0 within them or
    /// for any other joint. A revolute joint's angle is taken in the turn centred on the middle
    /// of its limits; limits that span a full turn or more do not limit it.
    double jointLimitError(const Joint& joint, const std::vector<Pose>& poses) const;
    /// |jointLimitError()|.
    double jointLimitExcess(const Joint& joint, const std::vector<Pose>& poses) const;
};

}  // namespace protoplan::sdk
