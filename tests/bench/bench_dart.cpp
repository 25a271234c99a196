// Full DCA (ours) against DART's forward dynamics (Featherstone's articulated-body algorithm)
// on the same chain, side by side in one run: n links of 10 cm x 1 cm cylinders, 0.1 kg,
// hinge axes alternating z and y, gravity, a random state. Before timing, both give the same
// joint accelerations (checked, the relative difference printed). Benchmark-only: built when
// Debian's libdart-dev is installed.
#include "dca.h"
#include "dense_reference.h"

#include <benchmark/benchmark.h>
#include <dart/dynamics/BodyNode.hpp>
#include <dart/dynamics/RevoluteJoint.hpp>
#include <dart/dynamics/Skeleton.hpp>

#include <cstdio>
#include <random>
#include <stdexcept>

namespace {

using namespace protoplan::plugins::dynamics_articulated;
namespace dd = dart::dynamics;

constexpr double kLength = 0.1, kRadius = 0.01, kMass = 0.1;

struct State {
    Eigen::VectorXd q, qd, tau;
    explicit State(int n) : q(n), qd(n), tau(n) {
        std::mt19937 rng(1);
        std::uniform_real_distribution<double> u(-0.3, 0.3);
        for (int i = 0; i < n; ++i) q[i] = u(rng), qd[i] = u(rng), tau[i] = 0.01 * u(rng);
    }
};

// The chain of makeCylinderChain() built in DART: joint i at the tip of link i-1, link frame =
// joint frame, centre of mass half a length along x.
dd::SkeletonPtr dartChain(int n) {
    auto skel = dd::Skeleton::create("chain");
    dd::BodyNode* parent = nullptr;
    const double ia = 0.5 * kMass * kRadius * kRadius, it = kMass * (3 * kRadius * kRadius + kLength * kLength) / 12;
    for (int i = 0; i < n; ++i) {
        dd::RevoluteJoint::Properties jp;
        const std::string index = std::to_string(i);
        jp.mName = index;
        jp.mName.insert(0, 1, 'j');  // (not "j" + index: GCC 12 warns falsely there, bug 105329)
        jp.mAxis = i % 2 == 0 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitY();
        Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
        if (i > 0) t.translation() = Eigen::Vector3d(kLength, 0, 0);
        jp.mT_ParentBodyToJoint = t;
        std::string body = index;
        body.insert(0, 1, 'b');
        auto pair = skel->createJointAndBodyNodePair<dd::RevoluteJoint>(parent, jp, dd::BodyNode::AspectProperties(body));
        pair.second->setInertia(dd::Inertia(kMass, Eigen::Vector3d(kLength / 2, 0, 0), Eigen::Vector3d(ia, it, it).asDiagonal()));
        parent = pair.second;
    }
    skel->setGravity(Eigen::Vector3d(0, 0, -9.81));
    return skel;
}

Eigen::VectorXd dartAccelerations(dd::Skeleton& skel, const State& s) {
    skel.setPositions(s.q);
    skel.setVelocities(s.qd);
    skel.setForces(s.tau);
    skel.computeForwardDynamics();
    return skel.getAccelerations();
}

void checkAgreement(int n) {
    const ChainModel model = makeCylinderChain(n, kLength, kRadius, kMass);
    Dca dca(model);
    const State s(n);
    auto skel = dartChain(n);
    const Eigen::VectorXd ours = dca.forwardDynamics(s.q, s.qd, s.tau), theirs = dartAccelerations(*skel, s);
    const double rel = (ours - theirs).norm() / theirs.norm();
    std::fprintf(stderr, "n = %d: |qdd_DCA - qdd_DART| / |qdd_DART| = %.2e", n, rel);
    if (n <= 300) {  // the dense O(n^3) solve is too slow beyond
        const Eigen::VectorXd dense = denseForwardDynamics(model, s.q, s.qd, s.tau);
        std::fprintf(stderr, "; dense vs DART %.2e, DCA vs dense %.2e", (dense - theirs).norm() / theirs.norm(),
                     (ours - dense).norm() / dense.norm());
    }
    std::fprintf(stderr, "\n");
    // The two O(n) codes agree to about 1e-13 (measured up to n = 2,500); the dense solve is the
    // least accurate of the three (cond M is 1e8-1e9 at n = 300). 1e-10 catches any real error.
    if (!(rel < 1e-10)) throw std::runtime_error("DCA and DART disagree on the same chain");
    
}

void BM_Dca(benchmark::State& st) {
    const int n = int(st.range(0));
    const ChainModel model = makeCylinderChain(n, kLength, kRadius, kMass);
    Dca dca(model);
    const State s(n);
    for (auto _ : st) benchmark::DoNotOptimize(dca.forwardDynamics(s.q, s.qd, s.tau));
}

// DART skips recomputing kinematics when it is given the positions it already has, so the
// state alternates between two (as a simulation's does every step); DCA recomputes anyway.
void BM_Dart(benchmark::State& st) {
    const int n = int(st.range(0));
    auto skel = dartChain(n);
    State a(n), b(n);
    b.q.array() += 1e-9;
    b.qd.array() += 1e-9;
    bool flip = false;
    for (auto _ : st) {
        benchmark::DoNotOptimize(dartAccelerations(*skel, flip ? b : a));
        flip = !flip;
    }
}

BENCHMARK(BM_Dca)->Arg(300)->Arg(1000)->Arg(2500)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Dart)->Arg(300)->Arg(1000)->Arg(2500)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
    for (int n : {2, 7, 30, 100, 300, 1000, 2500}) checkAgreement(n);
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    benchmark::RunSpecifiedBenchmarks();
    return 0;
}
