#pragma once

// The "articulated" dynamics provider (SPEC §3): robots of type "chain" — serial chains or trees
// of rigid links on 1-DOF joints from a fixed or a free base — in reduced coordinates, advanced by Featherstone's
// DCA, full or adaptive (Redon), with contacts and joint limits handled here rather than by the
// hard-constraint solver (a link moved on its own would tear the chain).
//
// One step of h seconds, per chain (the seed's Algorithm 1):
//  1. soft forces: the host's force field gives every link a wrench (plus the provider's own
//     viscous `link_drag` -c m v on each link's centre of mass, a stand-in for friction and air); their damping D = -dF/dv
//     (estimated per link by a velocity difference, one more evaluation) is taken implicitly as
//     added inertia h D at the link (explicitly, a gain D on a link of effective mass m/4 would
//     need D h < m/2); joint damping -c qdot, implicit as joint armature h c;
//  2. adaptive selection (every `reprioritize_every` steps) from the metrics of the state; the
//     inactive joints get qdot = 0 — joints leaving the active set through joint impulses that
//     stop them as an inelastic lock would (the rest of the chain keeps its generalized
//     momentum: Dca::lockedRates, one pass for all of them) — and their subtrees are rigidified;
//  3. reduced accelerations, qdot += h qddot on the active joints;
//  3b. (penalty_stiffness > 0) penalty contacts, SPEC 2: the contacts of step 4 are found before
//     the accelerations, and each within the band `penalty_distance` of the shell pushes its
//     link with k (band - gap) - c v_n >= 0 along its normal, an external force of step 3; the
//     impulses of step 4 still keep the shells out (hard non-penetration);
//  4. contacts: every link is a swept sphere (its axis segment, shell radius covering its mesh)
//     tested against the obstacles' surfaces — broad phase: the boxes of the assembly tree's
//     nodes (each holding its links' spheres grown by the search distance) from the root down
//     against each obstacle's BVH, a node meeting no triangle box skipped with all its links;
//     then each remaining link's points along its axis against the triangles (the collision world's point queries,
//     through its BVH) —; each contact with gap g (m) and normal velocity
//     v_n asks v_n >= -g/h (approach no further than the gap; beta g/h out when g < 0).
//     Impulses along the normals are found by projected Jacobi sweeps, each applied to the
//     hybrid body (rigidified subtrees act as single links) by one impulse pass of the DCA,
//     sized first with the free compliance of the contact's rigid piece (its link or its
//     rigidified subassembly; pieces welded to the base are left out), then with the response
//     measured (secant), accumulated and kept >= 0. Joint limits take part as unilateral joint
//     constraints (a joint impulse: a moment pair about a hinge's axis, a force pair along a
//     slider's), their compliance (M^-1)_jj exact, from one impulse pass each;
//  5. q += h qdot; a joint still past a limit (the sweeps stopped early) is put back on it
//     (its position only);
//  6. link poses and velocities from forward kinematics into the run state, q/qdot into the
//     robot state.
//
// Free base (the study's `free_base`: link 0, the head, has no joint): the model's base is link
// 0's body, its model links are links 1..n-1 (dof j = SceneModel joint `joints[j]`, between
// links j and j+1). The base state (BaseState: pose of the head's frame in the model frame, and
// twist [w; v_o] on model axes, v_o the velocity of its origin) is kept in ChainRobot::baseState
// next to q/qd. Steps 3 and 4 use Dca's BaseState overloads (the head's own forces, gravity,
// contacts and joint impulses on it move the base), and the base is integrated like the joints,
// semi-implicit Euler: w += h dw/dt, v_o += h a_o (a_o = classical acceleration of the origin),
// then origin += h v_o and orientation = exp(h w) R, renormalised. Adaptive modes rank and lock
// the joints only: the metrics come from the BaseState pass, the base is always simulated, and
// a leaving joint's inelastic lock impulses change the base twist too.
//
// Run-state layout: bodies[link i].pose/velocities = every link's (link 0 = the head = the base
// pose; linear velocity at each link's centre of mass) in both cases; robots[r].q, qd = the
// joint positions and rates, one per robot joint (n with a fixed base, n-1 with a free one), so
// that the host and constraints read them as reduced coordinates; a free base's pose and twist
// are read from link 0's body state (its pose; angular velocity w; v_o = linear velocity - w x
// (R com)).

#include "adaptive.h"
#include "chain_model.h"
#include "dca.h"

#include "protoplan/dynamics.h"
#include "protoplan/phase_timing.h"
#include "protoplan/util/mesh_query.h"

#include <memory>
#include <unordered_map>
#include <vector>

namespace protoplan::plugins::dynamics_articulated {

struct ChainDynamicsOptions {
    sdk::Vec3 gravity = sdk::Vec3::Zero();  ///< m/s^2, world
    double jointDamping = 0;                ///< N m s/rad (N s/m for a prismatic joint)
    enum class Adaptive { Off, Threshold, Count } adaptive = Adaptive::Off;
    double epsilon = 0;         ///< threshold mode, (rad/s^2)^2
    int activeJoints = -1;      ///< count mode
    AdaptiveDynamics::Metric metric = AdaptiveDynamics::Metric::Acceleration;
    /// How the metrics are computed: a full DCA pass, or Redon's quadratic forms in the handle
    /// forces (AdaptiveDynamics::selectByForces) with the given refresh.
    AdaptiveDynamics::Metrics metrics = AdaptiveDynamics::Metrics::FullPass;
    Dca::MetricRefresh refresh = Dca::MetricRefresh::Changed;
    int reprioritizeEvery = 1;  ///< steps between selections
    int contactIterations = 30;  ///< projected Jacobi sweeps per step, at most (they stop once no constraint is violated)
    double contactMargin = 0;   ///< m; 0 = the shell radius (speculative contacts within it)
    double pushOut = 0.2;       ///< beta: fraction of a penetration removed per step
    double contactSkin = 0;     ///< m added to every link's shell radius (a clearance kept)
    double linkDrag = 0;          ///< viscous drag on every link, F = -c m v (1/s), taken implicitly
    double penaltyStiffness = 0;  ///< k of SPEC 2's penalty contacts k N d, N/m; 0 = none
    double penaltyDamping = 0;    ///< N s/m, on the approach speed
    double penaltyDistance = 0;   ///< m: the band beyond each link's shell where penalty forces act (d = band - gap)
    bool implicitDamping = true;
    bool feedAlwaysActive = true;  ///< adaptive modes keep prismatic joints active  ///< soft forces' -dF/dv per link, taken as added inertia h D
};

/// Where a contact sample near a surface was at the last step (obstacle frame): the direction
/// from its nearest surface point, the sample's position, its distance (negative once it has
/// gone through), and whether it had gone through and is being pushed back.
struct SampleSide {
    sdk::Vec3 out, point;
    double distance = 0;
    bool crossed = false;
};

/// One chain robot's model and scratch.
struct ChainRobot {
    int robot = -1;
    /// A URDF arm (robot type "arm", arm_contacts.cpp): links of any shape, whose contacts come
    /// from the collision world's distance queries on their meshes (self-collisions between its
    /// links included), a base body welded to the model frame, joints measured from their
    /// initial positions and mimic joints held to their sources.
    bool arm = false;
    int baseBody = -1;              ///< arm: the body its base joint fixes (held at `base`)
    std::vector<int> slot;          ///< arm: per dof, its entry in Robot::joints (RobotState::q's layout)
    int robotJoints = 0;            ///< arm: Robot::joints' size
    Eigen::VectorXd q0;             ///< per dof, the joint's initial position (0 for a chain's); limits are absolute
    struct Mimic {
        int dof, source;  ///< q0 + q of `dof` = ratio (q0 + q of `source`) + offset
        double ratio, offset;
    };
    std::vector<Mimic> mimics;                ///< arm: its mimic joints
    std::vector<std::vector<int>> partners;   ///< arm: per link, the bodies it may touch (collision pairs)
    std::vector<int> linkOfBody;              ///< arm: per model body, its link index here, -1
    /// Per (link, obstacle, sample) near a surface: the side of it the sample was last on
    /// (findContacts keeps contacts on it); and the next step's, being built.
    std::unordered_map<std::uint64_t, SampleSide> side, sideNext;
    std::vector<int> bodies;  ///< link i's body
    std::vector<int> joints;  ///< SceneModel joint of dof j (= of link j, or of link j+1 with a free base)
    sdk::Pose base;           ///< world pose of the model frame (joint 0's origin; a free head's starting pose)
    ChainModel model;         ///< in the model frame
    bool freeBase = false;    ///< link 0 is the model's free base (no joint), links 1.. its model links
    BaseState baseState;      ///< free base: head pose in the model frame, twist [w; v_o] (model axes)
    spatial::Vec6 baseAcc = spatial::Vec6::Zero(), dTwist = spatial::Vec6::Zero();  ///< free base scratch
    int links() const { return int(bodies.size()); }
    /// DCA body of link i (body 0 is the world for a fixed base, the head for a free one).
    int body(int link) const { return freeBase ? link : link + 1; }
    /// dof moving link i (-1: the free head), and the link dof j moves.
    int dofOf(int link) const { return freeBase ? link - 1 : link; }
    int childLink(int dof) const { return freeBase ? dof + 1 : dof; }
    /// Link that link i hangs from (-1: the world). A serial chain's is i - 1; a tree's branches
    /// leave from any earlier link.
    int parentLink(int link) const { return freeBase && link == 0 ? -1 : childLink(model.links[dofOf(link)].parent); }
    /// Centre of mass of link i in its frame.
    const Eigen::Vector3d& com(int link) const {
        return freeBase && link == 0 ? model.baseCom : model.links[dofOf(link)].com;
    }
    std::unique_ptr<AdaptiveDynamics> adaptive;
    std::vector<double> length;  ///< axis segment of each link, m (from its joint along x)
    std::vector<double> shell;   ///< swept-sphere radius of each link, m
    std::vector<int> samples;    ///< points along the axis tested per link
    std::vector<std::vector<int>> obstacles;  ///< per link: obstacle indices it may touch
    std::vector<int> touchable;               ///< the obstacle indices any link may touch
    // The broad phase's AABB hierarchy over the assembly tree (SPEC 2): the DCA nodes children
    // first, each node's world box, and per link x obstacle whether its box meets a triangle box.
    std::vector<int> nodesUp;
    std::vector<sdk::Aabb> nodeBox;
    std::vector<char> near;
    AdaptiveDynamics::Selection selection;
    std::vector<char> wasActive;  ///< active joints of the previous step
    Eigen::VectorXd q, qd, qdd, dqd, tau;
    std::vector<spatial::Vec6> fext, impulses;
    std::vector<Eigen::Isometry3d> frames;  ///< per link, model frame
    std::vector<Eigen::Matrix3d> turn;      ///< per dof, Rot(axis_i, q_i), valid for qTurn[i]
    std::vector<double> qTurn;
    std::vector<Eigen::Vector3d> w, v;      ///< angular velocity, velocity of each link origin (model frame)
    std::int64_t steps = 0;
    double armatureStep = 0;  ///< h the armature was set for
    std::vector<double> damping, angularDamping;  ///< per DCA body (body(link)): -dF/dv, -dT/dw
    std::vector<double> addedMass, addedRot;
};

class ChainDynamics final : public sdk::Dynamics, public sdk::PhaseTiming {
public:
    /// The step's parts (SPEC 2's per-phase shares): soft forces (with the damping probe),
    /// selection (metrics, active set, locking), accelerations (DCA), contact detection (contacts
    /// and limits found, penalty forces), contact response (the impulse sweeps), integration
    /// (positions, kinematics, run state).
    std::vector<std::pair<std::string, double>> phaseSeconds() const override;
    ChainDynamics(const sdk::SceneModel& model, const ChainDynamicsOptions& options, std::vector<ChainRobot> chains);
protected:
    void doInitialize(sdk::RunState& state) override;
    void doStep(sdk::RunState& state, const sdk::ForceField& forces, double h) override;

public:
    /// Active joints of each chain at the last step (for tests and benchmarks).
    int activeJoints(std::size_t chain) const { return chains_[chain].selection.numActive; }
    const ChainRobot& chain(std::size_t i) const { return chains_[i]; }

    /// Builds chains from the model's robots of type "chain": link 0's joint from the world (or
    /// no joint: a free head), every other link's joint from an earlier link of the robot (the
    /// previous one in a serial chain, any in a tree); a rotated joint origin after the first
    /// becomes the link's rest rotation. Errors go to `diag`.
    static std::vector<ChainRobot> buildChains(const sdk::SceneModel& model, sdk::Diagnostics& diag);

private:
    struct Obstacle {
        int body;  ///< its surface is queried through the run's collision world
    };
    /// The run's collision world (its point queries); a logic error when the host set none.
    sdk::CollisionWorld& world() const;
    struct ContactPoint {
        int link, obstacle;  ///< link index, obstacle body
        /// An arm's self-contact: the other link (index here; `obstacle` is its body), pushed the
        /// other way at lever2 (its point - its origin, model frame); -1: an obstacle.
        int link2 = -1;
        Eigen::Vector3d lever2 = Eigen::Vector3d::Zero();
        int piece = -1;      ///< assembly node of its rigid piece of the hybrid body
        Eigen::Vector3d normal, lever;  ///< model frame: from the obstacle towards the link; point - link origin
        double gap, target, invMass = 0, lambda = 0;  ///< invMass: the free compliance of its rigid piece
        double compliance = 0, vn = 0, delta = 0;  ///< solver scratch
        sdk::Vec3 worldPoint, obstacleVelocity;
    };
    void selectJoints(ChainRobot& c);
    void lockJoints(ChainRobot& c);
    void estimateDamping(const sdk::RunState& state, const sdk::ForceField& forces);
    void positions(ChainRobot& c);  ///< link frames from q (rotations of unchanged joints reused)
    void velocities(ChainRobot& c, const Eigen::VectorXd& qd);
    /// Contacts within the margin (plus `extra` m, for the penalty band) of every link's shell.
    /// Three stages: the assembly tree's AABB hierarchy against each obstacle's BVH (a
    /// subassembly whose box meets no triangle box is skipped whole; nearLinks), then each
    /// remaining link's sample points against the triangles through the BVH (the world's point queries).
    void findContacts(ChainRobot& c, const sdk::RunState& state, double h, double extra = 0);
    void nearLinks(ChainRobot& c, const sdk::RunState& state, const std::vector<double>& reach);
    /// SPEC 2's penalty contacts: k (band - gap) - c v_n >= 0 along each normal, into c.fext.
    void penaltyForces(ChainRobot& c);
    void findLimits(ChainRobot& c, double h);
    /// An arm's contacts (arm_contacts.cpp): each link against the bodies it may touch whose boxes
    /// come within the margin, by distance queries (one contact per pair at its closest points)
    /// and, for pairs in contact, the backend's contact points with their depths.
    void findArmContacts(ChainRobot& c, const sdk::RunState& state, double h);
    /// Builds an arm (robot type "arm") into `c` (arm_contacts.cpp); false with errors in `diag`.
    static bool buildArm(const sdk::SceneModel& model, std::size_t robot, ChainRobot& c, sdk::Diagnostics& diag);
    /// The arm's mimic joints as equality constraints on the joint rates (into limits_).
    void findMimics(ChainRobot& c, double h);
    static void addJointImpulse(ChainRobot& c, int joint, double mu);
    /// c.dqd (and c.dTwist for a free base) from c.impulses on the hybrid body.
    static void impulseResponse(ChainRobot& c);
    void solveContacts(ChainRobot& c, double h);
    void writeState(ChainRobot& c, sdk::RunState& state) const;

    const sdk::SceneModel& model_;
    ChainDynamicsOptions o_;
    std::vector<ChainRobot> chains_;
    std::vector<Obstacle> obstacles_;
    std::vector<sdk::Wrench> wrenches_, probeWrenches_;
    sdk::RunState probe_;
    std::vector<ContactPoint> contacts_;
    struct JointLimit {
        int joint, sign;  ///< s = +1 at the lower limit (s qdot >= target), -1 at the upper
        double target, invMass, compliance = 0, lambda = 0, v = 0, delta = 0;
        /// A mimic: qdot_joint - ratio qdot_other = target, both ways (sign +1, lambda unbounded).
        int other = -1;
        double ratio = 0;
        bool equality() const { return other >= 0; }
    };
    std::vector<sdk::BodyPair> armPairs_;               ///< findArmContacts' scratch
    std::vector<std::pair<int, int>> armPairLinks_;     ///< per pair: (link, partner body)
    sdk::DistanceRequest armDistance_;
    sdk::DistanceResult armDistances_;
    sdk::CollisionRequest armCollide_;
    sdk::CollisionResult armCollisions_;
    std::vector<JointLimit> limits_;
    std::vector<double> reach_;  ///< per link: contact search distance from its axis, m
    std::int64_t crossings_ = 0;  ///< contact samples found on the far side of a surface and kept on theirs
    std::vector<sdk::Contact> reported_;
    double tForces_ = 0, tSelect_ = 0, tAccel_ = 0, tDetect_ = 0, tSolve_ = 0, tIntegrate_ = 0;
};

class ChainDynamicsProvider final : public sdk::DynamicsProvider {
public:
    sdk::ProviderInfo info() const override;
    std::vector<std::string> robotTypes() const override { return {"chain", "arm"}; }
    std::unique_ptr<sdk::Dynamics> create(const sdk::SceneModel& model, const sdk::ParamValues& params,
                                          sdk::Diagnostics& diag) const override;
};

}  // namespace protoplan::plugins::dynamics_articulated
