// The scene's sizes against the limits of study/limits.h, once every body exists: each mesh
// within kMaxMeshExtent of its frame, every position within kMaxPositionInSceneSizes scene
// sizes of the origin, obstacles' velocities within that distance per second. Finite but
// absurd values (a start at 1e155 m) are refused here, at their place, before any collision
// library sees them.

#include "study/compilation.h"
#include "study/limits.h"

#include <cmath>
#include <sstream>

namespace protoplan::app {
namespace {

using sdk::childPointer;

std::string num(double x) {
    std::ostringstream os;
    os.precision(4);
    os << x;
    return os.str();
}

// The study entry a body came from: its robot's, or the obstacle of that name.
std::string entryOf(const StudyCompilation& c, const sdk::Body& b) {
    if (b.robot >= 0 && std::size_t(b.robot) < c.robotPointers.size()) return c.robotPointers[std::size_t(b.robot)];
    const auto& j = c.doc.json;
    if (j.contains("scene") && j["scene"].is_object() && j["scene"].contains("obstacles") && j["scene"]["obstacles"].is_array()) {
        const auto& list = j["scene"]["obstacles"];
        for (std::size_t i = 0; i < list.size(); ++i)
            if (list[i].is_object() && list[i].value("name", nlohmann::json()).is_string() &&
                list[i]["name"].get<std::string>() == b.name)
                return childPointer("/scene/obstacles", i);
    }
    return "/scene";
}

}  // namespace

double positionBound(const sdk::SceneModel& m) {
    double sceneSize = 1e-3;
    for (const auto& b : m.bodies)
        if (b.mesh && (b.localBounds.max - b.localBounds.min).allFinite())
            sceneSize = std::max(sceneSize, std::min(2 * kMaxMeshExtent, (b.localBounds.max - b.localBounds.min).norm()));
    return std::max(kMinPositionBound, kMaxPositionInSceneSizes * sceneSize);
}

void checkSceneLimits(StudyCompilation& c) {
    sdk::SceneModel& m = *c.model;
    for (const auto& b : m.bodies) {
        if (!b.mesh) continue;
        double reach = 0;
        for (const auto& v : b.mesh->vertices) reach = std::max(reach, v.cwiseAbs().maxCoeff());
        if (!(reach <= kMaxMeshExtent)) {
            c.diag.error(entryOf(c, b), "body \"" + b.name + "\": its mesh reaches " + num(reach) + " m from its frame's origin; meshes "
                                        "must lie within " + num(kMaxMeshExtent) + " m of it (check the mesh's scale and units)");
            return;  // the bound below would follow from it
        }
    }
    const double bound = positionBound(m);
    const std::string rule = "positions must lie within " + num(bound) + " m of the origin (1000 times the scene's size, its largest "
                             "body diagonal, and at least 1 m)";
    auto far = [&](const sdk::Vec3& p) { return !p.allFinite() || p.cwiseAbs().maxCoeff() > bound; };
    for (const auto& b : m.bodies) {
        const std::string ptr = entryOf(c, b);
        const bool robotStartFar = b.robot >= 0 && std::size_t(b.robot) < m.robots.size() && far(m.robots[std::size_t(b.robot)].start.position);
        if (far(b.initialPose.position) && !robotStartFar)  // a robot's own start is reported once, below
            c.diag.error(ptr, "body \"" + b.name + "\" starts at " + num(b.initialPose.position.cwiseAbs().maxCoeff()) + " m; " + rule);
        const auto& s = b.motion;
        if (s.type == sdk::MotionScript::Type::Velocity) {
            if (!(s.linearVelocity.norm() <= bound))
                c.diag.error(childPointer(childPointer(ptr, "motion"), "linear_velocity"),
                             "obstacle \"" + b.name + "\" moves at " + num(s.linearVelocity.norm()) + " m/s; at most " + num(bound) +
                                 " m/s (the scene's position bound per second)");
            if (!(s.angularVelocity.norm() <= kMaxAngularVelocity))
                c.diag.error(childPointer(childPointer(ptr, "motion"), "angular_velocity"),
                             "obstacle \"" + b.name + "\" turns at " + num(s.angularVelocity.norm()) + " rad/s; at most " +
                                 num(kMaxAngularVelocity) + " rad/s");
        }
        for (std::size_t k = 0; k < s.keyframes.size(); ++k)
            if (far(s.keyframes[k].pose.position))
                c.diag.error(childPointer(childPointer(childPointer(ptr, "motion"), "keyframes"), k),
                             "obstacle \"" + b.name + "\": keyframe at " + num(s.keyframes[k].pose.position.cwiseAbs().maxCoeff()) +
                                 " m; " + rule);
    }
    for (std::size_t r = 0; r < m.robots.size(); ++r) {
        const auto& robot = m.robots[r];
        const std::string ptr = r < c.robotPointers.size() ? c.robotPointers[r] : "/scene/robots";
        if (far(robot.start.position)) c.diag.error(childPointer(ptr, "start"), "robot \"" + robot.name + "\": the start; " + rule);
        if (far(robot.goal.position)) c.diag.error(childPointer(ptr, "goal"), "robot \"" + robot.name + "\": the goal; " + rule);
        for (std::size_t k = 0; k < robot.waypoints.size(); ++k)
            if (far(robot.waypoints[k]))
                c.diag.error(childPointer(childPointer(ptr, "waypoints"), k), "robot \"" + robot.name + "\": waypoint " +
                                                                                  std::to_string(k) + "; " + rule);
    }
    std::size_t triangles = 0;
    for (const auto& b : m.bodies)
        if (b.mesh) triangles += b.mesh->triangles.size();
    if (triangles > kMaxStudyTriangles)
        c.diag.error("/scene", "the scene has " + std::to_string(triangles) + " triangles; a study has at most " +
                                   std::to_string(kMaxStudyTriangles) + " (simplify the meshes, or use collision proxies)");
}

}  // namespace protoplan::app
