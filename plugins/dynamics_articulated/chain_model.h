#pragma once

// Kinematic tree of rigid links joined by 1-DOF joints, fixed base (SPEC §3). SI units.
// Link i's frame = parent frame (or world for the base) * Trans(offset) * Rot(axis, q_i) for a
// revolute joint, * Trans(offset + axis q_i) for a prismatic one. axis (unit) and offset are in
// the parent's frame; com and inertia (about the com) in the link's own frame. Links are in
// topological order (parent < index). A free base is not supported.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <vector>

namespace protoplan::plugins::dynamics_articulated {

enum class JointType { Revolute, Prismatic };

struct Link {
    int parent = -1;  ///< index of the parent link, -1 = fixed base (world)
    JointType joint = JointType::Revolute;
    Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();    ///< unit joint axis, parent frame
    Eigen::Vector3d offset = Eigen::Vector3d::Zero();   ///< joint origin, parent frame, m
    double mass = 1;                                    ///< kg, > 0
    Eigen::Vector3d com = Eigen::Vector3d::Zero();      ///< centre of mass, link frame, m
    Eigen::Matrix3d inertia = Eigen::Matrix3d::Identity();  ///< about the com, link frame, kg m^2, SPD
};

struct ChainModel {
    std::vector<Link> links;  ///< one joint (= one DOF) per link
    Eigen::Vector3d gravity = Eigen::Vector3d(0, 0, -9.81);  ///< m/s^2, world frame

    int dof() const { return static_cast<int>(links.size()); }
    /// True when every link's parent is the previous link (a serial chain from the base).
    bool isSerialChain() const;
    /// Throws std::invalid_argument on a bad parent order, a non-unit axis, non-positive mass.
    void validate() const;
};

/// Serial chain of n solid cylinders (length along the link's x axis, radius, mass each).
/// Joint i sits at the tip of link i-1 (the first at the world origin); hinge axes alternate z,
/// y, z, ... (both perpendicular to the link), so two consecutive joints act as a 2-DOF joint.
ChainModel makeCylinderChain(int n, double length, double radius, double mass);

/// World pose of every link frame, O(n).
std::vector<Eigen::Isometry3d> forwardKinematics(const ChainModel& model, const Eigen::VectorXd& q);

}  // namespace protoplan::plugins::dynamics_articulated
