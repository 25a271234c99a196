#include "joint_limits.h"

#include <cmath>

namespace protoplan::plugins::constraints_standard {
namespace {

bool movable(const sdk::SceneModel& m, int body) {
    return body >= 0 && m.bodies[body].role == sdk::BodyRole::Robot && m.bodies[body].mass > 0;
}

}  // namespace

JointLimits::JointLimits(const sdk::SceneModel& model) : model_(model) {
    for (std::size_t k = 0; k < model.joints.size(); ++k) {
        const auto& j = model.joints[k];
        const bool turn = j.type == sdk::JointType::Revolute && j.upper - j.lower < 2 * M_PI - 1e-9;
        if (j.limited && (turn || j.type == sdk::JointType::Prismatic)) limited_.push_back(int(k));
    }
}

std::string JointLimits::describe() const { return "joint_limits(" + std::to_string(limited_.size()) + " joints)"; }

double JointLimits::residual(sdk::ConstraintContext& ctx) {
    ctx.state.copyPoses(poses_);
    double r = 0;
    for (int k : limited_) r += model_.jointLimitExcess(model_.joints[k], poses_);
    return r;
}

void JointLimits::project(sdk::ConstraintContext& ctx) {
    ctx.state.copyPoses(poses_);
    for (int k : limited_) {
        const sdk::Joint& j = model_.joints[k];
        const double e = model_.jointLimitError(j, poses_);
        if (e == 0) continue;
        const bool child = movable(model_, j.child);
        const int body = child ? j.child : j.parent;
        if (!movable(model_, body)) continue;
        const sdk::Pose frame = (j.parent >= 0 ? poses_[j.parent] : sdk::Pose{}) * j.origin;
        const sdk::Vec3 a = (frame.orientation * j.axis).normalized();
        // The child goes back by e; the parent, when it moves instead, forward by e.
        const double amount = child ? -e : e;
        sdk::BodyState& b = ctx.state.bodies[body];
        if (j.type == sdk::JointType::Prismatic) {
            b.pose.position += a * amount;
        } else {
            const sdk::Quat r(Eigen::AngleAxisd(amount, a));
            b.pose.position = frame.position + r * (b.pose.position - frame.position);
            b.pose.orientation = (r * b.pose.orientation).normalized();
        }
        sdk::setVelocityFromMotion(b, model_.bodies[body].centerOfMass, ctx.previous.bodies[body].pose, ctx.timeStep);
        poses_[body] = b.pose;
    }
}

sdk::ProviderInfo JointLimitsProvider::info() const {
    sdk::ProviderInfo i;
    i.name = "joint_limits";
    i.version = PROTOPLAN_PLUGIN_VERSION;
    i.summary = "hard: the scene's revolute and prismatic joint limits, on the bodies' poses (added with the joints)";
    i.capabilities = {"hard", "body-level"};
    return i;
}

std::unique_ptr<sdk::Constraint> JointLimitsProvider::create(const sdk::SceneModel& model, const sdk::ParamValues&,
                                                             sdk::Diagnostics&) const {
    return std::make_unique<JointLimits>(model);
}

}  // namespace protoplan::plugins::constraints_standard
