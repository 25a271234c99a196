// Adaptive dynamics (Redon) on chains: the motion metrics, every joint active equals full DCA
// bitwise, the threshold mode, rigidified joints keeping their shape; and the force-based
// metrics (quadratic forms in the handle forces) against the full pass, their caches, the
// selection from them and what the Rigid refresh costs.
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


TEST(ArticulatedAdaptive, MetricsAreSumsOverSubtrees) {
    const int n = 30;
    std::mt19937 rng(5);
    const ChainModel m = randomChain(n, rng, false);
    AdaptiveDynamics ad(m);
    Dca dca(m);
    const VectorXd q = randomVec(n, rng, 3), qd = randomVec(n, rng, 1), tau = randomVec(n, rng, 5);
    ad.computeMetrics(q, qd, tau);
    const VectorXd qdd = dca.forwardDynamics(q, qd, tau);
    const int r = ad.dca().root();
    EXPECT_NEAR(ad.accelerationMetric()[r], qdd.squaredNorm(), 1e-12 * qdd.squaredNorm());
    EXPECT_NEAR(ad.velocityMetric()[r], qd.squaredNorm(), 1e-12 * qd.squaredNorm());
    const auto& nd = ad.dca().nodes()[ad.dca().nodes()[r].left];
    EXPECT_NEAR(ad.accelerationMetric()[ad.dca().nodes()[r].left], qdd.segment(nd.lo, nd.hi - nd.lo).squaredNorm(),
                1e-12 * qdd.squaredNorm());
}

TEST(ArticulatedAdaptive, AllJointsActiveEqualsFullDcaBitwise) {
    // With every joint active no node is rigid, so the reduced pass runs exactly the arithmetic
    // of the full DCA pass: results are bitwise equal, not merely close.
    const int n = 30;
    std::mt19937 rng(21);
    const ChainModel m = randomChain(n, rng, true);
    VectorXd q, qd, tau;
    ASSERT_NO_FATAL_FAILURE(
        expectAdaptiveStepsAreFullDca(m, rng, {AdaptiveDynamics::Mode::FixedCount, AdaptiveDynamics::Mode::Threshold}, q, qd, tau));
}

TEST(ArticulatedAdaptive, ThresholdModeLeavesAtMostEpsilon) {
    const int n = 100;
    std::mt19937 rng(8);
    const ChainModel m = randomChain(n, rng, false);
    AdaptiveDynamics ad(m);
    const VectorXd q = randomVec(n, rng, 3), qd = randomVec(n, rng, 1), tau = randomVec(n, rng, 5);
    ad.computeMetrics(q, qd, tau);
    const double total = ad.accelerationMetric()[ad.dca().root()];
    AdaptiveDynamics::Options o;
    o.mode = AdaptiveDynamics::Mode::Threshold;
    int previous = 0;
    for (double frac : {0.5, 0.1, 0.01, 1e-4}) {
        o.epsilon = frac * total;
        const auto sel = ad.select(o);
        EXPECT_LE(sel.remaining, o.epsilon * (1 + 1e-12));
        EXPECT_GE(sel.numActive, previous);  // smaller epsilon, more active joints
        EXPECT_LT(sel.numActive, n);
        previous = sel.numActive;
        // Active joints form a connected top of the assembly tree.
        for (std::size_t i = 0; i < ad.dca().nodes().size(); ++i) {
            const auto& nd = ad.dca().nodes()[i];
            if (!nd.leaf() && sel.active[nd.joint] && nd.parent >= 0) {
                EXPECT_TRUE(sel.active[ad.dca().nodes()[nd.parent].joint]);
            }
        }
    }
}

TEST(ArticulatedAdaptive, RigidifiedJointsKeepTheirShape) {
    const int n = 40;
    std::mt19937 rng(13);
    const ChainModel m = makeCylinderChain(n, 0.1, 0.01, 0.1);
    AdaptiveDynamics ad(m);
    VectorXd q = randomVec(n, rng, 0.5), qd = VectorXd::Zero(n);
    const VectorXd q0 = q;
    AdaptiveDynamics::Options o;
    o.k = 4;
    std::vector<char> ever(n, 0);
    for (int s = 0; s < 500; ++s) {
        const VectorXd tau = randomVec(n, rng, 0.01);
        const VectorXd before = q;
        const auto sel = ad.step(q, qd, tau, 1e-3, o);
        ASSERT_EQ(sel.numActive, 4);
        for (int i = 0; i < n; ++i) {
            ever[i] |= sel.active[i];
            if (!sel.active[i]) {
                ASSERT_EQ(q[i], before[i]) << "step " << s << " joint " << i;
                ASSERT_EQ(qd[i], 0.0);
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
}


// ---- Force-based metrics (adaptive.h: A(C) = F^T Psi_C F + 2 phi_C^T F + alpha_C) ----
namespace {

// Worst relative difference, over the internal nodes, of the force-based A and V (lazily
// evaluated for every node) against the full-pass metrics for the same state.
struct MetricError {
    double a = 0, v = 0;
};
MetricError compareMetrics(AdaptiveDynamics& forces, AdaptiveDynamics& exact, const VectorXd& q, const VectorXd& qd,
                           const VectorXd& tau, const std::vector<Vec6>* f, const BaseState* base) {
    exact.computeMetrics(q, qd, tau, f, base);
    MetricError e;
    const auto& nodes = exact.dca().nodes();
    for (std::size_t i = 0; i < nodes.size(); ++i) {
        if (nodes[i].leaf()) continue;
        const double a = forces.forceAccelerationMetric(int(i)), ra = exact.accelerationMetric()[i];
        const double v = forces.forceVelocityMetric(int(i)), rv = exact.velocityMetric()[i];
        e.a = std::max(e.a, std::abs(a - ra) / std::max(ra, 1e-300));
        if (rv > 0 || v > 0) e.v = std::max(e.v, std::abs(v - rv) / std::max(rv, 1e-300));
    }
    return e;
}

}  // namespace

// The metric of every node from its handle forces equals the full pass's sum of qddot^2 (and
// V the sum of qdot^2), on random chains and trees, fixed and free base, for free states and for
// states with most joints locked (qdot = 0, as rigidified), with and without external forces.
TEST(ArticulatedForceMetrics, EqualFullPassMetricsOnRandomModels) {
    std::mt19937 rng(301);
    double worstA = 0, worstV = 0;
    for (int n : {1, 7, 40}) {
        for (auto& c : metricCases(n, rng)) {
            for (int trial = 0; trial < 4; ++trial) {
                AdaptiveDynamics forces(c.model), exact(c.model);
                VectorXd q = randomVec(n, rng, 3), qd = randomVec(n, rng, 1);
                const VectorXd tau = randomVec(n, rng, 2);
                const bool locked = trial % 2 == 1, withForces = trial >= 2;
                if (locked)
                    for (int j = 0; j < n; ++j)
                        if (j % 4 != 1) qd[j] = 0;
                const auto f = c.model.freeBase ? randomForcesWithBase(n, rng) : randomForces(n, rng);
                const BaseState base = randomBase(rng);
                const BaseState* b = c.model.freeBase ? &base : nullptr;
                AdaptiveDynamics::Options o;
                o.refresh = Dca::MetricRefresh::Changed;
                forces.selectByForces(q, qd, tau, o, withForces ? &f : nullptr, b);
                const MetricError e = compareMetrics(forces, exact, q, qd, tau, withForces ? &f : nullptr, b);
                EXPECT_LT(e.a, 1e-9) << c.name << " n=" << n << " trial " << trial;
                EXPECT_LT(e.v, 1e-12) << c.name << " n=" << n << " trial " << trial;
                worstA = std::max(worstA, e.a), worstV = std::max(worstV, e.v);
            }
        }
    }
    std::printf("[ force metrics vs full pass ] worst rel err A %.2e  V %.2e\n", worstA, worstV);
}

// The cache across steps. Changed: adaptive steps (k joints active, the others locked) with a
// tip force; every node's force-based metric equals the full pass's at every step, and only
// the nodes above a change are recomputed. Rigid (Redon's): the locked subtrees keep their
// coefficients, rotated with them; exact when their loads co-rotate: here the chain is at rest
// (no velocity terms), a few joints are moved, under gravity.
TEST(ArticulatedForceMetrics, CachedCoefficientsStayExact) {
    std::mt19937 rng(302);
    const int n = 60;
    double worstChanged = 0, worstRigid = 0;
    for (auto& c : metricCases(n, rng)) {
        AdaptiveDynamics forces(c.model), exact(c.model);
        Dca dca(c.model);
        VectorXd q = randomVec(n, rng, 0.5), qd = VectorXd::Zero(n);
        const VectorXd tau = VectorXd::Zero(n);
        std::vector<Vec6> f(n + 1, Vec6::Zero());
        BaseState base = randomBase(rng);
        const BaseState* b = c.model.freeBase ? &base : nullptr;
        AdaptiveDynamics::Options o;
        o.k = 6;
        o.refresh = Dca::MetricRefresh::Changed;
        const double h = 1e-3;
        for (int s = 0; s < 30; ++s) {
            f[n].tail<3>() = Eigen::Vector3d(0.3 * std::sin(0.2 * s), 0.2, -0.1);  // a tip force
            const auto sel = forces.selectByForces(q, qd, tau, o, &f, b);
            const MetricError e = compareMetrics(forces, exact, q, qd, tau, &f, b);
            ASSERT_LT(e.a, 1e-9) << c.name << " step " << s;
            ASSERT_LT(e.v, 1e-12) << c.name << " step " << s;
            worstChanged = std::max(worstChanged, e.a);
            for (int j = 0; j < n; ++j)
                if (!sel.active[j]) qd[j] = 0;
            VectorXd qdd;
            Vec6 acc;
            if (b) dca.forwardDynamics(base, q, qd, tau, sel.rigid, f, qdd, acc);
            else dca.forwardDynamics(q, qd, tau, sel.rigid, f, qdd);
            for (int j = 0; j < n; ++j)
                if (sel.active[j]) qd[j] += h * qdd[j], q[j] += h * qd[j];
        }
        // Rigid refresh, chain at rest: move 3 joints per step.
        AdaptiveDynamics rigid(c.model);
        o.refresh = Dca::MetricRefresh::Rigid;
        qd.setZero();
        if (b) base.twist.setZero();
        int recomputed = 0;
        for (int s = 0; s < 10; ++s) {
            rigid.selectByForces(q, qd, tau, o, nullptr, b);
            if (s > 0) recomputed = std::max(recomputed, rigid.dca().metricNodesRecomputed());
            const MetricError e = compareMetrics(rigid, exact, q, qd, tau, nullptr, b);
            ASSERT_LT(e.a, 1e-9) << c.name << " rigid step " << s;
            worstRigid = std::max(worstRigid, e.a);
            for (int r = 0; r < 3; ++r) q[(7 * s + 13 * r) % n] += 0.05;
            if (b) base.pose.linear() = base.pose.linear() * Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitZ()).toRotationMatrix();
        }
        // 3 root paths of an assembly tree about log2(n) deep (a free base also turns the
        // base leaf: nothing more, the rest is rotated, not recomputed).
        EXPECT_LT(recomputed, n) << c.name;
        std::printf("[ force metrics, cache ] %-10s n=%d  worst rel err: Changed %.2e  Rigid %.2e; Rigid recomputes <= %d of %zu nodes\n",
                    c.name, n, worstChanged, worstRigid, recomputed, forces.dca().nodes().size());
    }
}

// Selection from the force-based metrics equals the selection from the full pass's (random
// states, no ties), in both modes and with every priority.
TEST(ArticulatedForceMetrics, SelectionEqualsFullPassSelection) {
    std::mt19937 rng(303);
    int compared = 0;
    for (int n : {10, 50, 200}) {
        for (auto& c : metricCases(n, rng)) {
            AdaptiveDynamics forces(c.model), exact(c.model);
            for (int trial = 0; trial < 3; ++trial) {
                VectorXd q = randomVec(n, rng, 2), qd = randomVec(n, rng, 1);
                for (int j = 0; j < n; ++j)
                    if (rng() % 3 == 0) qd[j] = 0;
                const VectorXd tau = randomVec(n, rng, 2);
                const auto f = c.model.freeBase ? randomForcesWithBase(n, rng) : randomForces(n, rng);
                const BaseState base = randomBase(rng);
                const BaseState* b = c.model.freeBase ? &base : nullptr;
                exact.computeMetrics(q, qd, tau, &f, b);
                const double total = exact.accelerationMetric()[exact.dca().root()];
                for (auto metric : {AdaptiveDynamics::Metric::Acceleration, AdaptiveDynamics::Metric::Sum}) {
                    for (auto mode : {AdaptiveDynamics::Mode::FixedCount, AdaptiveDynamics::Mode::Threshold}) {
                        AdaptiveDynamics::Options o;
                        o.mode = mode;
                        o.metric = metric;
                        o.k = std::max(1, n / 7);
                        o.epsilon = 0.05 * total;
                        o.refresh = Dca::MetricRefresh::Changed;
                        const auto ref = exact.select(o);
                        const auto got = forces.selectByForces(q, qd, tau, o, &f, b);
                        ASSERT_EQ(got.numActive, ref.numActive) << c.name << " n=" << n;
                        for (int j = 0; j < n; ++j) ASSERT_EQ(got.active[j], ref.active[j]) << c.name << " n=" << n << " joint " << j;
                        EXPECT_NEAR(got.remaining, ref.remaining, 1e-9 * total);
                        ++compared;
                    }
                }
            }
        }
    }
    std::printf("[ force metrics, selection ] %d selections equal to the full pass's\n", compared);
}

// epsilon = 0 (and k = n): every joint active, no node rigid, so step() with force-based
// metrics runs exactly the full DCA arithmetic: bitwise equal, step by step (chain and tree).
TEST(ArticulatedForceMetrics, AtZeroEpsilonEqualsFullDcaBitwise) {
    std::mt19937 rng(304);
    const int n = 30;
    for (const ChainModel& m : {randomChain(n, rng, true), randomTree(n, rng, 4)}) {
        for (auto mode : {AdaptiveDynamics::Mode::Threshold, AdaptiveDynamics::Mode::FixedCount}) {
            AdaptiveDynamics ad(m);
            Dca dca(m);
            VectorXd q = randomVec(n, rng, 3), qd = randomVec(n, rng, 1);
            VectorXd q2 = q, qd2 = qd;
            const VectorXd tau = randomVec(n, rng, 5);
            AdaptiveDynamics::Options o;
            o.mode = mode;
            o.k = n;
            o.epsilon = 0;
            o.metrics = AdaptiveDynamics::Metrics::Forces;
            for (int s = 0; s < 20; ++s) {
                VectorXd qdd;
                const auto sel = ad.step(q, qd, tau, 1e-3, o, &qdd);
                ASSERT_EQ(sel.numActive, n);
                const VectorXd ref = dca.forwardDynamics(q2, qd2, tau);
                for (int i = 0; i < n; ++i) ASSERT_EQ(qdd[i], ref[i]) << "step " << s << " joint " << i;
                qd2 += 1e-3 * ref;
                q2 += 1e-3 * qd2;
                for (int i = 0; i < n; ++i) ASSERT_EQ(q[i], q2[i]);
            }
        }
    }
}

// Sub-linear work: on a 2000-link chain with 20 active joints (Rigid refresh, the chain
// swinging under gravity), a selection recomputes and evaluates a few hundred of the 4001 nodes.
TEST(ArticulatedForceMetrics, SelectionTouchesFewNodesOnALongChain) {
    const int n = 2000;
    const ChainModel m = makeCylinderChain(n, 0.1, 0.01, 0.1);
    std::mt19937 rng(305);
    AdaptiveDynamics ad(m);
    VectorXd q = randomVec(n, rng, 0.3), qd = VectorXd::Zero(n), tau = VectorXd::Zero(n);
    AdaptiveDynamics::Options o;
    o.k = 20;
    o.metrics = AdaptiveDynamics::Metrics::Forces;
    o.refresh = Dca::MetricRefresh::Rigid;
    int worst = 0;
    for (int s = 0; s < 20; ++s) {
        const auto sel = ad.step(q, qd, tau, 1e-3, o);
        ASSERT_EQ(sel.numActive, 20);
        // (steps 0 and 1 fill the cache: every node, then every Psi below the first frontier)
        if (s > 1) worst = std::max(worst, ad.dca().metricNodesRecomputed() + ad.dca().metricNodesEvaluated());
    }
    EXPECT_LT(worst, 2 * n / 5);
    std::printf("[ force metrics, work ] n=%d k=20: <= %d nodes recomputed + evaluated per selection of %zu\n", n, worst,
                ad.dca().nodes().size());
}

// What the Rigid refresh costs in accuracy (adaptive.h: the velocity-product forces of moving
// rigidified subtrees are those of when they were last dirty): a 300-link chain of thin
// cylinders swinging under gravity with k = 30, 200 steps of 1 ms; each step the force-based
// root metric against the full pass's, and whether the selections agree. Changed must be exact
// along the whole run; Rigid's deviation is measured and printed, not bounded (it is large: the
// centripetal forces of a swinging chain matter).
TEST(ArticulatedForceMetrics, RigidRefreshDeviationOnASwingingChain) {
    const int n = 300;
    const ChainModel m = makeCylinderChain(n, 0.1, 0.01, 0.1);
    std::mt19937 rng(306);
    const VectorXd start = randomVec(n, rng, 0.3);
    for (auto refresh : {Dca::MetricRefresh::Changed, Dca::MetricRefresh::Rigid}) {
    AdaptiveDynamics ad(m), exact(m);
    VectorXd q = start, qd = VectorXd::Zero(n), tau = VectorXd::Zero(n);
    AdaptiveDynamics::Options o;
    o.k = 30;
    o.metrics = AdaptiveDynamics::Metrics::Forces;
    o.refresh = refresh;
    double worst = 0;
    int same = 0;
    const int steps = 200;
    for (int s = 0; s < steps; ++s) {
        const VectorXd q0 = q, qd0 = qd;
        const auto sel = ad.step(q, qd, tau, 1e-3, o);
        exact.computeMetrics(q0, qd0, tau);
        const double a = ad.forceAccelerationMetric(ad.dca().root()), ra = exact.accelerationMetric()[exact.dca().root()];
        worst = std::max(worst, std::abs(a - ra) / ra);
        same += sel.active == exact.select(o).active;
    }
    if (refresh == Dca::MetricRefresh::Changed) {
        EXPECT_LT(worst, 1e-9);
        EXPECT_EQ(same, steps);
    }
    EXPECT_TRUE(std::isfinite(worst));
    std::printf("[ force metrics, %s refresh ] n=%d k=30, %d steps: root A within %.2e of the full pass's; "
                "selection equal in %d steps\n", refresh == Dca::MetricRefresh::Changed ? "Changed" : "Rigid", n, steps,
                worst, same);
    }
}

}  // namespace
