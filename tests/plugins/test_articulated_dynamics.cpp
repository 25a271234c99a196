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
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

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

TEST(ArticulatedAdaptive, AllJointsActiveEqualsFullDcaBitwise) {
    // With every joint active no node is rigid, so the reduced pass runs exactly the arithmetic
    // of the full DCA pass: results are bitwise equal, not merely close.
    const int n = 30;
    std::mt19937 rng(21);
    const ChainModel m = randomChain(n, rng, true);
    AdaptiveDynamics ad(m);
    Dca dca(m);
    VectorXd q = randomVec(n, rng, 3), qd = randomVec(n, rng, 1);
    VectorXd q2 = q, qd2 = qd;
    const VectorXd tau = randomVec(n, rng, 5);
    const double h = 1e-3;
    for (auto mode : {AdaptiveDynamics::Mode::FixedCount, AdaptiveDynamics::Mode::Threshold}) {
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
