#pragma once

// Featherstone's divide-and-conquer articulated-body forward dynamics (DCA, "A divide-and-
// conquer articulated-body algorithm", Parts 1 and 2, 1999) for a kinematic tree on a fixed or a
// free base (SPEC §3). O(n) time.
//
// Spatial algebra: Featherstone's Plücker coordinates with world-aligned axes, but never at the
// world origin: every quantity sits at a nearby joint point, so no matrix carries a lever arm
// longer than one subassembly (mixing m|c|^2 ~ 90 with axial inertias ~ 5e-6 at 30 m, as world-
// origin coordinates did, cost up to 2e-3 relative error on a 300-link chain). Motion vector
// [w; v_P] (angular first; v_P = velocity of the body-fixed point at P), force vector [n_P; f].
// Spatial acceleration is the time derivative of the spatial velocity (not the classical
// acceleration); gravity enters as the body force I [0; g]. Let J(j) be joint j's point (the
// origin of link j's frame; J(-1) = the base frame's origin, the world origin for a fixed base).
// Body b's inertia, inverse inertia and velocity are at its own point J(b-1); joint j's
// S = [axis; 0] (revolute) or [0; axis] (prismatic) and its bias at J(j). Body b (1..n) is link
// b-1, body 0 the base; joint j joins body j+1 to its parent body links[j].parent + 1.
//
// Assembly tree: leaves are the bodies, internal nodes the joints; each internal node joins the
// subassembly on the base side of its joint (left child) to the one beyond it (right child). A
// subassembly is a connected set of bodies; with f_k the external spatial force on handle k, its
// spatial accelerations are a_i = sum_k Phi_ik f_k + b_i (Phi = inverse articulated inertias and
// cross-coupling, b = bias accelerations). Bottom-up pass: Phi, b of every node. Top-down pass:
// from the root (no external handle force), each joint's constraint force and acceleration.
//
// Serial chains (model.isSerialChain()) keep the original two-handle layout, bit for bit: node
// over bodies [lo, hi] splits at the middle joint m = (lo+hi)/2 (dof m joins bodies m and m+1),
// so the root is the middle joint and the depth is ceil(log2(n+1)). Its handles are its end
// bodies lo (1) and hi (2); handle 1 is at J(lo-1), the joint to its parent side, and handle 2 at
// J(hi) (J(n-1) for the last body), so both children of joint m meet at J(m): combining them
// needs no transform, and only the leaves (and rigidified nodes, whose composite inertia is
// summed at J(lo-1)) shift their Phi from handle 1 to handle 2. Measured on
// makeCylinderChain(n, 0.1, 0.01, 0.1): 1e-13 relative at n = 300 (see the tests).
//
// Trees (every other model): Featherstone's multi-handle assembly. A subassembly's handles are
// its bodies joined by a joint to a body outside it (several joints on one body make one handle:
// their forces are moved to the body's point and summed), each handle at its body's own point.
// Joining A and B at joint j (body u in A, w = j+1 in B) moves A's Phi at u to J(j) = w's point
// (one link offset), so the joint equations are the chain's; the joined subassembly's blocks are
// Phi_ik - s_i s_k Q_i K Q_k^T (+ the child's own block when i, k are on one side; Q_i the
// coupling of handle i to the joint, s_i = -1 on A's side, +1 on B's). The tree is split top-down
// at joints: a subassembly with at most 2 handles at its most balanced joint (fewest bodies in the
// larger part), one with 3 at the most balanced joint that leaves at most 3 handles on either
// side. Such a joint exists (one on the paths between the 3 handle bodies leaves at most 2 of
// them on each side, plus the new one), so by induction no subassembly has more than 3 handles
// and every node's work is bounded: at most 9 blocks, each a few 6x6 products; 2n+1 nodes, O(n)
// in all, whatever the branching (a body with many children still has one handle). Depth: the
// balanced splits make it logarithmic on bounded-degree trees (measured on combs in the tests);
// it cannot be on a star (every split removes one leaf), which costs no extra work. The passes
// over a tree are iterative (no recursion as deep as the assembly tree). Node::lo..hi are
// positions in bodyOrder() (the leaves in order), the identity on a chain.
//
// Base: fixed (model.freeBase false): body 0 is the world at the origin, immovable (zero inverse
// inertia, also for any rigidified node containing it), its external force is ignored. Free: body
// 0 is the base body at J(-1) = the base frame's origin, with its own inertia, velocity (the
// BaseState twist), gravity and external force like any link; a rigidified node containing it is
// the composite body including the base. The base's spatial acceleration is that of the rigid
// piece holding body 0 under its handle forces (on a chain, the root's handle-1 bias b1). The
// base-state overloads below serve free-base models only, the others fixed-base models only (each
// throws std::invalid_argument otherwise).

#include "chain_model.h"

#include <Eigen/Core>

#include <vector>

namespace protoplan::plugins::dynamics_articulated {

namespace spatial {
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;
Eigen::Matrix3d skew(const Eigen::Vector3d& v);
Mat6 crm(const Vec6& v);  ///< motion cross product v x
Mat6 crf(const Vec6& v);  ///< force cross product v x* = -crm(v)^T
/// Spatial inertia at a point P of a body with mass m, com at P + c, world-aligned inertia Ic
/// about the com.
Mat6 inertia(double m, const Eigen::Vector3d& c, const Eigen::Matrix3d& Ic);
/// Its inverse, in closed form.
Mat6 inverseInertia(double m, const Eigen::Vector3d& c, const Eigen::Matrix3d& Ic);
/// Motion vector v at point p re-expressed at p + d (X v, X = [1 0; -dx 1]).
Vec6 shiftMotion(const Vec6& v, const Eigen::Vector3d& d);
/// X M and M X^T for that X (rows of a motion result / columns acting on a force at p + d).
Mat6 shiftMotionRows(const Mat6& M, const Eigen::Vector3d& d);
Mat6 shiftForceCols(const Mat6& M, const Eigen::Vector3d& d);
/// Force f acting at p + d as the equivalent force at p (X^T f = [n + d x F; F]).
Vec6 shiftForce(const Vec6& f, const Eigen::Vector3d& d);
/// Inverse of a symmetric positive definite 6x6 matrix (Cholesky, then the inverse factor's
/// product; exactly symmetric). Only the lower triangle of A is read.
Mat6 inverseSpd(const Mat6& A);
/// X M X^T and X v for X = blockdiag(R, R): a spatial matrix or vector (at a point, on some axes)
/// turned onto axes rotated by R (the point unchanged).
Mat6 rotated(const Mat6& M, const Eigen::Matrix3d& R);
Vec6 rotated(const Vec6& v, const Eigen::Matrix3d& R);
}  // namespace spatial

class Dca {
public:
    struct Node {
        int left = -1, right = -1;  ///< children, -1 for a leaf
        int parent = -1;
        int joint = -1;             ///< dof index of the joint at this node, -1 for a leaf
        /// Positions lo..hi in bodyOrder() hold the subassembly's bodies. On a serial chain these
        /// are bodies lo..hi and joints (dofs) lo..hi-1 lie in the subtree; in general the joints
        /// in the subtree are b-1 for its bodies b other than `top`.
        int lo = 0, hi = 0;
        int top = 0;                ///< the subassembly's body nearest the base (its lowest index)
        int handles = 0;            ///< bodies joined to bodies outside it (<= 2 on a chain, <= 3 in a tree)
        bool leaf() const { return left < 0; }
    };

    /// Throws std::invalid_argument unless model is valid (ChainModel::validate()): any tree in
    /// topological order. Keeps a reference.
    explicit Dca(const ChainModel& model);

    /// Armature a_j added to each joint's inertia (N m s^2/rad or kg; size dof(), default 0): the
    /// joint equation becomes tau_j - a_j qddot_j = S_j^T f_j. With a_j = h c_j and tau_j - c_j qdot_j
    /// this makes joint damping c_j implicit (backward Euler): (M + h C) qddot = tau - C qdot - ...
    void setArmature(const Eigen::VectorXd& armature);

    /// Extra mass (kg, at the centre of mass) and rotational inertia (kg m^2, isotropic) per body
    /// (index 0, the base, ignored unless the base is free), seen by the solve but not by gravity
    /// or the velocity terms: with h D for
    /// a force -D v at a body this is backward Euler in D (linearly implicit damping). Zero by default.
    void setAddedInertia(const std::vector<double>& mass, const std::vector<double>& rotational);

    const std::vector<Node>& nodes() const { return nodes_; }
    int root() const { return root_; }
    /// The bodies in the order of the assembly tree's leaves (node n covers positions lo..hi).
    const std::vector<int>& bodyOrder() const { return order_; }
    /// True when the model is a serial chain (the two-handle layout above).
    bool serial() const { return serial_; }
    const ChainModel& model() const { return model_; }

    /// qddot for the given state and joint forces (gravity from the model).
    Eigen::VectorXd forwardDynamics(const Eigen::VectorXd& q, const Eigen::VectorXd& qdot, const Eigen::VectorXd& tau);

    /// Same, with every node where rigid[node] != 0 (size nodes().size(), or empty = none) treated
    /// as one rigid body: all joints in it locked, qddot = 0 there, and the recursion does not
    /// descend into it (its composite inertia is summed from its bodies). The joints inside a
    /// rigid node must have qdot = 0. Result written into qddot (resized to dof()).
    void forwardDynamics(const Eigen::VectorXd& q, const Eigen::VectorXd& qdot, const Eigen::VectorXd& tau,
                         const std::vector<char>& rigid, Eigen::VectorXd& qddot);

    /// Same, with external spatial forces: `fext` has one entry per body (index 0, the base, is
    /// ignored; body b = link b-1), [moment; force] at the body's point J(b-1) = the origin of
    /// link b-1's frame, in model coordinates.
    void forwardDynamics(const Eigen::VectorXd& q, const Eigen::VectorXd& qdot, const Eigen::VectorXd& tau,
                         const std::vector<char>& rigid, const std::vector<spatial::Vec6>& fext, Eigen::VectorXd& qddot);

    /// Free base: qddot and the base's spatial acceleration baseAcc = [dw/dt; dv_o/dt - w x v_o]
    /// (world axes, at the base origin; the classical acceleration of the origin is
    /// baseAcc.tail(3) + w x v_o) for the base state `base`, joint state, joint forces and
    /// optional external forces `fext` (empty = none, else one per body laid out as above, with
    /// fext[0] acting on the base at its origin). `rigid` as above; a rigidified node containing
    /// body 0 moves with the base as one composite body.
    void forwardDynamics(const BaseState& base, const Eigen::VectorXd& q, const Eigen::VectorXd& qdot,
                         const Eigen::VectorXd& tau, const std::vector<char>& rigid,
                         const std::vector<spatial::Vec6>& fext, Eigen::VectorXd& qddot, spatial::Vec6& baseAcc);

    /// Joint-velocity change caused by spatial impulses `impulses` (laid out like `fext`) on the
    /// chain at configuration q: dqdot = M^-1 J^T impulses, solved by the same recursion with no
    /// velocity or gravity terms (joints inside rigid nodes stay locked: the hybrid body). At the
    /// q of the previous call the kinematics are reused, and when that call solved with the same
    /// `rigid` flags (and no set*() call came between) so are its articulated inertias: only the
    /// bias terms are formed, matrix-vector work (the contact sweeps of a step: one forward pass,
    /// then impulse passes at its q). The result is the same to the last bit either way.
    void impulseResponse(const Eigen::VectorXd& q, const std::vector<spatial::Vec6>& impulses,
                         const std::vector<char>& rigid, Eigen::VectorXd& dqdot);
    /// Free base: the same with the base frame at basePose, also returning the change of the
    /// base twist dTwist = [dw; dv_o] (impulses[0] acts on the base). The kinematics are reused
    /// when q and basePose are those of the previous call.
    void impulseResponse(const Eigen::Isometry3d& basePose, const Eigen::VectorXd& q,
                         const std::vector<spatial::Vec6>& impulses, const std::vector<char>& rigid,
                         Eigen::VectorXd& dqdot, spatial::Vec6& dTwist);

    /// Rigidification as a perfectly inelastic joint collision (Redon's adaptive dynamics, the
    /// provider's lock of joints leaving the active set): the rates once the joints inside rigid
    /// nodes are stopped by impulses on those joints alone. The generalized momentum of the joints
    /// left free is kept, M_AA qdot'_A = (M qdot)_A (M with the armature and added inertia the
    /// solves use), so qdot' is the M-orthogonal projection of qdot onto qdot_locked = 0: the
    /// kinetic energy in that metric can only drop, and with no armature a free chain's spatial
    /// momentum is kept. (M qdot)_A = J_A^T (I v) + armature qdot_A, so one kinematics pass, every
    /// body's momentum I v applied as an impulse, and one impulse pass on the hybrid body give it,
    /// whatever the number of joints locked. `qdotOut` (resized to dof()) is 0 on locked joints.
    void lockedRates(const Eigen::VectorXd& q, const Eigen::VectorXd& qdot, const std::vector<char>& rigid,
                     Eigen::VectorXd& qdotOut);
    /// Free base: the same from the base state `base`, also giving the base twist after the lock
    /// (the base is never locked: its momentum is kept with the free joints').
    void lockedRates(const BaseState& base, const Eigen::VectorXd& q, const Eigen::VectorXd& qdot,
                     const std::vector<char>& rigid, Eigen::VectorXd& qdotOut, spatial::Vec6& twistOut);

    /// After a forwardDynamics() call with these `rigid` flags: n^T Phi f for a unit force along n
    /// (model frame) at point p on body b, Phi being the inverse inertia of the rigid piece of the
    /// hybrid body that b belongs to (b itself, or its rigidified subassembly) as if it were free:
    /// the normal velocity a unit impulse there would give it, an upper bound of the articulated
    /// one (m/s per N s). 0 for a fixed base and anything welded to it.
    double freeCompliance(int body, const Eigen::Vector3d& p, const Eigen::Vector3d& n, const std::vector<char>& rigid) const;
    /// The assembly node of that rigid piece: body b's leaf or its highest rigidified ancestor.
    int pieceOf(int body, const std::vector<char>& rigid) const;

    // ---- Force-based motion metrics (Redon's quadratic forms; used by AdaptiveDynamics, the
    // formulas are in adaptive.h). A separate per-node cache of the UNREDUCED articulated data
    // (Phi, b, joint terms, and Psi, phi, alpha of A(C) = F^T Psi F + 2 phi^T F + alpha, F the
    // node's stacked handle forces) that the other passes do not touch.
    enum class MetricRefresh {
        Changed,  ///< recompute every node whose subtree has any changed input: exact
        Rigid     ///< Redon: recompute where joints moved; rigid subtrees keep theirs (see adaptive.h)
    };
    /// Brings the cache up to date for the state (fixed base: base = null; free base: required),
    /// recomputing the dirty nodes bottom-up, then runs the top-down pass over them: their exact
    /// (unreduced) qddot and the handle forces of the clean nodes just below. Metrics of deeper
    /// nodes are evaluated on demand by accelerationMetric(). `fext` as forwardDynamics (null = none).
    void prepareMetrics(const BaseState* base, const Eigen::VectorXd& q, const Eigen::VectorXd& qdot,
                        const Eigen::VectorXd& tau, const std::vector<spatial::Vec6>* fext, MetricRefresh refresh);
    /// A(C) of an internal node after prepareMetrics() (0 for a leaf): from its handle forces,
    /// descending from the nearest node whose forces are known (O(1) per level).
    double accelerationMetric(int node);
    /// V(C): sum of qdot^2 over the joints of C (only dirty nodes can hold a moving joint).
    double velocityMetric(int node) const;
    /// Nodes recomputed by the last prepareMetrics() and nodes whose Psi was formed or that were
    /// descended into since (work counters, for tests and benchmarks).
    int metricNodesRecomputed() const { return metricRecomputed_; }
    int metricNodesEvaluated() const { return metricEvaluated_; }

private:
    struct Data {
        spatial::Mat6 P11, P12, P21, P22;  // Phi blocks
        spatial::Vec6 b1, b2;
        spatial::Mat6 K;                   // W^-1 - W^-1 S D^-1 S^T W^-1 (joint nodes)
        spatial::Vec6 WiS, g, beta;        // W^-1 S, constraint-force offset, relative bias
        double Dinv = 0;                   // D^-1 = (S^T W^-1 S)^-1
    };
    // Per tree node (general path): handle bodies (ascending) and, for a joint node, where the
    // joint's bodies u (base side) and w sit among the children's handles and where each handle
    // comes from (index in the left child's handles, or -1 - index in the right child's).
    struct Handles {
        int k = 0;
        int h[3] = {-1, -1, -1};
        int iu = -1, iw = -1;
        int src[3] = {0, 0, 0};
    };
    // Per tree node: Phi blocks P[3 i + k] between handles i and k, bias accelerations b[i], all
    // at the handle bodies' points; f: handle forces during the top-down pass.
    struct Blocks {
        spatial::Mat6 P[9];
        spatial::Vec6 b[3];
        spatial::Vec6 f[3];
        spatial::Mat6 Q[3];  // handle i's coupling to the joint (joint nodes), for biasOnly passes
    };
    int build(int lo, int hi, int parent);
    void buildTree();
    void upTree(const Eigen::VectorXd& tau, const std::vector<char>& rigid, bool biasOnly = false);
    /// A tree node's joint (general path): from its children's Phi blocks and bias accelerations
    /// at their handles (PA, bA; PB, bB), the joint's solve (K, W^-1 S, g, beta, D^-1) and the
    /// joined subassembly's blocks (PC, bC). Shared by the forward pass (upTree) and the metric
    /// cache (artJoint). Q (optional): receives the handles' couplings to the joint; with
    /// biasOnly it holds them, K, W^-1 S and D^-1 are inputs, and only g, beta, bC are formed.
    void joinTreeJoint(int node, const Eigen::VectorXd& tau, const spatial::Mat6* PA, const spatial::Vec6* bA,
                       const spatial::Mat6* PB, const spatial::Vec6* bB, spatial::Mat6& K, spatial::Vec6& WiS,
                       spatial::Vec6& g, spatial::Vec6& beta, double& Dinv, spatial::Mat6* PC, spatial::Vec6* bC,
                       spatial::Mat6* Q = nullptr, bool biasOnly = false) const;
    void downTree(const Eigen::VectorXd& tau, const std::vector<char>& rigid, Eigen::VectorXd& qddot);
    void solve(const Eigen::VectorXd& tau, const std::vector<char>& rigid, Eigen::VectorXd& qddot, bool biasOnly = false);
    // The articulated inertias in data_/blocks_ are those of the last kinematics() with these rigid
    // flags (a full solve since; kinematics(), the metric cache and the set* calls clear it), so
    // an impulse pass at that configuration reuses them (biasOnly).
    bool phiValid_ = false;
    std::vector<char> phiRigid_;
    bool stops(int node, const std::vector<char>& rigid) const {
        return nodes_[node].leaf() || (!rigid.empty() && rigid[node]);
    }
    /// One forward pass; `fext` may be null (no external forces).
    void pass(const Eigen::Isometry3d& basePose, const spatial::Vec6& baseTwist, const Eigen::VectorXd& q,
              const Eigen::VectorXd& qdot, const Eigen::VectorXd& tau, const std::vector<char>& rigid,
              const std::vector<spatial::Vec6>* fext, Eigen::VectorXd& qddot);
    /// Fills the per-body and per-joint quantities; basePose/baseTwist: identity/zero for a fixed base.
    void kinematics(const Eigen::Isometry3d& basePose, const spatial::Vec6& baseTwist, const Eigen::VectorXd& q,
                    const Eigen::VectorXd& qdot);
    void impulsePass(const Eigen::Isometry3d& basePose, const Eigen::VectorXd& q, const std::vector<spatial::Vec6>& impulses,
                     const std::vector<char>& rigid, Eigen::VectorXd& dqdot);
    void lockPass(const Eigen::Isometry3d& basePose, const spatial::Vec6& baseTwist, const Eigen::VectorXd& q,
                  const Eigen::VectorXd& qdot, const std::vector<char>& rigid, Eigen::VectorXd& qdotOut);
    std::vector<spatial::Vec6> momentum_;  // lockPass: each body's momentum, as an impulse
    Eigen::VectorXd lockTau_;
    // Mass, com (body frame) and inertia about the com (body frame) of body b (0 = the base).
    double bodyMass(int b) const { return b == 0 ? model_.baseMass : model_.links[b - 1].mass; }
    const Eigen::Vector3d& bodyCom(int b) const { return b == 0 ? model_.baseCom : model_.links[b - 1].com; }
    const Eigen::Matrix3d& bodyInertia(int b) const { return b == 0 ? model_.baseInertia : model_.links[b - 1].inertia; }
    void requireBase(bool free) const;
    // biasOnly: the node's Phi (and a joint's K, W^-1 S, D^-1, couplings) are kept from the last
    // full pass at this configuration, only the bias terms are formed from the forces (an impulse
    // pass: no velocity or gravity terms). Same arithmetic for those terms as a full pass.
    void rigidBody(int node, bool biasOnly = false);
    /// f += the external forces (fext_) on the node's bodies, moved to its top body's point.
    void addPieceForces(int node, spatial::Vec6& f) const;
    bool cacheValid(int node, const Eigen::VectorXd& q) const;
    void buildCache(int node, const Eigen::VectorXd& q);
    void up(int node, const Eigen::VectorXd& tau, const std::vector<char>& rigid, bool biasOnly = false);
    void down(int node, const spatial::Vec6& f1, const spatial::Vec6& f2, const Eigen::VectorXd& tau,
              const std::vector<char>& rigid, Eigen::VectorXd& qddot);

    // Force-based metrics (see prepareMetrics): per node, the unreduced articulated data in the
    // handle layout (chain: 2 handles, P[0] P[1] P[3] P[4] = P11 P12 P21 P22; tree: handles_),
    // world axes as of the rotation R0 of the node's top body.
    using HVec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 18, 1>;
    using HMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 18, 18>;
    using YMat = Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, 18>;
    struct Art {
        int k = 0;
        spatial::Mat6 P[9];
        spatial::Vec6 b[3];
        spatial::Mat6 K;
        spatial::Vec6 WiS, g, beta;
        double Dinv = 0, w0 = 0, qdd = 0;
        HMat Psi;
        HVec phi, F;
        double alpha = 0, A = 0, V = 0;
        bool psi = false;
        Eigen::Matrix3d R0;
        int viewStamp = -1, fStamp = -1, aStamp = -1;
    };
    void artLeaf(int node);
    void artJoint(int node, const Eigen::VectorXd& tau);
    void artView(int node);                       // re-express a clean node for its top body's rotation
    YMat artY(int node);                          // joint relative acceleration = Y F (+ bias)
    void artDescend(int node);                    // children's handle forces from the node's
    void artEnsureForce(int node);
    void artEnsurePsi(int node);
    double artEval(int node) const;               // F^T Psi F + 2 phi^T F + alpha
    void artMaps(int node, const YMat& Y, HMat& TA, HVec& tA, HMat& TB, HVec& tB) const;
    std::vector<Art> art_;
    std::vector<int> jointNode_;
    std::vector<char> dirty_;
    std::vector<int> dirtyList_;
    Eigen::VectorXd mq_, mqd_, mtau_, marm_;
    std::vector<spatial::Vec6> mfext_, mv_;
    std::vector<Eigen::Matrix3d> mR_;
    std::vector<double> mAddM_, mAddR_;
    int metricStamp_ = 0, metricRecomputed_ = 0, metricEvaluated_ = 0;

    const ChainModel& model_;
    std::vector<Node> nodes_;
    std::vector<int> leafOf_;  // node of each body's leaf
    std::vector<int> order_;   // bodies in leaf order
    int root_ = -1;
    bool serial_ = true;
    std::vector<Data> data_;   // tree nodes: P11, b1 = a rigid piece's Phi and bias at its top body's point
    std::vector<Handles> handles_;  // tree only
    std::vector<Blocks> blocks_;    // tree only
    std::vector<int> visit_;        // tree: the nodes a pass visits, parents first
    spatial::Vec6 baseAcc_ = spatial::Vec6::Zero();  // tree, free base: the base's acceleration
    // Per rigidified node: composite inertia and its inverse at its top body's point J(top-1)
    // (J(lo-1) on a chain) in that body's frame, the lever to J(hi) in that frame (chain only),
    // and the positions of the joints inside it they were built at (reused while those are
    // unchanged: a locked subassembly's shape does not change).
    struct Cache {
        bool valid = false;
        spatial::Mat6 I, Iinv;
        Eigen::Vector3d lever;
        std::vector<double> q;
    };
    // per body b (0 = base), at its point J(b-1): velocity, world rotation R_, world point
    // p_[b] = J(b-1), world com; per dof j: lever d_[j] = J(j) - J(parent body's point) (on a
    // chain J(j) - J(j-1), and d_[n] = 0 for the last body), at J(j): S, bias v x S qdot
    std::vector<spatial::Vec6> v_, S_, c_;
    std::vector<Eigen::Vector3d> d_, p_, com_;
    std::vector<Eigen::Matrix3d> R_;
    std::vector<Cache> cache_;
    const Eigen::VectorXd* q_ = nullptr;  // during a call
    std::vector<Eigen::Matrix3d> turn_;   // Rot(axis_i, q_i) of each revolute joint, for qTurn_[i]
    std::vector<double> qTurn_;
    Eigen::VectorXd lastQ_;               // q of the last kinematics()
    Eigen::Isometry3d lastBasePose_ = Eigen::Isometry3d::Identity();  // base pose of the last kinematics()
    spatial::Vec6 ag_;  // [0; g]
    const std::vector<spatial::Vec6>* fext_ = nullptr;  // during a call, or null
    Eigen::VectorXd zeros_, armature_;
    std::vector<double> addedMass_, addedRot_;
    bool anyAdded_ = false;
};

}  // namespace protoplan::plugins::dynamics_articulated
