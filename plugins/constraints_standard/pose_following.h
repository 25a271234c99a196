#pragma once

// Pose following (soft): the robot's reference frame servoed to its current milestone as a pose —
// position and, on a guiding path of poses (a screw's, or waypoints with turns), orientation.
// The host advances the milestone once the frame is within the milestone tolerances of both, so
// the frame turns through every milestone in order and may wind any number of turns; each step
// takes the short way to a milestone at most max_turn away. Velocity servos:
//   F = m sat(g (v* - v), a_max),  v* toward the milestone at min(speed, g d)
//   T = s I sat(g (w* - w), alpha_max),  w* about the turn's axis at min(angular_speed, g angle)
// (m SceneModel::pullMass, s pullScale, I the reference body's world inertia), the force acting
// at the reference point.

#include "protoplan/constraint.h"

namespace protoplan::plugins::constraints_standard {

struct PoseFollowingOptions {
    int robot = -1;
    double speed = 0.05;                 ///< m/s
    double angularSpeed = 1.0;           ///< rad/s
    double gain = 10;                    ///< 1/s
    double maxAcceleration = 1;          ///< m/s^2
    double maxAngularAcceleration = 20;  ///< rad/s^2
};

class PoseFollowing final : public sdk::SoftConstraint {
public:
    PoseFollowing(const sdk::SceneModel& model, double priority, const PoseFollowingOptions& o);
    std::string type() const override { return "pose_following"; }
    std::string describe() const override;

protected:
    void computeForces(const sdk::ForceContext& ctx, std::span<sdk::Wrench> wrenches) override;

private:
    const sdk::SceneModel& model_;
    PoseFollowingOptions o_;
    int body_;
    double mass_;
};

class PoseFollowingProvider final : public sdk::ConstraintProvider {
public:
    sdk::ProviderInfo info() const override;
    bool hard() const override { return false; }
    std::unique_ptr<sdk::Constraint> create(const sdk::SceneModel& model, const sdk::ParamValues& params,
                                            sdk::Diagnostics& diag) const override;
};

}  // namespace protoplan::plugins::constraints_standard
