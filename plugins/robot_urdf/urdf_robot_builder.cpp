#include "urdf_robot_builder.h"

#include "articulated.h"

#include "protoplan/mesh.h"
#include "protoplan/util/appearance.h"
#include "protoplan/util/pose_params.h"

#include <algorithm>
#include <filesystem>
#include <map>

namespace protoplan::plugins::robot_urdf {

using sdk::childPointer;
using sdk::param;
using sdk::ParamType;
namespace fs = std::filesystem;

sdk::ProviderInfo UrdfRobotBuilder::info() const {
    sdk::ProviderInfo i;
    i.name = "urdf";
    i.version = PROTOPLAN_PLUGIN_VERSION;
    i.summary = "an arm from a URDF (and SRDF): links lumped over fixed joints, joints held by point constraints (entries with \"urdf\")";
    i.parameters = {param("urdf", ParamType::Object, "URDF file, or {file, search_roots, srdf}"),
                    param("base", ParamType::Object, "pose of the URDF's root link").optional(),
                    param("base_attached_to", ParamType::String, "a body the base is fixed to").optional(),
                    param("start_configuration", ParamType::Object, "{joint: position} at t = 0").optional(),
                    param("end_effector", ParamType::String, "the link the goal and waypoints refer to"),
                    param("goal", ParamType::Object, "end-effector pose, {configuration} or {end_of_path}"),
                    param("waypoints", ParamType::Vec3List, "user waypoints of the end effector, m").optional(),
                    param("self_collision", ParamType::Bool, "links not joined to each other must not touch").optional()};
    return i;
}

std::optional<sdk::RobotBuild> UrdfRobotBuilder::doBuild(const sdk::RobotBuildRequest& rq) const {
    const auto& j = rq.entry;
    const std::string& ptr = rq.pointer;
    const std::string& name = rq.name;
    auto& diag = rq.diag;
    sdk::RobotBuild out;
    const std::string owner = "robot \"" + name + "\"";
    const std::vector<sdk::ParamSpec> specs = {
        param("name", ParamType::String, "unique name"),
        param("type", ParamType::Enum, "robot type").withDefault("articulated").oneOf({"articulated"}),
        param("urdf", ParamType::Object, "URDF file, or {file, search_roots, srdf}"),
        param("base", ParamType::Object, "pose of the URDF's root link in the world (or in base_attached_to)")
            .withDefault(nlohmann::json::object()),
        param("base_attached_to", ParamType::String, "a body the base is fixed to, moving with it").optional(),
        param("start_configuration", ParamType::Object, "{joint: position} at t = 0 (rad or m); others 0")
            .withDefault(nlohmann::json::object()),
        param("end_effector", ParamType::String, "the link whose frame the goal and waypoints refer to"),
        param("goal", ParamType::Object, "end-effector pose (position, orientation, tolerances), {configuration} or {end_of_path}"),
        param("waypoints", ParamType::Vec3List, "user waypoints of the end effector, m").withDefault(nlohmann::json::array()),
        param("self_collision", ParamType::Bool, "links not joined to each other must not touch").withDefault(true),
        param("color", ParamType::Vec3, "linear RGB in [0, 1]; default: the URDF's colours").optional(),
        param("material", ParamType::Object, "{specular, shininess, opacity} for pictures").optional()};
    const int before = diag.errorCount();
    nlohmann::json copy = j;
    if (j["urdf"].is_string()) copy["urdf"] = nlohmann::json::object();
    sdk::ParamValues v = sdk::resolveParams(specs, copy, ptr, {}, nullptr, owner, diag);
    if (diag.errorCount() != before) return std::nullopt;

    // The description.
    const std::string uptr = childPointer(ptr, "urdf");
    std::string file;
    std::vector<fs::path> roots;
    std::string srdf;
    if (j["urdf"].is_string()) {
        file = j["urdf"].get<std::string>();
    } else {
        const sdk::ParamValues u = sdk::resolveParams(
            {param("file", ParamType::String, "the .urdf file, relative to the study"),
             param("search_roots", ParamType::Array, "directories package:// URIs are looked for in (default: the URDF's "
                                                     "directory and its parent)").withDefault(nlohmann::json::array()),
             param("srdf", ParamType::String, "SRDF whose disable_collisions pairs are never checked").optional()},
            j["urdf"], uptr, {}, nullptr, owner + " urdf", diag);
        if (diag.errorCount() != before) return std::nullopt;
        file = u.getString("file");
        for (std::size_t i = 0; i < u.get("search_roots").size(); ++i) {
            const auto& r = u.get("search_roots")[i];
            if (!r.is_string()) {
                diag.error(childPointer(childPointer(uptr, "search_roots"), i), "a search root is a directory name (string)");
                continue;
            }
            roots.push_back((rq.studyDir / r.get<std::string>()).lexically_normal());
        }
        if (u.has("srdf")) srdf = (rq.studyDir / u.getString("srdf")).lexically_normal().string();
    }
    const fs::path urdfPath = (rq.studyDir / file).lexically_normal();
    if (roots.empty()) roots = {urdfPath.parent_path(), urdfPath.parent_path().parent_path()};
    sdk::ImportRequest req;
    req.file = urdfPath;
    req.searchRoots = roots;
    req.options = sdk::ParamValues(nlohmann::json{{"srdf", srdf}});
    std::string importer;
    std::vector<std::string> tried;
    sdk::ImportResult r = rq.services.importDescription(req, "robot", importer, tried);
    if (r.status == sdk::ImportStatus::NotFound) {
        diag.error(uptr, owner + ": URDF file \"" + file + "\" does not exist (looked for " + urdfPath.string() + ")");
        return std::nullopt;
    }
    if (r.status == sdk::ImportStatus::NotHandled) {
        diag.error(uptr, owner + ": no robot importer reads \"" + file + "\"; robot importers: " + sdk::joinNames(tried));
        return std::nullopt;
    }
    rq.services.reportImport(r.diagnostics, uptr, owner, file, importer, "urdf");  // warnings too (missing visuals)
    if (r.status != sdk::ImportStatus::Loaded) {
        if (!r.diagnostics.hasErrors()) diag.error(uptr, owner + ": \"" + file + "\" could not be imported by " + importer);
        return std::nullopt;
    }

    // Bodies and joints at the start configuration.
    ArticulatedSpec spec;
    spec.robot = name;
    spec.robotIndex = rq.robotIndex;
    spec.firstBody = rq.firstBody;
    spec.base = sdk::parsePose(v.get("base"), childPointer(ptr, "base"), owner + " base", {}, diag);
    const std::string sptr = childPointer(ptr, "start_configuration");
    for (const auto& [k, q] : v.get("start_configuration").items()) {
        if (!q.is_number()) {
            diag.error(childPointer(sptr, k), "a joint position is a number (rad or m), got " + q.dump());
            continue;
        }
        spec.start[k] = q.get<double>();
    }
    std::vector<std::string> errors;
    ArticulatedRobot built = buildArticulated(r.scene, spec, errors);
    for (const auto& e : errors) diag.error(sptr, owner + ": " + e);
    const std::string eeName = v.getString("end_effector");
    const auto ee = built.frames.find(eeName);
    if (ee == built.frames.end()) {
        std::vector<std::string> links;
        for (const auto& [l, f] : built.frames) links.push_back(l);
        diag.error(childPointer(ptr, "end_effector"), owner + ": no link named \"" + eeName + "\"; links: " + sdk::joinNames(links));
    }
    if (diag.errorCount() != before) return std::nullopt;

    sdk::Robot& robot = out.robot;
    robot.name = name;
    robot.type = v.getString("type");
    robot.properties.pullScale = double(built.bodies.size());
    robot.selfCollision = v.getBool("self_collision");
    robot.referenceBody = ee->second.first;
    robot.referenceFrame = ee->second.second;
    for (const auto& [l, f] : built.frames) robot.frames.push_back({l, f.first, f.second});
    robot.waypoints = v.getVec3List("waypoints");
    const bool colorGiven = v.has("color");
    for (auto& b : built.bodies) {
        b.meshFile = file;
        if (colorGiven) b.color = sdk::colorFrom(v, ptr, sdk::kRobotColor, diag);
        else if (b.color == sdk::Body().color) b.color = sdk::kRobotColor;  // no colour in the URDF
        sdk::applyMaterial(v, ptr, b, diag);
        robot.bodies.push_back(rq.firstBody + int(out.bodies.size()));
        out.bodies.push_back(std::move(b));
    }
    for (std::size_t k = 0; k < built.joints.size(); ++k) {
        robot.joints.push_back(rq.firstJoint + int(out.joints.size()));
        out.joints.push_back(built.joints[k]);
    }
    out.allowedPairs = built.disabledPairs;
    robot.start = robot.reference(out.bodies[std::size_t(robot.referenceBody - rq.firstBody)].initialPose);

    // The goal: an end-effector pose (in the world or on a body), or a joint configuration.
    const std::string gptr = childPointer(ptr, "goal");
    const auto& gj = v.get("goal");
    const std::vector<sdk::ParamSpec> common = {
        param("hold_time", ParamType::Double, "stay within tolerance this long before the goal counts").withDefault(0.0).atLeast(0).inUnit("s")};
    if (gj.contains("end_of_path")) {
        std::vector<sdk::ParamSpec> gs = common;
        gs.push_back(param("end_of_path", ParamType::Bool, "the goal is the last milestone of the sampler's path"));
        gs.push_back(param("tolerance", ParamType::Double, "position tolerance").withDefault(1e-3).above(0).inUnit("m"));
        const sdk::ParamValues g = sdk::resolveParams(gs, gj, gptr, {}, nullptr, owner + " goal", diag);
        if (diag.errorCount() != before) return std::nullopt;
        if (!g.getBool("end_of_path")) {
            diag.error(childPointer(gptr, "end_of_path"), owner + " goal: \"end_of_path\" is only ever true; give \"position\" "
                                                                  "or \"configuration\" for another goal");
            return std::nullopt;
        }
        robot.goal.endOfPath = true;
        robot.goal.positionTolerance = g.getDouble("tolerance");
        robot.goal.holdTime = g.getDouble("hold_time");
        robot.goal.position = robot.start.position;  // until the sampler lays the path
    } else if (gj.contains("configuration")) {
        std::vector<sdk::ParamSpec> gs = common;
        gs.push_back(param("configuration", ParamType::Object, "{joint: position} (rad or m)"));
        gs.push_back(param("joint_tolerance", ParamType::Double, "per joint").withDefault(0.01).above(0));
        const sdk::ParamValues g = sdk::resolveParams(gs, gj, gptr, {}, nullptr, owner + " goal", diag);
        if (diag.errorCount() != before) return std::nullopt;
        std::map<std::string, double> target;
        for (const auto& [k, q] : g.get("configuration").items()) {
            const std::string qp = childPointer(childPointer(gptr, "configuration"), k);
            const auto it = std::find(built.jointNames.begin(), built.jointNames.end(), k);
            if (!q.is_number() || it == built.jointNames.end()) {
                diag.error(qp, owner + ": goal configuration entries are movable joints with numbers; joints: " +
                                    sdk::joinNames(built.jointNames));
                continue;
            }
            const int ji = robot.joints[1 + std::size_t(it - built.jointNames.begin())];
            const sdk::Joint& jt = out.joints[std::size_t(ji - rq.firstJoint)];
            const double x = q.get<double>();
            if (jt.limited && (x < jt.lower || x > jt.upper))
                diag.error(qp, owner + ": joint \"" + k + "\" goal " + q.dump() + " is outside its limits [" + std::to_string(jt.lower) +
                                    ", " + std::to_string(jt.upper) + "]");
            target[k] = x;
            robot.goal.configuration.emplace_back(ji, x);
        }
        robot.goal.jointTolerance = g.getDouble("joint_tolerance");
        robot.goal.holdTime = g.getDouble("hold_time");
        const auto poses = articulatedPoses(built, target);
        const sdk::Pose eePose = robot.reference(poses[std::size_t(robot.referenceBody - spec.firstBody)]);
        robot.goal.position = eePose.position;
        robot.goal.orientation = eePose.orientation;
        robot.goal.hasOrientation = true;
        robot.goal.positionTolerance = 1e30;  // the joints decide
        robot.goal.orientationTolerance = 1e30;
    } else {
        std::vector<sdk::ParamSpec> gs = common;
        gs.push_back(param("tolerance", ParamType::Double, "position tolerance").withDefault(1e-3).above(0).inUnit("m"));
        gs.push_back(param("orientation_tolerance", ParamType::Double, "orientation tolerance").withDefault(0.05).above(0).inUnit("rad"));
        gs.push_back(param("attached_to", ParamType::String, "a body the goal pose is given in and moves with").optional());
        if (!gj.contains("position"))
            diag.error(gptr, owner + " goal needs \"position\" (end-effector position, m), \"configuration\" ({joint: position}) "
                              "or \"end_of_path\": true");
        sdk::ParamValues g;
        const sdk::Pose goal = sdk::parsePose(gj, gptr, owner + " goal", gs, diag, &g);
        if (diag.errorCount() != before) return std::nullopt;
        robot.goal.position = goal.position;
        if (auto q = sdk::orientationFrom(g, gptr, diag)) {
            robot.goal.hasOrientation = true;
            robot.goal.orientation = *q;
        }
        robot.goal.local = sdk::Pose{goal.position, robot.goal.hasOrientation ? robot.goal.orientation : sdk::Quat::Identity()};
        robot.goal.positionTolerance = g.getDouble("tolerance");
        robot.goal.orientationTolerance = g.getDouble("orientation_tolerance");
        robot.goal.holdTime = g.getDouble("hold_time");
        if (g.has("attached_to")) out.attachments.push_back({g.getString("attached_to"), childPointer(gptr, "attached_to"), false});
    }
    if (v.has("base_attached_to")) out.attachments.push_back({v.getString("base_attached_to"), childPointer(ptr, "base_attached_to"), true});
    if (diag.errorCount() != before) return std::nullopt;
    return out;
}

}  // namespace protoplan::plugins::robot_urdf
