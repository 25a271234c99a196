#pragma once

/// @file
/// Forward kinematics of one robot of a SceneModel from its joint positions (SDK 3.0 utility):
/// where each of its bodies is when its joints are at given positions. Works for every robot
/// whose bodies hang from joints — URDF arms, chains and trees — whatever the kind, from the
/// model alone: a body's pose is its parent's pose times the joint origin, the joint's motion
/// from its initial position, and the body's rest offset in the joint frame as at t = 0.
/// Mimic joints (Joint::mimic) follow their source. Joint-space samplers, path following and
/// checks of configurations use it.
///
/// Positions are in the joints' own coordinates (as Joint::lower/upper, goals and
/// GuidingPath::configurations: Joint::initialPosition at the start), one per Robot::joints
/// entry; a fixed joint's entry is ignored. Thread-safety: const methods are thread-safe.

#include "protoplan/run_state.h"
#include "protoplan/scene_model.h"

#include <span>
#include <string>
#include <vector>

namespace protoplan::sdk {

/// Forward kinematics of one robot of a SceneModel (see the file comment).
class RobotKinematics {
public:
    /// The kinematics of robot `robot` (a valid index) of `model`, which must outlive it.
    /// A robot without joints has no degrees of freedom and one body that never moves here.
    RobotKinematics(const SceneModel& model, int robot);

    /// Number of Robot::joints entries (the length of a configuration).
    int joints() const { return int(joints_.size()); }
    /// The robot's degrees of freedom: indices into Robot::joints of the joints that move on
    /// their own (revolute, continuous, prismatic; not fixed, not mimics), in Robot::joints order.
    const std::vector<int>& dofs() const { return dofs_; }
    /// SceneModel joint of entry k of Robot::joints.
    const Joint& joint(int k) const { return model_.joints[std::size_t(joints_[std::size_t(k)])]; }
    /// The configuration with the degrees of freedom at `values` (one per dofs() entry), fixed
    /// joints 0 and every mimic joint following its source.
    std::vector<double> expand(std::span<const double> values) const;
    /// The degrees of freedom of a configuration (one per dofs() entry).
    std::vector<double> reduce(std::span<const double> configuration) const;
    /// Sets every mimic joint of `configuration` from its source (in place).
    void applyMimics(std::vector<double>& configuration) const;
    /// The robot's configuration at t = 0 (every joint at its initialPosition, mimics applied).
    std::vector<double> initial() const;
    /// Writes the mesh-frame world pose of each of the robot's bodies into `poses` (one entry per
    /// SceneModel::bodies, which must be sized so) for the joints at `configuration` (one per
    /// Robot::joints entry; mimic joints follow their source whatever it holds). A base joint's
    /// parent body (a carrier) is taken where `poses` has it. Other entries are left alone.
    void poses(std::span<const double> configuration, std::vector<Pose>& poses) const;
    /// The robot's configuration in `state`: initialPosition + RobotState::q for a robot whose
    /// dynamics keeps its joint coordinates (q sized to Robot::joints), else read from the
    /// bodies' poses (SceneModel::jointPosition: revolute joints wrapped to [-pi, pi]).
    std::vector<double> configuration(const RunState& state) const;
    /// The reference frame's world pose (Robot::reference of the reference body) at
    /// `configuration`, from `poses` for the bodies outside the robot (its carrier).
    Pose referencePose(std::span<const double> configuration, std::vector<Pose>& poses) const;
    /// Problems with a configuration, in words naming the joints: a size that is not joints(),
    /// a position that is not finite or outside its joint's limits (by more than `tolerance`,
    /// rad or m), a mimic joint off its source by more than `tolerance`. Empty when none.
    std::string checkConfiguration(std::span<const double> configuration, double tolerance = 1e-9) const;

private:
    const SceneModel& model_;
    int robot_;
    std::vector<int> joints_;  ///< Robot::joints
    std::vector<int> order_;   ///< entries of joints_, parents first
    std::vector<int> mimicSource_;  ///< per entry: the entry it mimics, -1
    std::vector<int> dofs_;
    std::vector<Pose> rest_;   ///< per entry: the child's mesh frame in the joint frame at t = 0
};

}  // namespace protoplan::sdk
