#include "path_following.h"
#include "saturate.h"

#include <sstream>

namespace protoplan::plugins::constraints_standard {

PathFollowing::PathFollowing(const sdk::SceneModel& model, double priority, const PathFollowingOptions& o)
    : sdk::SoftConstraint(priority), model_(model), o_(o), body_(model.robots[o.robot].referenceBody) {
    if (o_.threshold <= 0) o_.threshold = model.bodies[body_].boundingRadius;
    mass_ = model.pullMass(o_.robot);
}

std::string PathFollowing::describe() const {
    std::ostringstream os;
    os << "path_following(" << model_.robots[o_.robot].name << ", r " << o_.threshold << " m, " << o_.speed << " m/s)";
    return os.str();
}

void PathFollowing::computeForces(const sdk::ForceContext& ctx, std::span<sdk::Wrench> wrenches) {
    const auto& path = ctx.state.robots[o_.robot].guide.milestones;
    const auto& s = ctx.state.bodies[body_];
    const sdk::Body& body = model_.bodies[body_];
    const auto& robot = model_.robots[o_.robot];
    const sdk::Vec3 com = s.pose.transformPoint(body.centerOfMass);
    // Milestones are for the reference frame. A rigid robot follows the path with its centre of
    // mass, offset as the body is now; an articulated one with its end effector, pulled there.
    const bool articulated = robot.type != "rigid";  // articulated arms and chains: the reference frame
    const sdk::Vec3 c = articulated ? robot.reference(s.pose).position : com;
    const sdk::Vec3 offset = articulated ? sdk::Vec3::Zero() : sdk::Vec3(c - s.pose.position);
    if (!started_ || path != guide_) {
        origin_ = started_ ? sdk::Vec3(c - offset) : model_.robots[o_.robot].start.position;
        guide_ = path;
        segment_ = 0;
        started_ = true;
    }
    auto point = [&](int i) { return sdk::Vec3((i == 0 ? origin_ : path[i - 1]) + offset); };
    const int n = int(path.size()) + 1;
    if (n < 2) return;
    // A milestone within r counts as reached: head for the next one. Then the nearest point of
    // the remaining path; progress never goes back.
    while (segment_ < n - 2 && (point(segment_ + 1) - c).norm() < o_.threshold) ++segment_;
    int best = segment_;
    double bestD = std::numeric_limits<double>::infinity();
    sdk::Vec3 nearest = c;
    for (int i = segment_; i < n - 1; ++i) {
        const sdk::Vec3 a = point(i), b = point(i + 1);
        const sdk::Vec3 q = a + sdk::closestOnSegment(c, a, b) * (b - a);
        const double d = (q - c).norm();
        if (d < bestD - 1e-12) {
            bestD = d;
            best = i;
            nearest = q;
        }
    }
    segment_ = best;
    sdk::Vec3 dir;
    double speed = o_.speed;
    const sdk::Vec3 goal = point(n - 1);
    if (bestD > o_.threshold) {
        dir = (nearest - c).normalized();
    } else if (segment_ == n - 2 && (goal - c).norm() < o_.threshold) {
        dir = (goal - c).norm() > 1e-12 ? sdk::Vec3((goal - c).normalized()) : sdk::Vec3::Zero();
        speed *= (goal - c).norm() / o_.threshold;  // arrive, do not overshoot
    } else {
        const sdk::Vec3 t = point(segment_ + 1) - point(segment_);
        dir = t.norm() > 0 ? sdk::Vec3(t.normalized()) : sdk::Vec3::Zero();
    }
    const sdk::Vec3 v = s.linearVelocity + s.angularVelocity.cross(c - com);
    const sdk::Vec3 f = mass_ * saturate(o_.gain * (speed * dir - v), o_.maxAcceleration);
    wrenches[body_].force += f;
    wrenches[body_].torque += (c - com).cross(f);
}

sdk::ProviderInfo PathFollowingProvider::info() const {
    sdk::ProviderInfo i;
    i.name = "path_following";
    i.version = PROTOPLAN_PLUGIN_VERSION;
    i.summary = "soft: follows the robot's guiding path (pull to the nearest path point beyond r, else push along it)";
    using sdk::ParamType;
    i.parameters = {
        sdk::param("robot", ParamType::RobotName, "the robot it guides"),
        sdk::param("priority", ParamType::Double, "scales the force").withDefault(1.0).range(0, 1),
        sdk::param("threshold", ParamType::Double, "r; 0 = radius of the body's bounding sphere").withDefault(0.0).atLeast(0).inUnit("m"),
        sdk::param("speed", ParamType::Double, "speed along the path").withDefault(0.05).above(0).inUnit("m/s"),
        sdk::param("gain", ParamType::Double, "velocity servo gain").withDefault(10.0).above(0).inUnit("1/s"),
        sdk::param("max_acceleration", ParamType::Double, "saturation").withDefault(1.0).above(0).inUnit("m/s^2")};
    i.capabilities = {"soft"};
    return i;
}

std::unique_ptr<sdk::Constraint> PathFollowingProvider::create(const sdk::SceneModel& model, const sdk::ParamValues& params,
                                                               sdk::Diagnostics&) const {
    PathFollowingOptions o;
    o.robot = model.findRobot(params.getString("robot"));
    o.threshold = params.getDouble("threshold");
    o.speed = params.getDouble("speed");
    o.gain = params.getDouble("gain");
    o.maxAcceleration = params.getDouble("max_acceleration");
    return std::make_unique<PathFollowing>(model, params.getDouble("priority"), o);
}

}  // namespace protoplan::plugins::constraints_standard
