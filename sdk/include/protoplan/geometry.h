#pragma once

/// @file
/// Geometric value types shared by every plugin kind. Units are SI: metres, seconds,
/// radians, kilograms, newtons. All quantities are expressed in the world frame unless a
/// name says otherwise; the world is right-handed with +z up.
///
/// Everything here is a plain value: copy it freely; const member functions and the free
/// functions have no side effects and may be called from any thread. Nothing here checks its
/// input: a non-unit quaternion or an empty box gives whatever the arithmetic gives (noted
/// below where that matters).

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <limits>

namespace protoplan::sdk {

/// A point, direction, velocity or force (m, m/s, N, ... as the name of the variable says).
using Vec3 = Eigen::Vector3d;
/// An orientation (a unit quaternion; Eigen stores x, y, z, w, the constructor takes w first).
using Quat = Eigen::Quaterniond;
/// A 3x3 matrix: rotations, inertia tensors (kg m^2).
using Mat3 = Eigen::Matrix3d;

/// A rigid transform: the pose of a frame (a body's mesh frame) in the world.
/// `orientation` is a unit quaternion; `position` is the frame origin in metres.
struct Pose {
    Vec3 position = Vec3::Zero();          ///< the frame's origin in the parent frame, m
    Quat orientation = Quat::Identity();  ///< the frame's axes in the parent frame (unit)

    /// Maps a point from this frame into the parent (world) frame.
    Vec3 transformPoint(const Vec3& local) const { return orientation * local + position; }
    /// Maps a direction from this frame into the parent frame.
    Vec3 transformVector(const Vec3& local) const { return orientation * local; }
    /// Maps a world point into this frame.
    Vec3 inverseTransformPoint(const Vec3& world) const {
        return orientation.conjugate() * (world - position);
    }
    /// this * other: `other` expressed in this frame, mapped to the parent. The orientation of
    /// the product is renormalised.
    Pose operator*(const Pose& other) const {
        return {transformPoint(other.position), (orientation * other.orientation).normalized()};
    }
    /// The inverse transform (parent into this frame); assumes a unit orientation.
    Pose inverse() const {
        const Quat qi = orientation.conjugate();
        return {-(qi * position), qi};
    }
    /// The identity: origin at the parent's, axes along the parent's.
    static Pose identity() { return {}; }
};

/// Linear interpolation of position and spherical interpolation of orientation,
/// s in [0, 1] (not clamped; s = 0 gives `a`, 1 gives `b`; the orientation is renormalised).
/// Used wherever motion between two recorded states is sub-sampled.
Pose interpolate(const Pose& a, const Pose& b, double s);

/// The rotation of a body turning at angular velocity `w` (rad/s) for `dt` seconds (the
/// exponential map); identity for a zero rotation.
Quat rotationFromAngularVelocity(const Vec3& w, double dt);

/// Angle in radians of the rotation between two orientations, in [0, pi]. The inputs are
/// normalised first, and q and -q count as the same orientation.
double angleBetween(const Quat& a, const Quat& b);

/// The point of segment a-b nearest p, as its parameter t in [0, 1] (a + t (b - a)); 0 when the
/// segment is a point.
double closestOnSegment(const Vec3& p, const Vec3& a, const Vec3& b);

/// Force and torque on a body, in world coordinates; the torque is about the body's
/// centre of mass.
struct Wrench {
    Vec3 force = Vec3::Zero();   ///< N, world frame, acting at the centre of mass
    Vec3 torque = Vec3::Zero();  ///< N m, world axes, about the centre of mass
    /// Adds another wrench on the same body (both about its centre of mass).
    Wrench& operator+=(const Wrench& o) {
        force += o.force;
        torque += o.torque;
        return *this;
    }
};

/// Axis-aligned bounding box. Empty when min > max on any axis (the default).
/// Comparisons are inclusive: boxes that only touch overlap.
struct Aabb {
    Vec3 min = Vec3::Constant(std::numeric_limits<double>::infinity());   ///< lowest corner, m
    Vec3 max = Vec3::Constant(-std::numeric_limits<double>::infinity());  ///< highest corner, m

    /// True when min > max on some axis: the box holds no point (extend() it first).
    bool empty() const { return (min.array() > max.array()).any(); }
    /// Grows the box to hold `p`.
    void extend(const Vec3& p) {
        min = min.cwiseMin(p);
        max = max.cwiseMax(p);
    }
    /// Grows the box to hold `b` (an empty `b` changes nothing).
    void extend(const Aabb& b) {
        min = min.cwiseMin(b.min);
        max = max.cwiseMax(b.max);
    }
    /// The box grown by `margin` on every side.
    Aabb grown(double margin) const {
        return {min.array() - margin, max.array() + margin};
    }
    /// True when the boxes share a point (touching counts); false when either is empty.
    bool overlaps(const Aabb& b) const {
        return (min.array() <= b.max.array()).all() && (b.min.array() <= max.array()).all();
    }
    /// True when `b` lies inside this box (its faces may touch ours); an empty `b` is inside
    /// every box.
    bool contains(const Aabb& b) const {
        return (min.array() <= b.min.array()).all() && (b.max.array() <= max.array()).all();
    }
    /// The centre point, m (not finite for an empty box).
    Vec3 center() const { return 0.5 * (min + max); }
    /// The full edge lengths along x, y, z, m (negative for an empty box).
    Vec3 extents() const { return max - min; }
    /// Euclidean distance between the boxes; 0 when they overlap.
    double distance(const Aabb& b) const;
    /// The axis-aligned box of this box after transforming it by `pose` (the box of the rotated
    /// box, so it can be larger than the box of the transformed contents). Not for an empty box.
    Aabb transformed(const Pose& pose) const;
};

}  // namespace protoplan::sdk
