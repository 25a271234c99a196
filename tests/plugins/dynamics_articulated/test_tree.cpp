// Kinematic trees (Featherstone's multi-handle assembly): the assembly tree's structure and
// depth, DCA against the dense reference on fixed- and free-base trees, rotated joint origins.
#include "articulated_models.h"

#include "adaptive.h"
#include "chain_model.h"
#include "dca.h"
#include "dense_reference.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

namespace {

using namespace protoplan::plugins::dynamics_articulated;
using namespace protoplan::plugins::dynamics_articulated::test_models;
using Eigen::VectorXd;
using spatial::Vec6;



// The assembly tree of a tree model is a valid decomposition with at most 3 handles per node, on
// random trees (narrow and wide branching), combs, a star (every link on the base) and a spider.
TEST(ArticulatedTree, AssemblyTreeSplitsAtJointsWithAtMostThreeHandles) {
    std::mt19937 rng(50);
    std::vector<ChainModel> models;
    for (int window : {2, 5, 1000}) models.push_back(randomTree(120, rng, window));
    models.push_back(comb(30, 2));
    ChainModel star = randomChain(60, rng, true);
    for (Link& l : star.links) l.parent = -1;
    models.push_back(star);
    ChainModel spider = randomChain(60, rng, true);
    for (int i = 0; i < 60; ++i) spider.links[i].parent = i % 10 == 0 ? -1 : i - 1;
    models.push_back(spider);
    for (const ChainModel& m : models) {
        ASSERT_FALSE(m.isSerialChain());
        const Dca dca(m);
        EXPECT_FALSE(dca.serial());
        const int worst = checkAssembly(m, dca);
        std::printf("[ DCA tree assembly ] n=%3d  max handles %d  depth %d\n", m.dof(), worst, assemblyDepth(dca));
    }
    // Serial chains keep the two-handle layout: identity body order, <= 2 handles.
    const ChainModel chain = randomChain(40, rng, true);
    const Dca dca(chain);
    EXPECT_TRUE(dca.serial());
    EXPECT_EQ(checkAssembly(chain, dca), 2);
}

// The O(n) claim, structurally: a long comb (spine of 1000 links, side branches of 2: n = 3000)
// has 2n+1 nodes of at most 3 handles each (the per-node work is bounded by the handle count,
// dca.h), and the assembly tree stays as shallow as a chain's: measured depth = ceil(log2(n+1))
// (11, 12, 13 for branches of 1, 2, 5 links; 2 handles at most); bound 2 ceil(log2(n+1)). On a
// star the depth is n (no split can do better), with one handle per node: still bounded work.
TEST(ArticulatedTree, CombAssemblyTreeIsShallowWithBoundedHandles) {
    for (int side : {1, 2, 5}) {
        const ChainModel m = comb(1000, side);
        const Dca dca(m);
        const int n = m.dof();
        ASSERT_EQ(dca.nodes().size(), std::size_t(2 * n + 1));
        int worst = 0;
        for (const auto& nd : dca.nodes()) worst = std::max(worst, nd.handles);
        const int depth = assemblyDepth(dca), logn = int(std::ceil(std::log2(n + 1.0)));
        EXPECT_LE(worst, 3) << "side " << side;
        EXPECT_LE(depth, 2 * logn) << "side " << side;
        std::printf("[ DCA comb ] n=%d  max handles %d  depth %d  (ceil log2(n+1) = %d)\n", n, worst, depth, logn);
    }
    // A star of 2000 random links on a fixed base: 2000 independent pendulums, each equal to its
    // own one-link chain (the serial path) up to rounding, through an assembly tree 2000 deep
    // (the passes over a tree are iterative: no stack overflow).
    const int n = 2000;
    std::mt19937 rng(51);
    ChainModel star = randomChain(n, rng, true);
    for (Link& l : star.links) l.parent = -1;
    Dca dca(star);
    int worst = 0;
    for (const auto& nd : dca.nodes()) worst = std::max(worst, nd.handles);
    EXPECT_EQ(worst, 1);
    EXPECT_EQ(assemblyDepth(dca), n);
    const VectorXd q = randomVec(n, rng, 3), qd = randomVec(n, rng, 2), tau = randomVec(n, rng, 5);
    const VectorXd qdd = dca.forwardDynamics(q, qd, tau);
    double err = 0;
    for (int i = 0; i < n; ++i) {
        ChainModel one;
        one.links = {star.links[i]};
        Dca single(one);
        const double ref = single.forwardDynamics(q.segment(i, 1), qd.segment(i, 1), tau.segment(i, 1))[0];
        err = std::max(err, std::abs(qdd[i] - ref) / std::max(1.0, std::abs(ref)));
    }
    EXPECT_LT(err, 1e-12);
    std::printf("[ DCA star ] n=%d  depth %d  max rel err vs one-link chains %.2e\n", n, assemblyDepth(dca), err);
}

// Fixed-base trees against the dense reference: random trees of n links (narrow and wide
// branching: each link on one of the 3 or 30 links before it, or on the base), revolute and
// prismatic joints, random states, joint forces, gravity and external forces on every link
// (through their equivalent joint torques), plus a comb of thin cylinders (the ill-conditioned
// case of the chain tests). 1e-9 as for chains (the dense solve's own error is <= cond(M) eps).
TEST(ArticulatedTree, MatchesDenseReferenceOnRandomTrees) {
    for (int n : {2, 3, 7, 30, 100}) {
        for (int window : {3, 30}) {
            std::mt19937 rng(5000 + 10 * n + window);
            const ChainModel m = randomTree(n, rng, window);
            ASSERT_FALSE(m.isSerialChain());
            Dca dca(m);
            double worst = 0;
            for (int trial = 0; trial < 5; ++trial) {
                const VectorXd q = randomVec(n, rng, 3.14), qd = randomVec(n, rng, 2), tau = randomVec(n, rng, 5);
                const auto f = randomForces(n, rng);
                VectorXd qdd;
                dca.forwardDynamics(q, qd, tau, {}, f, qdd);
                const VectorXd ref = denseForwardDynamics(m, q, qd, tau + equivalentTorques(m, q, f));
                worst = std::max(worst, relErr(qdd, ref));
                if (trial == 0) worst = std::max(worst, relErr(dca.forwardDynamics(q, qd, tau), denseForwardDynamics(m, q, qd, tau)));
            }
            EXPECT_LT(worst, 1e-9) << "n=" << n << " window=" << window;
            std::printf("[ tree DCA vs dense ] n=%3d window=%2d  max rel err %.2e\n", n, window, worst);
        }
    }
    // Thin-cylinder comb (spine 50, branches of 2: n = 150) against the refined dense solution
    // (as in MatchesDenseReferenceOnThinCylinderChain).
    const ChainModel m = comb(50, 2);
    std::mt19937 rng(5999);
    Dca dca(m);
    const int n = m.dof();
    double worst = 0;
    for (int trial = 0; trial < 4; ++trial) {
        const VectorXd q = randomVec(n, rng, 0.5), qd = randomVec(n, rng, 0.5), tau = randomVec(n, rng, 0.005);
        const auto ldlt = massMatrix(m, q).ldlt();
        VectorXd ref = denseForwardDynamics(m, q, qd, tau);
        for (int it = 0; it < 2; ++it) ref += ldlt.solve(tau - inverseDynamics(m, q, qd, ref));
        worst = std::max(worst, relErr(dca.forwardDynamics(q, qd, tau), ref));
    }
    EXPECT_LT(worst, 1e-9);
    std::printf("[ tree DCA vs dense, thin-cylinder comb ] n=%d  max rel err %.2e\n", n, worst);
}

// Free-base trees against the dense 6-DOF-root reference (as ArticulatedFreeBase.
// MatchesDenseReferenceOnRandomChains): random base poses and twists, external forces on every
// body including the base; joint and base accelerations to 1e-9 relative.
TEST(ArticulatedTree, FreeBaseMatchesDenseReferenceOnRandomTrees) {
    for (int n : {2, 3, 7, 30, 100}) {
        for (int window : {3, 30}) {
            std::mt19937 rng(6000 + 10 * n + window);
            const ChainModel m = randomFreeTree(n, rng, window);
            ASSERT_FALSE(m.isSerialChain());
            Dca dca(m);
            double worstJoint = 0, worstBase = 0;
            for (int trial = 0; trial < 5; ++trial) {
                const BaseState base = randomBase(rng);
                const VectorXd q = randomVec(n, rng, 3.14), qd = randomVec(n, rng, 2), tau = randomVec(n, rng, 5);
                const auto f = trial == 0 ? std::vector<Vec6>{} : randomForcesWithBase(n, rng);
                VectorXd force = f.empty() ? VectorXd::Zero(6 + n) : freeEquivalentForce(m, base.pose, q, f);
                force.tail(n) += tau;
                const VectorXd ref = denseForwardDynamics(m, base, q, qd, force);
                VectorXd qdd;
                Vec6 baseAcc;
                dca.forwardDynamics(base, q, qd, tau, {}, f, qdd, baseAcc);
                const VectorXd u = asGeneralised(base, baseAcc, qdd);
                worstBase = std::max(worstBase, relErr(u.head<6>(), ref.head<6>()));
                worstJoint = std::max(worstJoint, relErr(u.tail(n), ref.tail(n)));
            }
            EXPECT_LT(worstJoint, 1e-9) << "n=" << n << " window=" << window;
            EXPECT_LT(worstBase, 1e-9) << "n=" << n << " window=" << window;
            std::printf("[ free-base tree DCA vs dense ] n=%3d window=%2d  max rel err joints %.2e base %.2e\n", n, window,
                        worstJoint, worstBase);
        }
    }
}

// Rotated joint origins (Link::rest, a branch leaving at an angle; a URDF joint's origin
// rotation): frame = parent * Trans(offset) * Rot(axis, q) * rest. Half the links of random
// trees and chains, fixed and free base, get a random rest rotation; DCA against the dense
// reference (which sees the rests only through forwardKinematics) to 1e-9 as without them, and
// the kinematics as the formula says (1e-12).
TEST(ArticulatedTree, RotatedJointOriginsMatchTheDenseReference) {
    std::mt19937 rng(71);
    std::uniform_real_distribution<double> u(-1, 1);
    auto withRests = [&](ChainModel m) {
        for (Link& l : m.links)
            if (u(rng) > 0) {
                l.rotated = true;
                l.rest = Eigen::AngleAxisd(3 * u(rng), Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized()).toRotationMatrix();
            }
        return m;
    };
    double worstFixed = 0, worstJoint = 0, worstBase = 0, worstFrame = 0;
    for (int n : {3, 30, 100})
        for (int window : {1, 5}) {  // window 1: a serial chain (the two-handle path)
            const ChainModel m = withRests(window == 1 ? randomChain(n, rng, true) : randomTree(n, rng, window));
            ASSERT_NO_THROW(m.validate());
            Dca dca(m);
            const VectorXd q = randomVec(n, rng, 3.14), qd = randomVec(n, rng, 2), tau = randomVec(n, rng, 5);
            const auto f = randomForces(n, rng);
            VectorXd qdd;
            dca.forwardDynamics(q, qd, tau, {}, f, qdd);
            worstFixed = std::max(worstFixed, relErr(qdd, denseForwardDynamics(m, q, qd, tau + equivalentTorques(m, q, f))));
            const auto frames = forwardKinematics(m, q);
            for (int i = 0; i < n; ++i) {
                const Link& l = m.links[i];
                const Eigen::Isometry3d parent = l.parent < 0 ? Eigen::Isometry3d::Identity() : frames[l.parent];
                Eigen::Isometry3d local = Eigen::Isometry3d::Identity();
                local.translation() = l.offset + (l.joint == JointType::Prismatic ? Eigen::Vector3d(l.axis * q[i]) : Eigen::Vector3d::Zero());
                local.linear() = (l.joint == JointType::Revolute ? Eigen::Matrix3d(Eigen::AngleAxisd(q[i], l.axis)) : Eigen::Matrix3d::Identity()) * l.rest;
                worstFrame = std::max(worstFrame, ((parent * local).matrix() - frames[i].matrix()).norm());
            }
            const ChainModel fm = withRests(window == 1 ? randomFreeChain(n, rng, true) : randomFreeTree(n, rng, window));
            Dca fdca(fm);
            const BaseState base = randomBase(rng);
            const auto fb = randomForcesWithBase(n, rng);
            VectorXd force = freeEquivalentForce(fm, base.pose, q, fb);
            force.tail(n) += tau;
            const VectorXd ref = denseForwardDynamics(fm, base, q, qd, force);
            Vec6 baseAcc;
            fdca.forwardDynamics(base, q, qd, tau, {}, fb, qdd, baseAcc);
            const VectorXd got = asGeneralised(base, baseAcc, qdd);
            worstBase = std::max(worstBase, relErr(got.head<6>(), ref.head<6>()));
            worstJoint = std::max(worstJoint, relErr(got.tail(n), ref.tail(n)));
        }
    EXPECT_LT(worstFixed, 1e-9);
    EXPECT_LT(worstJoint, 1e-9);
    EXPECT_LT(worstBase, 1e-9);
    EXPECT_LT(worstFrame, 1e-12);
    std::printf("[ rotated joint origins vs dense ] fixed %.2e  free joints %.2e base %.2e  frames %.2e\n", worstFixed,
                worstJoint, worstBase, worstFrame);
    // A rest that is not a rotation is refused.
    ChainModel bad = makeCylinderChain(3, 0.1, 0.01, 0.1);
    bad.links[1].rotated = true;
    bad.links[1].rest = 2 * Eigen::Matrix3d::Identity();
    EXPECT_THROW(bad.validate(), std::invalid_argument);
}

}  // namespace
