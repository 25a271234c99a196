// The SDK's constraint conformance suites on every constraint of constraints_standard, each on
// one of three small scenes: a rigid box "peg" beside a block, a two-link arm on revolute
// joints from the world, and a two-segment cable (a free-base chain led by its head).
#include "aim.h"
#include "cable_guidance.h"
#include "fcl_provider.h"
#include "goal_attraction.h"
#include "joint_attraction.h"
#include "joint_limits.h"
#include "non_penetration.h"
#include "path_following.h"
#include "point_constraints.h"
#include "pose_following.h"
#include "surface_repulsion.h"
#include "torsion_springs.h"

#include "protoplan/testing/constraint_conformance.h"
#include "protoplan/testing/scene_builders.h"

#include <functional>

namespace {

using namespace protoplan;
namespace cs = protoplan::plugins::constraints_standard;
using protoplan::testing::at;
using protoplan::testing::ConstraintScene;
using protoplan::testing::ConstraintUnderTest;
using protoplan::testing::makeTestBody;
using sdk::Vec3;

std::unique_ptr<sdk::CollisionWorld> fclWorld(const sdk::SceneModel& m) {
    sdk::Diagnostics d;
    return plugins::collision_fcl::FclCollisionProvider().createWorld(
        m, sdk::ParamValues(nlohmann::json{{"containment", true}}), d);
}

sdk::Robot robot(const std::string& name, const std::string& type, std::vector<int> bodies,
                 int reference) {
    sdk::Robot r;
    r.name = name;
    r.type = type;
    r.bodies = std::move(bodies);
    r.referenceBody = reference;
    return r;
}

// Both states at the model's initial poses, the robots' states sized.
void initialStates(ConstraintScene& s) {
    s.previous.bodies.resize(s.model.bodies.size());
    for (std::size_t i = 0; i < s.model.bodies.size(); ++i)
        s.previous.bodies[i].pose = s.model.bodies[i].initialPose;
    s.previous.robots.resize(s.model.robots.size());
    s.state = s.previous;
}

// A 10 cm box "peg" at the origin, moving at 0.1 m/s along x, its goal 0.5 m ahead; a 20 cm
// block "block" whose face is 5 cm in front of it. Guided along two milestones.
ConstraintScene pegScene() {
    ConstraintScene s;
    s.model.bodies.push_back(makeTestBody("peg", sdk::makeBox({0.1, 0.1, 0.1}), {}, true));
    s.model.bodies[0].robot = 0;
    s.model.bodies.push_back(makeTestBody("block", sdk::makeBox({0.2, 0.2, 0.2}), at(0.2), false));
    sdk::Robot r = robot("peg", "rigid", {0}, 0);
    r.goal.position = {0.5, 0, 0};
    s.model.robots.push_back(r);
    protoplan::testing::addAllPairs(s.model);
    initialStates(s);
    s.state.bodies[0].linearVelocity = {0.1, 0, 0};
    auto& rs = s.state.robots[0];
    rs.guide.milestones = {{0, 0.3, 0}, {0.5, 0.3, 0}};
    rs.target = rs.guide.milestones[0];
    s.makeWorld = fclWorld;
    return s;
}

// The peg 2 cm into the block at the end of the step (it was free at its start).
ConstraintScene pegIntoBlock() {
    ConstraintScene s = pegScene();
    s.previous.bodies[0].linearVelocity = {1, 0, 0};
    s.state.bodies[0].pose.position = {0.07, 0, 0};
    s.state.bodies[0].linearVelocity = {1, 0, 0};
    s.timeStep = 0.07;
    return s;
}

// The peg turned by 0.3 rad about z (for the planar angle) or moved 5 cm back (for a distance).
ConstraintScene pegTurned() {
    ConstraintScene s = pegScene();
    s.state.bodies[0].pose.orientation = sdk::Quat(Eigen::AngleAxisd(0.3, Vec3::UnitZ()));
    return s;
}
ConstraintScene pegMovedBack() {
    ConstraintScene s = pegScene();
    s.state.bodies[0].pose.position = {-0.05, 0, 0};
    return s;
}

// A link of `length` along its x axis from its joint.
sdk::Mesh link(double length) {
    return sdk::transformed(sdk::makeBox({length, 0.04, 0.04}), at(length / 2));
}

sdk::Joint revolute(const std::string& name, int parent, int child, const Vec3& origin,
                    bool limited = false) {
    sdk::Joint j;
    j.name = name;
    j.type = sdk::JointType::Revolute;
    j.parent = parent;
    j.child = child;
    j.origin = at(origin.x(), origin.y(), origin.z());
    j.axis = Vec3::UnitZ();
    j.limited = limited;
    j.lower = -0.2;
    j.upper = 0.2;
    return j;
}

// A two-link arm along x from the world origin, revolute joints about z (limits +-0.2 rad), a
// block far away; its goal configuration 0.5 and -0.3 rad. The state's elbow is bent by 0.4 rad
// (beyond its limit) and the forearm moving.
ConstraintScene armScene(bool broken = false) {
    ConstraintScene s;
    auto& m = s.model;
    m.bodies.push_back(makeTestBody("upper", link(0.2), {}, true));
    m.bodies.push_back(makeTestBody("fore", link(0.2), at(0.2), true));
    m.bodies[0].robot = m.bodies[1].robot = 0;
    m.bodies.push_back(makeTestBody("block", sdk::makeBox({0.1, 0.1, 0.1}), at(2, 2, 0), false));
    m.joints = {revolute("shoulder", -1, 0, Vec3::Zero(), true),
                revolute("elbow", 0, 1, {0.2, 0, 0}, true)};
    sdk::Robot r = robot("arm", "articulated", {0, 1}, 1);
    r.joints = {0, 1};
    r.referenceFrame = at(0.2);
    r.goal.configuration = {{0, 0.5}, {1, -0.3}};
    r.goal.position = {0.4, 0, 0};
    m.robots.push_back(r);
    protoplan::testing::addAllPairs(m);
    std::erase_if(m.collisionPairs, [](const sdk::BodyPair& p) {
        return p == sdk::BodyPair{0, 1};
    });
    initialStates(s);
    // The elbow turned by 0.4 rad about its axis through (0.2, 0, 0).
    sdk::Pose elbow = at(0.2);
    elbow.orientation = sdk::Quat(Eigen::AngleAxisd(0.4, Vec3::UnitZ()));
    s.state.bodies[1].pose = elbow;
    s.state.bodies[1].angularVelocity = {0, 0, 0.5};
    if (broken) s.state.bodies[1].pose.position += Vec3(0, 0.01, 0);  // and torn 1 cm off its joint
    s.makeWorld = fclWorld;
    return s;
}

// A cable of two 10 cm segments led by its head at the origin (free base, one joint), guided
// towards a milestone 1 m ahead.
ConstraintScene cableScene() {
    ConstraintScene s;
    auto& m = s.model;
    m.bodies.push_back(makeTestBody("head", link(0.1), {}, true));
    m.bodies.push_back(makeTestBody("tail", link(0.1), at(-0.1), true));
    m.bodies[0].robot = m.bodies[1].robot = 0;
    m.joints = {revolute("joint_1", 0, 1, {-0.1, 0, 0})};
    sdk::Robot r = robot("cable", "chain", {0, 1}, 0);
    r.joints = {0};
    r.properties.reducedCoordinates = true;
    r.properties.freeBase = true;
    r.options = {{"free_base", true}};
    r.goal.position = {1, 0, 0};
    m.robots.push_back(r);
    initialStates(s);
    s.state.robots[0].q = {0.0};
    s.state.robots[0].qd = {0.0};
    s.state.robots[0].guide.milestones = {{1, 0, 0}};
    return s;
}

template <class P>
ConstraintUnderTest under(const std::string& name, nlohmann::json params,
                          std::function<ConstraintScene()> scene) {
    return {name, [] { return std::make_unique<P>(); }, std::move(params), std::move(scene)};
}

nlohmann::json point(const std::string& body, const Vec3& p) {
    return {{"body", body}, {"point", {p.x(), p.y(), p.z()}}};
}

}  // namespace

PROTOPLAN_SOFT_CONSTRAINT_CONFORMANCE(
    Standard, under<cs::GoalAttractionProvider>("goal_attraction", {{"robot", "peg"}}, pegScene),
    under<cs::SurfaceRepulsionProvider>("surface_repulsion",
                                        {{"robot", "peg"}, {"threshold", 0.1}, {"method", "exact"}},
                                        pegScene),
    under<cs::PathFollowingProvider>("path_following", {{"robot", "peg"}}, pegScene),
    under<cs::PoseFollowingProvider>("pose_following", {{"robot", "peg"}}, pegScene),
    under<cs::AimProvider>("aim", {{"robot", "peg"}, {"target", "block"}}, pegScene),
    under<cs::JointAttractionProvider>("joint_attraction", {{"robot", "arm"}},
                                       [] { return armScene(); }),
    under<cs::TorsionSpringsProvider>("torsion_springs", {{"robot", "arm"}, {"rest", {0}}},
                                      [] { return armScene(); }),
    under<cs::CableGuidanceProvider>("cable_guidance", {{"robot", "cable"}}, cableScene))

PROTOPLAN_HARD_CONSTRAINT_CONFORMANCE(
    Standard,
    under<cs::NonPenetrationProvider>("non_penetration", nlohmann::json::object(), pegIntoBlock),
    under<cs::JointLimitsProvider>("joint_limits", nlohmann::json::object(),
                                   [] { return armScene(); }),
    under<cs::PointDistanceProvider>(
        "point_distance",
        {{"a", point("peg", Vec3::Zero())}, {"b", point("world", {0.5, 0, 0})}, {"distance", 0.5}},
        pegMovedBack),
    under<cs::PointPlanarAngleProvider>("point_planar_angle",
                                        {{"p1", point("peg", {0.1, 0, 0})},
                                         {"p2", point("world", {1, 0, 0})},
                                         {"origin", point("world", Vec3::Zero())},
                                         {"axis_to", point("world", {0, 0, 1})},
                                         {"min", -0.1},
                                         {"max", 0.1}},
                                        pegTurned),
    under<cs::JointsProvider>("joints", nlohmann::json::object(), [] { return armScene(true); }))
