#include "protoplan/scene_model.h"

#include "protoplan/run_state.h"

#include <algorithm>
#include <cmath>

namespace protoplan::sdk {
Pose MotionScript::sample(const Pose& initial, double t) const {
    switch (type) {
        case Type::Static: return initial;
        case Type::Velocity: {
            const double tt = (loop && period > 0) ? std::fmod(t, period) : t;
            Pose p;
            p.position = initial.position + linearVelocity * tt;
            p.orientation = (rotationFromAngularVelocity(angularVelocity, tt) * initial.orientation).normalized();
            return p;
        }
        case Type::Keyframes: {
            if (keyframes.empty()) return initial;
            double tt = t;
            const double last = keyframes.back().time;
            if (loop && last > 0) tt = std::fmod(t, last);
            if (tt <= keyframes.front().time) return keyframes.front().pose;
            if (tt >= last) return keyframes.back().pose;
            auto it = std::upper_bound(keyframes.begin(), keyframes.end(), tt,
                                       [](double x, const Keyframe& k) { return x < k.time; });
            const Keyframe& b = *it;
            const Keyframe& a = *(it - 1);
            double s = (tt - a.time) / (b.time - a.time);
            if (interpolation == Interpolation::Step) return a.pose;
            if (interpolation == Interpolation::Smooth) s = s * s * (3 - 2 * s);
            return interpolate(a.pose, b.pose, s);
        }
    }
    return initial;
}

int SceneModel::findBody(const std::string& n) const {
    for (std::size_t i = 0; i < bodies.size(); ++i)
        if (bodies[i].name == n) return int(i);
    return -1;
}

int SceneModel::findRobot(const std::string& n) const {
    for (std::size_t i = 0; i < robots.size(); ++i)
        if (robots[i].name == n) return int(i);
    return -1;
}

std::vector<Pose> SceneModel::initialPoses() const {
    std::vector<Pose> out;
    out.reserve(bodies.size());
    for (const auto& b : bodies) out.push_back(b.initialPose);
    return out;
}

std::vector<std::pair<int, int>> SceneModel::pairsOf(int body) const {
    std::vector<std::pair<int, int>> out;
    for (const auto& p : collisionPairs)
        if (p.first == body || p.second == body) out.push_back(p);
    return out;
}

std::size_t SceneModel::triangleCount() const {
    std::size_t n = 0;
    for (const auto& b : bodies) n += b.mesh ? b.mesh->triangleCount() : 0;
    return n;
}

double SceneModel::pullScale(int robot) const { return robots[robot].properties.pullScale; }

double SceneModel::pullMass(int robot) const {
    const Robot& r = robots[robot];
    if (r.properties.pullScale == 1) {
        double m = 0;
        for (int b : r.bodies) m += bodies[b].mass;
        return m;
    }
    return bodies[r.referenceBody].mass * pullScale(robot);
}

double SceneModel::jointAngle(const Joint& j, const std::vector<Pose>& poses) const {
    const Pose parentNow = j.parent >= 0 ? poses[j.parent] : Pose{};
    const Pose parentStart = j.parent >= 0 ? bodies[j.parent].initialPose : Pose{};
    // A direction normal to the axis, fixed in the parent and in the child at the start.
    const Vec3 axisLocal = (j.origin.orientation * j.axis).normalized();  // parent frame
    const Vec3 refParent = axisLocal.cross(std::abs(axisLocal.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY()).normalized();
    const Vec3 refWorldStart = parentStart.orientation * refParent;
    const Vec3 refChild = bodies[j.child].initialPose.orientation.conjugate() * refWorldStart;
    const Vec3 a = parentNow.orientation * axisLocal;
    Vec3 u1 = parentNow.orientation * refParent, u2 = poses[j.child].orientation * refChild;
    u1 -= a * a.dot(u1);
    u2 -= a * a.dot(u2);
    const double q = j.initialPosition + std::atan2(a.dot(u1.cross(u2)), u1.dot(u2));
    return std::remainder(q, 2 * M_PI);  // (-pi, pi]
}

double SceneModel::jointPosition(const Joint& j, const std::vector<Pose>& poses) const {
    switch (j.type) {
        case JointType::Revolute:
        case JointType::Continuous: return jointAngle(j, poses);
        case JointType::Prismatic: {
            const Pose parentNow = j.parent >= 0 ? poses[j.parent] : Pose{};
            const Pose parentStart = j.parent >= 0 ? bodies[j.parent].initialPose : Pose{};
            // The joint frame's origin as carried by the child, against where the parent holds it.
            const Vec3 anchorStart = (parentStart * j.origin).position;
            const Vec3 inChild = bodies[j.child].initialPose.inverseTransformPoint(anchorStart);
            const Vec3 carried = poses[j.child].transformPoint(inChild);
            const Vec3 a = parentNow.orientation * (j.origin.orientation * j.axis).normalized();
            return j.initialPosition + a.dot(carried - parentNow.transformPoint(parentStart.inverseTransformPoint(anchorStart)));
        }
        default: return 0;
    }
}

std::vector<int> regionTriangles(const Mesh& mesh, const SurfaceRegion& region) {
    std::vector<int> out;
    const double cosMax = std::cos(region.maxAngle);
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
        const auto& tri = mesh.triangles[t];
        const Vec3 &a = mesh.vertices[tri[0]], &b = mesh.vertices[tri[1]], &c = mesh.vertices[tri[2]];
        const Vec3 n = (b - a).cross(c - a);
        if (n.squaredNorm() == 0) continue;
        const Vec3 centroid = (a + b + c) / 3;
        if ((centroid.array() < region.box.min.array()).any() || (centroid.array() > region.box.max.array()).any()) continue;
        if (n.normalized().dot(region.facing) >= cosMax - 1e-12) out.push_back(int(t));
    }
    return out;
}

double SceneModel::jointLimitError(const Joint& j, const std::vector<Pose>& poses) const {
    if ((j.type != JointType::Revolute && j.type != JointType::Prismatic) || !j.limited) return 0;
    double q = jointPosition(j, poses);
    if (j.type == JointType::Revolute) {
        if (j.upper - j.lower >= 2 * M_PI - 1e-9) return 0;
        const double mid = 0.5 * (j.lower + j.upper);
        q = mid + std::remainder(q - mid, 2 * M_PI);
    }
    return q > j.upper ? q - j.upper : q < j.lower ? q - j.lower : 0.0;
}

double SceneModel::jointLimitExcess(const Joint& j, const std::vector<Pose>& poses) const {
    return std::abs(jointLimitError(j, poses));
}

void setVelocityFromMotion(BodyState& b, const Vec3& centerOfMass, const Pose& before, double h) {
    if (h <= 0) return;
    b.linearVelocity = (b.pose.transformPoint(centerOfMass) - before.transformPoint(centerOfMass)) / h;
    const Eigen::AngleAxisd turn(b.pose.orientation * before.orientation.conjugate());
    const double angle = turn.angle() > M_PI ? turn.angle() - 2 * M_PI : turn.angle();
    b.angularVelocity = turn.axis() * (angle / h);
}

std::vector<Pose> RunState::poses() const {
    std::vector<Pose> out;
    copyPoses(out);
    return out;
}

void RunState::copyPoses(std::vector<Pose>& out) const {
    out.resize(bodies.size());
    for (std::size_t i = 0; i < bodies.size(); ++i) out[i] = bodies[i].pose;
}

}  // namespace protoplan::sdk
