#include "box_robot_builder.h"

#include "protoplan/mesh.h"
#include "protoplan/util/appearance.h"
#include "protoplan/util/pose_params.h"

namespace protoplan::tests::robot_kind {
namespace {

using sdk::param;
using sdk::ParamType;

std::vector<sdk::ParamSpec> specs() {
    return {param("name", ParamType::String, "unique name"),
            param("box", ParamType::Object, "{size: [x, y, z] m, density: kg/m^3}"),
            param("start", ParamType::Object, "start pose").withDefault(nlohmann::json::object()),
            param("goal", ParamType::Object, "goal position with tolerance")};
}

}  // namespace

sdk::ProviderInfo BoxRobotBuilder::info() const {
    sdk::ProviderInfo i;
    i.name = "box";
    i.version = PROTOPLAN_PLUGIN_VERSION;
    i.summary = "a rigid box robot (test kind)";
    i.parameters = specs();
    return i;
}

std::optional<sdk::RobotBuild> BoxRobotBuilder::doBuild(const sdk::RobotBuildRequest& rq) const {
    const int before = rq.diag.errorCount();
    const sdk::ParamValues v = sdk::resolveParams(specs(), rq.entry, rq.pointer, {}, nullptr, "robot \"" + rq.name + "\"", rq.diag);
    if (rq.diag.errorCount() != before) return std::nullopt;
    const sdk::ParamValues box = sdk::resolveParams(
        {param("size", ParamType::Vec3, "edge lengths, m"), param("density", ParamType::Double, "kg/m^3").withDefault(1000.0).above(0)},
        v.get("box"), sdk::childPointer(rq.pointer, "box"), {}, nullptr, "box", rq.diag);
    if (rq.diag.errorCount() != before) return std::nullopt;
    const sdk::Vec3 size = box.getVec3("size");
    if ((size.array() <= 0).any()) {
        rq.diag.error(sdk::childPointer(sdk::childPointer(rq.pointer, "box"), "size"), "a box's edges must be positive lengths");
        return std::nullopt;
    }
    sdk::RobotBuild out;
    sdk::Body b;
    b.name = rq.name;
    b.role = sdk::BodyRole::Robot;
    b.robot = rq.robotIndex;
    b.mesh = std::make_shared<const sdk::Mesh>(sdk::makeBox(size));
    b.meshFile = "(box)";
    const auto mp = sdk::massProperties(*b.mesh, box.getDouble("density"));
    b.mass = mp->mass;
    b.centerOfMass = mp->centerOfMass;
    b.inertia = mp->inertia;
    b.color = sdk::kRobotColor;
    out.robot.name = rq.name;
    out.robot.type = "rigid";
    out.robot.start = sdk::parsePose(v.get("start"), sdk::childPointer(rq.pointer, "start"), "box start", {}, rq.diag);
    b.initialPose = out.robot.start;
    sdk::ParamValues g;
    const sdk::Pose goal = sdk::parsePose(
        v.get("goal"), sdk::childPointer(rq.pointer, "goal"), "box goal",
        {param("tolerance", ParamType::Double, "position tolerance").withDefault(1e-3).above(0).inUnit("m")}, rq.diag, &g);
    if (rq.diag.errorCount() != before) return std::nullopt;
    out.robot.goal.position = goal.position;
    out.robot.goal.positionTolerance = g.getDouble("tolerance");
    out.robot.bodies = {rq.firstBody};
    out.robot.referenceBody = rq.firstBody;
    out.bodies.push_back(std::move(b));
    return out;
}

}  // namespace protoplan::tests::robot_kind
