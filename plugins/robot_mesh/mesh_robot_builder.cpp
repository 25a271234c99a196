#include "mesh_robot_builder.h"

#include "protoplan/mesh.h"
#include "protoplan/util/appearance.h"
#include "protoplan/util/pose_params.h"

#include <Eigen/Eigenvalues>

#include <algorithm>

namespace protoplan::plugins::robot_mesh {
namespace {

using sdk::childPointer;
using sdk::param;
using sdk::ParamType;

std::vector<sdk::ParamSpec> entrySpecs() {
    std::vector<sdk::ParamSpec> specs = {
        param("name", ParamType::String, "unique name"),
        param("type", ParamType::Enum, "robot type: a rigid body, or a deformable one whose vertices are simulated")
            .withDefault("rigid").oneOf({"deformable", "rigid"}),
        param("mesh", ParamType::Object, "mesh file or {file, scale, up_axis}"),
        param("start", ParamType::Object, "start pose").withDefault(nlohmann::json::object()),
        param("goal", ParamType::Object, "goal position (and orientation) with tolerances"),
        param("waypoints", ParamType::Array, "user waypoints of the mesh-frame origin: [x, y, z] (m), or {position, turn: {axis, "
                                             "angle_deg}} to turn on the way there (the angle may exceed 180: a screw)")
            .withDefault(nlohmann::json::array()),
        param("density", ParamType::Double, "for mass properties from a closed mesh").withDefault(1000.0).above(0).inUnit("kg/m^3"),
        param("mass", ParamType::Double, "overrides the mass from density").optional().above(0).inUnit("kg"),
        param("inertia", ParamType::Array, "[ixx, iyy, izz(, ixy, ixz, iyz)] about the centre of mass").optional(),
        param("center_of_mass", ParamType::Vec3, "in the mesh frame, m").optional(),
        param("options", ParamType::Object, "settings of its robot type, checked by its dynamics (a deformable robot's "
                                            "model and material)").withDefault(nlohmann::json::object())};
    for (auto& s : sdk::appearanceSpecs()) specs.push_back(s);
    return specs;
}

// Waypoints: positions, or positions with a turn of the reference frame on the way there.
void readWaypoints(const nlohmann::json& list, const std::string& ptr, const std::string& owner, sdk::Robot& robot,
                   sdk::Diagnostics& diag) {
    bool turns = false;
    for (const auto& w : list) turns |= w.is_object();
    for (std::size_t i = 0; i < list.size(); ++i) {
        const auto& w = list[i];
        const std::string wp = childPointer(ptr, i);
        if (const auto p = sdk::vec3FromJson(w)) {
            robot.waypoints.push_back(*p);
            if (turns) robot.waypointTurns.push_back({});
            continue;
        }
        if (!w.is_object()) {
            diag.error(wp, owner + ": a waypoint is [x, y, z] or {\"position\": [x, y, z], \"turn\": {\"axis\": [x, y, z], \"angle_deg\": a}}, got " + w.dump());
            continue;
        }
        const int before = diag.errorCount();
        const sdk::ParamValues v = sdk::resolveParams(
            {param("position", ParamType::Vec3, "where the reference point goes, m"),
             param("turn", ParamType::Object, "{axis: [x, y, z] world, angle_deg}: the turn on the way there, from the last waypoint's "
                                              "orientation (the start's for the first); the angle may exceed 180")
                 .optional()},
            w, wp, {}, nullptr, owner + " waypoint", diag);
        if (diag.errorCount() != before) continue;
        sdk::Robot::Turn turn;
        if (v.has("turn")) {
            const sdk::ParamValues t = sdk::resolveParams(
                {param("axis", ParamType::Vec3, "turn axis, world frame"), param("angle_deg", ParamType::Double, "signed, about the axis (right hand)").inUnit("deg")},
                v.get("turn"), childPointer(wp, "turn"), {}, nullptr, owner + " waypoint turn", diag);
            if (diag.errorCount() != before) continue;
            turn.axis = t.getVec3("axis");
            if (turn.axis.norm() < 1e-12) {
                diag.error(childPointer(childPointer(wp, "turn"), "axis"), owner + ": a turn's axis is a non-zero direction");
                continue;
            }
            turn.axis.normalize();
            turn.angle = t.getDouble("angle_deg") * M_PI / 180;
        }
        robot.waypoints.push_back(v.getVec3("position"));
        robot.waypointTurns.push_back(turn);
    }
}

}  // namespace

sdk::ProviderInfo MeshRobotBuilder::info() const {
    sdk::ProviderInfo i;
    i.name = "mesh";
    i.version = PROTOPLAN_PLUGIN_VERSION;
    i.summary = "a rigid or deformable robot made of one mesh (entries with \"mesh\")";
    i.parameters = entrySpecs();
    return i;
}

void massProperties(sdk::Body& body, const sdk::ParamValues& v, const std::string& ptr, sdk::Diagnostics& diag) {
    const auto mp = body.closed ? sdk::massProperties(*body.mesh, v.getDouble("density")) : std::nullopt;
    if (mp) {
        body.mass = mp->mass;
        body.centerOfMass = mp->centerOfMass;
        body.inertia = mp->inertia;
    }
    if (v.has("mass")) {
        const double m = v.getDouble("mass");
        if (mp) body.inertia *= m / mp->mass;
        body.mass = m;
    }
    if (v.has("center_of_mass")) body.centerOfMass = v.getVec3("center_of_mass");
    if (v.has("inertia")) {
        const auto& in = v.get("inertia");
        const bool numbers = std::all_of(in.begin(), in.end(), [](const auto& x) { return x.is_number(); });
        if (!numbers || (in.size() != 3 && in.size() != 6)) {
            diag.error(childPointer(ptr, "inertia"),
                       "inertia must be [ixx, iyy, izz] or [ixx, iyy, izz, ixy, ixz, iyz] in kg m^2 "
                       "about the centre of mass, got " + in.dump());
            return;
        }
        sdk::Mat3 I = sdk::Mat3::Zero();
        I(0, 0) = in[0];
        I(1, 1) = in[1];
        I(2, 2) = in[2];
        if (in.size() == 6) {
            I(0, 1) = I(1, 0) = in[3];
            I(0, 2) = I(2, 0) = in[4];
            I(1, 2) = I(2, 1) = in[5];
        }
        if (Eigen::SelfAdjointEigenSolver<sdk::Mat3>(I).eigenvalues().minCoeff() <= 0) {
            diag.error(childPointer(ptr, "inertia"), "inertia must be positive definite, got " + in.dump());
            return;
        }
        body.inertia = I;
    }
    if (mp) return;
    if (!v.has("mass") || !v.has("inertia")) {
        diag.error(ptr, "robot \"" + body.name + "\": its mesh is not a closed surface — " + sdk::surfaceReport(*body.mesh).describe() +
                            " — so mass properties cannot be computed from it; give \"mass\" and \"inertia\" (and \"center_of_mass\", "
                            "else the surface's centroid is used), or close the mesh");
        return;
    }
    if (!v.has("center_of_mass")) {
        body.centerOfMass = sdk::surfaceCentroid(*body.mesh);
        const auto& c = body.centerOfMass;
        diag.warning(childPointer(ptr, "center_of_mass"),
                     "robot \"" + body.name + "\": its mesh is open, so its centre of mass is taken at the surface's centroid [" +
                         std::to_string(c.x()) + ", " + std::to_string(c.y()) + ", " + std::to_string(c.z()) +
                         "] (mesh frame, m); give \"center_of_mass\" to set it");
    }
}

std::optional<sdk::RobotBuild> MeshRobotBuilder::doBuild(const sdk::RobotBuildRequest& rq) const {
    const auto& j = rq.entry;
    const std::string& ptr = rq.pointer;
    const std::string owner = "robot \"" + rq.name + "\"";
    auto& diag = rq.diag;
    const int before = diag.errorCount();
    nlohmann::json copy = j;
    if (j.contains("mesh") && j["mesh"].is_string()) copy["mesh"] = nlohmann::json::object();
    const sdk::ParamValues v = sdk::resolveParams(entrySpecs(), copy, ptr, {}, nullptr, owner, diag);
    if (diag.errorCount() != before) return std::nullopt;

    sdk::RobotBuild out;
    sdk::Robot& robot = out.robot;
    robot.name = rq.name;
    robot.type = v.getString("type");
    const bool deformable = robot.type == "deformable";
    robot.properties.deformable = deformable;
    sdk::Body body;
    body.name = rq.name;
    body.role = sdk::BodyRole::Robot;
    body.robot = rq.robotIndex;
    body.mesh = rq.services.importMesh(j["mesh"], childPointer(ptr, "mesh"), owner, body.meshFile);
    robot.options = v.get("options");
    if (!deformable && !robot.options.empty())
        diag.error(childPointer(ptr, "options"), owner + ": a rigid robot has no options (they are for other robot types, "
                                                         "such as deformable)");
    // A deformable robot's vertices are its simulated points: seams split by the file format
    // are welded so that neighbouring triangles share them.
    if (deformable && body.mesh) body.mesh = std::make_shared<const sdk::Mesh>(sdk::weldVertices(*body.mesh));
    robot.start = sdk::parsePose(v.get("start"), childPointer(ptr, "start"), owner + " start", {}, diag);
    sdk::ParamValues gv;
    const std::vector<sdk::ParamSpec> goalExtra = {
        param("tolerance", ParamType::Double, "position tolerance").withDefault(1e-3).above(0).inUnit("m"),
        param("orientation_tolerance", ParamType::Double, "orientation tolerance").withDefault(0.05).above(0).inUnit("rad")};
    const std::string gptr = childPointer(ptr, "goal");
    if (!v.get("goal").contains("position"))
        diag.error(gptr, owner + " goal is missing required key \"position\" ([x, y, z]: goal of the mesh-frame origin, m)");
    const int gbefore = diag.errorCount();
    const sdk::Pose goal = sdk::parsePose(v.get("goal"), gptr, owner + " goal", goalExtra, diag, &gv);
    if (diag.errorCount() == gbefore) {
        robot.goal.position = goal.position;
        if (auto q = sdk::orientationFrom(gv, gptr, diag)) {
            robot.goal.hasOrientation = true;
            robot.goal.orientation = *q;
        }
        robot.goal.positionTolerance = gv.getDouble("tolerance");
        robot.goal.orientationTolerance = gv.getDouble("orientation_tolerance");
    }
    readWaypoints(v.get("waypoints"), childPointer(ptr, "waypoints"), owner, robot, diag);
    if (!body.mesh) return std::nullopt;
    body.closed = sdk::isClosed(*body.mesh);
    body.initialPose = robot.start;
    body.color = sdk::colorFrom(v, ptr, sdk::kRobotColor, diag);
    sdk::applyMaterial(v, ptr, body, diag);
    massProperties(body, v, ptr, diag);
    if (diag.errorCount() != before) return std::nullopt;
    robot.bodies = {rq.firstBody};
    robot.referenceBody = rq.firstBody;
    out.bodies.push_back(std::move(body));
    return out;
}

}  // namespace protoplan::plugins::robot_mesh
