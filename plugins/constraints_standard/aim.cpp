#include "aim.h"
#include "saturate.h"

#include <cmath>

namespace protoplan::plugins::constraints_standard {
namespace {

// The rotation vector (axis times angle) that turns unit u onto unit w.
sdk::Vec3 rotationBetween(const sdk::Vec3& u, const sdk::Vec3& w) {
    const sdk::Vec3 c = u.cross(w);
    const double s = c.norm(), cosine = u.dot(w);
    const double angle = std::atan2(s, cosine);
    if (s > 1e-12) return c / s * angle;
    if (cosine > 0) return sdk::Vec3::Zero();
    // Opposite: any axis perpendicular to u.
    const sdk::Vec3 t = std::abs(u.x()) < 0.9 ? sdk::Vec3::UnitX() : sdk::Vec3::UnitY();
    return u.cross(t).normalized() * M_PI;
}

}  // namespace

Aim::Aim(const sdk::SceneModel& model, double priority, const AimOptions& o)
    : sdk::SoftConstraint(priority), model_(model), o_(o) {}

std::string Aim::describe() const {
    return "aim(" + model_.robots[o_.robot].name + " at " + model_.bodies[o_.target].name + ")";
}

void Aim::computeForces(const sdk::ForceContext& ctx, std::span<sdk::Wrench> wrenches) {
    const auto& robot = model_.robots[o_.robot];
    const int b = robot.referenceBody;
    const auto& s = ctx.state.bodies[b];
    const sdk::Pose tool = robot.reference(s.pose);
    const sdk::Pose& targetPose = ctx.state.bodies[o_.target].pose;
    sdk::PointResult near;
    ctx.collision.closestPoint({o_.target, targetPose, tool.position, o_.range}, near);
    if (!std::isfinite(near.distance) || near.distance < 1e-9) return;
    const sdk::Vec3 wanted = (near.point - tool.position).normalized();
    const sdk::Vec3 axis = tool.orientation * o_.axis;
    const sdk::Vec3 rot = rotationBetween(axis, wanted);
    const auto& body = model_.bodies[b];
    const sdk::Mat3 r = s.pose.orientation.toRotationMatrix();
    const double scale = model_.pullScale(o_.robot);
    const sdk::Vec3 alpha = saturate(o_.stiffness * rot, o_.maxAngularAcceleration) - o_.damping * s.angularVelocity;
    wrenches[b].torque += scale * (r * body.inertia * r.transpose() * alpha);
}

sdk::ProviderInfo AimProvider::info() const {
    sdk::ProviderInfo i;
    i.name = "aim";
    i.version = PROTOPLAN_PLUGIN_VERSION;
    i.summary = "soft: turns a tool axis of the end effector onto the target surface's local normal (a spray gun's aim)";
    using sdk::ParamType;
    i.parameters = {
        sdk::param("robot", ParamType::RobotName, "the robot whose end effector it turns"),
        sdk::param("target", ParamType::BodyName, "the surface aimed at"),
        sdk::param("axis", ParamType::Vec3, "tool axis in the end-effector frame").withDefault({0, 0, 1}),
        sdk::param("priority", ParamType::Double, "scales the torque").withDefault(1.0).range(0, 1),
        sdk::param("stiffness", ParamType::Double, "angular acceleration per radian of aim error").withDefault(25.0).range(0, 1e6).inUnit("1/s^2"),
        sdk::param("damping", ParamType::Double, "per rad/s of the end effector's angular velocity").withDefault(10.0).range(0, 1e6).inUnit("1/s"),
        sdk::param("max_angular_acceleration", ParamType::Double, "saturation of the spring").withDefault(10.0).above(0).inUnit("rad/s^2"),
        sdk::param("range", ParamType::Double, "no torque when the surface is farther than this; 0: any distance")
            .withDefault(0.0).atLeast(0).inUnit("m")};
    i.capabilities = {"soft"};
    return i;
}

std::unique_ptr<sdk::Constraint> AimProvider::create(const sdk::SceneModel& model, const sdk::ParamValues& params,
                                                     sdk::Diagnostics& diag) const {
    AimOptions o;
    o.robot = model.findRobot(params.getString("robot"));
    o.target = model.findBody(params.getString("target"));
    if (!model.bodies[o.target].mesh || model.bodies[o.target].mesh->empty()) {
        diag.error("/target", "aim: body \"" + model.bodies[o.target].name + "\" has no surface to aim at");
        return nullptr;
    }
    if (model.bodies[o.target].robot == o.robot) {
        diag.error("/target", "aim: the target must not be a body of the robot itself");
        return nullptr;
    }
    const sdk::Vec3 axis = params.getVec3("axis");
    if (axis.norm() < 1e-12) {
        diag.error("/axis", "aim: the tool axis must be a non-zero direction");
        return nullptr;
    }
    o.axis = axis.normalized();
    o.stiffness = params.getDouble("stiffness");
    o.damping = params.getDouble("damping");
    o.maxAngularAcceleration = params.getDouble("max_angular_acceleration");
    if (params.getDouble("range") > 0) o.range = params.getDouble("range");
    return std::make_unique<Aim>(model, params.getDouble("priority"), o);
}

}  // namespace protoplan::plugins::constraints_standard
