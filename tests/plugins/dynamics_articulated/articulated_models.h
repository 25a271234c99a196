#pragma once

// Random and structured models for the articulated-dynamics core tests (tests of DCA, adaptive
// dynamics and the lock against the dense reference), and the force and kinematics helpers they
// share: random serial chains (fixed and free base) and trees, combs, random states, base poses
// and external forces, their equivalent joint forces, the composite rigid-body motion, a check
// of an assembly tree's structure, and adaptive steps with every joint active against full DCA.

#include "adaptive.h"
#include "chain_model.h"
#include "dca.h"
#include "dense_reference.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <random>
#include <vector>

namespace protoplan::plugins::dynamics_articulated::test_models {

using Eigen::VectorXd;
using spatial::Vec6;

inline double relErr(const VectorXd& a, const VectorXd& b) { return (a - b).norm() / b.norm(); }

// Random serial chain: random axes, offsets, masses, coms and SPD inertias; some prismatic joints.
inline ChainModel randomChain(int n, std::mt19937& rng, bool prismatic) {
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

inline VectorXd randomVec(int n, std::mt19937& rng, double scale) {
    std::uniform_real_distribution<double> u(-scale, scale);
    VectorXd v(n);
    for (int i = 0; i < n; ++i) v[i] = u(rng);
    return v;
}

// Joint forces equivalent to spatial forces f_b ([moment; force] at body b's point J(b-1), the
// origin of link b-1's frame), from the link frames alone: joint j (an ancestor of link b-1)
// takes z_j . (n + (J(b-1) - J(j)) x F) when revolute and z_j . F when prismatic.
inline VectorXd equivalentTorques(const ChainModel& m, const VectorXd& q, const std::vector<spatial::Vec6>& f) {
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

inline std::vector<spatial::Vec6> randomForces(int n, std::mt19937& rng) {
    std::vector<spatial::Vec6> f(n + 1, spatial::Vec6::Zero());
    for (int b = 1; b <= n; ++b) f[b] = randomVec(6, rng, 2);
    return f;
}


// randomChain on a free base: random base mass, com and SPD inertia (a somewhat heavier body).
inline ChainModel randomFreeChain(int n, std::mt19937& rng, bool prismatic) {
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
inline BaseState randomBase(std::mt19937& rng) {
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
inline VectorXd freeEquivalentForce(const ChainModel& m, const Eigen::Isometry3d& basePose, const VectorXd& q,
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
inline VectorXd asGeneralised(const BaseState& base, const Vec6& baseAcc, const VectorXd& qdd) {
    VectorXd u(6 + qdd.size());
    u.head<3>() = baseAcc.head<3>();
    u.segment<3>(3) = baseAcc.tail<3>() + base.twist.head<3>().cross(base.twist.tail<3>());
    u.tail(qdd.size()) = qdd;
    return u;
}

inline std::vector<Vec6> randomForcesWithBase(int n, std::mt19937& rng) {
    std::vector<Vec6> f(n + 1);
    for (int b = 0; b <= n; ++b) f[b] = randomVec(6, rng, 2);
    return f;
}


// randomChain / randomFreeChain rewired into a tree: link i hangs from one of the `window` links
// before it or from the base (uniformly), and links 0 and 1 both from the base, so every model
// with n >= 2 branches (the multi-handle path of dca.h, not the serial one).
inline ChainModel branched(ChainModel m, std::mt19937& rng, int window) {
    for (int i = 1; i < m.dof(); ++i)
        m.links[i].parent = i == 1 ? -1 : std::uniform_int_distribution<int>(std::max(-1, i - window), i - 1)(rng);
    return m;
}
inline ChainModel randomTree(int n, std::mt19937& rng, int window) { return branched(randomChain(n, rng, true), rng, window); }
inline ChainModel randomFreeTree(int n, std::mt19937& rng, int window) {
    return branched(randomFreeChain(n, rng, true), rng, window);
}

// A comb: a spine of `spine` links, each with a side branch of `side` links (link order: spine
// link, then its branch), thin cylinders as in makeCylinderChain; spine joints alternate z / y.
inline ChainModel comb(int spine, int side, double length = 0.1, double radius = 0.01, double mass = 0.1) {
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

inline int assemblyDepth(const Dca& dca) {
    int depth = 0;
    for (std::size_t i = 0; i < dca.nodes().size(); ++i) {
        int d = 0;
        for (int p = static_cast<int>(i); p != dca.root(); p = dca.nodes()[p].parent) ++d;
        depth = std::max(depth, d);
    }
    return depth;
}

// The bodies of assembly node `node` (bodyOrder() positions lo..hi).
inline std::vector<int> bodiesOf(const Dca& dca, int node) {
    const auto& nd = dca.nodes()[node];
    return {dca.bodyOrder().begin() + nd.lo, dca.bodyOrder().begin() + nd.hi + 1};
}

// Checks that the assembly tree is a valid decomposition of the model's tree: 2n+1 nodes, each
// joint at one node, whose children are the two sides of that joint within the node (base side
// left); the leaves are the bodies; every node's `top` and handle count (bodies with a joint to
// a body outside it), recounted here, and at most 3 handles. Returns the largest handle count.
inline int checkAssembly(const ChainModel& m, const Dca& dca) {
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
inline Vec6 rigidMotion(const ChainModel& m, const BaseState& base, const VectorXd& q, const std::vector<Vec6>& f) {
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

// One random model of each kind: chain and tree, fixed and free base.
struct MetricCase {
    const char* name;
    ChainModel model;
};

inline std::vector<MetricCase> metricCases(int n, std::mt19937& rng) {
    return {{"chain", randomChain(n, rng, true)},
            {"free chain", randomFreeChain(n, rng, true)},
            {"tree", randomTree(n, rng, 4)},
            {"free tree", randomFreeTree(n, rng, 4)}};
}

// 20 adaptive steps per mode with every joint active (k = n, epsilon = 0) against full DCA steps
// from the same random state (q, qd, tau drawn from rng; q and qd end as the adaptive run left
// them): accelerations, positions and rates bitwise equal.
inline void expectAdaptiveStepsAreFullDca(const ChainModel& m, std::mt19937& rng, std::initializer_list<AdaptiveDynamics::Mode> modes,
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

}  // namespace protoplan::plugins::dynamics_articulated::test_models
