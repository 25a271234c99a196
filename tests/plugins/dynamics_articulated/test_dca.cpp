// Articulated-chain dynamics core (SPEC §3), serial chains on a fixed base: the dense O(n^3)
// reference itself, DCA against it (random chains, thin cylinders, rigidified nodes), external
// link forces and impulses against their joint-space equivalents, cached rigid bodies, and the
// energy drift of a free-swinging chain.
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


TEST(ArticulatedDense, MassMatrixSymmetricPositiveAndInverseDynamicsConsistent) {
    std::mt19937 rng(7);
    const ChainModel m = randomChain(6, rng, true);
    const VectorXd q = randomVec(6, rng, 2), qd = randomVec(6, rng, 1), qdd = randomVec(6, rng, 1);
    const Eigen::MatrixXd M = massMatrix(m, q);
    EXPECT_GT(M.ldlt().vectorD().minCoeff(), 0);
    const VectorXd tau = inverseDynamics(m, q, qd, qdd);
    EXPECT_LT(relErr(denseForwardDynamics(m, q, qd, tau), qdd), 1e-11);
    // Kinetic energy = 1/2 qd^T M qd (independent code paths).
    EXPECT_NEAR(kineticEnergy(m, q, qd), 0.5 * qd.dot(M * qd), 1e-12 * (1 + kineticEnergy(m, q, qd)));
}

TEST(ArticulatedDca, AssemblyTreeIsBalancedWithMiddleRoot) {
    const ChainModel m = makeCylinderChain(100, 0.1, 0.01, 0.1);
    const Dca dca(m);
    EXPECT_EQ(dca.nodes().size(), 2u * 100 + 1);
    EXPECT_EQ(dca.nodes()[dca.root()].joint, 50);
    int depth = 0;
    for (std::size_t i = 0; i < dca.nodes().size(); ++i) {
        int d = 0;
        for (int p = static_cast<int>(i); p != dca.root(); p = dca.nodes()[p].parent) ++d;
        depth = std::max(depth, d);
    }
    EXPECT_LE(depth, 7);  // ceil(log2(101))
}

TEST(ArticulatedDca, MatchesDenseReferenceOnRandomChains) {
    for (int n : {1, 2, 7, 30, 100}) {
        for (bool prismatic : {false, true}) {
            std::mt19937 rng(1000 + n + (prismatic ? 1 : 0));
            const ChainModel m = randomChain(n, rng, prismatic);
            Dca dca(m);
            double worst = 0;
            for (int trial = 0; trial < 5; ++trial) {
                const VectorXd q = randomVec(n, rng, 3.14), qd = randomVec(n, rng, 2), tau = randomVec(n, rng, 5);
                const VectorXd ref = denseForwardDynamics(m, q, qd, tau);
                worst = std::max(worst, relErr(dca.forwardDynamics(q, qd, tau), ref));
            }
            EXPECT_LT(worst, 1e-9) << "n=" << n << " prismatic=" << prismatic;
            std::printf("[ DCA vs dense ] n=%3d prismatic=%d  max rel err %.2e\n", n, prismatic ? 1 : 0, worst);
        }
    }
}

// Thin cylinders (radius / length = 0.1) are the ill-conditioned case: the leaves' inverse inertias
// reach 1/I_axial = 2e5 and the Phi updates must cancel them. With world-origin Plücker coordinates
// (lever arms up to 30 m at n = 300) DCA lost digits: 1.75e-8 / 4.8e-5 / 2.0e-3 relative at
// n = 30 / 100 / 300. With every handle at its own joint point (dca.h) the measured worst relative
// error over these states is 1.0e-13 / 1.6e-13 / 1.5e-13.
// At n = 300, cond(M) reaches 2e9 and the plain dense LDLT solution is itself off by up to 1.4e-8
// (6.1e-9 here, 3.8e-9 on bench_dca's state), an error that is not DCA's. So the reference is the
// dense solution after two rounds of iterative refinement, qdd += M^-1 (tau - RNEA(q, qd, qdd)).
// Its correction converges to 3e-16, and an independent code path agrees with it to 1e-13.
TEST(ArticulatedDca, MatchesDenseReferenceOnThinCylinderChain) {
    for (int n : {30, 100, 300}) {
        const ChainModel m = makeCylinderChain(n, 0.1, 0.01, 0.1);
        std::mt19937 rng(3 + n);
        Dca dca(m);
        double worst = 0, worstPlain = 0;
        for (int trial = 0; trial < 8; ++trial) {
            const double s = trial < 4 ? 0.3 : 1.0;  // bench_dca's state range, then a wider one
            const VectorXd q = randomVec(n, rng, s), qd = randomVec(n, rng, s), tau = randomVec(n, rng, 0.01 * s);
            const VectorXd plain = denseForwardDynamics(m, q, qd, tau);
            const auto ldlt = massMatrix(m, q).ldlt();
            VectorXd ref = plain;
            for (int it = 0; it < 2; ++it) ref += ldlt.solve(tau - inverseDynamics(m, q, qd, ref));
            const VectorXd qdd = dca.forwardDynamics(q, qd, tau);
            worst = std::max(worst, relErr(qdd, ref));
            worstPlain = std::max(worstPlain, relErr(qdd, plain));
        }
        std::printf("[ DCA vs dense, thin cylinders ] n=%3d  max rel err %.2e (vs unrefined dense %.2e)\n", n, worst,
                    worstPlain);
        EXPECT_LT(worst, 1e-9) << "n=" << n;
    }
}

TEST(ArticulatedDca, RigidifiedNodesMatchDenseLockedReference) {
    const int n = 30;
    std::mt19937 rng(11);
    const ChainModel m = randomChain(n, rng, false);
    AdaptiveDynamics ad(m);
    VectorXd q = randomVec(n, rng, 3), qd = randomVec(n, rng, 1);
    const VectorXd tau = randomVec(n, rng, 5);
    ad.computeMetrics(q, qd, tau);
    AdaptiveDynamics::Options o;
    o.k = 6;
    const auto sel = ad.select(o);
    ASSERT_EQ(sel.numActive, 6);
    std::vector<char> locked(n);
    for (int i = 0; i < n; ++i) {
        locked[i] = !sel.active[i];
        if (locked[i]) qd[i] = 0;
    }
    VectorXd qdd;
    ad.reducedAccelerations(q, qd, tau, sel, qdd);
    const VectorXd ref = denseForwardDynamicsLocked(m, q, qd, tau, locked);
    const double err = relErr(qdd, ref);
    EXPECT_LT(err, 1e-9);
    std::printf("[ reduced DCA vs dense locked ] n=%d k=6  rel err %.2e\n", n, err);
    for (int i = 0; i < n; ++i) {
        if (locked[i]) {
            EXPECT_EQ(qdd[i], 0.0);
        }
    }
}


// Total energy of an undamped chain swinging under gravity, semi-implicit Euler with full DCA.
double energyDrift(const ChainModel& m, VectorXd q, double h, int steps) {
    Dca dca(m);
    VectorXd qd = VectorXd::Zero(m.dof());
    const VectorXd tau = VectorXd::Zero(m.dof());
    // Energy scale: potential drop from the start (links horizontal at z = 0) to hanging down.
    double scale = 0;
    for (int i = 0; i < m.dof(); ++i) scale += m.links[i].mass * m.gravity.norm() * (i + 0.5) * 0.1;
    const double e0 = kineticEnergy(m, q, qd) + potentialEnergy(m, q);
    double drift = 0;
    for (int s = 1; s <= steps; ++s) {
        qd += h * dca.forwardDynamics(q, qd, tau);
        q += h * qd;
        if (s % 50 == 0) drift = std::max(drift, std::abs(kineticEnergy(m, q, qd) + potentialEnergy(m, q) - e0) / scale);
    }
    return drift;
}

TEST(ArticulatedDca, EnergyDriftOfFreeSwingingChainIsBounded) {
    const int n = 20;
    const ChainModel m = makeCylinderChain(n, 0.1, 0.01, 0.1);  // 2 m long, 2 kg
    VectorXd q = VectorXd::Zero(n);
    for (int i = 0; i < n; i += 2) q[i] = 0.05;  // bend in the horizontal plane: 3-D motion
    const double h = 1e-4;
    const double drift = energyDrift(m, q, h, 10000);
    std::printf("[ energy ] n=%d h=%g 10000 steps: max |E-E0| / E_scale = %.3e\n", n, h, drift);
    // Semi-implicit Euler is first order; M(q) makes the Hamiltonian non-separable, so it is not
    // exactly symplectic and its energy error is O(h) over a fixed time, not bounded O(h) forever.
    // Measured drift over T = 1 s scales linearly: 5.4e-2, 2.6e-2, 1.3e-2, 6.4e-3 for h = 2e-4,
    // 1e-4, 5e-5, 2.5e-5 (~260 h, dominated by the whipping tip, |qdot| up to 93 rad/s). Bound:
    // 400 h = 4e-2. Dropping the velocity-product (Coriolis) terms in Dca gives 1.28 (checked once).
    EXPECT_LT(drift, 400 * h);
}


TEST(ArticulatedDca, ExternalLinkForcesMatchTheirEquivalentJointTorques) {
    std::mt19937 rng(21);
    for (int n : {1, 7, 40}) {
        const ChainModel m = randomChain(n, rng, true);
        Dca dca(m);
        const VectorXd q = randomVec(n, rng, 2), qd = randomVec(n, rng, 1), tau = randomVec(n, rng, 3);
        const auto f = randomForces(n, rng);
        VectorXd qdd;
        dca.forwardDynamics(q, qd, tau, {}, f, qdd);
        const VectorXd ref = denseForwardDynamics(m, q, qd, tau + equivalentTorques(m, q, f));
        EXPECT_LT(relErr(qdd, ref), 1e-9) << "n = " << n;
    }
}

TEST(ArticulatedDca, ImpulseResponseIsTheInverseMassMatrixTimesTheJacobianTranspose) {
    std::mt19937 rng(22);
    const int n = 25;
    const ChainModel m = randomChain(n, rng, true);
    Dca dca(m);
    const VectorXd q = randomVec(n, rng, 2), qd = randomVec(n, rng, 1), tau = randomVec(n, rng, 3);
    const auto impulse = randomForces(n, rng);
    VectorXd a, b;
    dca.forwardDynamics(q, qd, tau, {}, a);  // the kinematics at q are then reused ...
    dca.impulseResponse(q, impulse, {}, b);
    const VectorXd ref = massMatrix(m, q).ldlt().solve(equivalentTorques(m, q, impulse));
    EXPECT_LT(relErr(b, ref), 1e-9);
    VectorXd q2 = q;  // ... and recomputed at another q
    q2[3] += 0.4;
    dca.impulseResponse(q2, impulse, {}, b);
    EXPECT_LT(relErr(b, massMatrix(m, q2).ldlt().solve(equivalentTorques(m, q2, impulse))), 1e-9);
}

TEST(ArticulatedDca, CachedRigidBodiesFollowAChangeOfTheirLockedJoints) {
    // A rigidified node's composite inertia is cached while its joints are unchanged; changing a
    // locked joint's position must rebuild it (else the accelerations are those of the old shape).
    const int n = 30;
    std::mt19937 rng(23);
    const ChainModel m = randomChain(n, rng, false);
    AdaptiveDynamics ad(m);
    VectorXd q = randomVec(n, rng, 3), qd = randomVec(n, rng, 1);
    const VectorXd tau = randomVec(n, rng, 5);
    const auto f = randomForces(n, rng);
    ad.computeMetrics(q, qd, tau, &f);
    AdaptiveDynamics::Options o;
    o.k = 5;
    const auto sel = ad.select(o);
    std::vector<char> locked(n);
    int lastLocked = -1;  // on the far side of the base: its subassembly moves
    for (int i = 0; i < n; ++i) {
        locked[i] = !sel.active[i];
        if (locked[i]) qd[i] = 0;
        if (locked[i]) lastLocked = i;
    }
    ASSERT_GT(lastLocked, n / 2);
    VectorXd qdd;
    for (int round = 0; round < 3; ++round) {
        ad.reducedAccelerations(q, qd, tau, sel, qdd, &f);
        const VectorXd ref = denseForwardDynamicsLocked(m, q, qd, tau + equivalentTorques(m, q, f), locked);
        EXPECT_LT(relErr(qdd, ref), 1e-9) << "round " << round;
        q[lastLocked - 1] += 0.7;  // reshape a locked subassembly
    }
}

}  // namespace
