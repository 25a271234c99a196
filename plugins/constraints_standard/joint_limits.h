#pragma once

// Hard, body level: the limits of the scene's revolute and prismatic joints, on the bodies'
// rigid poses. A joint past a limit turns (or slides) its child back about (along) the joint
// axis through the joint's current frame, so the joint's own points stay where they are; the
// parent moves only when the child cannot. The moved body gets the velocity of its motion over
// the step, as the point system's read-back gives. Working on poses rather than on points of
// the point system matters: mid-relaxation the points are strained, and a limit judged on them
// acts early and holds the link short of it.
//
// A revolute joint whose limits span a turn or more (an IRB5400's or KUKA's wrist, +-300 deg)
// is judged on its angle unwrapped over the run (the last step's plus the wrapped change, a
// turn per step being far more than any arm makes), since the poses tell it only modulo a turn.
// Mimic joints (a URDF's <mimic>) are held at their source's position times the multiplier
// plus the offset the same way: the mimic's child turns (slides) onto it.

#include "protoplan/constraint.h"
#include "protoplan/residual_explanation.h"

#include <map>
#include <vector>

namespace protoplan::plugins::constraints_standard {

class JointLimits final : public sdk::HardConstraint, public sdk::ResidualExplanation {
public:
    explicit JointLimits(const sdk::SceneModel& model);
    std::string type() const override { return "joint_limits"; }
    std::string describe() const override;
    sdk::ConstraintLevel level() const override { return sdk::ConstraintLevel::Body; }
    /// Sum over limited joints of how far each is outside its limits, rad or m.
    double residual(sdk::ConstraintContext& ctx) override;
    /// Each joint beyond its limits (or off its mimic), by name, in rad or m.
    std::string explainResidual(sdk::ConstraintContext& ctx) override;
    void project(sdk::ConstraintContext& ctx) override;

private:
    /// The signed excess of limited joint i (index into limited_) and of mimic m at ctx.state.
    double limitError(std::size_t i, sdk::ConstraintContext& ctx);
    double mimicError(std::size_t m, sdk::ConstraintContext& ctx);
    /// Joint k's angle at ctx.state, unwrapped from the previous state's (wide joints).
    double unwrapped(int k, sdk::ConstraintContext& ctx);
    /// Turns the joint's child (or slides it) by `amount` about (along) its axis.
    void move(const sdk::Joint& j, double amount, sdk::ConstraintContext& ctx);

    const sdk::SceneModel& model_;
    std::vector<int> limited_;  ///< indices into model.joints
    std::vector<char> wide_;    ///< per limited_: limits a turn or more apart (judged unwrapped)
    struct Mimic {
        int joint, source;  ///< model.joints
        double ratio, offset;
    };
    std::vector<Mimic> mimics_;
    /// Unwrapped angles of the wide and mimic-source revolute joints by state time (a
    /// backtracked run looks its earlier states up).
    std::map<double, std::map<int, double>> history_;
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
