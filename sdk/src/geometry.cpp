#include "protoplan/geometry.h"

#include <algorithm>
#include <cmath>

namespace protoplan::sdk {

Pose interpolate(const Pose& a, const Pose& b, double s) {
    Pose p;
    p.position = (1 - s) * a.position + s * b.position;
    p.orientation = a.orientation.slerp(s, b.orientation).normalized();
    return p;
}

Quat rotationFromAngularVelocity(const Vec3& w, double dt) {
    const double n = w.norm();
    if (n * dt == 0) return Quat::Identity();
    return Quat(Eigen::AngleAxisd(n * dt, w / n));
}

double closestOnSegment(const Vec3& p, const Vec3& a, const Vec3& b) {
    const Vec3 ab = b - a;
    const double len2 = ab.squaredNorm();
    return len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
}

double angleBetween(const Quat& a, const Quat& b) {
    const double d = std::clamp(std::abs(a.normalized().dot(b.normalized())), 0.0, 1.0);
    return 2.0 * std::acos(d);
}

double Aabb::distance(const Aabb& b) const {
    const Vec3 gap = (b.min - max).cwiseMax(min - b.max).cwiseMax(Vec3::Zero());
    return gap.norm();
}

Aabb Aabb::transformed(const Pose& pose) const {
    // Arvo's method: the box of a rotated box from the absolute rotation matrix.
    const Mat3 r = pose.orientation.toRotationMatrix();
    const Vec3 c = pose.transformPoint(center());
    const Vec3 h = r.cwiseAbs() * (0.5 * extents());
    return {c - h, c + h};
}

}  // namespace protoplan::sdk
