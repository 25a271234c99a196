#pragma once

// Joint-space path following (soft): an arm tracks its guiding path in joint space (the
// configurations of a joint-space sampler such as "ompl"; without them, its joint-space goal),
// so that the planned motion is simulated and verified rather than replayed. (Without a
// joint-space path, the path is the straight segment from the arm's joints now to its goal.) With q the arm's
// degrees of freedom (its movable joints, mimics excepted), q' their rates, p the point of the
// path nearest q (on the segments about the milestone the goal tracker says it pursues), t the
// path's unit tangent there and e = p - q:
//
//     a* = sat(k e + d (s(e) v t - q'), a_max)        s(e) = clamp(1 - |e|_inf / r, 0, 1)
//
// v is the path speed (the fastest joint moves at `speed`, none faster than its URDF velocity
// limit when `velocity_limits` is on, and it slows to stop at the path's end within a_max);
// within r of the path it is pushed along it, farther off it is pulled back first (SPEC §1's
// path following, in joint space). At the path's end e is the distance to its last
// configuration and v = 0: a critically damped servo (d = 2 sqrt(k) by default) onto the goal.
// The accelerations become joint torques tau = M(q) a*, M the joint-space mass matrix of the
// arm's links (composite rigid bodies, from the poses) for a robot in reduced coordinates, or
// each joint's child inertia about its axis (as joint_attraction) for a point-constraint arm;
// each torque acts about its joint's axis on the child and against it on the parent (a force
// pair along a slider's), so the base takes the reaction, as an actuator's would.

#include "protoplan/constraint.h"
#include "protoplan/util/robot_kinematics.h"

#include <Eigen/Core>

#include <memory>
#include <vector>

namespace protoplan::plugins::constraints_standard {

struct JointPathFollowingOptions {
    int robot = -1;
    double speed = 1.0;          ///< rad/s (m/s) of the fastest joint along the path
    double stiffness = 400;      ///< k, 1/s^2
    double damping = 40;         ///< d, 1/s
    double maxAcceleration = 20; ///< rad/s^2 (m/s^2), per joint
    double threshold = 0.05;     ///< r, rad (m)
    bool velocityLimits = true;  ///< cap each joint's speed at its Joint::maxVelocity
};

class JointPathFollowing final : public sdk::SoftConstraint {
public:
    JointPathFollowing(const sdk::SceneModel& model, double priority, const JointPathFollowingOptions& o);
    std::string type() const override { return "joint_path_following"; }
    std::string describe() const override;

    /// The accelerations a* (one per degree of freedom, kinematics().dofs() order) for the
    /// robot at dof positions q and rates qd following `path` (dof configurations) from segment
    /// `milestone` on: the law above, for tests.
    Eigen::VectorXd accelerations(const std::vector<Eigen::VectorXd>& path, int milestone, const Eigen::VectorXd& q,
                                  const Eigen::VectorXd& qd) const;

protected:
    void computeForces(const sdk::ForceContext& ctx, std::span<sdk::Wrench> wrenches) override;

private:
    /// The joint-space mass matrix of the degrees of freedom at the bodies' `poses` (world).
    Eigen::MatrixXd massMatrix(const std::vector<sdk::Pose>& poses) const;

    const sdk::SceneModel& model_;
    JointPathFollowingOptions o_;
    sdk::RobotKinematics kin_;
    std::vector<int> dofJoint_;     ///< per dof: SceneModel joint
    Eigen::VectorXd vmax_;          ///< per dof: speed cap (inf: none)
    std::vector<std::vector<int>> chain_;  ///< per robot body (index into Robot::bodies): Robot::joints entries from it to the base
    std::vector<int> dofOf_;        ///< per Robot::joints entry: its dof, or the dof it mimics (-1: fixed)
    std::vector<double> factor_;    ///< per entry: d q_entry / d q_dof (1, or the mimic ratios' product)
    std::vector<sdk::Pose> poses_;  ///< scratch
    std::vector<Eigen::VectorXd> path_;  ///< scratch: the path in dofs
};

class JointPathFollowingProvider final : public sdk::ConstraintProvider {
public:
    sdk::ProviderInfo info() const override;
    bool hard() const override { return false; }
    std::unique_ptr<sdk::Constraint> create(const sdk::SceneModel& model, const sdk::ParamValues& params,
                                            sdk::Diagnostics& diag) const override;
};

}  // namespace protoplan::plugins::constraints_standard
