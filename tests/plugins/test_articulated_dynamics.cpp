// Articulated-chain dynamics core (SPEC §3): DCA against the dense reference, adaptive dynamics
// against DCA, energy behaviour, rigidification; fixed and free base.
#include "adaptive.h"
#include "chain_model.h"
#include "dca.h"
#include "dense_reference.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include <algorithm>
#include <initializer_list>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

namespace {

using namespace protoplan::plugins::dynamics_articulated;
using Eigen::VectorXd;

double relErr(const VectorXd& a, const VectorXd& b) { return (a - b).norm() / b.norm(); }

// Random serial chain: random axes, offsets, masses, coms and SPD inertias; some prismatic joints.
ChainModel randomChain(int n, std::mt19937& rng, bool prismatic) {
    std::uniform_real_distribution<double> u(-1, 1), pos(0.5, 2);
    ChainModel m;
    m.links.resize(n);
    for (int i = 0; i < n; ++i) {
        Link& l = m.links[i];
        l.parent = i - 1;
        l.joint = (prismatic && i % 3 == 1) ? JointType::Prismatic : JointType::Revolute;
        l.axis = Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
        l.offset = 0.3 * Eigen::Vector3d(u(rng), u(rng), u(rng)) + Eigen::Vector3d(0.2, 0, 0);
        l.mass = pos(rng);
        l.com = 0.2 * Eigen::Vector3d(u(rng), u(rng), u(rng));
        const Eigen::Matrix3d R =
            Eigen::AngleAxisd(3 * u(rng), Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized()).toRotationMatrix();
        l.inertia = R * Eigen::Vector3d(0.05 * pos(rng), 0.05 * pos(rng), 0.05 * pos(rng)).asDiagonal() * R.transpose();
    }
    return m;
}

VectorXd randomVec(int n, std::mt19937& rng, double scale) {
    std::uniform_real_distribution<double> u(-scale, scale);
    VectorXd v(n);
    for (int i = 0; i < n; ++i) v[i] = u(rng);
    return v;
}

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

// 20 adaptive steps per mode with every joint active (k = n, epsilon = 0) against full DCA steps
// from the same random state (q, qd, tau drawn from rng; q and qd end as the adaptive run left
// them): accelerations, positions and rates bitwise equal.
void expectAdaptiveStepsAreFullDca(const ChainModel& m, std::mt19937& rng, std::initializer_list<AdaptiveDynamics::Mode> modes,
                                   VectorXd& q, VectorXd& qd, VectorXd& tau) {
    const int n = m.dof();
    AdaptiveDynamics ad(m);
    Dca dca(m);
    q = randomVec(n, rng, 3), qd = randomVec(n, rng, 1);
    VectorXd q2 = q, qd2 = qd;
    tau = randomVec(n, rng, 5);
    const double h = 1e-3;
    for (auto mode : modes) {
        AdaptiveDynamics::Options o;
        o.mode = mode;
        o.k = n;
        o.epsilon = 0;
        for (int s = 0; s < 20; ++s) {
            VectorXd qdd;
            const auto sel = ad.step(q, qd, tau, h, o, &qdd);
            ASSERT_EQ(sel.numActive, n);
            const VectorXd ref = dca.forwardDynamics(q2, qd2, tau);
            for (int i = 0; i < n; ++i) ASSERT_EQ(qdd[i], ref[i]) << "step " << s << " joint " << i;
            qd2 += h * ref;
            q2 += h * qd2;
            for (int i = 0; i < n; ++i) {
                ASSERT_EQ(q[i], q2[i]);
                ASSERT_EQ(qd[i], qd2[i]);
            }
        }
    }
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

}  // namespace

namespace {

// Joint forces equivalent to spatial forces f_b ([moment; force] at body b's point J(b-1), the
// origin of link b-1's frame), from the link frames alone: joint j (an ancestor of link b-1)
// takes z_j . (n + (J(b-1) - J(j)) x F) when revolute and z_j . F when prismatic.
VectorXd equivalentTorques(const ChainModel& m, const VectorXd& q, const std::vector<spatial::Vec6>& f) {
    const auto frames = forwardKinematics(m, q);
    const int n = m.dof();
    VectorXd tau = VectorXd::Zero(n);
    for (int b = 1; b <= n; ++b) {
        const Eigen::Vector3d p = frames[b - 1].translation(), mo = f[b].head<3>(), F = f[b].tail<3>();
        for (int j = b - 1; j >= 0; j = m.links[j].parent) {
            const Eigen::Matrix3d Rp = m.links[j].parent < 0 ? Eigen::Matrix3d::Identity()
                                                             : Eigen::Matrix3d(frames[m.links[j].parent].linear());
            const Eigen::Vector3d z = Rp * m.links[j].axis, o = frames[j].translation();
            tau[j] += m.links[j].joint == JointType::Revolute ? z.dot(mo + (p - o).cross(F)) : z.dot(F);
        }
    }
    return tau;
}

std::vector<spatial::Vec6> randomForces(int n, std::mt19937& rng) {
    std::vector<spatial::Vec6> f(n + 1, spatial::Vec6::Zero());
    for (int b = 1; b <= n; ++b) f[b] = randomVec(6, rng, 2);
    return f;
}

}  // namespace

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

// ---- free-floating base ---------------------------------------------------------------------

namespace {

using spatial::Vec6;

// randomChain on a free base: random base mass, com and SPD inertia (a somewhat heavier body).
ChainModel randomFreeChain(int n, std::mt19937& rng, bool prismatic) {
    ChainModel m = randomChain(n, rng, prismatic);
    std::uniform_real_distribution<double> u(-1, 1), pos(0.5, 2);
    m.freeBase = true;
    m.baseMass = 2 * pos(rng);
    m.baseCom = 0.2 * Eigen::Vector3d(u(rng), u(rng), u(rng));
    const Eigen::Matrix3d R =
        Eigen::AngleAxisd(3 * u(rng), Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized()).toRotationMatrix();
    m.baseInertia = R * Eigen::Vector3d(0.1 * pos(rng), 0.1 * pos(rng), 0.1 * pos(rng)).asDiagonal() * R.transpose();
    return m;
}

// Random base pose (any orientation, a few metres from the origin) and twist.
BaseState randomBase(std::mt19937& rng) {
    std::uniform_real_distribution<double> u(-1, 1);
    BaseState b;
    b.pose.linear() =
        Eigen::AngleAxisd(3 * u(rng), Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized()).toRotationMatrix();
    b.pose.translation() = 3 * Eigen::Vector3d(u(rng), u(rng), u(rng));
    b.twist = randomVec(6, rng, 1);
    return b;
}

// Generalised force [n_o; f; tau] (dense_reference's free-base layout) equivalent to spatial
// forces f_b at body b's point (the base origin for b = 0, J(b-1) else): the base takes every
// force moved to its origin, joint j the forces on the links beyond it (as equivalentTorques).
VectorXd freeEquivalentForce(const ChainModel& m, const Eigen::Isometry3d& basePose, const VectorXd& q,
                             const std::vector<Vec6>& f) {
    const auto frames = forwardKinematics(m, basePose, q);
    const int n = m.dof();
    const Eigen::Vector3d o = basePose.translation();
    VectorXd g = VectorXd::Zero(6 + n);
    for (int b = 0; b <= n; ++b) {
        const Eigen::Vector3d p = b == 0 ? o : Eigen::Vector3d(frames[b - 1].translation());
        const Eigen::Vector3d mo = f[b].head<3>(), F = f[b].tail<3>();
        g.head<3>() += mo + (p - o).cross(F);
        g.segment<3>(3) += F;
        for (int j = b - 1; j >= 0; j = m.links[j].parent) {
            const Eigen::Matrix3d Rp = m.links[j].parent < 0 ? Eigen::Matrix3d(basePose.linear())
                                                             : Eigen::Matrix3d(frames[m.links[j].parent].linear());
            const Eigen::Vector3d z = Rp * m.links[j].axis, oj = frames[j].translation();
            g[6 + j] += m.links[j].joint == JointType::Revolute ? z.dot(mo + (p - oj).cross(F)) : z.dot(F);
        }
    }
    return g;
}

// Dca's free-base result as dense_reference's du/dt = [dw; a_o; qddot]: the classical
// acceleration of the base origin is the spatial one plus w x v_o.
VectorXd asGeneralised(const BaseState& base, const Vec6& baseAcc, const VectorXd& qdd) {
    VectorXd u(6 + qdd.size());
    u.head<3>() = baseAcc.head<3>();
    u.segment<3>(3) = baseAcc.tail<3>() + base.twist.head<3>().cross(base.twist.tail<3>());
    u.tail(qdd.size()) = qdd;
    return u;
}

std::vector<Vec6> randomForcesWithBase(int n, std::mt19937& rng) {
    std::vector<Vec6> f(n + 1);
    for (int b = 0; b <= n; ++b) f[b] = randomVec(6, rng, 2);
    return f;
}

}  // namespace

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

// ---- kinematic trees ------------------------------------------------------------------------

namespace {

// randomChain / randomFreeChain rewired into a tree: link i hangs from one of the `window` links
// before it or from the base (uniformly), and links 0 and 1 both from the base, so every model
// with n >= 2 branches (the multi-handle path of dca.h, not the serial one).
ChainModel branched(ChainModel m, std::mt19937& rng, int window) {
    for (int i = 1; i < m.dof(); ++i)
        m.links[i].parent = i == 1 ? -1 : std::uniform_int_distribution<int>(std::max(-1, i - window), i - 1)(rng);
    return m;
}
ChainModel randomTree(int n, std::mt19937& rng, int window) { return branched(randomChain(n, rng, true), rng, window); }
ChainModel randomFreeTree(int n, std::mt19937& rng, int window) {
    return branched(randomFreeChain(n, rng, true), rng, window);
}

// A comb: a spine of `spine` links, each with a side branch of `side` links (link order: spine
// link, then its branch), thin cylinders as in makeCylinderChain; spine joints alternate z / y.
ChainModel comb(int spine, int side, double length = 0.1, double radius = 0.01, double mass = 0.1) {
    const ChainModel cyl = makeCylinderChain(1, length, radius, mass);
    ChainModel m;
    int last = -1;
    for (int k = 0; k < spine; ++k) {
        Link s = cyl.links[0];
        s.parent = last;
        s.axis = k % 2 == 0 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitY();
        s.offset = k == 0 ? Eigen::Vector3d::Zero() : Eigen::Vector3d(length, 0, 0);
        m.links.push_back(s);
        last = m.dof() - 1;
        for (int i = 0; i < side; ++i) {
            Link b = cyl.links[0];
            b.parent = m.dof() - 1;
            b.axis = i % 2 == 0 ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitZ();
            b.offset = i == 0 ? Eigen::Vector3d(length / 2, 0, 0) : Eigen::Vector3d(length, 0, 0);
            m.links.push_back(b);
        }
    }
    return m;
}

int assemblyDepth(const Dca& dca) {
    int depth = 0;
    for (std::size_t i = 0; i < dca.nodes().size(); ++i) {
        int d = 0;
        for (int p = static_cast<int>(i); p != dca.root(); p = dca.nodes()[p].parent) ++d;
        depth = std::max(depth, d);
    }
    return depth;
}

// The bodies of assembly node `node` (bodyOrder() positions lo..hi).
std::vector<int> bodiesOf(const Dca& dca, int node) {
    const auto& nd = dca.nodes()[node];
    return {dca.bodyOrder().begin() + nd.lo, dca.bodyOrder().begin() + nd.hi + 1};
}

// Checks that the assembly tree is a valid decomposition of the model's tree: 2n+1 nodes, each
// joint at one node, whose children are the two sides of that joint within the node (base side
// left); the leaves are the bodies; every node's `top` and handle count (bodies with a joint to
// a body outside it), recounted here, and at most 3 handles. Returns the largest handle count.
int checkAssembly(const ChainModel& m, const Dca& dca) {
    const int n = m.dof();
    const auto& nodes = dca.nodes();
    EXPECT_EQ(nodes.size(), std::size_t(2 * n + 1));
    EXPECT_EQ(nodes[dca.root()].parent, -1);
    auto parentBody = [&](int b) { return m.links[b - 1].parent + 1; };
    std::vector<int> atJoint(n, 0), seen(n + 1, 0);
    for (int b : dca.bodyOrder()) ++seen[b];
    for (int b = 0; b <= n; ++b) EXPECT_EQ(seen[b], 1) << "body " << b;
    int worst = 0;
    for (std::size_t i = 0; i < nodes.size(); ++i) {
        const auto& nd = nodes[i];
        const std::vector<int> bodies = bodiesOf(dca, int(i));
        std::vector<char> in(n + 1, 0);
        for (int b : bodies) in[b] = 1;
        int handles = 0;
        for (int b : bodies) {
            bool out = b > 0 && !in[parentBody(b)];
            for (int c = b + 1; c <= n; ++c) out = out || (parentBody(c) == b && !in[c]);
            handles += out;
        }
        EXPECT_EQ(nd.handles, handles) << "node " << i;
        EXPECT_LE(nd.handles, 3) << "node " << i;
        worst = std::max(worst, nd.handles);
        EXPECT_EQ(nd.top, *std::min_element(bodies.begin(), bodies.end())) << "node " << i;
        if (nd.leaf()) {
            EXPECT_EQ(nd.lo, nd.hi);
            continue;
        }
        ++atJoint[nd.joint];
        EXPECT_EQ(nodes[nd.left].parent, int(i));
        EXPECT_EQ(nodes[nd.right].parent, int(i));
        EXPECT_EQ(nodes[nd.left].lo, nd.lo);
        EXPECT_EQ(nodes[nd.left].hi + 1, nodes[nd.right].lo);
        EXPECT_EQ(nodes[nd.right].hi, nd.hi);
        EXPECT_LT(int(i), nd.left);  // parents first (adaptive.cpp sweeps nodes() backwards)
        EXPECT_LT(int(i), nd.right);
        // The right child is what lies beyond the joint within the node: body joint+1 and the
        // node's bodies descending from it.
        const std::vector<int> right = bodiesOf(dca, nd.right);
        std::vector<char> beyond(n + 1, 0);
        beyond[nd.joint + 1] = 1;
        for (int b : bodies)
            if (b > nd.joint + 1 && beyond[parentBody(b)]) beyond[b] = 1;
        int count = 0;
        for (int b : bodies) count += beyond[b];
        EXPECT_EQ(count, int(right.size())) << "node " << i;
        for (int b : right) EXPECT_TRUE(beyond[b]) << "node " << i << " body " << b;
    }
    for (int j = 0; j < n; ++j) EXPECT_EQ(atJoint[j], 1) << "joint " << j;
    return worst;
}

// Composite rigid-body motion of the whole model (every joint locked) from the Newton-Euler
// equations about its com, with external forces f_b at the body points: du/dt's base part
// [dw; a_o] (a_o the classical acceleration of the base origin), as dense_reference lays it out.
Vec6 rigidMotion(const ChainModel& m, const BaseState& base, const VectorXd& q, const std::vector<Vec6>& f) {
    const int n = m.dof();
    const auto frames = forwardKinematics(m, base.pose, q);
    const Eigen::Vector3d o = base.pose.translation();
    std::vector<double> mass{m.baseMass};
    std::vector<Eigen::Vector3d> com{base.pose.linear() * m.baseCom}, point{Eigen::Vector3d::Zero()};
    std::vector<Eigen::Matrix3d> inertia{base.pose.linear() * m.baseInertia * base.pose.linear().transpose()};
    for (int i = 0; i < n; ++i) {
        mass.push_back(m.links[i].mass);
        com.push_back(frames[i] * m.links[i].com - o);
        point.push_back(frames[i].translation() - o);
        inertia.push_back(frames[i].linear() * m.links[i].inertia * frames[i].linear().transpose());
    }
    double mt = 0;
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (int b = 0; b <= n; ++b) mt += mass[b], c += mass[b] * com[b];
    c /= mt;
    Eigen::Matrix3d Ic = Eigen::Matrix3d::Zero();
    Eigen::Vector3d F = Eigen::Vector3d::Zero(), nc = Eigen::Vector3d::Zero();  // total force, moment about c
    for (int b = 0; b <= n; ++b) {
        const Eigen::Vector3d d = com[b] - c;
        Ic += inertia[b] + mass[b] * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
        F += f[b].tail<3>();
        nc += f[b].head<3>() + (point[b] - c).cross(f[b].tail<3>());
    }
    const Eigen::Vector3d w = base.twist.head<3>();
    const Eigen::Vector3d ac = m.gravity + F / mt;
    const Eigen::Vector3d dw = Ic.ldlt().solve(nc - w.cross(Ic * w));
    Vec6 u;
    u << dw, ac + dw.cross(-c) + w.cross(w.cross(-c));
    return u;
}

}  // namespace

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

// ---- Force-based metrics (adaptive.h: A(C) = F^T Psi_C F + 2 phi_C^T F + alpha_C) ----
namespace {

struct MetricCase {
    const char* name;
    ChainModel model;
};

std::vector<MetricCase> metricCases(int n, std::mt19937& rng) {
    return {{"chain", randomChain(n, rng, true)},
            {"free chain", randomFreeChain(n, rng, true)},
            {"tree", randomTree(n, rng, 4)},
            {"free tree", randomFreeTree(n, rng, 4)}};
}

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

namespace {

// Random added inertia per body (the provider's implicit damping), set on dca; returns it.
std::pair<std::vector<double>, std::vector<double>> setRandomAddedInertia(Dca& dca, int n, std::mt19937& rng) {
    std::vector<double> mass(n + 1), rot(n + 1);
    for (int b = 0; b <= n; ++b) mass[b] = std::abs(randomVec(1, rng, 2)[0]), rot[b] = std::abs(randomVec(1, rng, 0.1)[0]);
    dca.setAddedInertia(mass, rot);
    return {mass, rot};
}

// The count-mode selection of a third of the joints for the state, metrics from the full pass.
AdaptiveDynamics::Selection selectThird(AdaptiveDynamics& ad, const ChainModel& m, const VectorXd& q, const VectorXd& qd,
                                        const VectorXd& tau, const BaseState& base) {
    ad.computeMetrics(q, qd, tau, nullptr, m.freeBase ? &base : nullptr);
    AdaptiveDynamics::Options o;
    o.k = m.dof() / 3;
    return ad.select(o);
}

}  // namespace

// The inelastic lock (Dca::lockedRates): the joints of rigid nodes stopped by impulses on them
// alone, the free ones keeping their generalized momentum. Against the dense projection
// x_A = Mbar_AA^-1 (Mbar u)_A, Mbar = M + armature (free base: u = [w; v_o; qdot], the base always
// free), on random chains and trees, fixed and free base, with a count-mode selection of a third
// of the joints. Both sides solve with one mass matrix, so they agree to ~cond(M) eps: bound 1e-9
// as for the impulse response. Also: the base rows of Mbar u (a free chain's spatial momentum at
// the base origin) kept to the same bound, the kinetic energy u^T Mbar u not raised, and the
// locked joints exactly 0.
TEST(ArticulatedLock, LockedRatesAreTheMomentumProjection) {
    std::mt19937 rng(311);
    const int n = 40;
    double worst = 0;
    for (auto& mc : metricCases(n, rng)) {
        const ChainModel& m = mc.model;
        for (int trial = 0; trial < 3; ++trial) {
            AdaptiveDynamics ad(m);
            Dca& dca = ad.dca();
            const VectorXd armature = randomVec(n, rng, 0.05).cwiseAbs();
            dca.setArmature(armature);
            const BaseState base = randomBase(rng);
            const VectorXd q = randomVec(n, rng, 2), qd = randomVec(n, rng, 1), tau = VectorXd::Zero(n);
            const auto sel = selectThird(ad, m, q, qd, tau, base);
            VectorXd got;
            Vec6 twist = Vec6::Zero();
            if (m.freeBase)
                dca.lockedRates(base, q, qd, sel.rigid, got, twist);
            else
                dca.lockedRates(q, qd, sel.rigid, got);
            const int b6 = m.freeBase ? 6 : 0;
            Eigen::MatrixXd M = m.freeBase ? massMatrix(m, base.pose, q) : massMatrix(m, q);
            M.diagonal().tail(n) += armature;
            VectorXd u(b6 + n);
            if (m.freeBase) u.head<6>() = base.twist;
            u.tail(n) = qd;
            std::vector<int> A;
            for (int i = 0; i < b6; ++i) A.push_back(i);
            for (int j = 0; j < n; ++j)
                if (sel.active[j]) A.push_back(b6 + j);
            ASSERT_LT(int(A.size()), b6 + n);  // some joints are locked
            const VectorXd p = M * u;
            Eigen::MatrixXd MAA(A.size(), A.size());
            VectorXd pA(A.size());
            for (std::size_t r = 0; r < A.size(); ++r) {
                pA[r] = p[A[r]];
                for (std::size_t c = 0; c < A.size(); ++c) MAA(r, c) = M(A[r], A[c]);
            }
            const VectorXd xA = MAA.ldlt().solve(pA);
            VectorXd ref = VectorXd::Zero(b6 + n), all(b6 + n);
            for (std::size_t r = 0; r < A.size(); ++r) ref[A[r]] = xA[r];
            if (m.freeBase) all.head<6>() = twist;
            all.tail(n) = got;
            const double err = relErr(all, ref);
            EXPECT_LT(err, 1e-9) << mc.name << " trial " << trial;
            worst = std::max(worst, err);
            for (int j = 0; j < n; ++j) {
                if (!sel.active[j]) {
                    EXPECT_EQ(got[j], 0.0) << mc.name << " joint " << j;
                }
            }
            EXPECT_LE(all.dot(M * all), u.dot(p) * (1 + 1e-12)) << mc.name;
            if (m.freeBase) {
                const VectorXd before = p.head<6>(), after = (M * all).head<6>();
                EXPECT_LT((after - before).norm(), 1e-9 * before.norm()) << mc.name;
            }
        }
    }
    std::printf("[ inelastic lock vs dense projection ] n=%d  max rel err %.2e\n", n, worst);
}

// With added inertia (the provider's implicit damping) the lock projects in the metric the solves
// use: nothing rigid leaves the rates as they are (to 1e-9, the round trip through M), and a
// lock equals the impulse method it replaces (one impulse pass per locked joint on the hybrid
// body, the Gram matrix of those responses solved for the impulses that stop them).
TEST(ArticulatedLock, AddedInertiaIsInTheProjectionsMetric) {
    std::mt19937 rng(312);
    const int n = 30;
    double worst = 0;
    for (auto& mc : metricCases(n, rng)) {
        const ChainModel& m = mc.model;
        AdaptiveDynamics ad(m);
        Dca& dca = ad.dca();
        dca.setArmature(randomVec(n, rng, 0.05).cwiseAbs());
        setRandomAddedInertia(dca, n, rng);
        const BaseState base = randomBase(rng);
        const VectorXd q = randomVec(n, rng, 2), qd = randomVec(n, rng, 1), tau = VectorXd::Zero(n);
        const std::vector<char> none(dca.nodes().size(), 0);
        VectorXd same, got, col;
        Vec6 twistSame = Vec6::Zero(), twist = Vec6::Zero(), dTwist = Vec6::Zero();
        const auto sel = selectThird(ad, m, q, qd, tau, base);
        if (m.freeBase) {
            dca.lockedRates(base, q, qd, none, same, twistSame);
            dca.lockedRates(base, q, qd, sel.rigid, got, twist);
        } else {
            dca.lockedRates(q, qd, none, same);
            dca.lockedRates(q, qd, sel.rigid, got);
        }
        EXPECT_LT(relErr(same, qd), 1e-9) << mc.name;
        if (m.freeBase) {
            EXPECT_LT((twistSame - base.twist).norm(), 1e-9 * base.twist.norm()) << mc.name;
        }
        // The impulse method: a unit moment pair about each locked joint's axis, on the unlocked chain.
        const auto frames = m.freeBase ? forwardKinematics(m, base.pose, q) : forwardKinematics(m, q);
        std::vector<int> L;
        for (int j = 0; j < n; ++j)
            if (!sel.active[j]) L.push_back(j);
        Eigen::MatrixXd cols(n, L.size()), twists(6, L.size());
        std::vector<Vec6> impulses(n + 1, Vec6::Zero());
        for (std::size_t k = 0; k < L.size(); ++k) {
            const int j = L[k], parent = m.links[j].parent;
            const Eigen::Matrix3d R = parent >= 0 ? Eigen::Matrix3d(frames[parent].linear())
                                      : m.freeBase ? Eigen::Matrix3d(base.pose.linear())
                                                   : Eigen::Matrix3d::Identity();
            const Eigen::Vector3d z = R * m.links[j].axis;
            std::fill(impulses.begin(), impulses.end(), Vec6::Zero());
            if (m.links[j].joint == JointType::Revolute)
                impulses[j + 1].head<3>() += z, impulses[parent + 1].head<3>() -= z;
            else {  // a force pair along the axis at J(j), the parent's share moved to its point
                const Eigen::Vector3d pj = frames[j].translation();
                const Eigen::Vector3d pp = parent >= 0 ? Eigen::Vector3d(frames[parent].translation())
                                                       : m.freeBase ? Eigen::Vector3d(base.pose.translation())
                                                                    : Eigen::Vector3d::Zero();
                impulses[j + 1].tail<3>() += z;
                impulses[parent + 1].tail<3>() -= z;
                impulses[parent + 1].head<3>() -= (pj - pp).cross(z);
            }
            if (m.freeBase)
                dca.impulseResponse(base.pose, q, impulses, none, col, dTwist);
            else
                dca.impulseResponse(q, impulses, none, col);
            cols.col(k) = col;
            twists.col(k) = dTwist;
        }
        Eigen::MatrixXd G(L.size(), L.size());
        VectorXd rate(L.size());
        for (std::size_t a = 0; a < L.size(); ++a) {
            rate[a] = qd[L[a]];
            for (std::size_t k = 0; k < L.size(); ++k) G(a, k) = cols(L[a], k);
        }
        const VectorXd mu = G.ldlt().solve(-rate);
        VectorXd ref(n + 6), all(n + 6);
        ref << (m.freeBase ? Vec6(base.twist + twists * mu) : Vec6::Zero()), qd + cols * mu;
        for (int j : L) ref[6 + j] = 0;  // stopped to rounding by the impulses; exactly by lockedRates
        all << twist, got;
        const double err = relErr(all, ref);
        EXPECT_LT(err, 1e-9) << mc.name;
        worst = std::max(worst, err);
    }
    std::printf("[ inelastic lock vs impulse method, added inertia ] n=%d  max rel err %.2e\n", n, worst);
}

// Impulse passes at the configuration of the last full solve reuse its articulated inertias (only
// the bias terms are formed: the contact sweeps' case). Same arithmetic, so the responses equal a
// fresh Dca's exactly, over several passes in a row (as sweeps), after the rigid flags change,
// after q changes and after setAddedInertia; chains and trees, fixed and free base.
TEST(ArticulatedDca, RepeatedImpulsePassesEqualFreshOnesExactly) {
    std::mt19937 rng(313);
    const int n = 40;
    for (auto& mc : metricCases(n, rng)) {
        const ChainModel& m = mc.model;
        AdaptiveDynamics ad(m);
        Dca& dca = ad.dca();
        const VectorXd arm = randomVec(n, rng, 0.05).cwiseAbs();
        dca.setArmature(arm);
        auto [mass, rot] = setRandomAddedInertia(dca, n, rng);
        BaseState base = randomBase(rng);
        VectorXd q = randomVec(n, rng, 2), qd = randomVec(n, rng, 1), tau = randomVec(n, rng, 1);
        const AdaptiveDynamics::Selection sel = selectThird(ad, m, q, qd, tau, base);
        std::vector<char> rigid = sel.rigid;
        const std::vector<Vec6> f = randomForcesWithBase(n, rng);
        auto run = [&](Dca& d, const std::vector<Vec6>& impulse, VectorXd& out, Vec6& twist) {
            if (m.freeBase)
                d.impulseResponse(base.pose, q, impulse, rigid, out, twist);
            else
                d.impulseResponse(q, impulse, rigid, out);
        };
        auto forward = [&](Dca& d) {
            VectorXd qdd;
            Vec6 acc;
            VectorXd qz = qd;
            for (int j = 0; j < n; ++j)
                if (!sel.active[j]) qz[j] = 0;
            if (m.freeBase)
                d.forwardDynamics(base, q, qz, tau, rigid, f, qdd, acc);
            else
                d.forwardDynamics(q, qz, tau, rigid, f, qdd);
        };
        int checked = 0;
        for (int round = 0; round < 4; ++round) {
            if (round == 1) rigid.assign(rigid.size(), 0);  // other flags at the same q
            if (round == 2) q[n / 2] += 0.3;                 // another configuration
            if (round == 3) {
                mass[n / 3] += 1;
                dca.setAddedInertia(mass, rot);
            }
            forward(dca);
            for (int sweep = 0; sweep < 3; ++sweep) {
                const std::vector<Vec6> impulse = randomForcesWithBase(n, rng);
                Dca fresh(m);
                fresh.setArmature(arm);
                fresh.setAddedInertia(mass, rot);
                VectorXd a, b;
                Vec6 ta = Vec6::Zero(), tb = Vec6::Zero();
                run(dca, impulse, a, ta);
                run(fresh, impulse, b, tb);
                ASSERT_EQ(a.size(), b.size());
                for (int j = 0; j < n; ++j) EXPECT_EQ(a[j], b[j]) << mc.name << " round " << round << " sweep " << sweep << " joint " << j;
                for (int i = 0; i < 6; ++i) EXPECT_EQ(ta[i], tb[i]) << mc.name << " round " << round;
                ++checked;
            }
        }
        EXPECT_EQ(checked, 12);
    }
}
