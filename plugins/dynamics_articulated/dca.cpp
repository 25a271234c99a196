#include "dca.h"

#include <Eigen/Cholesky>

#include <limits>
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

Vec6 shiftMotion(const Vec6& v, const Eigen::Vector3d& d) {
    Vec6 r;
    r.head<3>() = v.head<3>();
    r.tail<3>() = v.tail<3>() + v.head<3>().cross(d);
    return r;
}

Mat6 shiftMotionRows(const Mat6& M, const Eigen::Vector3d& d) {
    // X M with X = [1 0; -dx 1]: bottom rows -= d x (top rows).
    Mat6 r = M;
    r.bottomRows<3>() -= skew(d) * M.topRows<3>();
    return r;
}

Mat6 shiftForceCols(const Mat6& M, const Eigen::Vector3d& d) {
    // M X^T with X = [1 0; -dx 1]: right cols += (left cols) dx.
    Mat6 r = M;
    r.rightCols<3>() += M.leftCols<3>() * skew(d);
    return r;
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
    leafOf_.assign(n + 1, -1);
    for (std::size_t i = 0; i < nodes_.size(); ++i)
        if (nodes_[i].leaf()) leafOf_[nodes_[i].lo] = int(i);
    v_.resize(n + 1), R_.resize(n + 1);
    d_.resize(n + 1), p_.resize(n + 1), com_.resize(n + 1);
    cache_.resize(nodes_.size());
    turn_.resize(n);
    qTurn_.assign(n, std::numeric_limits<double>::quiet_NaN());
    S_.resize(n), c_.resize(n);
    ag_ << 0, 0, 0, model.gravity;
    armature_.setZero(n);
    addedMass_.assign(n + 1, 0.0);
    addedRot_.assign(n + 1, 0.0);
}

int Dca::pieceOf(int body, const std::vector<char>& rigid) const {
    int node = leafOf_[body];
    for (int a = nodes_[node].parent; a >= 0; a = nodes_[a].parent)
        if (!rigid.empty() && rigid[a]) node = a;  // the highest rigidified ancestor
    return node;
}

double Dca::freeCompliance(int body, const Eigen::Vector3d& p, const Eigen::Vector3d& n, const std::vector<char>& rigid) const {
    if (body < 0 || body > model_.dof() || (body == 0 && !model_.freeBase)) return 0;
    const int node = pieceOf(body, rigid);
    if (nodes_[node].lo == 0 && !model_.freeBase) return 0;  // welded to the fixed base
    Vec6 f;
    f.head<3>() = (p - p_[nodes_[node].lo]).cross(n);
    f.tail<3>() = n;
    return f.dot(data_[node].P11 * f);
}

void Dca::setAddedInertia(const std::vector<double>& mass, const std::vector<double>& rotational) {
    const std::size_t n = std::size_t(model_.dof()) + 1;
    if (mass.size() != n || rotational.size() != n)
        throw std::invalid_argument("Dca: added inertia needs one mass and one rotational inertia per body (links + 1)");
    addedMass_ = mass;
    addedRot_ = rotational;
    anyAdded_ = false;
    for (std::size_t b = model_.freeBase ? 0 : 1; b < n; ++b) {  // a fixed base's entry is ignored
        if (!(mass[b] >= 0) || !(rotational[b] >= 0)) throw std::invalid_argument("Dca: added inertia must be >= 0");
        anyAdded_ = anyAdded_ || mass[b] > 0 || rotational[b] > 0;
    }
}

void Dca::setArmature(const Eigen::VectorXd& armature) {
    if (armature.size() != model_.dof() || (armature.array() < 0).any())
        throw std::invalid_argument("Dca: armature needs one value >= 0 per joint");
    armature_ = armature;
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

void Dca::requireBase(bool free) const {
    if (model_.freeBase == free) return;
    throw std::invalid_argument(free ? "Dca: the base-state overloads need a free-base model"
                                     : "Dca: a free-base model needs the base state (BaseState overloads)");
}

void Dca::kinematics(const Eigen::Isometry3d& basePose, const Vec6& baseTwist, const Eigen::VectorXd& q,
                     const Eigen::VectorXd& qdot) {
    // Body b (1..n) = link b-1; its reference point is joint b-1's point J(b-1) = origin of link
    // b-1's frame. All vectors are world-aligned, at that point. Only what every body needs is
    // computed here (O(n), no 6x6 work); spatial inertias are formed when a leaf is visited.
    const int n = model_.dof();
    // Body 0 (the base) sits at the base frame's origin J(-1); identity and at rest when fixed.
    v_[0] = baseTwist;
    Eigen::Matrix3d Rp = basePose.linear();        // parent link's world rotation
    Eigen::Vector3d pp = basePose.translation();   // parent link's world origin
    for (int i = 0; i < n; ++i) {
        const Link& l = model_.links[i];
        const Eigen::Vector3d t = l.joint == JointType::Revolute ? l.offset : Eigen::Vector3d(l.offset + l.axis * q[i]);
        const Eigen::Vector3d d = Rp * t;  // J(i) - J(i-1), exact in local terms
        const Eigen::Vector3d z = Rp * l.axis;
        if (l.joint == JointType::Revolute && !(qTurn_[i] == q[i])) {  // locked joints keep theirs
            turn_[i] = Eigen::AngleAxisd(q[i], l.axis).toRotationMatrix();
            qTurn_[i] = q[i];
        }
        const Eigen::Matrix3d R = l.joint == JointType::Revolute ? Eigen::Matrix3d(Rp * turn_[i]) : Rp;
        const Eigen::Vector3d p = pp + d;
        d_[i] = d;  // lever from body i's point to J(i) (body i = link i-1; body 0 = base at J(-1))
        p_[i + 1] = p;
        R_[i + 1] = R;
        if (l.joint == JointType::Revolute)
            S_[i] << z, Eigen::Vector3d::Zero();
        else
            S_[i] << Eigen::Vector3d::Zero(), z;
        com_[i + 1] = p + R * l.com;
        v_[i + 1] = spatial::shiftMotion(v_[i], d) + S_[i] * qdot[i];
        // v x (S qdot), the velocity-product bias of joint i
        const Vec6 s = S_[i] * qdot[i];
        const Vec6& v = v_[i + 1];
        c_[i].head<3>() = v.head<3>().cross(s.head<3>());
        c_[i].tail<3>() = v.head<3>().cross(s.tail<3>()) + v.tail<3>().cross(s.head<3>());
        Rp = R;
        pp = p;
    }
    d_[n].setZero();  // the last body's second handle point is its own joint point
    p_[0] = basePose.translation();
    R_[0] = basePose.linear();
    if (model_.freeBase) com_[0] = p_[0] + R_[0] * model_.baseCom;
    lastQ_ = q;
    lastBasePose_ = basePose;
}

bool Dca::cacheValid(int node, const Eigen::VectorXd& q) const {
    const Node& nd = nodes_[node];
    const Cache& k = cache_[node];
    if (!k.valid) return false;
    for (int j = nd.lo; j < nd.hi; ++j)
        if (k.q[j - nd.lo] != q[j]) return false;
    return true;
}

void Dca::buildCache(int node, const Eigen::VectorXd& q) {
    // Composite inertia of the rigid subassembly at J(lo-1), in the frame of body lo (constant
    // while its joints stay locked), and the lever from J(lo-1) to J(hi) in that frame.
    const Node& nd = nodes_[node];
    Cache& k = cache_[node];
    const Eigen::Matrix3d Rt = R_[nd.lo].transpose();
    const Eigen::Vector3d& p1 = p_[nd.lo];
    Mat6 Ic = Mat6::Zero();
    for (int b = nd.lo; b <= nd.hi; ++b) {  // b = 0 (a free base) included
        const Eigen::Matrix3d Rl = Rt * R_[b];  // body b in body lo's frame
        Ic += spatial::inertia(bodyMass(b), Rt * (com_[b] - p1), Rl * bodyInertia(b) * Rl.transpose());
    }
    k.I = Ic;
    k.Iinv = Eigen::LLT<Mat6>(Ic).solve(Mat6::Identity());
    k.lever = Rt * (p_[nd.hi] + d_[nd.hi] - p1);
    k.q.assign(q.data() + nd.lo, q.data() + nd.hi);
    k.valid = true;
}

namespace {
// X M X^T for X = blockdiag(R, R): a 6x6 spatial matrix from a body frame to world axes.
Mat6 rotated(const Mat6& M, const Eigen::Matrix3d& R) {
    Mat6 r;
    r.topLeftCorner<3, 3>() = R * M.topLeftCorner<3, 3>() * R.transpose();
    r.topRightCorner<3, 3>() = R * M.topRightCorner<3, 3>() * R.transpose();
    r.bottomLeftCorner<3, 3>() = R * M.bottomLeftCorner<3, 3>() * R.transpose();
    r.bottomRightCorner<3, 3>() = R * M.bottomRightCorner<3, 3>() * R.transpose();
    return r;
}
}  // namespace

void Dca::rigidBody(int node) {
    const Node& nd = nodes_[node];
    Data& d = data_[node];
    if (nd.lo == 0 && !model_.freeBase) {  // contains the fixed base: immovable
        d.P11.setZero();
        d.P12.setZero();
        d.P21.setZero();
        d.P22.setZero();
        d.b1.setZero();
        d.b2.setZero();
        return;
    }
    Eigen::Vector3d lever;
    if (nd.leaf()) {
        const int b = nd.lo;  // a link, or a free base
        const double mass = bodyMass(b);
        const Eigen::Vector3d c = com_[b] - p_[b];
        const Eigen::Matrix3d Ic = R_[b] * bodyInertia(b) * R_[b].transpose();
        const Mat6 I = spatial::inertia(mass, c, Ic);
        Vec6 f = -(spatial::crf(v_[b]) * (I * v_[b]));
        if (fext_) f += (*fext_)[b];
        if (addedMass_[b] > 0 || addedRot_[b] > 0) {  // implicit damping: the body weighs more
            d.P11 = spatial::inverseInertia(mass + addedMass_[b], c, Ic + addedRot_[b] * Eigen::Matrix3d::Identity());
            d.b1 = d.P11 * (f + I * ag_);
        } else {
            d.P11 = spatial::inverseInertia(mass, c, Ic);
            d.b1 = ag_ + d.P11 * f;
        }
        lever = d_[nd.hi];
    } else {  // rigidified subassembly: composite body moving with v of its first body, at J(lo-1)
        if (!cacheValid(node, *q_)) buildCache(node, *q_);
        const Cache& k = cache_[node];
        const Eigen::Matrix3d& R = R_[nd.lo];
        const Mat6 Ic = rotated(k.I, R);
        const Vec6& v = v_[nd.lo];
        Vec6 f = -(spatial::crf(v) * (Ic * v));
        const Eigen::Vector3d& p1 = p_[nd.lo];
        if (fext_) {
            for (int b = nd.lo; b <= nd.hi; ++b) {  // each body's force moved to p1
                const Vec6& fb = (*fext_)[b];
                f.head<3>() += fb.head<3>() + (p_[b] - p1).cross(fb.tail<3>());
                f.tail<3>() += fb.tail<3>();
            }
        }
        Mat6 added = Mat6::Zero();
        bool anyAdded = false;
        if (anyAdded_)
            for (int b = nd.lo; b <= nd.hi; ++b)
                if (addedMass_[b] > 0 || addedRot_[b] > 0) {
                    added += spatial::inertia(addedMass_[b], com_[b] - p1, addedRot_[b] * Eigen::Matrix3d::Identity());
                    anyAdded = true;
                }
        if (anyAdded) {
            d.P11 = Eigen::LLT<Mat6>(Ic + added).solve(Mat6::Identity());
            d.b1 = d.P11 * (f + Ic * ag_);
        } else {
            d.P11 = rotated(k.Iinv, R);
            d.b1 = ag_ + d.P11 * f;
        }
        lever = R * k.lever;
    }
    // Second handle at J(hi): lever from J(lo-1).
    d.P12 = spatial::shiftForceCols(d.P11, lever);
    d.P21 = spatial::shiftMotionRows(d.P11, lever);
    d.P22 = spatial::shiftMotionRows(d.P12, lever);
    d.b2 = spatial::shiftMotion(d.b1, lever);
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
    // Everything at J(j): A's handle 2 and B's handle 1 share that point.
    // Joint force f on B (and -f on A) with S^T f = tau and a_B1 - a_A2 = S qddot + c:
    // W f + r = S qddot, r = Phi^B_12 f2 - Phi^A_21 f1 + beta, so with D = S^T W^-1 S
    // qddot = D^-1 (tau + S^T W^-1 r), f = W^-1 S D^-1 tau - K r.
    const Mat6 W = A.P22 + B.P11;
    const Mat6 Wi = Eigen::LLT<Mat6>(W).solve(Mat6::Identity());
    d.beta = B.b1 - A.b2 - c_[j];
    d.WiS = Wi * S;
    d.Dinv = 1.0 / (S.dot(d.WiS) + armature_[j]);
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
    requireBase(false);
    pass(Eigen::Isometry3d::Identity(), Vec6::Zero(), q, qdot, tau, rigid, nullptr, qddot);
}

void Dca::forwardDynamics(const Eigen::VectorXd& q, const Eigen::VectorXd& qdot, const Eigen::VectorXd& tau,
                          const std::vector<char>& rigid, const std::vector<Vec6>& fext, Eigen::VectorXd& qddot) {
    requireBase(false);
    if (fext.size() != std::size_t(model_.dof() + 1))
        throw std::invalid_argument("Dca: fext needs one entry per body (links + 1)");
    pass(Eigen::Isometry3d::Identity(), Vec6::Zero(), q, qdot, tau, rigid, &fext, qddot);
}

void Dca::forwardDynamics(const BaseState& base, const Eigen::VectorXd& q, const Eigen::VectorXd& qdot,
                          const Eigen::VectorXd& tau, const std::vector<char>& rigid, const std::vector<Vec6>& fext,
                          Eigen::VectorXd& qddot, Vec6& baseAcc) {
    requireBase(true);
    if (!fext.empty() && fext.size() != std::size_t(model_.dof() + 1))
        throw std::invalid_argument("Dca: fext needs one entry per body (links + 1) or none");
    pass(base.pose, base.twist, q, qdot, tau, rigid, fext.empty() ? nullptr : &fext, qddot);
    baseAcc = data_[root_].b1;  // the root's handle 1 is body 0, and no force acts on the root
}

void Dca::pass(const Eigen::Isometry3d& basePose, const Vec6& baseTwist, const Eigen::VectorXd& q,
               const Eigen::VectorXd& qdot, const Eigen::VectorXd& tau, const std::vector<char>& rigid,
               const std::vector<Vec6>* fext, Eigen::VectorXd& qddot) {
    qddot.setZero(model_.dof());
    if (model_.dof() == 0 && !model_.freeBase) return;  // a free base alone still moves
    fext_ = fext;
    q_ = &q;
    kinematics(basePose, baseTwist, q, qdot);
    up(root_, tau, rigid);
    down(root_, Vec6::Zero(), Vec6::Zero(), tau, rigid, qddot);
    fext_ = nullptr;
}

void Dca::impulseResponse(const Eigen::VectorXd& q, const std::vector<Vec6>& impulses, const std::vector<char>& rigid,
                          Eigen::VectorXd& dqdot) {
    requireBase(false);
    impulsePass(Eigen::Isometry3d::Identity(), q, impulses, rigid, dqdot);
}

void Dca::impulseResponse(const Eigen::Isometry3d& basePose, const Eigen::VectorXd& q, const std::vector<Vec6>& impulses,
                          const std::vector<char>& rigid, Eigen::VectorXd& dqdot, Vec6& dTwist) {
    requireBase(true);
    impulsePass(basePose, q, impulses, rigid, dqdot);
    dTwist = data_[root_].b1;  // as baseAcc in forwardDynamics, with impulses for forces
}

void Dca::impulsePass(const Eigen::Isometry3d& basePose, const Eigen::VectorXd& q, const std::vector<Vec6>& impulses,
                      const std::vector<char>& rigid, Eigen::VectorXd& dqdot) {
    if (impulses.size() != std::size_t(model_.dof() + 1))
        throw std::invalid_argument("Dca: impulses need one entry per body (links + 1)");
    const int n = model_.dof();
    zeros_.setZero(n);
    dqdot.setZero(n);
    if (n == 0 && !model_.freeBase) return;
    // No velocity or gravity terms; the positions are those of the last call when q (and the
    // base pose) are the same.
    const bool same = lastQ_.size() == q.size() && lastQ_ == q && lastBasePose_.matrix() == basePose.matrix();
    const Vec6 ag = ag_;
    ag_.setZero();
    fext_ = &impulses;
    q_ = &q;
    if (same) {
        for (auto& v : v_) v.setZero();
        for (auto& c : c_) c.setZero();
    } else {
        kinematics(basePose, Vec6::Zero(), q, zeros_);
    }
    up(root_, zeros_, rigid);
    down(root_, Vec6::Zero(), Vec6::Zero(), zeros_, rigid, dqdot);
    fext_ = nullptr;
    ag_ = ag;
}

}  // namespace protoplan::plugins::dynamics_articulated
