#include "protoplan/point_system.h"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

namespace protoplan::sdk {

int PointSystem::structureFor(int body) {
    if (structureOfBody_[body] >= 0) return structureOfBody_[body];
    const Body& b = model_->bodies[body];
    // A tetrahedron centred on the centre of mass and shaped like the body's mass: a regular
    // one stretched along the principal axes so that its four equal points have the body's
    // second moments. Point corrections then act on the body about its centre of mass with
    // its own inertia, and a correction across one axis does not turn it about another.
    Structure st;
    st.body = body;
    st.first = int(positions_.size());
    Eigen::SelfAdjointEigenSolver<Mat3> eig(b.inertia / std::max(b.mass, 1e-300));
    const Vec3 I = eig.eigenvalues();
    Vec3 second((I.y() + I.z() - I.x()) / 2, (I.z() + I.x() - I.y()) / 2, (I.x() + I.y() - I.z()) / 2);
    const double floor = std::pow(0.25 * std::max(b.boundingRadius, 1e-3), 2);
    second = second.cwiseMax(floor);  // thin or flat bodies keep some depth, for conditioning
    // A regular tetrahedron with vertices (+-1, +-1, +-1) (even sign count) has second moment 1
    // per axis per vertex; scale each principal axis by the square root of the body's.
    const std::array<Vec3, 4> unit{Vec3(1, 1, 1), Vec3(1, -1, -1), Vec3(-1, 1, -1), Vec3(-1, -1, 1)};
    for (int k = 0; k < 4; ++k)
        st.local[k] = b.centerOfMass + eig.eigenvectors() * unit[k].cwiseProduct(second.cwiseSqrt());
    const double w = b.role == BodyRole::Robot ? 1.0 : 0.0;
    for (const auto& l : st.local) {
        anchors_.push_back({body, l});
        positions_.push_back(b.initialPose.transformPoint(l));
        weights_.push_back(w);
    }
    for (int i = 0; i < 4; ++i)
        for (int j = i + 1; j < 4; ++j) links_.push_back({st.first + i, st.first + j, (st.local[i] - st.local[j]).norm()});
    structureOfBody_[body] = int(structures_.size());
    structures_.push_back(st);
    return structureOfBody_[body];
}

int PointSystem::addPoint(const PointAnchor& anchor) {
    if (anchor.body < 0) {
        anchors_.push_back(anchor);
        positions_.push_back(anchor.local);
        weights_.push_back(0.0);
        return int(positions_.size()) - 1;
    }
    const Structure st = structures_[structureFor(anchor.body)];
    const int index = int(positions_.size());
    anchors_.push_back(anchor);
    positions_.push_back(model_->bodies[anchor.body].initialPose.transformPoint(anchor.local));
    weights_.push_back(weights_[st.first]);
    for (int k = 0; k < 4; ++k) links_.push_back({index, st.first + k, (anchor.local - st.local[k]).norm()});
    return index;
}

void PointSystem::placeFromBodies(const RunState& state) {
    for (std::size_t i = 0; i < anchors_.size(); ++i) {
        const PointAnchor& a = anchors_[i];
        positions_[i] = a.body < 0 ? a.local : state.bodies[a.body].pose.transformPoint(a.local);
    }
}

double PointSystem::distanceResidual(int i, int j, double d) const {
    return std::abs((positions_[i] - positions_[j]).norm() - d);
}

double PointSystem::projectDistance(int i, int j, double d) {
    const Vec3 delta = positions_[j] - positions_[i];
    const double len = delta.norm();
    const double err = len - d;
    const double wi = weights_[i], wj = weights_[j];
    if (wi + wj == 0 || err == 0) return std::abs(err);
    // Direction of the correction; coincident points (a ball joint) have none to give.
    const Vec3 n = len > 1e-15 ? Vec3(delta / len) : Vec3::UnitX();
    const double share = relaxation_ * err / (wi + wj);
    positions_[i] += wi * share * n;
    positions_[j] -= wj * share * n;
    return std::abs(err);
}

void PointSystem::projectStructures() {
    for (const auto& l : links_) projectDistance(l.a, l.b, l.d);
}

double PointSystem::structureResidual() const {
    double r = 0;
    for (const auto& l : links_) r += distanceResidual(l.a, l.b, l.d);
    return r;
}

void PointSystem::updateBodies(RunState& state, const RunState& previous, double h) const {
    for (const auto& st : structures_) {
        if (model_->bodies[st.body].role != BodyRole::Robot) continue;
        // Best-fit rigid transform local -> world of the four points (Kabsch).
        Vec3 cl = Vec3::Zero(), cw = Vec3::Zero();
        for (int k = 0; k < 4; ++k) {
            cl += st.local[k];
            cw += positions_[st.first + k];
        }
        cl /= 4;
        cw /= 4;
        Mat3 H = Mat3::Zero();
        for (int k = 0; k < 4; ++k) H += (st.local[k] - cl) * (positions_[st.first + k] - cw).transpose();
        Eigen::JacobiSVD<Mat3> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
        Mat3 d = Mat3::Identity();
        d(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0 ? -1 : 1;
        const Mat3 r = svd.matrixV() * d * svd.matrixU().transpose();
        BodyState& b = state.bodies[st.body];
        const Body& body = model_->bodies[st.body];
        const Quat q = Quat(r).normalized();
        const Vec3 p = cw - r * cl;
        const bool moved = (p - b.pose.position).norm() > 1e-13 || angleBetween(q, b.pose.orientation) > 1e-12;
        b.pose.position = p;
        b.pose.orientation = q;
        if (moved) setVelocityFromMotion(b, body.centerOfMass, previous.bodies[st.body].pose, h);
    }
}

std::vector<int> PointSystem::structuredBodies() const {
    std::vector<int> out;
    for (const auto& s : structures_) out.push_back(s.body);
    return out;
}

}  // namespace protoplan::sdk
