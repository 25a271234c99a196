// Force-based motion metrics on the DCA assembly tree (Redon, Galoppo & Lin 2005); the formulas
// and the refresh rules are in adaptive.h. Kept apart from dca.cpp: nothing here touches the
// data of the forward and impulse passes (data_, blocks_, cache_), so their results are unchanged.
#include "dca.h"

#include <Eigen/Cholesky>

#include <algorithm>
#include <stdexcept>

namespace protoplan::plugins::dynamics_articulated {

using spatial::Mat6;
using spatial::Vec6;

namespace {
// X_L^T: a force at J(j) = u's point + L moved to u's point (spatial::shiftForce as a matrix).
Mat6 forceShift(const Eigen::Vector3d& L) {
    Mat6 X = Mat6::Identity();
    X.topRightCorner<3, 3>() = spatial::skew(L);
    return X;
}
}  // namespace

void Dca::artLeaf(int node) {
    rigidBody(node);  // a leaf's P, b from the state (fext_ set by prepareMetrics)
    Art& a = art_[node];
    if (serial_) {
        const Data& d = data_[node];
        a.k = 2;
        a.P[0] = d.P11, a.P[1] = d.P12, a.P[3] = d.P21, a.P[4] = d.P22;
        a.b[0] = d.b1, a.b[1] = d.b2;
    } else {
        const Blocks& t = blocks_[node];
        a.k = handles_[node].k;
        for (int i = 0; i < a.k; ++i) {
            a.b[i] = t.b[i];
            for (int l = 0; l < a.k; ++l) a.P[3 * i + l] = t.P[3 * i + l];
        }
    }
    a.Psi.setZero(6 * a.k, 6 * a.k);
    a.phi.setZero(6 * a.k);
    a.alpha = 0;
    a.psi = true;
    a.R0 = R_[nodes_[node].top];
    a.viewStamp = metricStamp_;
}

void Dca::artJoint(int node, const Eigen::VectorXd& tau) {
    // The unreduced combination of the children, as up() / upTree() do it (same formulas).
    const Node& nd = nodes_[node];
    artView(nd.left);
    artView(nd.right);
    const Art& A = art_[nd.left];
    const Art& B = art_[nd.right];
    Art& C = art_[node];
    const int j = nd.joint;
    const Vec6& S = S_[j];
    if (serial_) {
        C.k = 2;
        const Mat6 W = A.P[4] + B.P[0];
        const Mat6 Wi = spatial::inverseSpd(W);
        C.beta = B.b[0] - A.b[1] - c_[j];
        C.WiS = Wi * S;
        C.Dinv = 1.0 / (S.dot(C.WiS) + armature_[j]);
        C.K = Wi - C.Dinv * C.WiS * C.WiS.transpose();
        C.g = C.WiS * (C.Dinv * tau[j]) - C.K * C.beta;
        const Mat6 KA = C.K * A.P[3], KB = C.K * B.P[1];
        C.P[0] = A.P[0] - A.P[1] * KA;
        C.P[1] = A.P[1] * KB;
        C.P[3] = B.P[3] * KA;
        C.P[4] = B.P[4] - B.P[3] * KB;
        C.b[0] = A.b[0] - A.P[1] * C.g;
        C.b[1] = B.b[1] + B.P[3] * C.g;
    } else {
        C.k = handles_[node].k;
        joinTreeJoint(node, tau, A.P, A.b, B.P, B.b, C.K, C.WiS, C.g, C.beta, C.Dinv, C.P, C.b);
    }
    C.w0 = C.Dinv * (tau[j] + C.WiS.dot(C.beta));
    C.psi = false;
    C.R0 = R_[nd.top];
    C.viewStamp = metricStamp_;
}

void Dca::artView(int node) {
    Art& a = art_[node];
    if (a.viewStamp == metricStamp_) return;
    a.viewStamp = metricStamp_;
    const Eigen::Matrix3d& R = R_[nodes_[node].top];
    if (R == a.R0) return;
    // The subtree moved rigidly since: every quantity sits at a body point on world axes, so a
    // rotation Q of the whole subtree rotates each 3-block. b = ag + (co-rotating part).
    const Eigen::Matrix3d Q = R * a.R0.transpose();
    const Eigen::Vector3d g = ag_.tail<3>();
    for (int i = 0; i < a.k; ++i) {
        a.b[i].head<3>() = Q * a.b[i].head<3>();
        a.b[i].tail<3>() = g + Q * (a.b[i].tail<3>() - g);
        for (int l = 0; l < a.k; ++l) a.P[3 * i + l] = spatial::rotated(a.P[3 * i + l], Q);
    }
    if (!nodes_[node].leaf()) {
        a.K = spatial::rotated(a.K, Q);
        a.WiS = spatial::rotated(a.WiS, Q);
        a.g = spatial::rotated(a.g, Q);
        a.beta = spatial::rotated(a.beta, Q);
    }
    if (a.psi && !nodes_[node].leaf()) {
        const int m = 2 * a.k;  // 3-blocks
        for (int r = 0; r < m; ++r) {
            a.phi.segment<3>(3 * r) = Q * a.phi.segment<3>(3 * r);
            for (int c = 0; c < m; ++c) a.Psi.block<3, 3>(3 * r, 3 * c) = Q * a.Psi.block<3, 3>(3 * r, 3 * c) * Q.transpose();
        }
    }
    a.R0 = R;
}

Dca::YMat Dca::artY(int node) {
    const Node& nd = nodes_[node];
    artView(nd.left);
    artView(nd.right);
    const Art& A = art_[nd.left];
    const Art& B = art_[nd.right];
    YMat Y(6, 6 * art_[node].k);
    if (serial_) {
        Y.leftCols<6>() = A.P[3];
        Y.rightCols<6>() = -B.P[1];
        return Y;
    }
    const Handles& hs = handles_[node];
    const Eigen::Vector3d& L = d_[nd.joint];
    for (int i = 0; i < hs.k; ++i) {
        const int src = hs.src[i];
        if (src >= 0) Y.middleCols<6>(6 * i) = spatial::shiftMotionRows(A.P[3 * hs.iu + src], L);
        else Y.middleCols<6>(6 * i) = -B.P[3 * hs.iw + (-1 - src)];
    }
    return Y;
}

void Dca::artDescend(int node) {
    // Down step: joint force f = K Y F + g on B at w (-f on A, moved to u), qddot = w0 - Dinv S^T W^-1 Y F.
    artView(node);
    const Node& nd = nodes_[node];
    Art& C = art_[node];
    const YMat Y = artY(node);
    const Vec6 y = Y * C.F;
    C.qdd = C.w0 - C.Dinv * C.WiS.dot(y);
    const Vec6 f = C.K * y + C.g;
    Art& A = art_[nd.left];
    Art& B = art_[nd.right];
    A.F.setZero(6 * A.k);
    B.F.setZero(6 * B.k);
    if (serial_) {
        A.F.head<6>() = C.F.head<6>();
        A.F.tail<6>() = -f;
        B.F.head<6>() = f;
        B.F.tail<6>() = C.F.tail<6>();
    } else {
        const Handles& hs = handles_[node];
        for (int i = 0; i < hs.k; ++i) {
            const int src = hs.src[i];
            if (src >= 0) A.F.segment<6>(6 * src) = C.F.segment<6>(6 * i);
            else B.F.segment<6>(6 * (-1 - src)) = C.F.segment<6>(6 * i);
        }
        A.F.segment<6>(6 * hs.iu) -= spatial::shiftForce(f, d_[nd.joint]);
        B.F.segment<6>(6 * hs.iw) += f;
    }
    A.fStamp = B.fStamp = metricStamp_;
}

void Dca::artEnsureForce(int node) {
    std::vector<int> path;
    for (int x = node; art_[x].fStamp != metricStamp_; x = nodes_[x].parent) path.push_back(nodes_[x].parent);
    for (auto it = path.rbegin(); it != path.rend(); ++it) artDescend(*it);
}

void Dca::artMaps(int node, const YMat& Y, HMat& TA, HVec& tA, HMat& TB, HVec& tB) const {
    // Children's handle forces F_A = TA F + tA, F_B = TB F + tB (the down step as affine maps).
    const Node& nd = nodes_[node];
    const Art& C = art_[node];
    const int k = C.k, kA = art_[nd.left].k, kB = art_[nd.right].k;
    const YMat KY = C.K * Y;
    TA.setZero(6 * kA, 6 * k);
    TB.setZero(6 * kB, 6 * k);
    tA.setZero(6 * kA);
    tB.setZero(6 * kB);
    if (serial_) {
        TA.topLeftCorner<6, 6>().setIdentity();
        TA.bottomRows<6>() = -KY;
        tA.tail<6>() = -C.g;
        TB.topRows<6>() = KY;
        TB.bottomRightCorner<6, 6>().setIdentity();
        tB.head<6>() = C.g;
        return;
    }
    const Handles& hs = handles_[node];
    for (int i = 0; i < hs.k; ++i) {
        const int src = hs.src[i];
        if (src >= 0) TA.block<6, 6>(6 * src, 6 * i).setIdentity();
        else TB.block<6, 6>(6 * (-1 - src), 6 * i).setIdentity();
    }
    const Mat6 X = forceShift(d_[nd.joint]);
    TA.middleRows<6>(6 * hs.iu) -= X * KY;
    tA.segment<6>(6 * hs.iu) = -(X * C.g);
    TB.middleRows<6>(6 * hs.iw) += KY;
    tB.segment<6>(6 * hs.iw) = C.g;
}

void Dca::artEnsurePsi(int node) {
    // Post-order over the clean nodes below without Psi (all their descendants are clean too).
    std::vector<std::pair<int, bool>> stack{{node, false}};
    HMat TA, TB;
    HVec tA, tB;
    while (!stack.empty()) {
        auto [x, expanded] = stack.back();
        stack.pop_back();
        if (nodes_[x].leaf() || art_[x].psi) continue;
        if (!expanded) {
            stack.push_back({x, true});
            stack.push_back({nodes_[x].left, false});
            stack.push_back({nodes_[x].right, false});
            continue;
        }
        artView(x);
        const Node& nd = nodes_[x];
        const YMat Y = artY(x);
        Art& C = art_[x];
        artMaps(x, Y, TA, tA, TB, tB);
        const HVec u = -C.Dinv * (Y.transpose() * C.WiS);
        C.Psi = u * u.transpose();
        C.phi = C.w0 * u;
        C.alpha = C.w0 * C.w0;
        for (int side = 0; side < 2; ++side) {
            const int ch = side == 0 ? nd.left : nd.right;
            if (nodes_[ch].leaf()) continue;
            const Art& D = art_[ch];
            const HMat& T = side == 0 ? TA : TB;
            const HVec& t = side == 0 ? tA : tB;
            const HMat PT = D.Psi * T;
            const HVec Pt = D.Psi * t;
            C.Psi.noalias() += T.transpose() * PT;
            C.phi.noalias() += T.transpose() * (Pt + D.phi);
            C.alpha += t.dot(Pt) + 2 * D.phi.dot(t) + D.alpha;
        }
        C.Psi = 0.5 * (C.Psi + C.Psi.transpose()).eval();
        C.psi = true;
        ++metricEvaluated_;
    }
}

double Dca::artEval(int node) const {
    const Art& a = art_[node];
    return a.F.dot(a.Psi * a.F) + 2 * a.phi.dot(a.F) + a.alpha;
}

double Dca::accelerationMetric(int node) {
    if (nodes_[node].leaf()) return 0;
    Art& a = art_[node];
    if (a.aStamp == metricStamp_) return a.A;
    artEnsureForce(node);
    artEnsurePsi(node);
    artView(node);
    a.A = std::max(0.0, artEval(node));  // a sum of squares (rounding can take it below 0)
    a.V = 0;  // a clean node holds no moving joint
    a.aStamp = metricStamp_;
    ++metricEvaluated_;
    return a.A;
}

double Dca::velocityMetric(int node) const {
    return nodes_[node].leaf() || dirty_.empty() || !dirty_[node] ? 0.0 : art_[node].V;
}

void Dca::prepareMetrics(const BaseState* base, const Eigen::VectorXd& q, const Eigen::VectorXd& qdot,
                         const Eigen::VectorXd& tau, const std::vector<Vec6>* fext, MetricRefresh refresh) {
    phiValid_ = false;  // artLeaf writes the leaves' data_
    requireBase(base != nullptr);
    const int n = model_.dof();
    if (fext && fext->size() != std::size_t(n + 1))
        throw std::invalid_argument("Dca: fext needs one entry per body (links + 1)");
    const std::size_t nn = nodes_.size();
    bool all = art_.empty() || marm_.size() != armature_.size() || marm_ != armature_;
    if (art_.empty()) {
        art_.resize(nn);
        dirty_.assign(nn, 0);
        jointNode_.assign(n, -1);
        for (std::size_t i = 0; i < nn; ++i)
            if (!nodes_[i].leaf()) jointNode_[nodes_[i].joint] = int(i);
        mfext_.assign(n + 1, Vec6::Zero());
        mv_.assign(n + 1, Vec6::Zero());
        mR_.assign(n + 1, Eigen::Matrix3d::Identity());
        mAddM_.assign(n + 1, 0.0), mAddR_.assign(n + 1, 0.0);
    }
    ++metricStamp_;
    metricRecomputed_ = metricEvaluated_ = 0;
    if (n == 0 && !model_.freeBase) return;
    fext_ = fext;
    q_ = &q;
    kinematics(base ? base->pose : Eigen::Isometry3d::Identity(), base ? base->twist : Vec6::Zero(), q, qdot);
    // Dirty nodes: ancestors (inclusive) of whatever changed (adaptive.h, "Refresh").
    std::fill(dirty_.begin(), dirty_.end(), 0);
    dirtyList_.clear();
    auto mark = [&](int x) {
        for (; x >= 0 && !dirty_[x]; x = nodes_[x].parent) dirty_[x] = 1, dirtyList_.push_back(x);
    };
    if (all || mq_.size() != q.size()) {
        for (std::size_t i = 0; i < nn; ++i) mark(int(i));
    } else {
        for (int j = 0; j < n; ++j)
            if (q[j] != mq_[j] || qdot[j] != 0 || qdot[j] != mqd_[j] || tau[j] != mtau_[j]) {
                mark(jointNode_[j]);
                // A chain's leaf j carries its second handle at J(j): a prismatic q_j moves it.
                if (serial_ && q[j] != mq_[j]) mark(leafOf_[j]);
            }
        for (int b = model_.freeBase ? 0 : 1; b <= n; ++b) {
            const Vec6 fb = fext ? (*fext)[b] : Vec6::Zero();
            const bool loaded = !fb.isZero(0) || addedMass_[b] > 0 || addedRot_[b] > 0;
            bool changed = fb != mfext_[b] || addedMass_[b] != mAddM_[b] || addedRot_[b] != mAddR_[b];
            const bool rotated = R_[b] != mR_[b];
            if (refresh == MetricRefresh::Changed) changed = changed || rotated || v_[b] != mv_[b];
            else changed = changed || (rotated && loaded);
            if (changed) mark(leafOf_[b]);
        }
    }
    mq_ = q, mqd_ = qdot, mtau_ = tau, marm_ = armature_;
    for (int b = 0; b <= n; ++b) {
        mfext_[b] = fext ? (*fext)[b] : Vec6::Zero();
        mv_[b] = v_[b];
        mR_[b] = R_[b];
        mAddM_[b] = addedMass_[b], mAddR_[b] = addedRot_[b];
    }
    // Bottom-up over the dirty nodes (children after parents in nodes()).
    std::sort(dirtyList_.begin(), dirtyList_.end());
    for (auto it = dirtyList_.rbegin(); it != dirtyList_.rend(); ++it) {
        if (nodes_[*it].leaf()) artLeaf(*it);
        else artJoint(*it, tau);
    }
    metricRecomputed_ = int(dirtyList_.size());
    fext_ = nullptr;
    // Top-down over them: no force on the root's handles.
    Art& r = art_[root_];
    r.F.setZero(6 * r.k);
    r.fStamp = metricStamp_;
    for (int x : dirtyList_)
        if (!nodes_[x].leaf()) artDescend(x);
    // Their metrics: exact qddot^2 here plus the quadratic forms of the clean nodes below.
    for (auto it = dirtyList_.rbegin(); it != dirtyList_.rend(); ++it) {
        const int x = *it;
        const Node& nd = nodes_[x];
        Art& a = art_[x];
        a.aStamp = metricStamp_;
        if (nd.leaf()) {
            a.A = a.V = 0;
            continue;
        }
        a.A = a.qdd * a.qdd;
        a.V = qdot[nd.joint] * qdot[nd.joint];
        for (int ch : {nd.left, nd.right}) {
            if (nodes_[ch].leaf()) continue;
            a.A += dirty_[ch] ? art_[ch].A : accelerationMetric(ch);
            if (dirty_[ch]) a.V += art_[ch].V;
        }
    }
}

}  // namespace protoplan::plugins::dynamics_articulated
