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

// Motion of the base frame (the world for a fixed base): pose, angular velocity / acceleration,
// velocity / classical acceleration of its origin (minus gravity when gravity is included).
struct BaseMotion {
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    Vector3d w = Vector3d::Zero(), dw = Vector3d::Zero(), vo = Vector3d::Zero(), ao = Vector3d::Zero();
};

std::vector<LinkMotion> propagate(const ChainModel& m, const std::vector<Eigen::Isometry3d>& pose,
                                  const Eigen::VectorXd& qd, const Eigen::VectorXd& qdd, const BaseMotion& base) {
    std::vector<LinkMotion> s(m.links.size());
    for (int i = 0; i < m.dof(); ++i) {
        const Link& l = m.links[i];
        LinkMotion& k = s[i];
        const Eigen::Matrix3d Rp = l.parent < 0 ? Eigen::Matrix3d(base.pose.linear()) : Eigen::Matrix3d(pose[l.parent].linear());
        Vector3d wp = base.w, dwp = base.dw, vp = base.vo, ap = base.ao, op = base.pose.translation();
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

// Newton-Euler backward pass: joint forces; with `baseWrench`, also the wrench [moment about the
// base origin; force] the links with parent -1 put on the base, plus the base body's own
// d/dt momentum (a free base).
Eigen::VectorXd backward(const ChainModel& m, const std::vector<LinkMotion>& s, const BaseMotion& base,
                         Eigen::Matrix<double, 6, 1>* baseWrench) {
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
    Vector3d fb = Vector3d::Zero(), mb = Vector3d::Zero();
    if (baseWrench) {  // the base body itself
        const Eigen::Matrix3d& Rb = base.pose.linear();
        const Vector3d rc = Rb * m.baseCom;
        const Eigen::Matrix3d Iw = Rb * m.baseInertia * Rb.transpose();
        fb = m.baseMass * (base.ao + base.dw.cross(rc) + base.w.cross(base.w.cross(rc)));
        mb = Iw * base.dw + base.w.cross(Iw * base.w) + rc.cross(fb);
    }
    Eigen::VectorXd tau(n);
    for (int i = n - 1; i >= 0; --i) {
        const int p = m.links[i].parent;
        tau[i] = m.links[i].joint == JointType::Revolute ? s[i].z.dot(mo[i]) : s[i].z.dot(f[i]);
        if (p >= 0) {
            f[p] += f[i];
            mo[p] += mo[i] + (s[i].o - s[p].o).cross(f[i]);
        } else if (baseWrench) {
            fb += f[i];
            mb += mo[i] + (s[i].o - base.pose.translation()).cross(f[i]);
        }
    }
    if (baseWrench) *baseWrench << mb, fb;
    return tau;
}

BaseMotion freeBaseMotion(const BaseState& base, const Eigen::Matrix<double, 6, 1>& acc, const Vector3d& shift) {
    BaseMotion b;
    b.pose = base.pose;
    b.w = base.twist.head<3>();
    b.vo = base.twist.tail<3>();
    b.dw = acc.head<3>();
    b.ao = acc.tail<3>() + shift;
    return b;
}

// x = A^-1 b restricted to the free indices (others 0).
Eigen::VectorXd solveOn(const Eigen::MatrixXd& M, const Eigen::VectorXd& rhs, const std::vector<int>& a) {
    const int na = static_cast<int>(a.size());
    Eigen::MatrixXd Maa(na, na);
    Eigen::VectorXd ra(na);
    for (int r = 0; r < na; ++r) {
        ra[r] = rhs[a[r]];
        for (int c = 0; c < na; ++c) Maa(r, c) = M(a[r], a[c]);
    }
    const Eigen::VectorXd xa = Maa.ldlt().solve(ra);
    Eigen::VectorXd x = Eigen::VectorXd::Zero(M.rows());
    for (int r = 0; r < na; ++r) x[a[r]] = xa[r];
    return x;
}

}  // namespace

Eigen::VectorXd inverseDynamics(const ChainModel& m, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                                const Eigen::VectorXd& qdd, bool withGravity) {
    BaseMotion base;
    if (withGravity) base.ao = -m.gravity;
    const auto s = propagate(m, forwardKinematics(m, q), qd, qdd, base);
    return backward(m, s, base, nullptr);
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
    std::vector<int> a;
    for (int i = 0; i < n; ++i)
        if (!locked[i]) a.push_back(i);
    return solveOn(massMatrix(m, q), rhs, a);
}

double kineticEnergy(const ChainModel& m, const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
    const auto s = propagate(m, forwardKinematics(m, q), qd, Eigen::VectorXd::Zero(m.dof()), BaseMotion{});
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

// ---- free base: u = [w; v_o; qdot], du/dt = [dw; a_o; qddot] --------------------------------

Eigen::VectorXd inverseDynamics(const ChainModel& m, const BaseState& base, const Eigen::VectorXd& q,
                                const Eigen::VectorXd& qd, const Eigen::VectorXd& acc, bool withGravity) {
    const int n = m.dof();
    const BaseMotion b = freeBaseMotion(base, acc.head<6>(), withGravity ? Vector3d(-m.gravity) : Vector3d::Zero());
    const auto s = propagate(m, forwardKinematics(m, base.pose, q), qd, acc.tail(n), b);
    Eigen::Matrix<double, 6, 1> wrench;
    Eigen::VectorXd out(6 + n);
    out.tail(n) = backward(m, s, b, &wrench);
    out.head<6>() = wrench;
    return out;
}

Eigen::MatrixXd massMatrix(const ChainModel& m, const Eigen::Isometry3d& basePose, const Eigen::VectorXd& q) {
    const int n = m.dof();
    Eigen::MatrixXd M(6 + n, 6 + n);
    BaseState still;
    still.pose = basePose;
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
    for (int j = 0; j < 6 + n; ++j)
        M.col(j) = inverseDynamics(m, still, q, zero, Eigen::VectorXd::Unit(6 + n, j), false);
    return 0.5 * (M + M.transpose());
}

Eigen::VectorXd denseForwardDynamics(const ChainModel& m, const BaseState& base, const Eigen::VectorXd& q,
                                     const Eigen::VectorXd& qd, const Eigen::VectorXd& force) {
    const Eigen::VectorXd C = inverseDynamics(m, base, q, qd, Eigen::VectorXd::Zero(6 + m.dof()), true);
    return massMatrix(m, base.pose, q).ldlt().solve(force - C);
}

Eigen::VectorXd denseForwardDynamicsLocked(const ChainModel& m, const BaseState& base, const Eigen::VectorXd& q,
                                           const Eigen::VectorXd& qd, const Eigen::VectorXd& force,
                                           const std::vector<char>& locked) {
    const int n = m.dof();
    const Eigen::VectorXd rhs = force - inverseDynamics(m, base, q, qd, Eigen::VectorXd::Zero(6 + n), true);
    std::vector<int> a{0, 1, 2, 3, 4, 5};
    for (int i = 0; i < n; ++i)
        if (!locked[i]) a.push_back(6 + i);
    return solveOn(massMatrix(m, base.pose, q), rhs, a);
}

double kineticEnergy(const ChainModel& m, const BaseState& base, const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
    const BaseMotion b = freeBaseMotion(base, Eigen::Matrix<double, 6, 1>::Zero(), Vector3d::Zero());
    const auto s = propagate(m, forwardKinematics(m, base.pose, q), qd, Eigen::VectorXd::Zero(m.dof()), b);
    const Eigen::Matrix3d& Rb = base.pose.linear();
    const Vector3d vcb = b.vo + b.w.cross(Rb * m.baseCom);
    double e = 0.5 * m.baseMass * vcb.squaredNorm() + 0.5 * b.w.dot(Rb * m.baseInertia * Rb.transpose() * b.w);
    for (int i = 0; i < m.dof(); ++i) {
        const Vector3d vc = s[i].vo + s[i].w.cross(s[i].c - s[i].o);
        e += 0.5 * m.links[i].mass * vc.squaredNorm() + 0.5 * s[i].w.dot(s[i].Iw * s[i].w);
    }
    return e;
}

double potentialEnergy(const ChainModel& m, const Eigen::Isometry3d& basePose, const Eigen::VectorXd& q) {
    const auto pose = forwardKinematics(m, basePose, q);
    double e = -m.baseMass * m.gravity.dot(basePose * m.baseCom);
    for (int i = 0; i < m.dof(); ++i) e -= m.links[i].mass * m.gravity.dot(pose[i] * m.links[i].com);
    return e;
}

Eigen::Matrix<double, 6, 1> momentumRate(const ChainModel& m, const BaseState& base, const Eigen::VectorXd& q,
                                         const Eigen::VectorXd& qd, const Eigen::VectorXd& acc) {
    const int n = m.dof();
    const BaseMotion b = freeBaseMotion(base, acc.head<6>(), Vector3d::Zero());
    const auto s = propagate(m, forwardKinematics(m, base.pose, q), qd, acc.tail(n), b);
    const Vector3d P = base.pose.translation();
    // One body: com c (world), its acceleration, angular velocity / acceleration, world inertia.
    Vector3d dL = Vector3d::Zero(), dp = Vector3d::Zero();
    auto add = [&](double mass, const Vector3d& c, const Vector3d& ac, const Vector3d& w, const Vector3d& dw,
                   const Eigen::Matrix3d& Iw) {
        dp += mass * ac;
        dL += (c - P).cross(mass * ac) + Iw * dw + w.cross(Iw * w);
    };
    const Eigen::Matrix3d& Rb = base.pose.linear();
    const Vector3d rb = Rb * m.baseCom;
    add(m.baseMass, P + rb, b.ao + b.dw.cross(rb) + b.w.cross(b.w.cross(rb)), b.w, b.dw,
        Rb * m.baseInertia * Rb.transpose());
    for (int i = 0; i < n; ++i) {
        const LinkMotion& k = s[i];
        const Vector3d rc = k.c - k.o;
        add(m.links[i].mass, k.c, k.ao + k.dw.cross(rc) + k.w.cross(k.w.cross(rc)), k.w, k.dw, k.Iw);
    }
    Eigen::Matrix<double, 6, 1> r;
    r << dL, dp;
    return r;
}

}  // namespace protoplan::plugins::dynamics_articulated
