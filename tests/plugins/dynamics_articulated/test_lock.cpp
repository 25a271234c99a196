// The inelastic lock (Dca::lockedRates) against the dense momentum projection, with and without
// added inertia, and repeated impulse passes (the contact sweeps' case) equal to fresh ones.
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

}  // namespace
