#include "torsion_springs.h"

#include <cmath>
#include <sstream>

namespace protoplan::plugins::constraints_standard {

TorsionSprings::TorsionSprings(const sdk::SceneModel& model, double priority, const TorsionSpringOptions& o)
    : sdk::SoftConstraint(priority), model_(model), o_(o) {}

std::string TorsionSprings::describe() const {
    std::ostringstream os;
    os << "torsion_springs(" << model_.robots[o_.robot].name << ", " << model_.robots[o_.robot].joints.size()
       << " joints, k_s " << o_.stiffness << ", k_d " << o_.damping << ")";
    return os.str();
}

void TorsionSprings::computeForces(const sdk::ForceContext& ctx, std::span<sdk::Wrench> wrenches) {
    const auto& robot = model_.robots[o_.robot];
    const auto& rs = ctx.state.robots[o_.robot];
    const bool reduced = rs.q.size() == robot.joints.size() && rs.qd.size() == robot.joints.size();
    if (!reduced) ctx.state.copyPoses(poses_);
    for (std::size_t k = 0; k < robot.joints.size(); ++k) {
        const sdk::Joint& j = model_.joints[robot.joints[k]];
        const bool slide = j.type == sdk::JointType::Prismatic;
        if ((slide && o_.skipPrismatic) || !(slide || j.type == sdk::JointType::Revolute || j.type == sdk::JointType::Continuous))
            continue;
        const auto& child = ctx.state.bodies[j.child];
        const sdk::Quat parentTurn = j.parent >= 0 ? ctx.state.bodies[j.parent].pose.orientation : sdk::Quat::Identity();
        const sdk::Vec3 a = parentTurn * (j.origin.orientation * j.axis).normalized();
        double q, qd;
        if (reduced) {
            q = rs.q[k], qd = rs.qd[k];
        } else {
            const sdk::Vec3 zero = sdk::Vec3::Zero();
            q = model_.jointPosition(j, poses_);
            qd = slide ? a.dot(child.linearVelocity - (j.parent >= 0 ? ctx.state.bodies[j.parent].linearVelocity : zero))
                       : a.dot(child.angularVelocity - (j.parent >= 0 ? ctx.state.bodies[j.parent].angularVelocity : zero));
        }
        double e = q - rest(k);
        if (j.type == sdk::JointType::Continuous) e = std::remainder(e, 2 * M_PI);
        const double tau = -o_.stiffness * e - o_.damping * qd;
        if (slide) {
            wrenches[j.child].force += tau * a;
            if (j.parent >= 0) wrenches[j.parent].force -= tau * a;
        } else {
            wrenches[j.child].torque += tau * a;
            if (j.parent >= 0) wrenches[j.parent].torque -= tau * a;
        }
    }
}

sdk::ProviderInfo TorsionSpringsProvider::info() const {
    sdk::ProviderInfo i;
    i.name = "torsion_springs";
    i.version = PROTOPLAN_PLUGIN_VERSION;
    i.summary = "soft: a torsion spring and damper on every joint of a robot, tau = -k_s (q - q_rest) - k_d qdot";
    using sdk::ParamType;
    i.parameters = {
        sdk::param("robot", ParamType::RobotName, "the robot whose joints are sprung"),
        sdk::param("priority", ParamType::Double, "scales the torques").withDefault(1.0).range(0, 1),
        sdk::param("stiffness", ParamType::Double, "k_s").withDefault(0.01).range(0, 1e6).inUnit("N m/rad"),
        sdk::param("damping", ParamType::Double, "k_d").withDefault(0.001).range(0, 1e6).inUnit("N m s/rad"),
        sdk::param("rest", ParamType::Array, "rest angles repeated along the joints ([0]: straight)")
            .withDefault(nlohmann::json::array({0.0})).inUnit("rad"),
        sdk::param("prismatic", ParamType::Bool, "spring prismatic (feed) joints too, towards their rest").withDefault(false)};
    i.capabilities = {"soft"};
    return i;
}

std::unique_ptr<sdk::Constraint> TorsionSpringsProvider::create(const sdk::SceneModel& model, const sdk::ParamValues& params,
                                                                sdk::Diagnostics& diag) const {
    TorsionSpringOptions o;
    o.robot = model.findRobot(params.getString("robot"));
    const auto& robot = model.robots[o.robot];
    if (robot.joints.empty()) {
        diag.error("/robot", "torsion_springs: robot \"" + robot.name + "\" has no joints");
        return nullptr;
    }
    o.stiffness = params.getDouble("stiffness");
    o.damping = params.getDouble("damping");
    o.skipPrismatic = !params.getBool("prismatic");
    const nlohmann::json& rest = params.get("rest");
    o.rest.clear();
    for (std::size_t k = 0; k < rest.size(); ++k) {
        if (!rest[k].is_number()) {
            diag.error("/rest/" + std::to_string(k), "torsion_springs: a rest angle is a number (rad), got " + rest[k].dump());
            return nullptr;
        }
        o.rest.push_back(rest[k].get<double>());
    }
    if (o.rest.empty()) {
        diag.error("/rest", "torsion_springs: give at least one rest angle (rad), e.g. [0] for a straight chain");
        return nullptr;
    }
    return std::make_unique<TorsionSprings>(model, params.getDouble("priority"), o);
}

}  // namespace protoplan::plugins::constraints_standard
