// Free-floating base: the dense 6-DOF-root reference, DCA against it, momentum conservation,
// a fully rigid chain as one rigid body, rigidified nodes with the base, impulse responses.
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


TEST(ArticulatedDense, FreeBaseMassMatrixAndEnergyConsistent) {
    // Same checks as for the fixed base: M is SPD, forward dynamics inverts inverse dynamics, and
    // T = 1/2 u^T M u (two code paths). The RNEA/LDLT round trip of a well-conditioned 12 x 12
    // system (cond(M) ~ 1e2-1e3 here) loses ~cond * eps ~ 1e-13: 1e-11 as in the fixed-base test.
    std::mt19937 rng(31);
    const ChainModel m = randomFreeChain(6, rng, true);
    const BaseState base = randomBase(rng);
    const VectorXd q = randomVec(6, rng, 2), qd = randomVec(6, rng, 1), acc = randomVec(12, rng, 1);
    const Eigen::MatrixXd M = massMatrix(m, base.pose, q);
    EXPECT_GT(M.ldlt().vectorD().minCoeff(), 0);
    const VectorXd force = inverseDynamics(m, base, q, qd, acc);
    EXPECT_LT(relErr(denseForwardDynamics(m, base, q, qd, force), acc), 1e-11);
    VectorXd u(12);
    u << base.twist, qd;
    const double T = kineticEnergy(m, base, q, qd);
    EXPECT_NEAR(T, 0.5 * u.dot(M * u), 1e-12 * (1 + T));
    // The potential energy's gradient along a base translation is the weight: dV/dx = -m_tot g.
    // V is linear in the translation, so the central difference is exact up to the rounding of
    // V (|V| ~ 1e2 J, eps |V| / h ~ 1e-14 / 1e-3): 1e-9 relative.
    double mtot = m.baseMass;
    for (const Link& l : m.links) mtot += l.mass;
    Eigen::Isometry3d up = base.pose, down = base.pose;
    up.translation().z() += 1e-3;
    down.translation().z() -= 1e-3;
    const double dVdz = (potentialEnergy(m, up, q) - potentialEnergy(m, down, q)) / 2e-3;
    EXPECT_NEAR(dVdz, -mtot * m.gravity.z(), 1e-9 * mtot * m.gravity.norm());
}

// Free-base DCA against the dense 6-DOF-root reference: random chains, states, base poses and
// twists, joint forces and external forces on every body including the base. Tolerance: the
// dense LDLT solve is backward stable, so its own forward error is at most ~cond(M) eps; the
// measured cond(M) of these chains (printed) reaches 3.7e6 at n = 100 with prismatic joints,
// i.e. <= 8e-10, and DCA's own error (every quantity at a nearby joint point) is of the order
// of the fixed-base one, ~1e-12. So 1e-9, the fixed-base bound, holds for both the joint and
// the base accelerations; the measured worst is 5e-11 (base, n = 100).
TEST(ArticulatedFreeBase, MatchesDenseReferenceOnRandomChains) {
    for (int n : {0, 1, 2, 7, 30, 100}) {
        for (bool prismatic : {false, true}) {
            std::mt19937 rng(2000 + n + (prismatic ? 1 : 0));
            const ChainModel m = randomFreeChain(n, rng, prismatic);
            Dca dca(m);
            double worstJoint = 0, worstBase = 0, worstCond = 0;
            for (int trial = 0; trial < 5; ++trial) {
                const BaseState base = randomBase(rng);
                const VectorXd q = randomVec(n, rng, 3.14), qd = randomVec(n, rng, 2), tau = randomVec(n, rng, 5);
                const auto f = randomForcesWithBase(n, rng);
                VectorXd force = freeEquivalentForce(m, base.pose, q, f);
                force.tail(n) += tau;
                const VectorXd ref = denseForwardDynamics(m, base, q, qd, force);
                VectorXd qdd;
                Vec6 baseAcc;
                dca.forwardDynamics(base, q, qd, tau, {}, f, qdd, baseAcc);
                const VectorXd u = asGeneralised(base, baseAcc, qdd);
                worstBase = std::max(worstBase, relErr(u.head<6>(), ref.head<6>()));
                if (n > 0) worstJoint = std::max(worstJoint, relErr(u.tail(n), ref.tail(n)));
                const auto ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(massMatrix(m, base.pose, q)).eigenvalues();
                worstCond = std::max(worstCond, ev.maxCoeff() / ev.minCoeff());
            }
            EXPECT_LT(worstJoint, 1e-9) << "n=" << n << " prismatic=" << prismatic;
            EXPECT_LT(worstBase, 1e-9) << "n=" << n << " prismatic=" << prismatic;
            std::printf("[ free-base DCA vs dense ] n=%3d prismatic=%d  max rel err joints %.2e base %.2e  cond(M) %.1e\n",
                        n, prismatic ? 1 : 0, worstJoint, worstBase, worstCond);
        }
    }
}

TEST(ArticulatedFreeBase, OverloadsCheckTheKindOfBase) {
    std::mt19937 rng(32);
    const ChainModel free = randomFreeChain(4, rng, false);
    const ChainModel fixed = randomChain(4, rng, false);
    const VectorXd z = VectorXd::Zero(4);
    const std::vector<Vec6> f(5, Vec6::Zero());
    VectorXd qdd;
    Vec6 a;
    Dca freeDca(free), fixedDca(fixed);
    EXPECT_THROW(freeDca.forwardDynamics(z, z, z), std::invalid_argument);
    EXPECT_THROW(freeDca.forwardDynamics(z, z, z, {}, f, qdd), std::invalid_argument);
    EXPECT_THROW(freeDca.impulseResponse(z, f, {}, qdd), std::invalid_argument);
    EXPECT_THROW(fixedDca.forwardDynamics(BaseState{}, z, z, z, {}, {}, qdd, a), std::invalid_argument);
    EXPECT_THROW(fixedDca.impulseResponse(Eigen::Isometry3d::Identity(), z, f, {}, qdd, a), std::invalid_argument);
    ChainModel bad = free;
    bad.baseMass = 0;
    EXPECT_THROW(Dca{bad}, std::invalid_argument);
}

// Zero gravity, no external force: joint forces are internal, so the total momentum of a free
// chain is constant whatever tau, and its rate at DCA's accelerations must vanish. That rate is
// linear in the accelerations: rate = M_b du + c_b (M_b, c_b: the base rows of M and of the
// velocity terms, i.e. inverseDynamics without gravity). With du exact it is 0 up to the
// rounding of a sum of ~10 (n+1) terms of size <= S = |M_b| |du| + |c_b|, ~(n+1) 10 eps S; DCA's
// error |du - du*| <= 1e-9 |du| (test above) adds <= 1e-9 |M_b| |du|. Bound: 1e-9 S + 1e-12 S.
TEST(ArticulatedFreeBase, MomentumIsConservedWithoutGravity) {
    for (int n : {1, 7, 30}) {
        std::mt19937 rng(3000 + n);
        ChainModel m = randomFreeChain(n, rng, true);
        m.gravity.setZero();
        Dca dca(m);
        double worst = 0;
        for (int trial = 0; trial < 6; ++trial) {
            const BaseState base = randomBase(rng);
            const VectorXd q = randomVec(n, rng, 3.14), qd = randomVec(n, rng, 2);
            const VectorXd tau = trial % 2 == 0 ? VectorXd::Zero(n) : randomVec(n, rng, 5);
            VectorXd qdd;
            Vec6 baseAcc;
            dca.forwardDynamics(base, q, qd, tau, {}, {}, qdd, baseAcc);
            const VectorXd u = asGeneralised(base, baseAcc, qdd);
            const Vec6 rate = momentumRate(m, base, q, qd, u);
            const Eigen::MatrixXd Mb = massMatrix(m, base.pose, q).topRows<6>();
            const VectorXd cb = inverseDynamics(m, base, q, qd, VectorXd::Zero(6 + n), false).head<6>();
            const double S = (Mb.cwiseAbs() * u.cwiseAbs()).norm() + cb.norm();
            ASSERT_GT(S, 0);
            EXPECT_LT(rate.norm(), (1e-9 + 1e-12) * S) << "n=" << n << " trial " << trial;
            worst = std::max(worst, rate.norm() / S);
        }
        std::printf("[ free-base momentum ] n=%2d  max |d/dt momentum| / S = %.2e\n", n, worst);
    }
}

// All joints rigidified (rigid root): the chain is one rigid body. Expected motion from the
// Newton-Euler equations of the composite body, summed in the test about its com: m a_c = m g + F,
// I_c dw + w x I_c w = n + (p - c) x F for the external force [n; F] at p. Both sides solve the
// same 6 x 6 system in other coordinates; the forward error of each is <= c kappa eps (kappa =
// cond of the composite inertia at the base origin, printed; c grows with the dimension, 6, and
// the number of summed inertias, n + 1 <= 31): bound 1000 kappa eps (3e-11 at most here; the
// measured errors are ~1e-16).
TEST(ArticulatedFreeBase, FullyRigidChainMovesAsOneRigidBody) {
    for (int n : {1, 8, 30}) {
        std::mt19937 rng(4000 + n);
        const ChainModel m = randomFreeChain(n, rng, true);
        Dca dca(m);
        std::vector<char> rigid(dca.nodes().size(), 0);
        rigid[dca.root()] = 1;
        const BaseState base = randomBase(rng);
        const VectorXd q = randomVec(n, rng, 3.14), qd = VectorXd::Zero(n), tau = randomVec(n, rng, 5);
        std::vector<Vec6> f(n + 1, Vec6::Zero());
        const int k = n / 2 + 1;  // one link
        f[k] = randomVec(6, rng, 2);
        VectorXd qdd;
        Vec6 baseAcc;
        dca.forwardDynamics(base, q, qd, tau, rigid, f, qdd, baseAcc);
        for (int i = 0; i < n; ++i) EXPECT_EQ(qdd[i], 0.0);

        // Composite body, positions relative to the base origin o.
        const auto frames = forwardKinematics(m, base.pose, q);
        const Eigen::Vector3d o = base.pose.translation();
        std::vector<double> mass{m.baseMass};
        std::vector<Eigen::Vector3d> com{base.pose.linear() * m.baseCom};
        std::vector<Eigen::Matrix3d> inertia{base.pose.linear() * m.baseInertia * base.pose.linear().transpose()};
        for (int i = 0; i < n; ++i) {
            mass.push_back(m.links[i].mass);
            com.push_back(frames[i] * m.links[i].com - o);
            inertia.push_back(frames[i].linear() * m.links[i].inertia * frames[i].linear().transpose());
        }
        double mt = 0;
        Eigen::Vector3d c = Eigen::Vector3d::Zero();
        for (int b = 0; b <= n; ++b) mt += mass[b], c += mass[b] * com[b];
        c /= mt;
        Eigen::Matrix3d Ic = Eigen::Matrix3d::Zero();
        for (int b = 0; b <= n; ++b) {
            const Eigen::Vector3d d = com[b] - c;
            Ic += inertia[b] + mass[b] * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
        }
        const Eigen::Vector3d w = base.twist.head<3>();
        const Eigen::Vector3d p = frames[k - 1].translation() - o;  // body k's point
        const Eigen::Vector3d F = f[k].tail<3>(), nk = f[k].head<3>();
        const Eigen::Vector3d ac = m.gravity + F / mt;
        const Eigen::Vector3d dw = Ic.ldlt().solve(nk + (p - c).cross(F) - w.cross(Ic * w));
        VectorXd expected(6);
        expected << dw, ac + dw.cross(-c) + w.cross(w.cross(-c));  // classical acceleration of o
        const VectorXd u = asGeneralised(base, baseAcc, qdd);
        const double err = relErr(u.head<6>(), expected);
        Eigen::Matrix<double, 6, 6> I6 = Eigen::Matrix<double, 6, 6>::Zero();  // composite inertia at o
        for (int b = 0; b <= n; ++b) I6 += spatial::inertia(mass[b], com[b], inertia[b]);
        const auto ev = Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>>(I6).eigenvalues();
        const double kappa = ev.maxCoeff() / ev.minCoeff();
        EXPECT_LT(err, 1000 * kappa * std::numeric_limits<double>::epsilon()) << "n=" << n;
        std::printf("[ free-base rigid chain ] n=%2d  rel err %.2e  (kappa %.1e, bound %.1e)\n", n, err, kappa,
                    1000 * kappa * std::numeric_limits<double>::epsilon());
    }
}

// Rigidified nodes with and without the base (the base's side of the root, and a node on the far
// side) against the dense reference with those joints locked, over changes of the base pose
// (the composite including the base is cached in the base's frame and must stay valid) and of a
// locked joint (it must be rebuilt). 1e-9 as in the unlocked comparison (same conditioning).
TEST(ArticulatedFreeBase, RigidifiedNodesMatchDenseLockedReference) {
    const int n = 30;
    std::mt19937 rng(41);
    const ChainModel m = randomFreeChain(n, rng, true);
    Dca dca(m);
    const auto& nodes = dca.nodes();
    std::vector<char> rigid(nodes.size(), 0), locked(n, 0);
    const int baseSide = nodes[nodes[dca.root()].left].left;  // bodies 0..~7
    const int farSide = nodes[nodes[dca.root()].right].right;  // bodies ~23..30
    ASSERT_EQ(nodes[baseSide].lo, 0);
    ASSERT_GT(nodes[farSide].hi - nodes[farSide].lo, 2);
    for (int node : {baseSide, farSide}) {
        rigid[node] = 1;
        for (int j = nodes[node].lo; j < nodes[node].hi; ++j) locked[j] = 1;
    }
    VectorXd q = randomVec(n, rng, 3), qd = randomVec(n, rng, 1);
    for (int i = 0; i < n; ++i)
        if (locked[i]) qd[i] = 0;
    const VectorXd tau = randomVec(n, rng, 5);
    const auto f = randomForcesWithBase(n, rng);
    for (int round = 0; round < 4; ++round) {
        const BaseState base = randomBase(rng);
        VectorXd qdd;
        Vec6 baseAcc;
        dca.forwardDynamics(base, q, qd, tau, rigid, f, qdd, baseAcc);
        VectorXd force = freeEquivalentForce(m, base.pose, q, f);
        force.tail(n) += tau;
        const VectorXd ref = denseForwardDynamicsLocked(m, base, q, qd, force, locked);
        const VectorXd u = asGeneralised(base, baseAcc, qdd);
        EXPECT_LT(relErr(u.tail(n), ref.tail(n)), 1e-9) << "round " << round;
        EXPECT_LT(relErr(u.head<6>(), ref.head<6>()), 1e-9) << "round " << round;
        for (int i = 0; i < n; ++i) {
            if (locked[i]) {
                EXPECT_EQ(qdd[i], 0.0);
            }
        }
        if (round == 1) q[nodes[baseSide].lo + 1] += 0.7;  // reshape the composite with the base
        if (round == 2) q[nodes[farSide].hi - 1] -= 0.5;
    }
}

// Impulse response on a free base: [dTwist; dqdot] = M^-1 (generalised impulse), M the
// (6+n) x (6+n) dense mass matrix; the base velocity change is a velocity (no w x v term).
// 1e-9 as in the forward comparison (the same solve without velocity terms).
TEST(ArticulatedFreeBase, ImpulseResponseIsTheInverseMassMatrixTimesTheJacobianTranspose) {
    std::mt19937 rng(42);
    const int n = 25;
    const ChainModel m = randomFreeChain(n, rng, true);
    Dca dca(m);
    BaseState base = randomBase(rng);
    const VectorXd q = randomVec(n, rng, 2), qd = randomVec(n, rng, 1), tau = randomVec(n, rng, 3);
    const auto impulse = randomForcesWithBase(n, rng);
    VectorXd a, b;
    Vec6 baseAcc, dTwist;
    for (int round = 0; round < 2; ++round) {
        if (round == 0) dca.forwardDynamics(base, q, qd, tau, {}, {}, a, baseAcc);  // kinematics reused ...
        else base = randomBase(rng);                                             // ... then recomputed
        dca.impulseResponse(base.pose, q, impulse, {}, b, dTwist);
        VectorXd got(6 + n);
        got << dTwist, b;
        const VectorXd ref = massMatrix(m, base.pose, q).ldlt().solve(freeEquivalentForce(m, base.pose, q, impulse));
        EXPECT_LT(relErr(got, ref), 1e-9) << "round " << round;
    }
}

}  // namespace
