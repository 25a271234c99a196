#include "dca.h"

#include <Eigen/Cholesky>

#include <stdexcept>

namespace protoplan::plugins::dynamics_articulated {

namespace spatial {

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
    Eigen::Matrix3d s;
    s << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
    return s;
}

Mat6 crm(const Vec6& v) {
    Mat6 m = Mat6::Zero();
    const Eigen::Matrix3d w = skew(v.head<3>());
    m.topLeftCorner<3, 3>() = w;
    m.bottomRightCorner<3, 3>() = w;
    m.bottomLeftCorner<3, 3>() = skew(v.tail<3>());
    return m;
}

Mat6 crf(const Vec6& v) { return -crm(v).transpose(); }

Mat6 inertia(double m, const Eigen::Vector3d& c, const Eigen::Matrix3d& Ic) {
    const Eigen::Matrix3d cx = skew(c);
    Mat6 I;
    I.topLeftCorner<3, 3>() = Ic + m * cx * cx.transpose();
    I.topRightCorner<3, 3>() = m * cx;
    I.bottomLeftCorner<3, 3>() = m * cx.transpose();
    I.bottomRightCorner<3, 3>() = m * Eigen::Matrix3d::Identity();
    return I;
}

Mat6 inverseInertia(double m, const Eigen::Vector3d& c, const Eigen::Matrix3d& Ic) {
    // I = X^T diag(Ic, m) X with X = [1 0; -cx 1]  =>  I^-1 = X^-1 diag(Ic^-1, 1/m) X^-T.
    const Eigen::Matrix3d cx = skew(c);
    const Eigen::Matrix3d Ici = Ic.inverse();
    Mat6 R;
    R.topLeftCorner<3, 3>() = Ici;
    R.topRightCorner<3, 3>() = Ici * cx.transpose();
    R.bottomLeftCorner<3, 3>() = cx * Ici;
    R.bottomRightCorner<3, 3>() = cx * Ici * cx.transpose() + Eigen::Matrix3d::Identity() / m;
    return R;
}

}  // namespace spatial

using spatial::Mat6;
using spatial::Vec6;

Dca::Dca(const ChainModel& model) : model_(model) {
    model.validate();
    if (!model.isSerialChain()) throw std::invalid_argument("Dca: the model must be a serial chain");
    const int n = model.dof();
    nodes_.reserve(2 * n + 1);
    root_ = build(0, n, -1);
    data_.resize(nodes_.size());
    I_.resize(n + 1), Iinv_.resize(n + 1), v_.resize(n + 1);
    S_.resize(n), c_.resize(n);
    ag_ << 0, 0, 0, model.gravity;
}

int Dca::build(int lo, int hi, int parent) {
    const int id = static_cast<int>(nodes_.size());
    nodes_.push_back(Node{});
    nodes_[id].parent = parent;
    nodes_[id].lo = lo;
    nodes_[id].hi = hi;
    if (lo < hi) {
        const int m = (lo + hi) / 2;
        nodes_[id].joint = m;
        const int l = build(lo, m, id);
        const int r = build(m + 1, hi, id);
        nodes_[id].left = l;
        nodes_[id].right = r;
    }
    return id;
}

void Dca::kinematics(const Eigen::VectorXd& q, const Eigen::VectorXd& qdot) {
    const auto pose = forwardKinematics(model_, q);
    I_[0].setZero(), Iinv_[0].setZero(), v_[0].setZero();
    for (int i = 0; i < model_.dof(); ++i) {
        const Link& l = model_.links[i];
        const Eigen::Matrix3d R = pose[i].linear();
        const Eigen::Vector3d c = pose[i] * l.com;
        const Eigen::Matrix3d Ic = R * l.inertia * R.transpose();
        I_[i + 1] = spatial::inertia(l.mass, c, Ic);
        Iinv_[i + 1] = spatial::inverseInertia(l.mass, c, Ic);
        const Eigen::Matrix3d Rp = i == 0 ? Eigen::Matrix3d(Eigen::Matrix3d::Identity()) : Eigen::Matrix3d(pose[i - 1].linear());
        const Eigen::Vector3d z = Rp * l.axis, p = pose[i].translation();
        if (l.joint == JointType::Revolute)
            S_[i] << z, p.cross(z);
        else
            S_[i] << Eigen::Vector3d::Zero(), z;
        v_[i + 1] = v_[i] + S_[i] * qdot[i];
        c_[i] = spatial::crm(v_[i + 1]) * (S_[i] * qdot[i]);
    }
}

void Dca::rigidBody(int node) {
    const Node& nd = nodes_[node];
    Data& d = data_[node];
    if (nd.leaf() && nd.lo > 0) {
        d.P11 = Iinv_[nd.lo];
        d.b1 = ag_ - Iinv_[nd.lo] * (spatial::crf(v_[nd.lo]) * (I_[nd.lo] * v_[nd.lo]));
    } else if (nd.lo == 0) {  // contains the fixed base: immovable
        d.P11.setZero();
        d.b1.setZero();
    } else {  // rigidified subassembly: composite body moving with v of its first body
        Mat6 Ic = Mat6::Zero();
        for (int b = nd.lo; b <= nd.hi; ++b) Ic += I_[b];
        const Vec6& v = v_[nd.lo];
        const Eigen::LLT<Mat6> llt(Ic);
        d.P11 = llt.solve(Mat6::Identity());
        d.b1 = ag_ - llt.solve(spatial::crf(v) * (Ic * v));
    }
    d.P12 = d.P21 = d.P22 = d.P11;
    d.b2 = d.b1;
}

void Dca::up(int node, const Eigen::VectorXd& tau, const std::vector<char>& rigid) {
    const Node& nd = nodes_[node];
    if (nd.leaf() || (!rigid.empty() && rigid[node])) {
        rigidBody(node);
        return;
    }
    up(nd.left, tau, rigid);
    up(nd.right, tau, rigid);
    const Data& A = data_[nd.left];
    const Data& B = data_[nd.right];
    Data& d = data_[node];
    const int j = nd.joint;
    const Vec6& S = S_[j];
    // Joint force f on B (and -f on A) with S^T f = tau and a_B1 - a_A2 = S qddot + c:
    // W f + r = S qddot, r = Phi^B_12 f2 - Phi^A_21 f1 + beta, so with D = S^T W^-1 S
    // qddot = D^-1 (tau + S^T W^-1 r), f = W^-1 S D^-1 tau - K r.
    const Mat6 W = A.P22 + B.P11;
    const Mat6 Wi = Eigen::LLT<Mat6>(W).solve(Mat6::Identity());
    d.beta = B.b1 - A.b2 - c_[j];
    d.WiS = Wi * S;
    d.Dinv = 1.0 / S.dot(d.WiS);
    d.K = Wi - d.Dinv * d.WiS * d.WiS.transpose();  // = T (T^T W T)^-1 T^T, T spanning S's complement
    // f = K Phi^A_21 f1 - K Phi^B_12 f2 + g
    d.g = d.WiS * (d.Dinv * tau[j]) - d.K * d.beta;
    const Mat6 KA = d.K * A.P21, KB = d.K * B.P12;
    d.P11 = A.P11 - A.P12 * KA;
    d.P12 = A.P12 * KB;
    d.P21 = B.P21 * KA;
    d.P22 = B.P22 - B.P21 * KB;
    d.b1 = A.b1 - A.P12 * d.g;
    d.b2 = B.b2 + B.P21 * d.g;
}

void Dca::down(int node, const Vec6& f1, const Vec6& f2, const Eigen::VectorXd& tau, const std::vector<char>& rigid,
               Eigen::VectorXd& qddot) {
    const Node& nd = nodes_[node];
    if (nd.leaf() || (!rigid.empty() && rigid[node])) return;
    const Data& A = data_[nd.left];
    const Data& B = data_[nd.right];
    const Data& d = data_[node];
    const Vec6 r = B.P12 * f2 - A.P21 * f1 + d.beta;
    qddot[nd.joint] = d.Dinv * (tau[nd.joint] + d.WiS.dot(r));
    const Vec6 f = d.K * (A.P21 * f1 - B.P12 * f2) + d.g;
    down(nd.left, f1, -f, tau, rigid, qddot);
    down(nd.right, f, f2, tau, rigid, qddot);
}

Eigen::VectorXd Dca::forwardDynamics(const Eigen::VectorXd& q, const Eigen::VectorXd& qdot,
                                     const Eigen::VectorXd& tau) {
    Eigen::VectorXd qddot;
    forwardDynamics(q, qdot, tau, {}, qddot);
    return qddot;
}

void Dca::forwardDynamics(const Eigen::VectorXd& q, const Eigen::VectorXd& qdot, const Eigen::VectorXd& tau,
                          const std::vector<char>& rigid, Eigen::VectorXd& qddot) {
    qddot.setZero(model_.dof());
    if (model_.dof() == 0) return;
    kinematics(q, qdot);
    up(root_, tau, rigid);
    down(root_, Vec6::Zero(), Vec6::Zero(), tau, rigid, qddot);
}

}  // namespace protoplan::plugins::dynamics_articulated
