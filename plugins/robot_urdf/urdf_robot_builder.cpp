#include "urdf_robot_builder.h"

#include "articulated.h"
#include "moveit_request.h"

#include "protoplan/mesh.h"
#include "protoplan/util/appearance.h"
#include "protoplan/util/pose_params.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>
#include <tuple>

namespace protoplan::plugins::robot_urdf {

using sdk::childPointer;
using sdk::param;
using sdk::ParamType;
namespace fs = std::filesystem;

namespace {

// The keys of an arm's entry (info() documents them, doBuild() checks them).
std::vector<sdk::ParamSpec> entryKeys() {
    return {
        param("name", ParamType::String, "unique name"),
        param("type", ParamType::Enum, "robot type: the coordinates' (\"arm\" with coordinates reduced, \"articulated\" with points)")
            .optional().oneOf({"arm", "articulated"}),
        param("urdf", ParamType::Object, "URDF file, or {file, search_roots, srdf}"),
        param("coordinates", ParamType::Enum, "reduced: joints as coordinates, simulated by dynamics \"articulated\" (DCA), "
                                              "limits and contacts by impulses; points: links held by point constraints (SPEC 1), "
                                              "simulated by dynamics \"rigid\"")
            .withDefault("points").oneOf({"reduced", "points"}),
        param("base", ParamType::Object, "pose of the URDF's root link in the world (or in base_attached_to)")
            .withDefault(nlohmann::json::object()),
        param("base_attached_to", ParamType::String, "a body the base is fixed to, moving with it").optional(),
        param("start_configuration", ParamType::Object, "{joint: position} at t = 0 (rad or m); others 0 (or the request's)")
            .withDefault(nlohmann::json::object()),
        param("moveit_request", ParamType::String, "a MoveIt motion-plan request (YAML): its start state and joint goal").optional(),
        param("end_effector", ParamType::String, "the link whose frame the goal and waypoints refer to"),
        param("goal", ParamType::Object, "end-effector pose (position, orientation, tolerances), {configuration} or {end_of_path}; "
                                         "optional with a moveit_request").optional(),
        param("waypoints", ParamType::Vec3List, "user waypoints of the end effector, m").withDefault(nlohmann::json::array()),
        param("self_collision", ParamType::Bool, "links not joined to each other must not touch").withDefault(true),
        param("color", ParamType::Vec3, "linear RGB in [0, 1]; default: the URDF's colours").optional(),
        param("material", ParamType::Object, "{specular, shininess, opacity} for pictures").optional()};
}

std::string num(double v) {
    std::ostringstream os;
    os.precision(6);
    os << v;
    return os.str();
}

// A diagnostic in a file of its own (the request), at a line.
void fileError(sdk::Diagnostics& diag, const std::string& pointer, const std::string& file, int line, const std::string& message,
               bool warning = false) {
    sdk::Diagnostic d;
    d.severity = warning ? sdk::Severity::Warning : sdk::Severity::Error;
    d.file = file;
    d.line = line;
    d.pointer = pointer;
    d.message = message;
    diag.add(std::move(d));
}

}  // namespace

sdk::ProviderInfo UrdfRobotBuilder::info() const {
    sdk::ProviderInfo i;
    i.name = "urdf";
    i.version = PROTOPLAN_PLUGIN_VERSION;
    i.summary = "an arm from a URDF (and SRDF): links lumped over fixed joints, joints in reduced coordinates (DCA) or held by "
                "point constraints, mimic joints followed; start and goal from the entry or a MoveIt request (entries with \"urdf\")";
    for (auto& p : entryKeys())
        if (p.name != "name") i.parameters.push_back(p);
    return i;
}

std::optional<sdk::RobotBuild> UrdfRobotBuilder::doBuild(const sdk::RobotBuildRequest& rq) const {
    const auto& j = rq.entry;
    const std::string& ptr = rq.pointer;
    const std::string& name = rq.name;
    auto& diag = rq.diag;
    sdk::RobotBuild out;
    const std::string owner = "robot \"" + name + "\"";
    const std::vector<sdk::ParamSpec> specs = entryKeys();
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

    // A MoveIt motion-plan request: its start state and joint goal, by URDF joint name.
    const std::string coordinates = v.getString("coordinates");
    const std::string type = coordinates == "reduced" ? "arm" : "articulated";
    if (v.has("type") && v.getString("type") != type)
        diag.error(childPointer(ptr, "type"), owner + ": type \"" + v.getString("type") + "\" is not that of coordinates \"" +
                                                  coordinates + "\" (\"" + type + "\"); leave \"type\" out or change \"coordinates\"");
    const std::string mptr = childPointer(ptr, "moveit_request");
    std::optional<MoveitRequest> request;
    std::string requestFile;
    if (v.has("moveit_request")) {
        requestFile = (rq.studyDir / v.getString("moveit_request")).lexically_normal().string();
        std::vector<std::string> errors;
        request = readMoveitRequest(requestFile, errors);
        for (const auto& e : errors) diag.error(mptr, owner + " moveit_request: " + e);
    }
    if (!v.has("goal") && !(request && !request->goal.empty()))
        diag.error(ptr, owner + " needs a \"goal\" (an end-effector pose, {\"configuration\"} or {\"end_of_path\": true}), or a "
                                "\"moveit_request\" with goal joint constraints");
    if (diag.errorCount() != before) return std::nullopt;
    // The URDF's joints by name: movable ones, and the fixed ones a request may list at 0 (a
    // gripper welded shut in this description).
    std::map<std::string, const sdk::Joint*> described;
    for (const auto& dj : r.scene.joints) described[dj.name] = &dj;
    std::vector<std::string> movableNames;
    for (const auto& dj : r.scene.joints)
        if (dj.type != sdk::JointType::Fixed) movableNames.push_back(dj.name);
    // Checks a request's joint value: known, movable (a fixed joint only at 0), no mimic off its
    // source's value. False when it is to be left out.
    auto requestJoint = [&](const MoveitJointValue& jv, const char* what) {
        const auto it = described.find(jv.joint);
        if (it == described.end()) {
            fileError(diag, mptr, requestFile, jv.line,
                      owner + " moveit_request: " + what + " names joint \"" + jv.joint + "\", which the URDF \"" + file +
                          "\" does not have; its movable joints: " + sdk::joinNames(movableNames));
            return false;
        }
        if (it->second->type == sdk::JointType::Fixed) {
            if (std::abs(jv.position) > 1e-9)
                fileError(diag, mptr, requestFile, jv.line,
                          owner + " moveit_request: " + what + " puts joint \"" + jv.joint + "\" at " + num(jv.position) +
                              ", but it is fixed in the URDF \"" + file + "\" (only 0 fits)");
            return false;
        }
        return true;
    };

    // Bodies and joints at the start configuration.
    ArticulatedSpec spec;
    spec.robot = name;
    spec.robotIndex = rq.robotIndex;
    spec.firstBody = rq.firstBody;
    spec.firstJoint = rq.firstJoint;
    spec.base = sdk::parsePose(v.get("base"), childPointer(ptr, "base"), owner + " base", {}, diag);
    std::map<std::string, double> mimicStart;  // a request's values of mimic joints, checked once built
    if (request)
        for (const auto& jv : request->start) {
            if (!requestJoint(jv, "start_state")) continue;
            if (described[jv.joint]->mimic >= 0) mimicStart[jv.joint] = jv.position;
            else spec.start[jv.joint] = jv.position;
        }
    const std::string sptr = childPointer(ptr, "start_configuration");
    for (const auto& [k, q] : v.get("start_configuration").items()) {
        if (!q.is_number()) {
            diag.error(childPointer(sptr, k), "a joint position is a number (rad or m), got " + q.dump());
            continue;
        }
        if (request && spec.start.count(k))
            diag.error(childPointer(sptr, k), owner + ": joint \"" + k + "\" is given both here and in the moveit_request's start state");
        spec.start[k] = q.get<double>();
    }
    if (diag.errorCount() != before) return std::nullopt;
    std::vector<std::string> errors;
    ArticulatedRobot built = buildArticulated(r.scene, spec, errors);
    for (const auto& e : errors) diag.error(request && v.get("start_configuration").empty() ? mptr : sptr, owner + ": " + e);
    for (const auto& [k, q] : mimicStart)
        for (std::size_t i = 0; i < built.jointNames.size(); ++i)
            if (built.jointNames[i] == k && std::abs(built.joints[i + 1].initialPosition - q) > 1e-6)
                diag.error(mptr, owner + " moveit_request: start_state puts joint \"" + k + "\" at " + num(q) +
                                     ", but it mimics another joint and is at " + num(built.joints[i + 1].initialPosition) + " there");
    for (const auto& g : built.guessed)
        diag.warning(ptr, owner + ": link" + (g.links.find(',') != std::string::npos ? "s " : " ") + g.links + " (body \"" + g.body +
                              "\") " + (g.links.find(',') != std::string::npos ? "have" : "has") + " no <inertial> in \"" + file +
                              "\": its mass properties are guessed as " + g.how + " at " + num(kGuessDensity) + " kg/m^3, " +
                              num(g.mass) + " kg; give the URDF inertials for dynamics that matter");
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
    robot.type = type;
    // Point-constraint joints share a link's displacement among every link it drags (SPEC 1);
    // in reduced coordinates the dynamics moves the arm with its true inertia.
    robot.properties.reducedCoordinates = coordinates == "reduced";
    robot.properties.pullScale = robot.properties.reducedCoordinates ? 1.0 : double(built.bodies.size());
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

    // A joint goal: the request's (when the entry gives no goal), or the entry's configuration.
    // Positions by URDF joint name, each a movable joint within its limits; mimic joints follow.
    auto jointGoal = [&](const std::vector<std::tuple<std::string, double, std::string, std::string, int>>& entries) {
        std::map<std::string, double> target;
        for (const auto& entry : entries) {
            // Named copies: clang 14 (the asan preset's) does not let a lambda capture a structured binding.
            const auto& [k, x, where, inFile, line] = entry;
            auto report = [&, where = where, inFile = inFile, line = line](const std::string& m) {
                if (inFile.empty()) diag.error(where, m);
                else fileError(diag, where, inFile, line, m);
            };
            const auto it = std::find(built.jointNames.begin(), built.jointNames.end(), k);
            if (it == built.jointNames.end()) {
                report(owner + ": the goal names joint \"" + k + "\", which is no movable joint of the robot; joints: " +
                       sdk::joinNames(built.jointNames));
                continue;
            }
            const std::size_t at = 1 + std::size_t(it - built.jointNames.begin());
            const int ji = robot.joints[at];
            const sdk::Joint& jt = out.joints[at];
            if (jt.mimic >= 0) {
                report(owner + ": the goal names joint \"" + k + "\", which mimics \"" +
                       built.jointNames[std::size_t(jt.mimic - rq.firstJoint) - 1] + "\"; give its source instead");
                continue;
            }
            if (jt.limited && jt.type != sdk::JointType::Continuous && (x < jt.lower || x > jt.upper)) {
                report(owner + ": joint \"" + k + "\" goal " + num(x) + (jt.type == sdk::JointType::Prismatic ? " m" : " rad") +
                       " is outside its limits [" + num(jt.lower) + ", " + num(jt.upper) + "]: no run can reach it");
                continue;
            }
            target[k] = x;
            robot.goal.configuration.emplace_back(ji, x);
        }
        // Mimic joints of the goal's joints are part of it too: the configuration says where they are.
        for (std::size_t at = 1; at < out.joints.size(); ++at) {
            const sdk::Joint& jt = out.joints[at];
            if (jt.mimic < 0) continue;
            const std::string& src = built.jointNames[std::size_t(jt.mimic - rq.firstJoint) - 1];
            if (target.count(src)) robot.goal.configuration.emplace_back(robot.joints[at], jt.mimicMultiplier * target[src] + jt.mimicOffset);
        }
        const auto poses = articulatedPoses(built, target);
        const sdk::Pose eePose = robot.reference(poses[std::size_t(robot.referenceBody - spec.firstBody)]);
        robot.goal.position = eePose.position;
        robot.goal.orientation = eePose.orientation;
        robot.goal.hasOrientation = true;
        robot.goal.positionTolerance = 1e30;  // the joints decide
        robot.goal.orientationTolerance = 1e30;
    };
    // The goal: an end-effector pose (in the world or on a body), or a joint configuration.
    const std::string gptr = childPointer(ptr, "goal");
    const nlohmann::json gj = v.has("goal") ? v.get("goal") : nlohmann::json::object();
    const std::vector<sdk::ParamSpec> common = {
        param("hold_time", ParamType::Double, "stay within tolerance this long before the goal counts").withDefault(0.0).atLeast(0).inUnit("s")};
    if (!v.has("goal")) {
        std::vector<std::tuple<std::string, double, std::string, std::string, int>> entries;
        double tolerance = 0;
        for (const auto& jv : request->goal) {
            if (!requestJoint(jv, "goal_constraints")) continue;
            entries.emplace_back(jv.joint, jv.position, mptr, requestFile, jv.line);
            if (jv.tolerance > 0) tolerance = tolerance == 0 ? jv.tolerance : std::min(tolerance, jv.tolerance);
        }
        jointGoal(entries);
        robot.goal.jointTolerance = tolerance > 0 ? tolerance : 0.01;
    } else if (gj.contains("end_of_path")) {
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
        std::vector<std::tuple<std::string, double, std::string, std::string, int>> entries;
        for (const auto& [k, q] : g.get("configuration").items()) {
            const std::string qp = childPointer(childPointer(gptr, "configuration"), k);
            if (!q.is_number()) {
                diag.error(qp, owner + ": a goal joint position is a number (rad or m), got " + q.dump());
                continue;
            }
            entries.emplace_back(k, q.get<double>(), qp, "", 0);
        }
        jointGoal(entries);
        robot.goal.jointTolerance = g.getDouble("joint_tolerance");
        robot.goal.holdTime = g.getDouble("hold_time");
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
