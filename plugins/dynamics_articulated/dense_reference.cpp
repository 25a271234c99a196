#include "dense_reference.h"

#include <Eigen/Cholesky>

namespace protoplan::plugins::dynamics_articulated {
namespace {

using Eigen::Vector3d;

struct LinkMotion {
    Vector3d o, z, c;   // joint origin, world axis, world com
    Vector3d w, dw;     // angular velocity / acceleration
    Vector3d vo, ao;    // velocity / acceleration of the link frame origin
    Eigen::Matrix3d Iw; // inertia about com, world frame
};

std::vector<LinkMotion> propagate(const ChainModel& m, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                                  const Eigen::VectorXd& qdd, const Vector3d& baseAcc) {
    const auto pose = forwardKinematics(m, q);
    std::vector<LinkMotion> s(m.links.size());
    for (int i = 0; i < m.dof(); ++i) {
        const Link& l = m.links[i];
        LinkMotion& k = s[i];
        const Eigen::Matrix3d Rp = l.parent < 0 ? Eigen::Matrix3d(Eigen::Matrix3d::Identity()) : Eigen::Matrix3d(pose[l.parent].linear());
        Vector3d wp = Vector3d::Zero(), dwp = Vector3d::Zero(), vp = Vector3d::Zero(), ap = baseAcc,
                 op = Vector3d::Zero();
        if (l.parent >= 0) {
            const LinkMotion& p = s[l.parent];
            wp = p.w, dwp = p.dw, vp = p.vo, ap = p.ao, op = p.o;
        }
        k.o = pose[i].translation();
        k.z = Rp * l.axis;
        k.c = pose[i] * l.com;
        k.Iw = pose[i].linear() * l.inertia * pose[i].linear().transpose();
        const Vector3d r = k.o - op;
        k.vo = vp + wp.cross(r);
        k.ao = ap + dwp.cross(r) + wp.cross(wp.cross(r));
        if (l.joint == JointType::Revolute) {
            k.w = wp + k.z * qd[i];
            k.dw = dwp + k.z * qdd[i] + wp.cross(k.z * qd[i]);
        } else {
            k.w = wp;
            k.dw = dwp;
            k.vo += k.z * qd[i];
            k.ao += k.z * qdd[i] + 2 * wp.cross(k.z * qd[i]);
        }
    }
    return s;
}

}  // namespace

Eigen::VectorXd inverseDynamics(const ChainModel& m, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                                const Eigen::VectorXd& qdd, bool withGravity) {
    const auto s = propagate(m, q, qd, qdd, withGravity ? Vector3d(-m.gravity) : Vector3d::Zero());
    const int n = m.dof();
    std::vector<Vector3d> f(n, Vector3d::Zero()), mo(n, Vector3d::Zero());  // force, moment about o
    for (int i = 0; i < n; ++i) {
        const LinkMotion& k = s[i];
        const Vector3d rc = k.c - k.o;
        const Vector3d ac = k.ao + k.dw.cross(rc) + k.w.cross(k.w.cross(rc));
        const Vector3d F = m.links[i].mass * ac;
        f[i] = F;
        mo[i] = k.Iw * k.dw + k.w.cross(k.Iw * k.w) + rc.cross(F);
    }
    Eigen::VectorXd tau(n);
    for (int i = n - 1; i >= 0; --i) {
        const int p = m.links[i].parent;
        tau[i] = m.links[i].joint == JointType::Revolute ? s[i].z.dot(mo[i]) : s[i].z.dot(f[i]);
        if (p >= 0) {
            f[p] += f[i];
            mo[p] += mo[i] + (s[i].o - s[p].o).cross(f[i]);
        }
    }
    return tau;
}

Eigen::MatrixXd massMatrix(const ChainModel& m, const Eigen::VectorXd& q) {
    const int n = m.dof();
    Eigen::MatrixXd M(n, n);
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
    for (int j = 0; j < n; ++j) M.col(j) = inverseDynamics(m, q, zero, Eigen::VectorXd::Unit(n, j), false);
    return 0.5 * (M + M.transpose());
}

Eigen::VectorXd denseForwardDynamics(const ChainModel& m, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                                     const Eigen::VectorXd& tau) {
    const Eigen::VectorXd C = inverseDynamics(m, q, qd, Eigen::VectorXd::Zero(m.dof()), true);
    return massMatrix(m, q).ldlt().solve(tau - C);
}

Eigen::VectorXd denseForwardDynamicsLocked(const ChainModel& m, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                                           const Eigen::VectorXd& tau, const std::vector<char>& locked) {
    const int n = m.dof();
    const Eigen::VectorXd rhs = tau - inverseDynamics(m, q, qd, Eigen::VectorXd::Zero(n), true);
    const Eigen::MatrixXd M = massMatrix(m, q);
    std::vector<int> a;
    for (int i = 0; i < n; ++i)
        if (!locked[i]) a.push_back(i);
    const int na = static_cast<int>(a.size());
    Eigen::MatrixXd Maa(na, na);
    Eigen::VectorXd ra(na);
    for (int r = 0; r < na; ++r) {
        ra[r] = rhs[a[r]];
        for (int c = 0; c < na; ++c) Maa(r, c) = M(a[r], a[c]);
    }
    const Eigen::VectorXd xa = Maa.ldlt().solve(ra);
    Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
    for (int r = 0; r < na; ++r) x[a[r]] = xa[r];
    return x;
}

double kineticEnergy(const ChainModel& m, const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
    const auto s = propagate(m, q, qd, Eigen::VectorXd::Zero(m.dof()), Vector3d::Zero());
    double e = 0;
    for (int i = 0; i < m.dof(); ++i) {
        const Vector3d vc = s[i].vo + s[i].w.cross(s[i].c - s[i].o);
        e += 0.5 * m.links[i].mass * vc.squaredNorm() + 0.5 * s[i].w.dot(s[i].Iw * s[i].w);
    }
    return e;
}

double potentialEnergy(const ChainModel& m, const Eigen::VectorXd& q) {
    const auto pose = forwardKinematics(m, q);
    double e = 0;
    for (int i = 0; i < m.dof(); ++i) e -= m.links[i].mass * m.gravity.dot(pose[i] * m.links[i].com);
    return e;
}

}  // namespace protoplan::plugins::dynamics_articulated
