#include "joint_attraction.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace protoplan::plugins::constraints_standard {

JointAttraction::JointAttraction(const sdk::SceneModel& model, double priority, const JointAttractionOptions& o)
    : sdk::SoftConstraint(priority), model_(model), o_(o) {}

std::string JointAttraction::describe() const {
    std::ostringstream os;
    os << "joint_attraction(" << model_.robots[o_.robot].name << ", " << model_.robots[o_.robot].goal.configuration.size()
       << " joints)";
    return os.str();
}

void JointAttraction::computeForces(const sdk::ForceContext& ctx, std::span<sdk::Wrench> wrenches) {
    poses_.resize(ctx.state.bodies.size());
    for (std::size_t i = 0; i < poses_.size(); ++i) poses_[i] = ctx.state.bodies[i].pose;
    for (const auto& [k, target] : model_.robots[o_.robot].goal.configuration) {
        const sdk::Joint& j = model_.joints[k];
        const auto& child = ctx.state.bodies[j.child];
        const sdk::Pose parent = j.parent >= 0 ? poses_[j.parent] : sdk::Pose{};
        const sdk::Vec3 a = parent.orientation * (j.origin.orientation * j.axis).normalized();
        const sdk::Vec3 zero = sdk::Vec3::Zero();
        const sdk::Vec3& wp = j.parent >= 0 ? ctx.state.bodies[j.parent].angularVelocity : zero;
        const sdk::Vec3& vp = j.parent >= 0 ? ctx.state.bodies[j.parent].linearVelocity : zero;
        double e = target - model_.jointPosition(j, poses_);
        if (j.type == sdk::JointType::Continuous) e = std::remainder(e, 2 * M_PI);
        const sdk::Body& cb = model_.bodies[j.child];
        if (j.type == sdk::JointType::Prismatic) {
            const double rate = a.dot(child.linearVelocity - vp);
            const double acc = std::clamp(o_.stiffness * e - o_.damping * rate, -o_.maxAcceleration, o_.maxAcceleration);
            const sdk::Vec3 f = cb.mass * acc * a;
            wrenches[j.child].force += f;
            if (j.parent >= 0) wrenches[j.parent].force -= f;
        } else if (j.type == sdk::JointType::Revolute || j.type == sdk::JointType::Continuous) {
            const double rate = a.dot(child.angularVelocity - wp);
            const double acc = std::clamp(o_.stiffness * e - o_.damping * rate, -o_.maxAcceleration, o_.maxAcceleration);
            const sdk::Mat3 r = child.pose.orientation.toRotationMatrix();
            // The child's inertia about the joint axis (through the joint, parallel axes).
            const sdk::Vec3 anchor = (parent * j.origin).position;
            const sdk::Vec3 d = child.pose.transformPoint(cb.centerOfMass) - anchor;
            const double ia = a.dot(r * cb.inertia * r.transpose() * a) + cb.mass * (d - a * a.dot(d)).squaredNorm();
            const sdk::Vec3 tau = ia * acc * a;
            wrenches[j.child].torque += tau;
            if (j.parent >= 0) wrenches[j.parent].torque -= tau;
        }
    }
}

sdk::ProviderInfo JointAttractionProvider::info() const {
    sdk::ProviderInfo i;
    i.name = "joint_attraction";
    i.version = PROTOPLAN_PLUGIN_VERSION;
    i.summary = "soft: servos each joint of a robot's joint-space goal (goal.configuration) towards its target";
    using sdk::ParamType;
    i.parameters = {
        sdk::param("robot", ParamType::RobotName, "the robot whose joints it drives"),
        sdk::param("priority", ParamType::Double, "scales the torques").withDefault(1.0).range(0, 1),
        sdk::param("stiffness", ParamType::Double, "angular acceleration per radian of error").withDefault(25.0).range(0, 1e6).inUnit("1/s^2"),
        sdk::param("damping", ParamType::Double, "per rad/s of joint rate").withDefault(10.0).range(0, 1e6).inUnit("1/s"),
        sdk::param("max_acceleration", ParamType::Double, "saturation of the servo").withDefault(5.0).above(0).inUnit("rad/s^2")};
    i.capabilities = {"soft"};
    return i;
}

std::unique_ptr<sdk::Constraint> JointAttractionProvider::create(const sdk::SceneModel& model, const sdk::ParamValues& params,
                                                                 sdk::Diagnostics& diag) const {
    JointAttractionOptions o;
    o.robot = model.findRobot(params.getString("robot"));
    if (model.robots[o.robot].goal.configuration.empty()) {
        diag.error("/robot", "joint_attraction: robot \"" + model.robots[o.robot].name +
                                 "\" has no joint-space goal (give its goal a \"configuration\")");
        return nullptr;
    }
    o.stiffness = params.getDouble("stiffness");
    o.damping = params.getDouble("damping");
    o.maxAcceleration = params.getDouble("max_acceleration");
    return std::make_unique<JointAttraction>(model, params.getDouble("priority"), o);
}

}  // namespace protoplan::plugins::constraints_standard
