#include "chain_robot_builder.h"

#include "protoplan/mesh.h"
#include "protoplan/util/appearance.h"
#include "protoplan/util/pose_params.h"

#include <algorithm>
#include <cmath>

namespace protoplan::plugins::robot_chain {
namespace {

using sdk::childPointer;
using sdk::param;
using sdk::ParamType;

// An open tube (no end caps) of `sides` sides and radius r along x from 0 to `length`: a chain's
// link, a cable's segment.
std::shared_ptr<sdk::Mesh> openTube(double length, double r, int sides) {
    auto mesh = std::make_shared<sdk::Mesh>();
    for (int e = 0; e < 2; ++e)
        for (int s = 0; s < sides; ++s) {
            const double a = 2 * M_PI * s / sides;
            mesh->vertices.emplace_back(e * length, r * std::cos(a), r * std::sin(a));
        }
    for (int s = 0; s < sides; ++s) {
        const int a = s, b = (s + 1) % sides;
        mesh->triangles.push_back({a, b, sides + b});
        mesh->triangles.push_back({a, sides + b, sides + a});
    }
    return mesh;
}

// A solid cylinder's inertia about its middle: mass m, radius r, length L along x.
sdk::Mat3 cylinderInertia(double m, double r, double L) {
    return sdk::Vec3(0.5 * m * r * r, m * (3 * r * r + L * L) / 12, m * (3 * r * r + L * L) / 12).asDiagonal();
}

// A chain's or cable's goal: a position for its `point` (tip, head) with tolerance and hold
// time; an orientation is an error. `kind`: "chain" or "cable", for the messages.
sdk::Pose pointGoal(const sdk::ParamValues& v, const std::string& ptr, const std::string& owner, const std::string& kind,
                    const std::string& point, sdk::ParamValues& g, sdk::Diagnostics& diag) {
    const std::string gptr = childPointer(ptr, "goal");
    const std::vector<sdk::ParamSpec> gs = {
        param("tolerance", ParamType::Double, point + " position tolerance").withDefault(1e-2).above(0).inUnit("m"),
        param("hold_time", ParamType::Double, "stay within tolerance this long before the goal counts").withDefault(0.0).atLeast(0).inUnit("s")};
    if (!v.get("goal").contains("position")) diag.error(gptr, owner + " goal needs \"position\" (the " + kind + "'s " + point + ", m)");
    for (const char* k : {"rpy", "rpy_deg", "quaternion_wxyz"})
        if (v.get("goal").contains(k))
            diag.error(childPointer(gptr, k), owner + " goal: a " + kind + "'s goal is a " + point + " position; it has no orientation");
    return sdk::parsePose(v.get("goal"), gptr, owner + " goal", gs, diag, &g);
}

// The robot's goal from pointGoal()'s results: a position of its reference point.
void setPointGoal(sdk::Robot& robot, const sdk::Pose& goal, const sdk::ParamValues& g) {
    robot.goal.position = goal.position;
    robot.goal.local = sdk::Pose{goal.position, sdk::Quat::Identity()};
    robot.goal.positionTolerance = g.getDouble("tolerance");
    robot.goal.holdTime = g.getDouble("hold_time");
}

}  // namespace

// A chain of equal cylinders (SPEC §3): link i runs along its own x axis from joint i; joint 0
// is at the base (revolute about z, or prismatic along x when the chain is fed in), and the
// revolute joints after it alternate z and y axes, so each pair acts as a 2-DOF joint. The chain
// starts straight along the base's x axis; the goal and waypoints are for its tip. With
// free_base, link 0 (the head) is a free rigid body at the base pose and has no joint: n bodies,
// n-1 joints (joint i joins link i-1 and link i as with a fixed base). With branches it is a
// tree: each branch's links follow, numbered on, its first joint at the far end of an earlier
// link with its origin turned about that link's z axis; the tip stays link n-1's.
std::optional<sdk::RobotBuild> ChainRobotBuilder::doBuild(const sdk::RobotBuildRequest& rq) const {
    const auto& j = rq.entry;
    const std::string& ptr = rq.pointer;
    const std::string& name = rq.name;
    auto& diag = rq.diag;
    sdk::RobotBuild out;
    const std::string owner = "robot \"" + name + "\"";
    const std::vector<sdk::ParamSpec> specs = {
        param("name", ParamType::String, "unique name"),
        param("type", ParamType::Enum, "robot type").withDefault("chain").oneOf({"chain"}),
        param("chain", ParamType::Object, "{links, link_length, radius, link_mass, sides, bend_limit_deg, insertion, free_base, branches}"),
        param("base", ParamType::Object, "pose of the first joint; the chain starts straight along its x axis")
            .withDefault(nlohmann::json::object()),
        param("goal", ParamType::Object, "tip position with tolerance"),
        param("waypoints", ParamType::Vec3List, "user waypoints of the tip, m").withDefault(nlohmann::json::array()),
        param("color", ParamType::Vec3, "linear RGB in [0, 1]").optional(),
        param("material", ParamType::Object, "{specular, shininess, opacity} for pictures").optional()};
    const int before = diag.errorCount();
    const sdk::ParamValues v = sdk::resolveParams(specs, j, ptr, {}, nullptr, owner, diag);
    if (diag.errorCount() != before) return std::nullopt;
    const std::string cptr = childPointer(ptr, "chain");
    const sdk::ParamValues c = sdk::resolveParams(
        {param("links", ParamType::Int, "number of links (= joints)").range(1, 100000),
         param("link_length", ParamType::Double, "length of each link").above(0).inUnit("m"),
         param("radius", ParamType::Double, "radius of each link's cylinder").above(0).inUnit("m"),
         param("link_mass", ParamType::Double, "mass of each link").withDefault(0.01).above(0).inUnit("kg"),
         param("sides", ParamType::Int, "sides of each cylinder (2 triangles each, open ends)").withDefault(10).range(3, 64),
         param("bend_limit_deg", ParamType::Double, "limit of each revolute joint, +-; 0 = none").withDefault(0.0).range(0, 180).inUnit("deg"),
         param("insertion", ParamType::Double, "travel of a prismatic first joint along the base's x axis (the chain "
                                               "fed in, as a catheter); 0 = a revolute first joint").withDefault(0.0).atLeast(0).inUnit("m"),
         param("free_base", ParamType::Bool, "link 0 is a free rigid body (the head) at the base pose, with no joint_0")
             .withDefault(false),
         param("branches", ParamType::Array, "side chains of the same links, each [{from, links, angle_deg}]: a tree")
             .withDefault(nlohmann::json::array())},
        v.get("chain"), cptr, {}, nullptr, owner + " chain", diag);
    if (diag.errorCount() != before) return std::nullopt;
    const int n = int(c.getInt("links"));
    // Branches (a tree): each leaves the far end of an earlier link, turned by angle_deg about
    // that link's z axis, and carries `links` more links numbered after those before it.
    struct Branch {
        int from, links;
        double angle;
    };
    std::vector<Branch> branches;
    int total = n;
    const nlohmann::json& bl = c.get("branches");
    for (std::size_t k = 0; k < bl.size(); ++k) {
        const std::string bptr = childPointer(childPointer(cptr, "branches"), std::to_string(k));
        const int at = diag.errorCount();
        const sdk::ParamValues b = sdk::resolveParams(
            {param("from", ParamType::Int, "the link it leaves from (its far end): 0 .. the links before this branch - 1").atLeast(0),
             param("links", ParamType::Int, "number of links of the branch").range(1, 100000),
             param("angle_deg", ParamType::Double, "turn of its first link about the parent link's z axis")
                 .withDefault(45.0).range(-180, 180).inUnit("deg")},
            bl[k], bptr, {}, nullptr, owner + " chain branch " + std::to_string(k), diag);
        if (diag.errorCount() != at) continue;
        const int from = int(b.getInt("from"));
        if (from >= total) {
            diag.error(childPointer(bptr, "from"), owner + " chain branch " + std::to_string(k) + ": from " + std::to_string(from) +
                                                        " is not an earlier link; valid: 0 .. " + std::to_string(total - 1) +
                                                        " (the chain's links, then the branches' before this one, in order)");
            continue;
        }
        branches.push_back({from, int(b.getInt("links")), b.getDouble("angle_deg") * M_PI / 180});
        total += branches.back().links;
    }
    if (total > 100000) diag.error(childPointer(cptr, "branches"), owner + " chain: " + std::to_string(total) + " links with the branches; at most 100000");
    if (diag.errorCount() != before) return std::nullopt;
    const double L = c.getDouble("link_length"), r = c.getDouble("radius"), m = c.getDouble("link_mass");
    const int sides = int(c.getInt("sides"));
    const double limit = c.getDouble("bend_limit_deg") * M_PI / 180, travel = c.getDouble("insertion");
    const bool freeBase = c.getBool("free_base");
    if (freeBase && travel > 0) {
        diag.error(childPointer(cptr, "insertion"), owner + " chain: a free base has no joint_0 to feed the chain in along; "
                                                     "insertion must be 0 with free_base");
        return std::nullopt;
    }
    const sdk::Pose base = sdk::parsePose(v.get("base"), childPointer(ptr, "base"), owner + " base", {}, diag);
    if (diag.errorCount() != before) return std::nullopt;

    // The goal first: nothing is added to the model unless the whole robot is valid.
    sdk::ParamValues g;
    const sdk::Pose goal = pointGoal(v, ptr, owner, "chain", "tip", g, diag);
    if (diag.errorCount() != before) return std::nullopt;
    if (std::find(rq.names.bodies.begin(), rq.names.bodies.end(), name + "/link_0") != rq.names.bodies.end()) {
        diag.error(childPointer(ptr, "name"), "duplicate name \"" + name + "\"; robots and obstacles need unique names");
        return std::nullopt;
    }

    const auto mesh = openTube(L, r, sides);
    sdk::Robot& robot = out.robot;
    robot.name = name;
    robot.type = "chain";
    robot.selfCollision = false;
    const int first = rq.firstBody;
    const auto rgba = sdk::colorFrom(v, ptr, sdk::kRobotColor, diag);
    const sdk::Vec3 color3(rgba[0], rgba[1], rgba[2]);
    // Link i's parent link (-1: the world), its joint's origin in the parent's frame, its place
    // along its own chain (the hinge axes alternate along each), its starting pose.
    std::vector<int> parentOf(std::size_t(total), -1), along(std::size_t(total), 0);
    std::vector<sdk::Pose> origin(std::size_t(total), sdk::Pose{sdk::Vec3(L, 0, 0), sdk::Quat::Identity()});
    std::vector<sdk::Pose> start(static_cast<std::size_t>(total));
    origin[0] = base;
    for (int i = 0; i < n; ++i) parentOf[std::size_t(i)] = i - 1, along[std::size_t(i)] = i;
    for (int i = 0, next = n; i < int(branches.size()); ++i)
        for (int k = 0; k < branches[std::size_t(i)].links; ++k, ++next) {
            parentOf[std::size_t(next)] = k == 0 ? branches[std::size_t(i)].from : next - 1;
            along[std::size_t(next)] = k;
            if (k == 0) origin[std::size_t(next)].orientation = sdk::Quat(Eigen::AngleAxisd(branches[std::size_t(i)].angle, sdk::Vec3::UnitZ()));
        }
    for (int i = 0; i < total; ++i) {
        sdk::Body b;
        b.name = name + "/link_" + std::to_string(i);
        b.role = sdk::BodyRole::Robot;
        b.robot = rq.robotIndex;
        b.mesh = mesh;
        b.meshFile = "(chain link)";
        // A serial chain's link i at i L along the base's x axis (as before); a branch's link
        // from its parent's pose and its joint's origin.
        start[std::size_t(i)] = i < n ? base * sdk::Pose{sdk::Vec3(i * L, 0, 0), sdk::Quat::Identity()}
                                      : start[std::size_t(parentOf[std::size_t(i)])] * origin[std::size_t(i)];
        b.initialPose = start[std::size_t(i)];
        b.mass = m;  // a solid cylinder's
        b.centerOfMass = sdk::Vec3(L / 2, 0, 0);
        b.inertia = cylinderInertia(m, r, L);
        // Alternate shades so that the links read as a chain.
        const float shade = i % 2 ? 0.8f : 1.0f;
        b.color = {float(color3.x()) * shade, float(color3.y()) * shade, float(color3.z()) * shade, 1.0f};
        sdk::applyMaterial(v, ptr, b, diag);
        robot.bodies.push_back(rq.firstBody + int(out.bodies.size()));
        out.bodies.push_back(std::move(b));

        if (freeBase && i == 0) continue;  // the head: a free rigid body, no joint_0
        sdk::Joint jt;
        jt.name = name + "/joint_" + std::to_string(i);
        jt.parent = i == 0 ? -1 : first + parentOf[std::size_t(i)];
        jt.child = first + i;
        jt.origin = origin[std::size_t(i)];
        const bool slide = i == 0 && travel > 0;
        jt.type = slide ? sdk::JointType::Prismatic : sdk::JointType::Revolute;
        jt.axis = slide ? sdk::Vec3::UnitX() : (along[std::size_t(i)] % 2 == 0 ? sdk::Vec3::UnitZ() : sdk::Vec3::UnitY());
        if (slide) {
            jt.limited = true;
            jt.lower = 0, jt.upper = travel;
        } else if (limit > 0) {
            jt.limited = true;
            jt.lower = -limit, jt.upper = limit;
        } else {
            jt.type = sdk::JointType::Continuous;
        }
        robot.joints.push_back(rq.firstJoint + int(out.joints.size()));
        out.joints.push_back(jt);
    }
    robot.referenceBody = robot.bodies[std::size_t(n - 1)];  // the main chain's tip (branches come after it)
    robot.referenceFrame = sdk::Pose{sdk::Vec3(L, 0, 0), sdk::Quat::Identity()};
    robot.start = robot.reference(out.bodies[std::size_t(robot.referenceBody - rq.firstBody)].initialPose);
    robot.waypoints = v.getVec3List("waypoints");
    robot.properties.reducedCoordinates = true;
    robot.properties.freeBase = freeBase;
    robot.properties.routeMetrics = true;
    robot.properties.linkLength = L;
    robot.properties.linkRadius = r;
    robot.options = {{"links", n}, {"link_length", L}, {"radius", r}, {"link_mass", m}, {"sides", sides},
                     {"bend_limit_rad", limit}, {"insertion", travel}, {"free_base", freeBase}};
    if (!branches.empty()) {
        nlohmann::json list = nlohmann::json::array();
        for (const auto& br : branches) list.push_back({{"from", br.from}, {"links", br.links}, {"angle_rad", br.angle}});
        robot.options["branches"] = list;
    }
    setPointGoal(robot, goal, g);
    if (diag.errorCount() != before) return std::nullopt;
    return out;
}


// A cable (SPEC §2): m equal cylindrical segments joined by m-1 two-DOF joints, each two
// perpendicular revolutes at one point (about the segment's z, then y), with a small knuckle
// body between them (1 % of a segment's mass, inside the cable's end, not solid) because every link
// of a chain carries one DOF. The head (segment 0) is a free rigid body at the base pose,
// leading along the base's +x; the cable trails straight behind it along -x. The head's front
// end is the robot's reference point: the goal and waypoints are for it.
std::optional<sdk::RobotBuild> CableRobotBuilder::doBuild(const sdk::RobotBuildRequest& rq) const {
    const auto& j = rq.entry;
    const std::string& ptr = rq.pointer;
    const std::string& name = rq.name;
    auto& diag = rq.diag;
    sdk::RobotBuild out;
    const std::string owner = "robot \"" + name + "\"";
    const std::vector<sdk::ParamSpec> specs = {
        param("name", ParamType::String, "unique name"),
        param("type", ParamType::Enum, "robot type").withDefault("chain").oneOf({"chain"}),
        param("cable", ParamType::Object, "{length, segments | segment_length, radius, mass | segment_mass, bend_limit_deg, sides}"),
        param("base", ParamType::Object, "pose of the head's front end; the head leads along its x axis, the cable trails behind")
            .withDefault(nlohmann::json::object()),
        param("goal", ParamType::Object, "head position with tolerance"),
        param("waypoints", ParamType::Vec3List, "user waypoints of the head, m").withDefault(nlohmann::json::array()),
        param("color", ParamType::Vec3, "linear RGB in [0, 1]").optional(),
        param("material", ParamType::Object, "{specular, shininess, opacity} for pictures").optional()};
    const int before = diag.errorCount();
    const sdk::ParamValues v = sdk::resolveParams(specs, j, ptr, {}, nullptr, owner, diag);
    if (diag.errorCount() != before) return std::nullopt;
    const std::string cptr = childPointer(ptr, "cable");
    const sdk::ParamValues c = sdk::resolveParams(
        {param("length", ParamType::Double, "total length").above(0).inUnit("m"),
         param("segments", ParamType::Int, "number of rigid segments (0: length / segment_length)").withDefault(0).range(0, 100000),
         param("segment_length", ParamType::Double, "length of each segment (0: length / segments)").withDefault(0.0).atLeast(0).inUnit("m"),
         param("radius", ParamType::Double, "radius of the cable").above(0).inUnit("m"),
         param("mass", ParamType::Double, "total mass of the segments (0: segment_mass each)").withDefault(0.0).atLeast(0).inUnit("kg"),
         param("segment_mass", ParamType::Double, "mass of each segment, when mass is 0").withDefault(0.01).above(0).inUnit("kg"),
         param("bend_limit_deg", ParamType::Double, "limit of each of a joint's two revolutes, +-; 0 = none").withDefault(0.0).range(0, 180).inUnit("deg"),
         param("sides", ParamType::Int, "sides of each segment's cylinder").withDefault(8).range(3, 64)},
        v.get("cable"), cptr, {}, nullptr, owner + " cable", diag);
    if (diag.errorCount() != before) return std::nullopt;
    const double total = c.getDouble("length");
    int m = int(c.getInt("segments"));
    double L = c.getDouble("segment_length");
    if ((m > 0) == (L > 0)) {
        diag.error(cptr, owner + " cable: give exactly one of \"segments\" (a count >= 2) and \"segment_length\" (m)");
        return std::nullopt;
    }
    if (m == 0) m = int(std::lround(total / L));
    if (m < 2 || m > 100000) {
        diag.error(childPointer(cptr, L > 0 ? "segment_length" : "segments"),
                    owner + " cable: " + std::to_string(m) + " segments; a cable has 2 to 100000 segments");
        return std::nullopt;
    }
    L = total / m;  // constant length: the segments divide it exactly
    const double r = c.getDouble("radius");
    const double ms = c.getDouble("mass") > 0 ? c.getDouble("mass") / m : c.getDouble("segment_mass");
    const double mk = 0.01 * ms;  // a knuckle's
    const int sides = int(c.getInt("sides"));
    const double limit = c.getDouble("bend_limit_deg") * M_PI / 180;
    const sdk::Pose head = sdk::parsePose(v.get("base"), childPointer(ptr, "base"), owner + " base", {}, diag);
    if (diag.errorCount() != before) return std::nullopt;
    sdk::ParamValues g;
    const sdk::Pose goal = pointGoal(v, ptr, owner, "cable", "head", g, diag);
    if (diag.errorCount() != before) return std::nullopt;
    if (std::find(rq.names.bodies.begin(), rq.names.bodies.end(), name + "/segment_0") != rq.names.bodies.end()) {
        diag.error(childPointer(ptr, "name"), "duplicate name \"" + name + "\"; robots and obstacles need unique names");
        return std::nullopt;
    }

    const auto segment = openTube(L, r, sides);
    // A knuckle: a closed half octahedron of radius r behind its joint (x in [-r, 0]), hidden in
    // the end of the segment before it; nothing beyond x = 0, so that its axis is its joint point.
    auto knuckle = std::make_shared<sdk::Mesh>();
    knuckle->vertices = {{0, r, 0}, {0, 0, r}, {0, -r, 0}, {0, 0, -r}, {-r, 0, 0}};
    knuckle->triangles = {{0, 4, 1}, {1, 4, 2}, {2, 4, 3}, {3, 4, 0}, {0, 1, 2}, {0, 2, 3}};
    sdk::Robot& robot = out.robot;
    robot.name = name;
    robot.type = "chain";
    robot.selfCollision = false;
    const auto rgba = sdk::colorFrom(v, ptr, sdk::kRobotColor, diag);
    const sdk::Vec3 color3(rgba[0], rgba[1], rgba[2]);
    // The cable's frame: the head's, turned half a turn about z so that links run along -x of the base.
    const sdk::Pose frame = head * sdk::Pose{sdk::Vec3::Zero(), sdk::Quat(Eigen::AngleAxisd(M_PI, sdk::Vec3::UnitZ()))};
    auto addBody = [&](const std::string& bname, bool isKnuckle, double x, int shadeIndex) {
        sdk::Body b;
        b.name = bname;
        b.role = sdk::BodyRole::Robot;
        b.robot = rq.robotIndex;
        b.mesh = isKnuckle ? knuckle : segment;
        b.meshFile = isKnuckle ? "(cable knuckle)" : "(cable segment)";
        b.solid = !isKnuckle;  // inside the segments' tubes: the segments carry the contacts
        b.initialPose = frame * sdk::Pose{sdk::Vec3(x, 0, 0), sdk::Quat::Identity()};
        if (isKnuckle) {
            b.mass = mk;
            b.centerOfMass = sdk::Vec3::Zero();
            b.inertia = sdk::Mat3::Identity() * (0.4 * mk * r * r);
        } else {
            b.mass = ms;
            b.centerOfMass = sdk::Vec3(L / 2, 0, 0);
            b.inertia = cylinderInertia(ms, r, L);
        }
        const float shade = shadeIndex % 2 ? 0.8f : 1.0f;
        b.color = {float(color3.x()) * shade, float(color3.y()) * shade, float(color3.z()) * shade, 1.0f};
        sdk::applyMaterial(v, ptr, b, diag);
        robot.bodies.push_back(rq.firstBody + int(out.bodies.size()));
        out.bodies.push_back(std::move(b));
    };
    auto addJoint = [&](const std::string& jname, const sdk::Vec3& axis, double offset) {
        sdk::Joint jt;
        jt.name = jname;
        jt.parent = robot.bodies[robot.bodies.size() - 2];
        jt.child = robot.bodies.back();
        jt.origin = sdk::Pose{sdk::Vec3(offset, 0, 0), sdk::Quat::Identity()};
        jt.axis = axis;
        if (limit > 0) {
            jt.type = sdk::JointType::Revolute;
            jt.limited = true;
            jt.lower = -limit, jt.upper = limit;
        } else {
            jt.type = sdk::JointType::Continuous;
        }
        robot.joints.push_back(rq.firstJoint + int(out.joints.size()));
        out.joints.push_back(jt);
    };
    for (int k = 0; k < m; ++k) {
        if (k > 0) {
            addBody(name + "/knuckle_" + std::to_string(k - 1), true, k * L, k);
            addJoint(name + "/joint_" + std::to_string(k - 1) + "_z", sdk::Vec3::UnitZ(), L);
        }
        addBody(name + "/segment_" + std::to_string(k), false, k * L, k);
        if (k > 0) addJoint(name + "/joint_" + std::to_string(k - 1) + "_y", sdk::Vec3::UnitY(), 0.0);
    }
    robot.referenceBody = robot.bodies.front();
    robot.referenceFrame = sdk::Pose::identity();
    robot.start = robot.reference(out.bodies[std::size_t(robot.referenceBody - rq.firstBody)].initialPose);
    robot.waypoints = v.getVec3List("waypoints");
    robot.properties.reducedCoordinates = true;
    robot.properties.freeBase = true;
    robot.properties.routeMetrics = true;
    robot.properties.linkLength = L;
    robot.properties.linkRadius = r;
    robot.options = {{"links", 2 * m - 1}, {"segments", m}, {"link_length", L}, {"radius", r}, {"link_mass", ms},
                     {"knuckle_mass", mk}, {"sides", sides}, {"bend_limit_rad", limit}, {"insertion", 0.0},
                     {"free_base", true}, {"cable", true}};
    setPointGoal(robot, goal, g);
    if (diag.errorCount() != before) return std::nullopt;
    return out;
}


sdk::ProviderInfo ChainRobotBuilder::info() const {
    sdk::ProviderInfo i;
    i.name = "chain";
    i.version = PROTOPLAN_PLUGIN_VERSION;
    i.summary = "a chain (or tree) of equal cylinder links joined by hinges, in reduced coordinates (entries with \"chain\")";
    i.parameters = {param("chain", ParamType::Object, "{links, link_length, radius, link_mass, sides, bend_limit_deg, insertion, "
                                                      "free_base, branches}"),
                    param("base", ParamType::Object, "pose of the first joint").optional(),
                    param("goal", ParamType::Object, "tip position with tolerance"),
                    param("waypoints", ParamType::Vec3List, "user waypoints of the tip, m").optional()};
    return i;
}

sdk::ProviderInfo CableRobotBuilder::info() const {
    sdk::ProviderInfo i;
    i.name = "cable";
    i.version = PROTOPLAN_PLUGIN_VERSION;
    i.summary = "a cable of rigid segments joined by two-DOF joints, led by a free head (entries with \"cable\")";
    i.parameters = {param("cable", ParamType::Object, "{length, segments | segment_length, radius, mass | segment_mass, "
                                                      "bend_limit_deg, sides}"),
                    param("base", ParamType::Object, "pose of the head's front end").optional(),
                    param("goal", ParamType::Object, "head position with tolerance"),
                    param("waypoints", ParamType::Vec3List, "user waypoints of the head, m").optional()};
    return i;
}

}  // namespace protoplan::plugins::robot_chain
