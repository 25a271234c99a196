// One dynamics STEP of a study's cable (SPEC §2) in ours (full DCA; adaptive, 10 % of the joints
// active) against DART 6.12 (Featherstone's articulated-body algorithm) on the same bodies and
// joints, side by side in one run. Benchmark-only: built when Debian's libdart-dev is installed.
//
// The cable: m rigid segments (solid cylinders of length L along x, radius r, mass ms) joined by
// m-1 two-DOF joints, each two perpendicular revolutes at one point: segment k --(revolute about
// z at (L,0,0) of segment k's frame)--> knuckle (mass 0.01 ms, com at its origin, inertia
// 0.4 mk r^2 I) --(revolute about y, no offset)--> segment k+1. Segment 0, the head, is a free
// base. Ours: a ChainModel with freeBase and 2(m-1) links (knuckle, segment, knuckle, ...).
// DART: a FreeJoint root for the head, then RevoluteJoint pairs, in the same order.
//
// DART's FreeJoint coordinates (identity joint transforms, as here): positions [log(R); p]
// (exponential map of the head's world rotation R, world position p of its origin); velocities
// and accelerations the head's body twist [R^T w; R^T v_o] and its time derivative. Ours:
// BaseState {pose, twist = [w; v_o] on world axes} and baseAcc = [dw/dt; a_o - w x v_o]
// (a_o the classical acceleration of the origin), so DART's FreeJoint qdd = [R^T baseAcc.head;
// R^T baseAcc.tail] (d/dt (R^T v_o) = R^T (a_o - w x v_o)). Before timing both are checked on a
// random state, joints and base (also against DART's world-frame classical accelerations).
//
// The step, semi-implicit Euler, h = 1e-3, gravity, a constant external force on the head,
// implicit joint damping (below):
//  - DART: computeForwardDynamics(); integrateVelocities(h); integratePositions(h) (the
//    FreeJoint integrates on SE(3): T <- T exp(h V_body));
//  - full DCA: Dca::forwardDynamics (BaseState overload), then as the provider
//    (chain_dynamics.cpp) integrates: twist += h [dw/dt; a_o], qd += h qdd, q += h qd,
//    origin += h v_o, orientation by the exponential map of h w (renormalised);
//  - adaptive: AdaptiveDynamics in count mode, k = 10 % of the joints, metrics from the exact
//    full pass (computeMetrics + select, as the provider does), every step or every 10 steps
//    (the selection reused in between: reprioritize_every 10); at each selection the joints
//    leaving the active set are stopped by the provider's inelastic lock (lockLeavingJoints), the
//    inactive joints' rates set to 0; then the reduced pass with the rest rigidified, the active
//    joints and the base integrated as above. (The provider's contacts, joint limits and pose
//    output are not part of any variant.)
// The state carries on from step to step, but every kReset steps it is reset to the random
// starting state (in every variant, DART included; O(n), counted in the times): from that state
// the explicit step of this cable diverges within 60-300 steps at h = 1e-3 for m >= 1,000
// (measured with full DCA), and the timings must not be of NaN arithmetic.
#include "adaptive.h"
#include "dca.h"
#include "dense_reference.h"

#include <benchmark/benchmark.h>
#include <dart/dynamics/BodyNode.hpp>
#include <dart/dynamics/FreeJoint.hpp>
#include <dart/dynamics/RevoluteJoint.hpp>
#include <dart/dynamics/Skeleton.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <random>
#include <stdexcept>
#include <string>

namespace {

using namespace protoplan::plugins::dynamics_articulated;
namespace dd = dart::dynamics;
using spatial::Vec6;

constexpr double kL = 0.015, kR = 0.005, kMs = 0.0015, kMk = 0.01 * kMs, kH = 1e-3;
// Joint damping (N m s/rad, every revolute; the studies' chains use 2e-4 to 2e-3), implicit in both: ours
// as the provider does it (armature h c, tau = -c qd: (M + h C) qdd = -C qd + ...), DART by its
// own implicit joint damping (the same equation, with the skeleton's time step h). Without it the
// step diverges within 60 steps at h = 1e-3 (the knuckles' inertia is 1.5e-10 kg m^2), with 2e-4
// within 1,000 (full DCA, m = 280, the head pulled by the force below); with 2e-3 not in 3,000.
constexpr double kDamping = 2e-3;
constexpr int kReset = 50;  // steps between resets to the starting state (a multiple of 10)
const Eigen::Vector3d kGravity(0, 0, -9.81);
// The external force on the head (world axes, N) at a point of its surface (head frame).
const Eigen::Vector3d kHeadForce(0.02, -0.01, 0.03), kHeadPoint(kL / 2, 0, kR);

Eigen::Matrix3d segmentInertia() {
    const double ia = 0.5 * kMs * kR * kR, it = kMs * (3 * kR * kR + kL * kL) / 12;
    return Eigen::Vector3d(ia, it, it).asDiagonal();
}
Eigen::Matrix3d knuckleInertia() { return 0.4 * kMk * kR * kR * Eigen::Matrix3d::Identity(); }

ChainModel cableModel(int m) {
    ChainModel model;
    model.gravity = kGravity;
    model.freeBase = true;
    model.baseMass = kMs;
    model.baseCom = Eigen::Vector3d(kL / 2, 0, 0);
    model.baseInertia = segmentInertia();
    for (int k = 0; k + 1 < m; ++k) {
        Link knuckle;
        knuckle.parent = 2 * k - 1;  // segment k (the base for k = 0)
        knuckle.axis = Eigen::Vector3d::UnitZ();
        knuckle.offset = Eigen::Vector3d(kL, 0, 0);
        knuckle.mass = kMk;
        knuckle.com.setZero();
        knuckle.inertia = knuckleInertia();
        model.links.push_back(knuckle);
        Link segment;
        segment.parent = 2 * k;
        segment.axis = Eigen::Vector3d::UnitY();
        segment.offset.setZero();
        segment.mass = kMs;
        segment.com = Eigen::Vector3d(kL / 2, 0, 0);
        segment.inertia = segmentInertia();
        model.links.push_back(segment);
    }
    model.validate();
    return model;
}

std::string name(char prefix, int i) {
    std::string s = std::to_string(i);
    s.insert(0, 1, prefix);  // (not prefix + s: GCC 12 warns falsely there, bug 105329)
    return s;
}

// The same bodies and joints in DART.
dd::SkeletonPtr dartCable(int m) {
    auto skel = dd::Skeleton::create("cable");
    dd::FreeJoint::Properties fp;
    fp.mName = "head";
    auto root = skel->createJointAndBodyNodePair<dd::FreeJoint>(nullptr, fp, dd::BodyNode::AspectProperties("s0"));
    root.second->setInertia(dd::Inertia(kMs, Eigen::Vector3d(kL / 2, 0, 0), segmentInertia()));
    dd::BodyNode* parent = root.second;
    for (int k = 0; k + 1 < m; ++k) {
        dd::RevoluteJoint::Properties jz;
        jz.mName = name('z', k);
        jz.mAxis = Eigen::Vector3d::UnitZ();
        jz.mT_ParentBodyToJoint = Eigen::Isometry3d::Identity();
        jz.mT_ParentBodyToJoint.translation() = Eigen::Vector3d(kL, 0, 0);
        jz.mDampingCoefficients[0] = kDamping;
        auto kn = skel->createJointAndBodyNodePair<dd::RevoluteJoint>(parent, jz, dd::BodyNode::AspectProperties(name('k', k)));
        kn.second->setInertia(dd::Inertia(kMk, Eigen::Vector3d::Zero(), knuckleInertia()));
        dd::RevoluteJoint::Properties jy;
        jy.mName = name('y', k);
        jy.mAxis = Eigen::Vector3d::UnitY();
        jy.mDampingCoefficients[0] = kDamping;
        auto seg = skel->createJointAndBodyNodePair<dd::RevoluteJoint>(kn.second, jy, dd::BodyNode::AspectProperties(name('s', k + 1)));
        seg.second->setInertia(dd::Inertia(kMs, Eigen::Vector3d(kL / 2, 0, 0), segmentInertia()));
        parent = seg.second;
    }
    skel->setGravity(kGravity);
    skel->setTimeStep(kH);  // the implicit damping's h
    return skel;
}

// DART's Skeleton keeps 8 dense dof x dof matrices (mass matrix and inverse caches, per tree and
// for the skeleton) and zeroes them anew at every body added (Skeleton::updateCacheDimensions),
// so building one costs O(dof^3) time and O(dof^2) memory: 72 s for m = 1,000 segments (2,004
// dofs) on this VM, ~8x that for 2,000, and for 5,000 (10,004 dofs) ~6.4 GB of matrices and hours.
// The computation of a step itself is O(n). Each skeleton is built once and kept; segment counts
// above --dart_max_segments (default 1000) are not built in DART at all.
int dartMaxSegments = 1000;
dd::Skeleton& dartCableCached(int m) {
    static std::map<int, dd::SkeletonPtr> cache;
    auto& skel = cache[m];
    if (!skel) {
        const auto t0 = std::chrono::steady_clock::now();
        skel = dartCable(m);
        std::fprintf(stderr, "  (DART skeleton of %d segments built in %.1f s)\n", m,
                     std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    return *skel;
}

// The external force on the head. DART stores it in the body frame, converting a world force
// with the head's pose at the time of the call, so it is set again at every step (as ours is).
void setHeadForce(dd::Skeleton& skel) {
    skel.getBodyNode(0)->setExtForce(kHeadForce, kHeadPoint, /*isForceLocal=*/false, /*isOffsetLocal=*/true);
}

// A random but reproducible state: joint q, qd in +-0.3, a turned and moving head.
struct CableState {
    BaseState base;
    Eigen::VectorXd q, qd, tau;
    explicit CableState(int m) : q(2 * (m - 1)), qd(2 * (m - 1)) {
        std::mt19937 rng(7);
        std::uniform_real_distribution<double> u(-0.3, 0.3);
        for (int i = 0; i < q.size(); ++i) q[i] = u(rng), qd[i] = u(rng);
        tau = -kDamping * qd;
        base.pose.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
        base.pose.translation() = Eigen::Vector3d(0.1, -0.2, 0.5);
        for (int i = 0; i < 6; ++i) base.twist[i] = u(rng);
    }
};

// DART's generalized coordinates for our state (FreeJoint first).
void toDart(dd::Skeleton& skel, const CableState& s) {
    const int n = int(s.q.size());
    const Eigen::Matrix3d Rt = s.base.pose.linear().transpose();
    Eigen::VectorXd q(6 + n), qd(6 + n);
    q.head<6>() = dd::FreeJoint::convertToPositions(s.base.pose);
    qd.head<3>() = Rt * s.base.twist.head<3>();
    qd.segment<3>(3) = Rt * s.base.twist.tail<3>();
    q.tail(n) = s.q;
    qd.tail(n) = s.qd;
    skel.setPositions(q);
    skel.setVelocities(qd);
    skel.setForces(Eigen::VectorXd::Zero(6 + n));  // the damping is DART's own (s.tau = -c qd is ours)
    setHeadForce(skel);
}

// The external force on the head as ours takes it: fext[0] at the base origin, world axes.
std::vector<Vec6> headForce(int n, const BaseState& base) {
    std::vector<Vec6> fext(n + 1, Vec6::Zero());
    const Eigen::Vector3d p = base.pose.linear() * kHeadPoint;
    fext[0].head<3>() = p.cross(kHeadForce);
    fext[0].tail<3>() = kHeadForce;
    return fext;
}

double rel(const Eigen::VectorXd& a, const Eigen::VectorXd& b) { return (a - b).norm() / b.norm(); }

void checkAgreement(int m) {
    const ChainModel model = cableModel(m);
    const int n = model.dof();
    Dca dca(model);
    dca.setArmature(Eigen::VectorXd::Constant(n, kH * kDamping));
    const CableState s(m);
    Eigen::VectorXd qdd;
    Vec6 acc;
    dca.forwardDynamics(s.base, s.q, s.qd, s.tau, {}, headForce(n, s.base), qdd, acc);

    dd::Skeleton* skel = &dartCableCached(m);
    toDart(*skel, s);
    dd::BodyNode* head = skel->getBodyNode(0);
    const Eigen::Vector3d w = s.base.twist.head<3>(), v = s.base.twist.tail<3>();
    const double velocityMap = std::max((head->getAngularVelocity() - w).norm() / w.norm(),
                                        (head->getLinearVelocity() - v).norm() / v.norm());
    skel->computeForwardDynamics();
    const Eigen::VectorXd theirs = skel->getAccelerations();

    const Eigen::Matrix3d Rt = s.base.pose.linear().transpose();
    Eigen::VectorXd oursBase(6);
    oursBase << Rt * acc.head<3>(), Rt * acc.tail<3>();
    const Eigen::Vector3d classical = acc.tail<3>() + w.cross(v);
    const double joints = rel(qdd, theirs.tail(n));
    const double jointsMax = (qdd - theirs.tail(n)).cwiseAbs().maxCoeff() / theirs.tail(n).cwiseAbs().maxCoeff();
    const double baseDof = rel(oursBase, theirs.head<6>());
    const double angular = rel(acc.head<3>(), head->getAngularAcceleration());
    const double linear = rel(classical, head->getLinearAcceleration());
    const double worst = std::max({joints, jointsMax, baseDof, angular, linear});
    if (m <= 300) {  // an independent third opinion: the dense O(n^3) reference, du/dt = [dw; a_o; qdd]
        Eigen::VectorXd force = Eigen::VectorXd::Zero(6 + n);
        const std::vector<Vec6> f = headForce(n, s.base);
        force.head<6>() = f[0];
        force.tail(n) = s.tau;
        // (M + diag(0, h c)) du/dt = force - C, the armature added by hand.
        Eigen::MatrixXd M = massMatrix(model, s.base.pose, s.q);
        M.diagonal().tail(n).array() += kH * kDamping;
        const Eigen::VectorXd C = inverseDynamics(model, s.base, s.q, s.qd, Eigen::VectorXd::Zero(6 + n));
        const Eigen::VectorXd dense = M.ldlt().solve(force - C);
        Eigen::VectorXd theirsU(6 + n), oursU(6 + n);
        theirsU << head->getAngularAcceleration(), head->getLinearAcceleration(), theirs.tail(n);
        oursU << acc.head<3>(), classical, qdd;
        std::fprintf(stderr, "  dense reference: vs DART %.2e, vs ours %.2e\n", rel(dense, theirsU), rel(dense, oursU));
    }
    std::fprintf(stderr,
                 "m = %d segments (%d joints + free head): relative difference ours vs DART: joints %.2e (max-norm "
                 "%.2e), FreeJoint qdd %.2e, head dw/dt %.2e, head classical a_o %.2e; worst %.2e (|qdd| %.3g "
                 "rad/s^2, |a_o| %.3g m/s^2; velocity mapping %.1e)\n",
                 m, n, joints, jointsMax, baseDof, angular, linear, worst, theirs.tail(n).norm(), classical.norm(),
                 velocityMap);
    if (!(worst < 1e-8) || !(velocityMap < 1e-12)) throw std::runtime_error("ours and DART disagree on the same cable");
}

// --- the steps -----------------------------------------------------------------------------

// Base: semi-implicit Euler as in chain_dynamics.cpp (the twist with the accelerations; after
// the joints, the origin by v_o and the orientation by the exponential map of h w).
void integrateTwist(BaseState& b, const Vec6& acc, double h) {
    auto& t = b.twist;
    const Eigen::Vector3d vdot = acc.tail<3>() + t.head<3>().cross(t.tail<3>());
    t.head<3>() += h * acc.head<3>();
    t.tail<3>() += h * vdot;
}
void integratePose(BaseState& b, double h) {
    b.pose.translation() += h * b.twist.tail<3>();
    const Eigen::Vector3d turn = h * b.twist.head<3>();
    const double angle = turn.norm();
    if (angle > 0) {
        const Eigen::Quaterniond r =
            Eigen::Quaterniond(Eigen::AngleAxisd(angle, turn / angle)) * Eigen::Quaterniond(b.pose.linear());
        b.pose.linear() = r.normalized().toRotationMatrix();
    }
}

struct Ours {
    ChainModel model;
    CableState s;
    const CableState start;
    AdaptiveDynamics ad;  // its Dca serves the full variant too
    std::vector<Vec6> fext;
    Eigen::VectorXd qdd;
    Vec6 acc = Vec6::Zero();
    AdaptiveDynamics::Selection sel;
    AdaptiveDynamics::Options o;
    long steps = 0;
    double active = 0;
    explicit Ours(int m) : model(cableModel(m)), s(m), start(m), ad(model), fext(model.dof() + 1, Vec6::Zero()) {
        o.mode = AdaptiveDynamics::Mode::FixedCount;
        o.k = model.dof() / 10;
        o.metric = AdaptiveDynamics::Metric::Acceleration;
        ad.dca().setArmature(Eigen::VectorXd::Constant(model.dof(), kH * kDamping));
    }
    void setForce() {  // world force at a head point: its moment about the origin turns with the head
        const Eigen::Vector3d p = s.base.pose.linear() * kHeadPoint;
        fext[0].head<3>() = p.cross(kHeadForce);
        fext[0].tail<3>() = kHeadForce;
    }
    int sinceReset = -1;  // steps since the last reset, 0 at the reset step
    void reset() {
        if (++sinceReset < kReset) return;
        sinceReset = 0;
        s = start;
    }
    void fullStep() {
        reset();
        setForce();
        s.tau = -kDamping * s.qd;
        ad.dca().forwardDynamics(s.base, s.q, s.qd, s.tau, {}, fext, qdd, acc);
        integrateTwist(s.base, acc, kH);
        s.qd += kH * qdd;
        s.q += kH * s.qd;
        integratePose(s.base, kH);
    }
    // As the provider's lockJoints (chain_dynamics.cpp): joints leaving the active set stop in a
    // perfectly inelastic joint collision, the rest (the head too) keeping its generalized
    // momentum (Dca::lockedRates, one pass however many leave). Zeroing the rates alone made this
    // cable diverge within 60-80 steps (measured with damping 2e-4, m = 280, 10 % re-selected
    // every step or every 10); with the lock it did not in 3,000.
    std::vector<char> wasActive;
    Eigen::VectorXd lockedQd;
    Vec6 lockedTwist;
    long locked = 0;
    void lockLeavingJoints() {
        const int n = model.dof();
        int leaving = 0;
        for (int j = 0; j < n; ++j) leaving += !sel.active[j] && s.qd[j] != 0;
        if (leaving > 0 && !wasActive.empty()) {
            ad.dca().lockedRates(s.base, s.q, s.qd, sel.rigid, lockedQd, lockedTwist);
            if (lockedQd.allFinite() && lockedTwist.allFinite()) {
                s.qd = lockedQd;
                s.base.twist = lockedTwist;
            }
            locked += leaving;
        }
        for (int j = 0; j < n; ++j)
            if (!sel.active[j]) s.qd[j] = 0;
        wasActive = sel.active;
    }
    bool lock = true;
    void adaptiveStep(int reselectEvery) {
        reset();
        setForce();
        const int n = model.dof();
        s.tau = -kDamping * s.qd;
        if (sinceReset % reselectEvery == 0) {  // also right after a reset
            ad.computeMetrics(s.q, s.qd, s.tau, &fext, &s.base);
            sel = ad.select(o);
            if (lock) lockLeavingJoints();
            else
                for (int j = 0; j < n; ++j)
                    if (!sel.active[j]) s.qd[j] = 0;
        }
        ad.dca().forwardDynamics(s.base, s.q, s.qd, s.tau, sel.rigid, fext, qdd, acc);
        integrateTwist(s.base, acc, kH);
        for (int j = 0; j < n; ++j) {
            if (!sel.active[j]) continue;
            s.qd[j] += kH * qdd[j];
            s.q[j] += kH * s.qd[j];
        }
        integratePose(s.base, kH);
        active += sel.numActive;
        ++steps;
    }
};

void report(benchmark::State& st, const Eigen::VectorXd& qd, double vHead) {
    // Sanity of the trajectory the timings ran on (a blown-up state would time NaN arithmetic).
    st.counters["max_qd"] = qd.cwiseAbs().maxCoeff();
    st.counters["v_head"] = vHead;
    if (!qd.allFinite()) st.SkipWithError("the state is no longer finite");
}

void BM_Dart(benchmark::State& st) {
    const int m = int(st.range(0));
    dd::Skeleton* skel = &dartCableCached(m);
    const CableState start(m);
    toDart(*skel, start);  // every repetition starts from the same state
    int sinceReset = 0;
    for (auto _ : st) {
        if (++sinceReset >= kReset) sinceReset = 0, toDart(*skel, start);
        setHeadForce(*skel);
        skel->computeForwardDynamics();
        skel->integrateVelocities(kH);
        skel->integratePositions(kH);
    }
    report(st, skel->getVelocities().tail(skel->getNumDofs() - 6), skel->getBodyNode(0)->getLinearVelocity().norm());
}

void BM_FullDca(benchmark::State& st) {
    Ours t(int(st.range(0)));
    for (auto _ : st) {
        t.fullStep();
        benchmark::DoNotOptimize(t.s.q.data());
    }
    report(st, t.s.qd, t.s.base.twist.tail<3>().norm());
}

// range(1): re-select every range(1) steps; range(2) = 0: no inelastic lock, the leaving
// joints' rates just set to 0 (not what the provider does: for the cost of the lock).
void BM_Adaptive10pct(benchmark::State& st) {
    Ours t(int(st.range(0)));
    const int every = int(st.range(1));
    t.lock = st.range(2) != 0;
    for (auto _ : st) {
        t.adaptiveStep(every);
        benchmark::DoNotOptimize(t.s.q.data());
    }
    report(st, t.s.qd, t.s.base.twist.tail<3>().norm());
    if (t.steps > 0) {
        st.counters["active"] = t.active / double(t.steps);
        st.counters["locked"] = double(t.locked) / double(t.steps);  // leaving joints stopped, per step
    }
}

constexpr int kSegments[] = {280, 1000, 5000};

}  // namespace

int main(int argc, char** argv) {
    // Our own flag, taken out before Google Benchmark sees the arguments.
    int kept = 1;
    for (int i = 1; i < argc; ++i) {
        if (std::strncmp(argv[i], "--dart_max_segments=", 20) == 0) dartMaxSegments = std::atoi(argv[i] + 20);
        else argv[kept++] = argv[i];
    }
    argc = kept;
    for (int m : {2, 3, 10, 280, 1000, 5000})
        if (m <= dartMaxSegments) checkAgreement(m);
        else std::fprintf(stderr, "m = %d segments: not built in DART (--dart_max_segments=%d), no check\n", m, dartMaxSegments);
    for (int m : kSegments) {
        if (m <= dartMaxSegments) benchmark::RegisterBenchmark("BM_Dart", BM_Dart)->Arg(m)->Unit(benchmark::kMicrosecond);
        benchmark::RegisterBenchmark("BM_FullDca", BM_FullDca)->Arg(m)->Unit(benchmark::kMicrosecond);
        for (int every : {1, 10})
            for (int lock : {1, 0})
                benchmark::RegisterBenchmark("BM_Adaptive10pct", BM_Adaptive10pct)->Args({m, every, lock})->Unit(benchmark::kMicrosecond);
    }
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    benchmark::RunSpecifiedBenchmarks();
    return 0;
}
