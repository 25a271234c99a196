// The study's scene: its robots and obstacles (each read by its own reader), the pairs that may
// touch (allow_contact) or start in contact (allow_initial_contact), and joints between bodies.

#include "study/compilation.h"

#include <algorithm>
#include <cmath>

namespace protoplan::app {
namespace {

using sdk::childPointer;
using sdk::param;
using sdk::ParamType;

std::set<std::pair<std::string, std::string>> readNamePairs(StudyCompilation& c, const nlohmann::json& j, const std::string& ptr,
                                                            const char* what) {
    std::set<std::pair<std::string, std::string>> out;
    for (std::size_t i = 0; i < j.size(); ++i) {
        const auto& e = j[i];
        const std::string ep = childPointer(ptr, i);
        if (!e.is_array() || e.size() != 2 || !e[0].is_string() || !e[1].is_string()) {
            c.diag.error(ep, std::string(what) + " entries must be pairs of body names [\"a\", \"b\"], got " + e.dump());
            continue;
        }
        for (int k = 0; k < 2; ++k) {
            const std::string n = e[k].get<std::string>();
            if (std::find(c.names.bodies.begin(), c.names.bodies.end(), n) == c.names.bodies.end())
                c.diag.error(childPointer(ep, k), "no body named \"" + n + "\"; bodies in this study: " +
                                                     sdk::joinNames(c.names.bodies));
        }
        out.insert(std::minmax(e[0].get<std::string>(), e[1].get<std::string>()));
    }
    return out;
}

void readSceneJoints(StudyCompilation& c, const nlohmann::json& j, const std::string& ptr) {
    const std::vector<sdk::ParamSpec> specs = {
        param("name", ParamType::String, "unique joint name"),
        param("type", ParamType::Enum, "joint type").oneOf({"ball", "revolute", "continuous", "prismatic", "fixed"}),
        param("parent", ParamType::String, "parent body, or \"world\""),
        param("child", ParamType::String, "child body (a robot)"),
        param("anchor", ParamType::Vec3, "joint centre in the world at the start, m"),
        param("axis", ParamType::Vec3, "revolute/continuous: rotation axis, prismatic: sliding direction, in the world at the start").withDefault({0, 0, 1}),
        param("limits", ParamType::Array, "revolute: [lower, upper] joint angle, rad; prismatic: [lower, upper] slide, m").optional()};
    std::set<std::string> seen;
    for (std::size_t i = 0; i < j.size(); ++i) {
        const std::string jp = childPointer(ptr, i);
        const int before = c.diag.errorCount();
        sdk::ParamValues v = sdk::resolveParams(specs, j[i], jp, {}, nullptr, "joint", c.diag);
        if (c.diag.errorCount() != before) continue;
        sdk::Joint joint;
        joint.name = v.getString("name");
        if (!seen.insert(joint.name).second) c.diag.error(childPointer(jp, "name"), "duplicate joint name \"" + joint.name + "\"");
        const std::string type = v.getString("type");
        joint.type = type == "ball" ? sdk::JointType::Ball : type == "revolute" ? sdk::JointType::Revolute
                   : type == "continuous" ? sdk::JointType::Continuous : type == "prismatic" ? sdk::JointType::Prismatic
                   : sdk::JointType::Fixed;
        const std::string parent = v.getString("parent"), child = v.getString("child");
        joint.parent = parent == "world" ? -1 : c.model->findBody(parent);
        joint.child = c.model->findBody(child);
        if (parent != "world" && joint.parent < 0)
            c.diag.error(childPointer(jp, "parent"), "no body named \"" + parent + "\"; valid: world, " + sdk::joinNames(c.names.bodies));
        if (joint.child < 0 || c.model->bodies[joint.child].role != sdk::BodyRole::Robot)
            c.diag.error(childPointer(jp, "child"), "the child must be a robot; robots in this study: " + sdk::joinNames(c.names.robots));
        if (joint.child >= 0 && joint.child == joint.parent)
            c.diag.error(childPointer(jp, "child"), "a joint needs two different bodies");
        const sdk::Vec3 axis = v.getVec3("axis");
        if (axis.norm() < 1e-12) c.diag.error(childPointer(jp, "axis"), "the axis must not be zero");
        if (v.has("limits")) {
            const auto& l = v.get("limits");
            const bool slide = joint.type == sdk::JointType::Prismatic;
            if (joint.type != sdk::JointType::Revolute && !slide)
                c.diag.error(childPointer(jp, "limits"), "only revolute and prismatic joints have limits");
            else if (!l.is_array() || l.size() != 2 || !l[0].is_number() || !l[1].is_number() ||
                     l[0].get<double>() > l[1].get<double>() || (!slide && (l[0].get<double>() < -M_PI || l[1].get<double>() > M_PI)))
                c.diag.error(childPointer(jp, "limits"), slide ? "limits are [lower, upper] in metres, lower <= upper; got " + l.dump()
                                                              : "limits are [lower, upper] in radians within [-pi, pi], lower <= upper; got " + l.dump());
            else {
                joint.limited = true;
                joint.lower = l[0].get<double>();
                joint.upper = l[1].get<double>();
            }
        }
        if (c.diag.errorCount() != before) continue;
        // The joint frame in the parent's mesh frame (world for the world), at the start.
        const sdk::Pose parentPose = joint.parent >= 0 ? c.model->bodies[joint.parent].initialPose : sdk::Pose{};
        joint.origin.position = parentPose.inverseTransformPoint(v.getVec3("anchor"));
        joint.axis = parentPose.orientation.conjugate() * axis.normalized();
        c.model->joints.push_back(joint);
    }
}

}  // namespace

void readScene(StudyCompilation& c, const nlohmann::json& j) {
    const std::vector<sdk::ParamSpec> specs = {
        param("robots", ParamType::Array, "the robots to plan"),
        param("obstacles", ParamType::Array, "static or scripted obstacles").withDefault(nlohmann::json::array()),
        param("allow_contact", ParamType::Array,
              "pairs of body names [a, b] that may touch or overlap (permeable to each other)")
            .withDefault(nlohmann::json::array()),
        param("allow_initial_contact", ParamType::Array,
              "pairs [a, b] that may be in contact at the start (an interference fit): they may separate, never deepen")
            .withDefault(nlohmann::json::array()),
        param("initial_contact_tolerance", ParamType::Double,
              "how much the interpenetration of a pair allowed to start in contact may grow while it is exempt")
            .withDefault(1e-5).range(0, 1).inUnit("m"),
        param("joints", ParamType::Array, "joints between bodies (at position 0 in the start configuration)")
            .withDefault(nlohmann::json::array())};
    const int before = c.diag.errorCount();
    const sdk::ParamValues v = sdk::resolveParams(specs, j, "/scene", {}, nullptr, "scene", c.diag);
    if (c.diag.errorCount() == before) c.model->initialContactTolerance = v.getDouble("initial_contact_tolerance");
    // Names first, so constraints and allow_contact can refer to any body.
    if (j.contains("robots") && j["robots"].is_array()) {
        if (j["robots"].empty()) c.diag.error("/scene/robots", "a study needs at least one robot");
        for (std::size_t i = 0; i < j["robots"].size(); ++i) {
            const auto& r = j["robots"][i];
            if (r.is_object() && r.contains("name") && r["name"].is_string())
                c.names.robots.push_back(r["name"].get<std::string>());
        }
        for (std::size_t i = 0; i < j["robots"].size(); ++i)
            readRobot(c, j["robots"][i], childPointer("/scene/robots", i), i);
    }
    if (j.contains("obstacles") && j["obstacles"].is_array())
        for (std::size_t i = 0; i < j["obstacles"].size(); ++i)
            readObstacle(c, j["obstacles"][i], childPointer("/scene/obstacles", i));
    if (j.contains("allow_contact") && j["allow_contact"].is_array())  // beside the robots' own (an SRDF's)
        for (const auto& p : readNamePairs(c, j["allow_contact"], "/scene/allow_contact", "allow_contact")) c.allowed.insert(p);
    if (j.contains("allow_initial_contact") && j["allow_initial_contact"].is_array()) {
        c.initialContact = readNamePairs(c, j["allow_initial_contact"], "/scene/allow_initial_contact", "allow_initial_contact");
        c.initialContactPtr = "/scene/allow_initial_contact";
    }
    if (j.contains("joints") && j["joints"].is_array()) readSceneJoints(c, j["joints"], "/scene/joints");
}


}  // namespace protoplan::app
