#pragma once

/// @file
/// Geometric value types shared by every plugin kind. Units are SI: metres, seconds,
/// radians, kilograms, newtons. All quantities are expressed in the world frame unless a
/// name says otherwise; the world is right-handed with +z up.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <limits>

namespace protoplan::sdk {

using Vec3 = Eigen::Vector3d;
using Quat = Eigen::Quaterniond;
using Mat3 = Eigen::Matrix3d;

/// A rigid transform: the pose of a frame (a body's mesh frame) in the world.
/// `orientation` is a unit quaternion; `position` is the frame origin in metres.
struct Pose {
    Vec3 position = Vec3::Zero();
    Quat orientation = Quat::Identity();

    /// Maps a point from this frame into the parent (world) frame.
    Vec3 transformPoint(const Vec3& local) const { return orientation * local + position; }
    /// Maps a direction from this frame into the parent frame.
    Vec3 transformVector(const Vec3& local) const { return orientation * local; }
    /// Maps a world point into this frame.
    Vec3 inverseTransformPoint(const Vec3& world) const {
        return orientation.conjugate() * (world - position);
    }
    /// this * other: `other` expressed in this frame, mapped to the parent.
    Pose operator*(const Pose& other) const {
        return {transformPoint(other.position), (orientation * other.orientation).normalized()};
    }
    Pose inverse() const {
        const Quat qi = orientation.conjugate();
        return {-(qi * position), qi};
    }
    static Pose identity() { return {}; }
};

/// Linear interpolation of position and spherical interpolation of orientation,
/// s in [0, 1]. Used wherever motion between two recorded states is sub-sampled.
Pose interpolate(const Pose& a, const Pose& b, double s);

/// The rotation of a body turning at angular velocity `w` (rad/s) for `dt` seconds (the
/// exponential map); identity for a zero rotation.
Quat rotationFromAngularVelocity(const Vec3& w, double dt);

/// Angle in radians of the rotation between two orientations, in [0, pi].
double angleBetween(const Quat& a, const Quat& b);

/// The point of segment a-b nearest p, as its parameter t in [0, 1] (a + t (b - a)); 0 when the
/// segment is a point.
double closestOnSegment(const Vec3& p, const Vec3& a, const Vec3& b);

/// Force and torque on a body, in world coordinates; the torque is about the body's
/// centre of mass.
struct Wrench {
    Vec3 force = Vec3::Zero();
    Vec3 torque = Vec3::Zero();
    Wrench& operator+=(const Wrench& o) {
        force += o.force;
        torque += o.torque;
        return *this;
    }
};

/// Axis-aligned bounding box. Empty when min > max on any axis (the default).
struct Aabb {
    Vec3 min = Vec3::Constant(std::numeric_limits<double>::infinity());
    Vec3 max = Vec3::Constant(-std::numeric_limits<double>::infinity());

    bool empty() const { return (min.array() > max.array()).any(); }
    void extend(const Vec3& p) {
        min = min.cwiseMin(p);
        max = max.cwiseMax(p);
    }
    void extend(const Aabb& b) {
        min = min.cwiseMin(b.min);
        max = max.cwiseMax(b.max);
    }
    /// The box grown by `margin` on every side.
    Aabb grown(double margin) const {
        return {min.array() - margin, max.array() + margin};
    }
    bool overlaps(const Aabb& b) const {
        return (min.array() <= b.max.array()).all() && (b.min.array() <= max.array()).all();
    }
    bool contains(const Aabb& b) const {
        return (min.array() <= b.min.array()).all() && (b.max.array() <= max.array()).all();
    }
    Vec3 center() const { return 0.5 * (min + max); }
    Vec3 extents() const { return max - min; }
    /// Euclidean distance between the boxes; 0 when they overlap.
    double distance(const Aabb& b) const;
    /// The axis-aligned box of this box after transforming it by `pose`.
    Aabb transformed(const Pose& pose) const;
};

}  // namespace protoplan::sdk
