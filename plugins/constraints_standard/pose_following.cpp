#include "pose_following.h"
#include "saturate.h"

#include <sstream>

namespace protoplan::plugins::constraints_standard {

PoseFollowing::PoseFollowing(const sdk::SceneModel& model, double priority, const PoseFollowingOptions& o)
    : sdk::SoftConstraint(priority), model_(model), o_(o), body_(model.robots[o.robot].referenceBody), mass_(model.pullMass(o.robot)) {}

std::string PoseFollowing::describe() const {
    std::ostringstream os;
    os << "pose_following(" << model_.robots[o_.robot].name << ", " << o_.speed << " m/s, " << o_.angularSpeed << " rad/s)";
    return os.str();
}

void PoseFollowing::computeForces(const sdk::ForceContext& ctx, std::span<sdk::Wrench> wrenches) {
    const auto& robot = model_.robots[o_.robot];
    const auto& rs = ctx.state.robots[o_.robot];
    if (rs.guide.milestones.empty()) return;
    const auto& s = ctx.state.bodies[body_];
    const sdk::Body& body = model_.bodies[body_];
    const sdk::Pose frame = robot.reference(s.pose);
    const sdk::Vec3 com = s.pose.transformPoint(body.centerOfMass);
    const std::size_t k = std::size_t(std::clamp(rs.milestone, 0, int(rs.guide.milestones.size()) - 1));
    // Towards the milestone's position.
    const sdk::Vec3 e = rs.guide.milestones[k] - frame.position;
    const double d = e.norm();
    const sdk::Vec3 vStar = d > 1e-15 ? sdk::Vec3(e / d * std::min(o_.speed, o_.gain * d)) : sdk::Vec3::Zero();
    const sdk::Vec3 v = s.linearVelocity + s.angularVelocity.cross(frame.position - com);
    const sdk::Vec3 f = mass_ * saturate(o_.gain * (vStar - v), o_.maxAcceleration);
    wrenches[body_].force += f;
    wrenches[body_].torque += (frame.position - com).cross(f);
    if (rs.guide.orientations.size() != rs.guide.milestones.size()) return;
    // Towards its orientation, the short way (milestones are less than half a turn apart).
    sdk::Quat err = rs.guide.orientations[k] * frame.orientation.conjugate();
    if (err.w() < 0) err.coeffs() *= -1;
    const Eigen::AngleAxisd aa(err.normalized());
    const sdk::Vec3 wStar = aa.angle() > 1e-15 ? sdk::Vec3(aa.axis() * std::min(o_.angularSpeed, o_.gain * aa.angle())) : sdk::Vec3::Zero();
    const sdk::Mat3 r = s.pose.orientation.toRotationMatrix();
    const sdk::Mat3 iWorld = r * body.inertia * r.transpose();
    wrenches[body_].torque += model_.pullScale(o_.robot) * (iWorld * saturate(o_.gain * (wStar - s.angularVelocity), o_.maxAngularAcceleration));
}

sdk::ProviderInfo PoseFollowingProvider::info() const {
    sdk::ProviderInfo i;
    i.name = "pose_following";
    i.version = PROTOPLAN_PLUGIN_VERSION;
    i.summary = "soft: servos the reference frame to its current milestone's position and orientation (screw motions, turns)";
    using sdk::ParamType;
    i.parameters = {
        sdk::param("robot", ParamType::RobotName, "the robot it guides"),
        sdk::param("priority", ParamType::Double, "scales force and torque").withDefault(1.0).range(0, 1),
        sdk::param("speed", ParamType::Double, "speed towards the milestone").withDefault(0.05).above(0).inUnit("m/s"),
        sdk::param("angular_speed", ParamType::Double, "turning speed towards its orientation").withDefault(1.0).above(0).inUnit("rad/s"),
        sdk::param("gain", ParamType::Double, "servo gain").withDefault(10.0).above(0).inUnit("1/s"),
        sdk::param("max_acceleration", ParamType::Double, "saturation").withDefault(1.0).above(0).inUnit("m/s^2"),
        sdk::param("max_angular_acceleration", ParamType::Double, "saturation").withDefault(20.0).above(0).inUnit("rad/s^2")};
    i.capabilities = {"soft"};
    return i;
}

std::unique_ptr<sdk::Constraint> PoseFollowingProvider::create(const sdk::SceneModel& model, const sdk::ParamValues& params,
                                                               sdk::Diagnostics&) const {
    PoseFollowingOptions o;
    o.robot = model.findRobot(params.getString("robot"));
    o.speed = params.getDouble("speed");
    o.angularSpeed = params.getDouble("angular_speed");
    o.gain = params.getDouble("gain");
    o.maxAcceleration = params.getDouble("max_acceleration");
    o.maxAngularAcceleration = params.getDouble("max_angular_acceleration");
    return std::make_unique<PoseFollowing>(model, params.getDouble("priority"), o);
}

}  // namespace protoplan::plugins::constraints_standard
