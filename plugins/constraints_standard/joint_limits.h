#pragma once

// Hard, body level: the limits of the scene's revolute and prismatic joints, on the bodies'
// rigid poses. A joint past a limit turns (or slides) its child back about (along) the joint
// axis through the joint's current frame, so the joint's own points stay where they are; the
// parent moves only when the child cannot. The moved body gets the velocity of its motion over
// the step, as the point system's read-back gives. Working on poses rather than on points of
// the point system matters: mid-relaxation the points are strained, and a limit judged on them
// acts early and holds the link short of it.

#include "protoplan/constraint.h"

#include <vector>

namespace protoplan::plugins::constraints_standard {

class JointLimits final : public sdk::HardConstraint {
public:
    explicit JointLimits(const sdk::SceneModel& model);
    std::string type() const override { return "joint_limits"; }
    std::string describe() const override;
    sdk::ConstraintLevel level() const override { return sdk::ConstraintLevel::Body; }
    /// Sum over limited joints of how far each is outside its limits, rad or m.
    double residual(sdk::ConstraintContext& ctx) override;
    void project(sdk::ConstraintContext& ctx) override;

private:
    const sdk::SceneModel& model_;
    std::vector<int> limited_;  ///< indices into model.joints
    std::vector<sdk::Pose> poses_;
};

class JointLimitsProvider final : public sdk::ConstraintProvider {
public:
    sdk::ProviderInfo info() const override;
    bool hard() const override { return true; }
    std::unique_ptr<sdk::Constraint> create(const sdk::SceneModel& model, const sdk::ParamValues& params,
                                            sdk::Diagnostics& diag) const override;
};

}  // namespace protoplan::plugins::constraints_standard
