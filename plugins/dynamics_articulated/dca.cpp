#include "dca.h"

#include <Eigen/Cholesky>

#include <algorithm>
#include <limits>
#include <numeric>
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

Vec6 shiftForce(const Vec6& f, const Eigen::Vector3d& d) {
    Vec6 r;
    r.head<3>() = f.head<3>() + d.cross(f.tail<3>());
    r.tail<3>() = f.tail<3>();
    return r;
}

Mat6 inverseSpd(const Mat6& A) {
    // A = L L^T, then A^-1 = L^-T L^-1. Fixed bounds, so the loops unroll (Eigen's LLT solve of a
    // 6x6 goes through its general triangular-solve kernels, a fifth of a DCA pass).
    double L[6][6] = {}, N[6][6] = {};  // L and N = L^-1, lower triangular
    for (int j = 0; j < 6; ++j) {
        double s = A(j, j);
        for (int k = 0; k < j; ++k) s -= L[j][k] * L[j][k];
        L[j][j] = std::sqrt(s);
        N[j][j] = 1.0 / L[j][j];
        for (int i = j + 1; i < 6; ++i) {
            double t = A(i, j);
            for (int k = 0; k < j; ++k) t -= L[i][k] * L[j][k];
            L[i][j] = t * N[j][j];
        }
    }
    for (int j = 0; j < 6; ++j)
        for (int i = j + 1; i < 6; ++i) {
            double t = 0;
            for (int k = j; k < i; ++k) t -= L[i][k] * N[k][j];
            N[i][j] = t * N[i][i];
        }
    Mat6 X;
    for (int i = 0; i < 6; ++i)
        for (int j = 0; j <= i; ++j) {
            double t = 0;
            for (int k = i; k < 6; ++k) t += N[k][i] * N[k][j];
            X(i, j) = X(j, i) = t;
        }
    return X;
}

Mat6 rotated(const Mat6& M, const Eigen::Matrix3d& R) {
    Mat6 r;
    r.topLeftCorner<3, 3>() = R * M.topLeftCorner<3, 3>() * R.transpose();
    r.topRightCorner<3, 3>() = R * M.topRightCorner<3, 3>() * R.transpose();
    r.bottomLeftCorner<3, 3>() = R * M.bottomLeftCorner<3, 3>() * R.transpose();
    r.bottomRightCorner<3, 3>() = R * M.bottomRightCorner<3, 3>() * R.transpose();
    return r;
}

Vec6 rotated(const Vec6& v, const Eigen::Matrix3d& R) {
    Vec6 r;
    r.head<3>() = R * v.head<3>();
    r.tail<3>() = R * v.tail<3>();
    return r;
}

}  // namespace spatial

using spatial::Mat6;
using spatial::Vec6;

Dca::Dca(const ChainModel& model) : model_(model) {
    model.validate();
    serial_ = model.isSerialChain();
    const int n = model.dof();
    nodes_.reserve(2 * n + 1);
    leafOf_.assign(n + 1, -1);
    if (serial_) {
        root_ = build(0, n, -1);
        order_.resize(n + 1);
        std::iota(order_.begin(), order_.end(), 0);
        for (std::size_t i = 0; i < nodes_.size(); ++i) {
            Node& nd = nodes_[i];
            if (nd.leaf()) leafOf_[nd.lo] = int(i);
            nd.top = nd.lo;
            nd.handles = (nd.lo > 0 || nd.hi < n) ? 1 + (nd.lo > 0 && nd.hi < n && nd.lo < nd.hi) : 0;
        }
    } else {
        buildTree();
        blocks_.resize(nodes_.size());
        visit_.reserve(nodes_.size());
    }
    data_.resize(nodes_.size());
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
    if (nodes_[node].top == 0 && !model_.freeBase) return 0;  // welded to the fixed base
    Vec6 f;
    f.head<3>() = (p - p_[nodes_[node].top]).cross(n);
    f.tail<3>() = n;
    return f.dot(data_[node].P11 * f);
}

void Dca::setAddedInertia(const std::vector<double>& mass, const std::vector<double>& rotational) {
    phiValid_ = false;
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
    phiValid_ = false;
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

void Dca::buildTree() {
    // Top-down split at joints (see dca.h): a subassembly with <= 2 handles at its most balanced
    // joint, one with 3 at the most balanced joint leaving <= 3 handles on either side. Explicit
    // stack, nodes in pre-order (parents first, left subtree before right: leaves in order).
    const int n = model_.dof();
    std::vector<int> pb(n + 1, -1);  // parent body
    std::vector<std::vector<int>> kids(n + 1);
    for (int b = 1; b <= n; ++b) {
        pb[b] = model_.links[b - 1].parent + 1;
        kids[pb[b]].push_back(b);
    }
    // Per body, for the subassembly being split (marked with its stamp): in it, on the split's
    // far side, a handle, and the size and handle count of its subtree within the subassembly.
    std::vector<int> mark(n + 1, 0), far(n + 1, 0), size(n + 1, 0), inside(n + 1, 0);
    std::vector<char> handle(n + 1, 0);
    struct Work {
        std::vector<int> bodies;  // ascending, connected: bodies[0] is the top
        int parent;
        bool left;
    };
    std::vector<Work> stack;
    stack.push_back(Work{std::vector<int>(n + 1), -1, true});
    std::iota(stack.back().bodies.begin(), stack.back().bodies.end(), 0);
    int stamp = 0;
    while (!stack.empty()) {
        const Work w = std::move(stack.back());
        stack.pop_back();
        const std::vector<int>& bs = w.bodies;
        const int id = static_cast<int>(nodes_.size());
        nodes_.push_back(Node{});
        handles_.push_back(Handles{});
        Node& nd = nodes_[id];
        nd.parent = w.parent;
        nd.top = bs[0];
        nd.lo = static_cast<int>(order_.size());
        nd.hi = nd.lo + static_cast<int>(bs.size()) - 1;
        if (w.parent >= 0) (w.left ? nodes_[w.parent].left : nodes_[w.parent].right) = id;
        ++stamp;
        for (int b : bs) mark[b] = stamp;
        Handles& hs = handles_[id];
        for (int b : bs) {
            bool out = b > 0 && mark[pb[b]] != stamp;
            for (int c : kids[b]) out = out || mark[c] != stamp;
            handle[b] = out;
            if (!out) continue;
            if (hs.k == 3) throw std::logic_error("Dca: a subassembly with more than 3 handles");
            hs.h[hs.k++] = b;
        }
        nd.handles = hs.k;
        if (bs.size() == 1) {
            order_.push_back(bs[0]);
            leafOf_[bs[0]] = id;
            continue;
        }
        for (int b : bs) size[b] = 1, inside[b] = handle[b];
        for (std::size_t i = bs.size() - 1; i > 0; --i) size[pb[bs[i]]] += size[bs[i]], inside[pb[bs[i]]] += inside[bs[i]];
        // Cutting joint b-1 (body b from its parent body) leaves b's subtree (with b as a new
        // handle) and the rest (with pb[b]).
        const int total = static_cast<int>(bs.size()), handles = inside[bs[0]];
        int best = -1, bestCost = 0, bestHandles = 0;
        for (std::size_t i = 1; i < bs.size(); ++i) {
            const int b = bs[i];
            const int kFar = inside[b] + !handle[b], kNear = handles - inside[b] + !handle[pb[b]];
            if (kFar > 3 || kNear > 3) continue;
            const int cost = std::max(size[b], total - size[b]);
            if (best < 0 || cost < bestCost || (cost == bestCost && kFar + kNear < bestHandles))
                best = b, bestCost = cost, bestHandles = kFar + kNear;
        }
        if (best < 0) throw std::logic_error("Dca: no joint to split a subassembly at");
        nd.joint = best - 1;
        Work near{{}, id, true}, farSide{{}, id, false};
        for (int b : bs) {
            far[b] = (b == best || (b != bs[0] && far[pb[b]] == stamp)) ? stamp : 0;
            (far[b] == stamp ? farSide : near).bodies.push_back(b);
        }
        stack.push_back(std::move(farSide));
        stack.push_back(std::move(near));  // popped first: the left subtree comes first
    }
    root_ = 0;
    // Where each handle of a joint node comes from.
    auto find = [](const Handles& hs, int b) {
        for (int i = 0; i < hs.k; ++i)
            if (hs.h[i] == b) return i;
        return -1;
    };
    for (std::size_t i = 0; i < nodes_.size(); ++i) {
        const Node& nd = nodes_[i];
        if (nd.leaf()) continue;
        Handles& hs = handles_[i];
        const Handles &ha = handles_[nd.left], &hb = handles_[nd.right];
        hs.iu = find(ha, pb[nd.joint + 1]);
        hs.iw = find(hb, nd.joint + 1);
        for (int k = 0; k < hs.k; ++k) {
            const int a = find(ha, hs.h[k]);
            hs.src[k] = a >= 0 ? a : -1 - find(hb, hs.h[k]);
        }
    }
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
    phiValid_ = false;
    // Body 0 (the base) sits at the base frame's origin J(-1); identity and at rest when fixed.
    v_[0] = baseTwist;
    p_[0] = basePose.translation();
    R_[0] = basePose.linear();
    for (int i = 0; i < n; ++i) {
        const Link& l = model_.links[i];
        const int pb = l.parent + 1;             // parent body (topological order: done already)
        const Eigen::Matrix3d& Rp = R_[pb];      // its world rotation
        const Eigen::Vector3d& pp = p_[pb];      // its world point
        const Eigen::Vector3d t = l.joint == JointType::Revolute ? l.offset : Eigen::Vector3d(l.offset + l.axis * q[i]);
        const Eigen::Vector3d d = Rp * t;  // J(i) - J(parent), exact in local terms
        const Eigen::Vector3d z = Rp * l.axis;
        if (l.joint == JointType::Revolute && !(qTurn_[i] == q[i])) {  // locked joints keep theirs
            turn_[i] = Eigen::AngleAxisd(q[i], l.axis).toRotationMatrix();
            if (l.rotated) turn_[i] = turn_[i] * l.rest;
            qTurn_[i] = q[i];
        }
        const Eigen::Matrix3d R = l.joint == JointType::Revolute ? Eigen::Matrix3d(Rp * turn_[i])
                                  : l.rotated                    ? Eigen::Matrix3d(Rp * l.rest)
                                                                 : Rp;
        const Eigen::Vector3d p = pp + d;
        d_[i] = d;  // lever from the parent body's point to J(i) (on a chain: body i = link i-1)
        p_[i + 1] = p;
        R_[i + 1] = R;
        if (l.joint == JointType::Revolute)
            S_[i] << z, Eigen::Vector3d::Zero();
        else
            S_[i] << Eigen::Vector3d::Zero(), z;
        com_[i + 1] = p + R * l.com;
        v_[i + 1] = spatial::shiftMotion(v_[pb], d) + S_[i] * qdot[i];
        // v x (S qdot), the velocity-product bias of joint i
        const Vec6 s = S_[i] * qdot[i];
        const Vec6& v = v_[i + 1];
        c_[i].head<3>() = v.head<3>().cross(s.head<3>());
        c_[i].tail<3>() = v.head<3>().cross(s.tail<3>()) + v.tail<3>().cross(s.head<3>());
    }
    d_[n].setZero();  // chain: the last body's second handle point is its own joint point
    if (model_.freeBase) com_[0] = p_[0] + R_[0] * model_.baseCom;
    lastQ_ = q;
    lastBasePose_ = basePose;
}

bool Dca::cacheValid(int node, const Eigen::VectorXd& q) const {
    const Node& nd = nodes_[node];
    const Cache& k = cache_[node];
    if (!k.valid) return false;
    std::size_t i = 0;  // the joints inside: b-1 for each body b but the top
    for (int pos = nd.lo; pos <= nd.hi; ++pos)
        if (order_[pos] != nd.top && k.q[i++] != q[order_[pos] - 1]) return false;
    return true;
}

void Dca::buildCache(int node, const Eigen::VectorXd& q) {
    // Composite inertia of the rigid subassembly at its top body's point (J(lo-1) on a chain), in
    // that body's frame (constant while its joints stay locked), and on a chain the lever from
    // J(lo-1) to J(hi) in that frame.
    const Node& nd = nodes_[node];
    Cache& k = cache_[node];
    const Eigen::Matrix3d Rt = R_[nd.top].transpose();
    const Eigen::Vector3d& p1 = p_[nd.top];
    Mat6 Ic = Mat6::Zero();
    k.q.clear();
    for (int pos = nd.lo; pos <= nd.hi; ++pos) {  // b = 0 (a free base) included
        const int b = order_[pos];
        const Eigen::Matrix3d Rl = Rt * R_[b];  // body b in the top body's frame
        Ic += spatial::inertia(bodyMass(b), Rt * (com_[b] - p1), Rl * bodyInertia(b) * Rl.transpose());
        if (b != nd.top) k.q.push_back(q[b - 1]);
    }
    k.I = Ic;
    k.Iinv = spatial::inverseSpd(Ic);
    if (serial_) k.lever = Rt * (p_[nd.hi] + d_[nd.hi] - p1);
    k.valid = true;
}


void Dca::addPieceForces(int node, Vec6& f) const {
    if (!fext_) return;
    const Node& nd = nodes_[node];
    if (nd.leaf()) {
        f += (*fext_)[nd.top];
        return;
    }
    const Eigen::Vector3d& p1 = p_[nd.top];
    for (int pos = nd.lo; pos <= nd.hi; ++pos) {  // each body's force moved to p1
        const int b = order_[pos];
        const Vec6& fb = (*fext_)[b];
        f.head<3>() += fb.head<3>() + (p_[b] - p1).cross(fb.tail<3>());
        f.tail<3>() += fb.tail<3>();
    }
}

void Dca::rigidBody(int node, bool biasOnly) {
    const Node& nd = nodes_[node];
    Data& d = data_[node];
    if (nd.top == 0 && !model_.freeBase) {  // contains the fixed base: immovable
        if (biasOnly) return;  // all zero already
        d.P11.setZero();
        d.P12.setZero();
        d.P21.setZero();
        d.P22.setZero();
        d.b1.setZero();
        d.b2.setZero();
        if (!serial_) {
            Blocks& t = blocks_[node];
            for (int i = 0; i < handles_[node].k; ++i) {
                t.b[i].setZero();
                for (int l = 0; l < handles_[node].k; ++l) t.P[3 * i + l].setZero();
            }
        }
        return;
    }
    if (biasOnly) {  // impulse pass (no velocity, no gravity): b1 = Phi f, f the forces moved to the top body's point
        Vec6 f = Vec6::Zero();
        addPieceForces(node, f);
        d.b1 = d.P11 * f;
    } else if (nd.leaf()) {
        const int b = nd.top;  // a link, or a free base (the leaf's only body)
        const double mass = bodyMass(b);
        const Eigen::Vector3d c = com_[b] - p_[b];
        const Eigen::Matrix3d Ic = R_[b] * bodyInertia(b) * R_[b].transpose();
        const Mat6 I = spatial::inertia(mass, c, Ic);
        Vec6 f = -(spatial::crf(v_[b]) * (I * v_[b]));
        addPieceForces(node, f);
        if (addedMass_[b] > 0 || addedRot_[b] > 0) {  // implicit damping: the body weighs more
            d.P11 = spatial::inverseInertia(mass + addedMass_[b], c, Ic + addedRot_[b] * Eigen::Matrix3d::Identity());
            d.b1 = d.P11 * (f + I * ag_);
        } else {
            d.P11 = spatial::inverseInertia(mass, c, Ic);
            d.b1 = ag_ + d.P11 * f;
        }
    } else {  // rigidified subassembly: composite body moving with v of its top body, at its point
        if (!cacheValid(node, *q_)) buildCache(node, *q_);
        const Cache& k = cache_[node];
        const Eigen::Matrix3d& R = R_[nd.top];
        const Mat6 Ic = spatial::rotated(k.I, R);
        const Vec6& v = v_[nd.top];
        Vec6 f = -(spatial::crf(v) * (Ic * v));
        addPieceForces(node, f);
        const Eigen::Vector3d& p1 = p_[nd.top];
        Mat6 added = Mat6::Zero();
        bool anyAdded = false;
        if (anyAdded_)
            for (int pos = nd.lo; pos <= nd.hi; ++pos)
                if (const int b = order_[pos]; addedMass_[b] > 0 || addedRot_[b] > 0) {
                    added += spatial::inertia(addedMass_[b], com_[b] - p1, addedRot_[b] * Eigen::Matrix3d::Identity());
                    anyAdded = true;
                }
        if (anyAdded) {
            d.P11 = spatial::inverseSpd(Ic + added);
            d.b1 = d.P11 * (f + Ic * ag_);
        } else {
            d.P11 = spatial::rotated(k.Iinv, R);
            d.b1 = ag_ + d.P11 * f;
        }
    }
    if (!serial_) {  // each handle at its body's point: P11, b1 moved from the top body's point
        const Handles& hs = handles_[node];
        Blocks& t = blocks_[node];
        Mat6 rows[3];
        Eigen::Vector3d arm[3];
        for (int i = 0; i < hs.k; ++i) {
            arm[i] = p_[hs.h[i]] - p_[nd.top];
            t.b[i] = hs.h[i] == nd.top ? d.b1 : spatial::shiftMotion(d.b1, arm[i]);
            if (!biasOnly) rows[i] = hs.h[i] == nd.top ? d.P11 : spatial::shiftMotionRows(d.P11, arm[i]);
        }
        if (biasOnly) return;
        for (int i = 0; i < hs.k; ++i)
            for (int l = 0; l < hs.k; ++l)
                t.P[3 * i + l] = hs.h[l] == nd.top ? rows[i] : spatial::shiftForceCols(rows[i], arm[l]);
        return;
    }
    // Second handle at J(hi): lever from J(lo-1) (a rigid piece's, cached in its top body's frame).
    const Eigen::Vector3d lever = nd.leaf() ? d_[nd.hi] : Eigen::Vector3d(R_[nd.top] * cache_[node].lever);
    d.b2 = spatial::shiftMotion(d.b1, lever);
    if (biasOnly) return;
    d.P12 = spatial::shiftForceCols(d.P11, lever);
    d.P21 = spatial::shiftMotionRows(d.P11, lever);
    d.P22 = spatial::shiftMotionRows(d.P12, lever);
}

void Dca::up(int node, const Eigen::VectorXd& tau, const std::vector<char>& rigid, bool biasOnly) {
    const Node& nd = nodes_[node];
    if (nd.leaf() || (!rigid.empty() && rigid[node])) {
        rigidBody(node, biasOnly);
        return;
    }
    up(nd.left, tau, rigid, biasOnly);
    up(nd.right, tau, rigid, biasOnly);
    const Data& A = data_[nd.left];
    const Data& B = data_[nd.right];
    Data& d = data_[node];
    const int j = nd.joint;
    // Everything at J(j): A's handle 2 and B's handle 1 share that point.
    // Joint force f on B (and -f on A) with S^T f = tau and a_B1 - a_A2 = S qddot + c:
    // W f + r = S qddot, r = Phi^B_12 f2 - Phi^A_21 f1 + beta, so with D = S^T W^-1 S
    // qddot = D^-1 (tau + S^T W^-1 r), f = W^-1 S D^-1 tau - K r.
    // biasOnly: K, W^-1 S, D^-1 and the Phi blocks are kept from the last full pass.
    if (!biasOnly) {
        const Vec6& S = S_[j];
        const Mat6 Wi = spatial::inverseSpd(A.P22 + B.P11);
        d.WiS = Wi * S;
        d.Dinv = 1.0 / (S.dot(d.WiS) + armature_[j]);
        d.K = Wi - d.Dinv * d.WiS * d.WiS.transpose();  // = T (T^T W T)^-1 T^T, T spanning S's complement
    }
    d.beta = B.b1 - A.b2 - c_[j];
    // f = K Phi^A_21 f1 - K Phi^B_12 f2 + g
    d.g = d.WiS * (d.Dinv * tau[j]) - d.K * d.beta;
    if (!biasOnly) {
        const Mat6 KA = d.K * A.P21, KB = d.K * B.P12;
        d.P11 = A.P11 - A.P12 * KA;
        d.P12 = A.P12 * KB;
        d.P21 = B.P21 * KA;
        d.P22 = B.P22 - B.P21 * KB;
    }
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

void Dca::upTree(const Eigen::VectorXd& tau, const std::vector<char>& rigid, bool biasOnly) {
    // The visited nodes breadth first (parents first), then bottom-up.
    visit_.assign(1, root_);
    for (std::size_t i = 0; i < visit_.size(); ++i)
        if (!stops(visit_[i], rigid)) {
            visit_.push_back(nodes_[visit_[i]].left);
            visit_.push_back(nodes_[visit_[i]].right);
        }
    for (auto it = visit_.rbegin(); it != visit_.rend(); ++it) {
        const int node = *it;
        if (stops(node, rigid)) {
            rigidBody(node, biasOnly);
            continue;
        }
        const Node& nd = nodes_[node];
        const Blocks& A = blocks_[nd.left];
        const Blocks& B = blocks_[nd.right];
        Blocks& C = blocks_[node];
        Data& d = data_[node];
        joinTreeJoint(node, tau, A.P, A.b, B.P, B.b, d.K, d.WiS, d.g, d.beta, d.Dinv, C.P, C.b, C.Q, biasOnly);
    }
}

void Dca::joinTreeJoint(int node, const Eigen::VectorXd& tau, const Mat6* PA, const Vec6* bA, const Mat6* PB,
                        const Vec6* bB, Mat6& K, Vec6& WiS, Vec6& g, Vec6& beta, double& Dinv, Mat6* PC, Vec6* bC,
                        Mat6* Qkept, bool biasOnly) const {
    const Handles& hs = handles_[node];
    const int j = nodes_[node].joint, iu = hs.iu, iw = hs.iw;
    const Vec6& S = S_[j];
    const Eigen::Vector3d& L = d_[j];  // from u's point to J(j) = w's point
    // At J(j), as on a chain (up()): joint force f on B at w, -f on A at J(j) (moved to u).
    // W f + r = S qddot with r = sum_B Phi^B_wy f_y - X_L sum_A Phi^A_ux f_x + beta.
    if (!biasOnly) {
        const Mat6 W = PB[3 * iw + iw] + spatial::shiftMotionRows(spatial::shiftForceCols(PA[3 * iu + iu], L), L);
        const Mat6 Wi = spatial::inverseSpd(W);
        WiS = Wi * S;
        Dinv = 1.0 / (S.dot(WiS) + armature_[j]);
        K = Wi - Dinv * WiS * WiS.transpose();
    }
    beta = bB[iw] - spatial::shiftMotion(bA[iu], L) - c_[j];
    g = WiS * (Dinv * tau[j]) - K * beta;
    // Handle i's coupling Q_i to the joint (its acceleration takes s_i Q_i f, and f takes
    // -s_i K Q_i^T f_i): s = -1, Q = Phi^A_iu X_L^T on A's side; s = +1, Q = Phi^B_iw on B's.
    Mat6 Q[3], KQt[3];
    int from[3];  // index in that child's handles
    bool onA[3];
    for (int i = 0; i < hs.k; ++i) {
        const int src = hs.src[i];
        onA[i] = src >= 0;
        from[i] = onA[i] ? src : -1 - src;
        if (biasOnly) {
            Q[i] = Qkept[i];
            continue;
        }
        Q[i] = onA[i] ? spatial::shiftForceCols(PA[3 * src + iu], L) : PB[3 * from[i] + iw];
        KQt[i] = K * Q[i].transpose();
    }
    for (int i = 0; i < hs.k; ++i) {
        const double si = onA[i] ? -1.0 : 1.0;
        bC[i] = (onA[i] ? bA : bB)[from[i]] + si * (Q[i] * g);
        if (biasOnly) continue;
        const Mat6* P = onA[i] ? PA : PB;
        for (int l = i; l < hs.k; ++l) {
            Mat6 M = Q[i] * KQt[l];  // enters with the sign -s_i s_l
            if (onA[l] == onA[i]) M = P[3 * from[i] + from[l]] - M;
            PC[3 * i + l] = M;
            if (l != i) PC[3 * l + i] = M.transpose();
        }
        if (Qkept) Qkept[i] = Q[i];
    }
}

void Dca::downTree(const Eigen::VectorXd& tau, const std::vector<char>& rigid, Eigen::VectorXd& qddot) {
    // Top-down over upTree()'s nodes; the root has no handles (nothing outside it).
    for (const int node : visit_) {
        const Node& nd = nodes_[node];
        const Handles& hs = handles_[node];
        const Blocks& C = blocks_[node];
        if (stops(node, rigid)) {
            if (model_.freeBase && nd.top == 0) {  // the piece holding the base: its acceleration
                Vec6 f = Vec6::Zero();
                for (int i = 0; i < hs.k; ++i) f += spatial::shiftForce(C.f[i], p_[hs.h[i]] - p_[0]);
                baseAcc_ = data_[node].P11 * f + data_[node].b1;
            }
            continue;
        }
        Blocks& A = blocks_[nd.left];
        Blocks& B = blocks_[nd.right];
        const Data& d = data_[node];
        const int j = nd.joint, iu = hs.iu, iw = hs.iw;
        const Eigen::Vector3d& L = d_[j];
        Vec6 sA = Vec6::Zero(), sB = Vec6::Zero();
        for (int i = 0; i < hs.k; ++i) {
            if (hs.src[i] >= 0) sA += A.P[3 * iu + hs.src[i]] * C.f[i];
            else sB += B.P[3 * iw + (-1 - hs.src[i])] * C.f[i];
        }
        const Vec6 aJ = spatial::shiftMotion(sA, L);
        const Vec6 r = sB - aJ + d.beta;
        qddot[j] = d.Dinv * (tau[j] + d.WiS.dot(r));
        const Vec6 f = d.K * (aJ - sB) + d.g;
        for (int i = 0; i < handles_[nd.left].k; ++i) A.f[i].setZero();
        for (int i = 0; i < handles_[nd.right].k; ++i) B.f[i].setZero();
        for (int i = 0; i < hs.k; ++i) (hs.src[i] >= 0 ? A.f[hs.src[i]] : B.f[-1 - hs.src[i]]) = C.f[i];
        A.f[iu] -= spatial::shiftForce(f, L);
        B.f[iw] += f;
    }
}

void Dca::solve(const Eigen::VectorXd& tau, const std::vector<char>& rigid, Eigen::VectorXd& qddot, bool biasOnly) {
    if (serial_) {
        up(root_, tau, rigid, biasOnly);
        down(root_, Vec6::Zero(), Vec6::Zero(), tau, rigid, qddot);
    } else {
        baseAcc_.setZero();
        upTree(tau, rigid, biasOnly);
        downTree(tau, rigid, qddot);
    }
    if (!biasOnly) {
        phiValid_ = true;
        phiRigid_ = rigid;
    }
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
    // Chain: the root's handle 1 is body 0, and no force acts on the root; tree: from downTree().
    baseAcc = serial_ ? data_[root_].b1 : baseAcc_;
}

void Dca::pass(const Eigen::Isometry3d& basePose, const Vec6& baseTwist, const Eigen::VectorXd& q,
               const Eigen::VectorXd& qdot, const Eigen::VectorXd& tau, const std::vector<char>& rigid,
               const std::vector<Vec6>* fext, Eigen::VectorXd& qddot) {
    qddot.setZero(model_.dof());
    if (model_.dof() == 0 && !model_.freeBase) return;  // a free base alone still moves
    fext_ = fext;
    q_ = &q;
    kinematics(basePose, baseTwist, q, qdot);
    solve(tau, rigid, qddot);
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
    dTwist = serial_ ? data_[root_].b1 : baseAcc_;  // as baseAcc in forwardDynamics, impulses for forces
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
    // At the configuration and rigid flags of the last full solve only the bias terms change
    // (the contact sweeps: one impulse pass each at the step's q).
    solve(zeros_, rigid, dqdot, same && phiValid_ && phiRigid_ == rigid);
    fext_ = nullptr;
    ag_ = ag;
}

void Dca::lockedRates(const Eigen::VectorXd& q, const Eigen::VectorXd& qdot, const std::vector<char>& rigid,
                      Eigen::VectorXd& qdotOut) {
    requireBase(false);
    lockPass(Eigen::Isometry3d::Identity(), Vec6::Zero(), q, qdot, rigid, qdotOut);
}

void Dca::lockedRates(const BaseState& base, const Eigen::VectorXd& q, const Eigen::VectorXd& qdot,
                      const std::vector<char>& rigid, Eigen::VectorXd& qdotOut, Vec6& twistOut) {
    requireBase(true);
    lockPass(base.pose, base.twist, q, qdot, rigid, qdotOut);
    twistOut = serial_ ? data_[root_].b1 : baseAcc_;
}

void Dca::lockPass(const Eigen::Isometry3d& basePose, const Vec6& baseTwist, const Eigen::VectorXd& q,
                   const Eigen::VectorXd& qdot, const std::vector<char>& rigid, Eigen::VectorXd& qdotOut) {
    const int n = model_.dof();
    qdotOut.setZero(n);
    if (n == 0 && !model_.freeBase) return;
    kinematics(basePose, baseTwist, q, qdot);
    // (M qdot)_A as impulses: each body's momentum (its inertia as the solve sees it, added
    // inertia included) at its point, and the armature's a_j qdot_j as joint impulses.
    momentum_.resize(std::size_t(n + 1));
    momentum_[0].setZero();
    for (int b = model_.freeBase ? 0 : 1; b <= n; ++b) {  // at the body's point: [Ic w + c x L; L], L = m v_com
        const Eigen::Vector3d w = v_[b].head<3>(), c = com_[b] - p_[b];
        const Eigen::Vector3d L = (bodyMass(b) + addedMass_[b]) * (v_[b].tail<3>() + w.cross(c));
        momentum_[b].head<3>() = R_[b] * (bodyInertia(b) * (R_[b].transpose() * w)) + addedRot_[b] * w + c.cross(L);
        momentum_[b].tail<3>() = L;
    }
    lockTau_ = armature_.cwiseProduct(qdot);
    // Then the hybrid body at rest takes them: no velocity or gravity terms.
    for (auto& v : v_) v.setZero();
    for (auto& c : c_) c.setZero();
    const Vec6 ag = ag_;
    ag_.setZero();
    fext_ = &momentum_;
    q_ = &q;
    solve(lockTau_, rigid, qdotOut);
    fext_ = nullptr;
    ag_ = ag;
}

}  // namespace protoplan::plugins::dynamics_articulated
