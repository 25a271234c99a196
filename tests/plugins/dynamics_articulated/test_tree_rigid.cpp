// Kinematic trees, rigidified: impulse responses, a fully rigid tree as one rigid body,
// rigidified subtrees against the dense reference with those joints locked, adaptive steps at
// epsilon = 0 equal to full DCA, locked subtrees keeping their shape, metrics over subtrees.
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


// Impulse responses on trees: dqdot = M^-1 J^T lambda (fixed base) and [dTwist; dqdot] =
// M^-1 (generalised impulse) (free base), with the kinematics of a previous forward call reused
// and then recomputed at another configuration; 1e-9 as in the chain tests.
TEST(ArticulatedTree, ImpulseResponseIsTheInverseMassMatrixTimesTheJacobianTranspose) {
    std::mt19937 rng(61);
    const int n = 40;
    double worst = 0;
    {
        const ChainModel m = randomTree(n, rng, 6);
        Dca dca(m);
        VectorXd q = randomVec(n, rng, 2);
        const VectorXd qd = randomVec(n, rng, 1), tau = randomVec(n, rng, 3);
        const auto impulse = randomForces(n, rng);
        VectorXd a, b;
        dca.forwardDynamics(q, qd, tau, {}, a);
        for (int round = 0; round < 2; ++round) {
            dca.impulseResponse(q, impulse, {}, b);
            const double err = relErr(b, massMatrix(m, q).ldlt().solve(equivalentTorques(m, q, impulse)));
            EXPECT_LT(err, 1e-9) << "fixed base, round " << round;
            worst = std::max(worst, err);
            q[n / 2] += 0.4;
        }
    }
    {
        const ChainModel m = randomFreeTree(n, rng, 6);
        Dca dca(m);
        BaseState base = randomBase(rng);
        const VectorXd q = randomVec(n, rng, 2), qd = randomVec(n, rng, 1), tau = randomVec(n, rng, 3);
        const auto impulse = randomForcesWithBase(n, rng);
        VectorXd a, b;
        Vec6 baseAcc, dTwist;
        dca.forwardDynamics(base, q, qd, tau, {}, {}, a, baseAcc);
        for (int round = 0; round < 2; ++round) {
            dca.impulseResponse(base.pose, q, impulse, {}, b, dTwist);
            VectorXd got(6 + n);
            got << dTwist, b;
            const VectorXd ref = massMatrix(m, base.pose, q).ldlt().solve(freeEquivalentForce(m, base.pose, q, impulse));
            const double err = relErr(got, ref);
            EXPECT_LT(err, 1e-9) << "free base, round " << round;
            worst = std::max(worst, err);
            base = randomBase(rng);
        }
    }
    std::printf("[ tree impulse response vs dense ] n=%d  max rel err %.2e\n", n, worst);
}

// Every joint rigidified: a free-base tree moves as one rigid body (rigidMotion: the composite's
// Newton-Euler equations; bound 1000 kappa eps as in ArticulatedFreeBase.FullyRigidChainMovesAs-
// OneRigidBody), with the rigid flag on the root alone and on every joint node (the same piece);
// qddot = 0. On a fixed base the whole tree is welded to the world: qddot = 0.
TEST(ArticulatedTree, FullyRigidTreeMovesAsOneRigidBody) {
    for (int n : {2, 9, 40}) {
        std::mt19937 rng(7000 + n);
        const ChainModel m = randomFreeTree(n, rng, 4);
        Dca dca(m);
        const BaseState base = randomBase(rng);
        const VectorXd q = randomVec(n, rng, 3.14), qd = VectorXd::Zero(n), tau = randomVec(n, rng, 5);
        const auto f = randomForcesWithBase(n, rng);
        const Vec6 expected = rigidMotion(m, base, q, f);
        Eigen::Matrix<double, 6, 6> I6 = Eigen::Matrix<double, 6, 6>::Zero();  // composite inertia at the origin
        const auto frames = forwardKinematics(m, base.pose, q);
        I6 += spatial::inertia(m.baseMass, base.pose.linear() * m.baseCom,
                               base.pose.linear() * m.baseInertia * base.pose.linear().transpose());
        for (int i = 0; i < n; ++i)
            I6 += spatial::inertia(m.links[i].mass, frames[i] * m.links[i].com - base.pose.translation(),
                                   frames[i].linear() * m.links[i].inertia * frames[i].linear().transpose());
        const auto ev = Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>>(I6).eigenvalues();
        const double bound = 1000 * ev.maxCoeff() / ev.minCoeff() * std::numeric_limits<double>::epsilon();
        for (bool everyNode : {false, true}) {
            std::vector<char> rigid(dca.nodes().size(), 0);
            for (std::size_t i = 0; i < rigid.size(); ++i) rigid[i] = everyNode ? !dca.nodes()[i].leaf() : int(i) == dca.root();
            VectorXd qdd;
            Vec6 baseAcc;
            dca.forwardDynamics(base, q, qd, tau, rigid, f, qdd, baseAcc);
            for (int i = 0; i < n; ++i) EXPECT_EQ(qdd[i], 0.0);
            const double err = relErr(asGeneralised(base, baseAcc, qdd).head<6>(), expected);
            EXPECT_LT(err, bound) << "n=" << n;
            std::printf("[ free-base rigid tree ] n=%2d  rigid %s  rel err %.2e  (bound %.1e)\n", n,
                        everyNode ? "every joint node" : "root", err, bound);
        }
        ChainModel fixed = m;
        fixed.freeBase = false;
        Dca fixedDca(fixed);
        std::vector<char> rigid(fixedDca.nodes().size(), 0);
        rigid[fixedDca.root()] = 1;
        VectorXd qdd;
        fixedDca.forwardDynamics(q, qd, tau, rigid, randomForces(n, rng), qdd);
        for (int i = 0; i < n; ++i) EXPECT_EQ(qdd[i], 0.0);
    }
}

// Rigidified subtrees (the adaptive selection's, k = 8 of 40 joints) against the dense reference
// with those joints locked, fixed and free base, with external forces; a locked joint is then
// changed (the cached composite must be rebuilt) and, on the free base, the base pose too (the
// composite with the base is kept in the base's frame). On the free base the base sits in a
// rigidified subtree with handles (its acceleration comes from the top-down pass). Also
// freeCompliance() against the composite inertia of the piece summed here at the contact point.
TEST(ArticulatedTree, RigidifiedSubtreesMatchDenseLockedReference) {
    const int n = 40;
    for (bool free : {false, true}) {
        std::mt19937 rng(free ? 81 : 80);
        const ChainModel m = free ? randomFreeTree(n, rng, 5) : randomTree(n, rng, 5);
        AdaptiveDynamics ad(m);
        VectorXd q = randomVec(n, rng, 3), qd = randomVec(n, rng, 1);
        const VectorXd tau = randomVec(n, rng, 5);
        const auto f = free ? randomForcesWithBase(n, rng) : randomForces(n, rng);
        BaseState base = randomBase(rng);
        ad.computeMetrics(q, qd, tau, &f, free ? &base : nullptr);
        AdaptiveDynamics::Options o;
        o.k = 8;
        const auto sel = ad.select(o);
        ASSERT_EQ(sel.numActive, 8);
        std::vector<char> locked(n);
        int lastLocked = -1;
        for (int i = 0; i < n; ++i) {
            locked[i] = !sel.active[i];
            if (locked[i]) qd[i] = 0, lastLocked = i;
        }
        if (free) {
            const auto& piece = ad.dca().nodes()[ad.dca().pieceOf(0, sel.rigid)];
            ASSERT_FALSE(piece.leaf());
            ASSERT_GT(piece.handles, 0);
        }
        double worst = 0, worstCompliance = 0;
        for (int round = 0; round < 3; ++round) {
            VectorXd qdd;
            if (free) {
                Vec6 baseAcc;
                ad.dca().forwardDynamics(base, q, qd, tau, sel.rigid, f, qdd, baseAcc);
                VectorXd force = freeEquivalentForce(m, base.pose, q, f);
                force.tail(n) += tau;
                const VectorXd ref = denseForwardDynamicsLocked(m, base, q, qd, force, locked);
                const VectorXd u = asGeneralised(base, baseAcc, qdd);
                worst = std::max({worst, relErr(u.tail(n), ref.tail(n)), relErr(u.head<6>(), ref.head<6>())});
            } else {
                ad.reducedAccelerations(q, qd, tau, sel, qdd, &f);
                worst = std::max(worst, relErr(qdd, denseForwardDynamicsLocked(m, q, qd, tau + equivalentTorques(m, q, f), locked)));
            }
            for (int i = 0; i < n; ++i) {
                if (locked[i]) {
                    EXPECT_EQ(qdd[i], 0.0);
                }
            }
            // freeCompliance of the piece holding the last locked link's body, at a point near it.
            const Eigen::Isometry3d pose = free ? base.pose : Eigen::Isometry3d::Identity();
            const int body = lastLocked + 1, node = ad.dca().pieceOf(body, sel.rigid);
            EXPECT_FALSE(ad.dca().nodes()[node].leaf());
            const auto frames = forwardKinematics(m, pose, q);
            const Eigen::Vector3d p = frames[lastLocked] * Eigen::Vector3d(0.1, 0.05, -0.02);
            const Eigen::Vector3d dir = Eigen::Vector3d(0.3, -0.4, 0.5).normalized();
            Eigen::Matrix<double, 6, 6> I = Eigen::Matrix<double, 6, 6>::Zero();  // the piece's inertia at p
            for (int b : bodiesOf(ad.dca(), node)) {
                const Eigen::Isometry3d X = b == 0 ? pose : frames[b - 1];
                const double mass = b == 0 ? m.baseMass : m.links[b - 1].mass;
                const Eigen::Vector3d com = b == 0 ? m.baseCom : m.links[b - 1].com;
                const Eigen::Matrix3d Ib = b == 0 ? m.baseInertia : m.links[b - 1].inertia;
                I += spatial::inertia(mass, X * com - p, X.linear() * Ib * X.linear().transpose());
            }
            Vec6 unit;
            unit << Eigen::Vector3d::Zero(), dir;
            const double got = ad.dca().freeCompliance(body, p, dir, sel.rigid);
            if (!free && ad.dca().nodes()[node].top == 0) {
                EXPECT_EQ(got, 0.0);  // welded to the fixed base
            } else {
                const double expected = unit.dot(I.ldlt().solve(unit));
                worstCompliance = std::max(worstCompliance, std::abs(got - expected) / expected);
            }
            if (free) base = randomBase(rng);
            q[lastLocked] += 0.7;  // reshape a locked subassembly
        }
        EXPECT_LT(worst, 1e-9) << "free=" << free;
        EXPECT_LT(worstCompliance, 1e-12) << "free=" << free;
        std::printf("[ reduced tree DCA vs dense locked ] n=%d k=8 free=%d  max rel err %.2e  freeCompliance %.2e\n", n,
                    free ? 1 : 0, worst, worstCompliance);
    }
}

// Adaptive selection on a tree at epsilon = 0 (Threshold) or k = n (FixedCount) activates every
// joint, so no node is rigid and the reduced pass is the full pass: bitwise equal, step by step
// (fixed base), and for the free base's forwardDynamics with the selection's rigid flags.
TEST(ArticulatedTree, AdaptiveAtZeroEpsilonEqualsFullDcaBitwise) {
    const int n = 30;
    std::mt19937 rng(91);
    const ChainModel m = randomTree(n, rng, 4);
    VectorXd q, qd, tau;
    ASSERT_NO_FATAL_FAILURE(
        expectAdaptiveStepsAreFullDca(m, rng, {AdaptiveDynamics::Mode::Threshold, AdaptiveDynamics::Mode::FixedCount}, q, qd, tau));
    const ChainModel mf = randomFreeTree(n, rng, 4);
    AdaptiveDynamics af(mf);
    Dca df(mf);
    const BaseState base = randomBase(rng);
    const auto f = randomForcesWithBase(n, rng);
    af.computeMetrics(q, qd, tau, &f, &base);
    AdaptiveDynamics::Options o;
    o.mode = AdaptiveDynamics::Mode::Threshold;
    o.epsilon = 0;
    const auto sel = af.select(o);
    ASSERT_EQ(sel.numActive, n);
    VectorXd a, b;
    Vec6 accA, accB;
    af.dca().forwardDynamics(base, q, qd, tau, sel.rigid, f, a, accA);
    df.forwardDynamics(base, q, qd, tau, {}, f, b, accB);
    for (int i = 0; i < n; ++i) EXPECT_EQ(a[i], b[i]) << "joint " << i;
    for (int i = 0; i < 6; ++i) EXPECT_EQ(accA[i], accB[i]);
}

// Adaptive steps on a tree with k = 4 active joints: the locked joints keep their positions
// exactly (a rigidified subtree keeps its shape: its bodies' relative poses do not change) and
// their velocities stay 0, while the active top of the assembly tree moves.
TEST(ArticulatedTree, RigidifiedSubtreesKeepTheirShape) {
    const int n = 40;
    std::mt19937 rng(101);
    const ChainModel m = randomTree(n, rng, 4);
    AdaptiveDynamics ad(m);
    VectorXd q = randomVec(n, rng, 0.5), qd = VectorXd::Zero(n);
    const VectorXd q0 = q;
    AdaptiveDynamics::Options o;
    o.k = 4;
    std::vector<char> ever(n, 0);
    for (int s = 0; s < 300; ++s) {
        const VectorXd tau = randomVec(n, rng, 0.5);
        const VectorXd before = q;
        const auto framesBefore = forwardKinematics(m, q);
        const auto sel = ad.step(q, qd, tau, 1e-3, o);
        ASSERT_EQ(sel.numActive, 4);
        for (int i = 0; i < n; ++i) {
            ever[i] |= sel.active[i];
            if (!sel.active[i]) {
                ASSERT_EQ(q[i], before[i]) << "step " << s << " joint " << i;
                ASSERT_EQ(qd[i], 0.0);
            }
        }
        // Each rigidified node's bodies keep their poses relative to its top body.
        const auto frames = forwardKinematics(m, q);
        auto pose = [&](const std::vector<Eigen::Isometry3d>& fr, int b) {
            return b == 0 ? Eigen::Isometry3d::Identity() : fr[b - 1];
        };
        for (std::size_t node = 0; node < ad.dca().nodes().size(); ++node) {
            if (!sel.rigid[node]) continue;
            const int top = ad.dca().nodes()[node].top;
            for (int b : bodiesOf(ad.dca(), int(node))) {
                const Eigen::Matrix4d rel0 = (pose(framesBefore, top).inverse() * pose(framesBefore, b)).matrix();
                const Eigen::Matrix4d rel1 = (pose(frames, top).inverse() * pose(frames, b)).matrix();
                ASSERT_LT((rel1 - rel0).norm(), 1e-12) << "step " << s << " node " << node << " body " << b;
            }
        }
    }
    int never = 0;
    for (int i = 0; i < n; ++i)
        if (!ever[i]) {
            ++never;
            EXPECT_EQ(q[i], q0[i]);
        }
    EXPECT_GT(never, 0);
    EXPECT_GT(relErr(q, q0), 0);
}

// The adaptive metrics on a tree are sums over each node's joints (b-1 for its bodies b but the top).
TEST(ArticulatedTree, MetricsAreSumsOverSubtrees) {
    const int n = 30;
    std::mt19937 rng(111);
    const ChainModel m = randomTree(n, rng, 5);
    AdaptiveDynamics ad(m);
    Dca dca(m);
    const VectorXd q = randomVec(n, rng, 3), qd = randomVec(n, rng, 1), tau = randomVec(n, rng, 5);
    ad.computeMetrics(q, qd, tau);
    const VectorXd qdd = dca.forwardDynamics(q, qd, tau);
    for (std::size_t node = 0; node < dca.nodes().size(); ++node) {
        double a = 0, v = 0;
        for (int b : bodiesOf(dca, int(node)))
            if (b != dca.nodes()[node].top) a += qdd[b - 1] * qdd[b - 1], v += qd[b - 1] * qd[b - 1];
        EXPECT_NEAR(ad.accelerationMetric()[node], a, 1e-12 * qdd.squaredNorm()) << "node " << node;
        EXPECT_NEAR(ad.velocityMetric()[node], v, 1e-12 * qd.squaredNorm()) << "node " << node;
    }
}

}  // namespace
