// The study's robots: each entry goes to the robot builder whose key it holds (mesh, urdf,
// chain, cable, or a third party's); the result is appended to the model with each body's
// derived geometry, and the robot's base or goal is attached to other bodies once they exist.

#include "study/compilation.h"

#include "protoplan/mesh.h"
#include "protoplan/robot_builder.h"

#include <algorithm>
#include <map>

namespace protoplan::app {
namespace {

using sdk::childPointer;

// What the host derives from a body's mesh: its hash, closedness, bounds, smallest extent and
// bounding radius. Bodies sharing one mesh object (a chain's links) share the mesh's figures.
struct MeshFigures {
    std::string hash;
    bool closed = false;
    sdk::Aabb bounds;
    double featureSize = 0;
};

void finishBodies(std::vector<sdk::Body>& bodies) {
    std::map<const sdk::Mesh*, MeshFigures> figures;
    for (auto& b : bodies) {
        auto [it, fresh] = figures.try_emplace(b.mesh.get());
        MeshFigures& f = it->second;
        if (fresh) {
            f.hash = sdk::contentHash(*b.mesh);
            f.closed = sdk::isClosed(*b.mesh);
            f.bounds = sdk::bounds(*b.mesh);
            f.featureSize = b.mesh->empty() ? 0.0 : sdk::smallestExtent(*b.mesh);
        }
        b.meshHash = f.hash;
        b.closed = f.closed;
        b.localBounds = f.bounds;
        b.featureSize = f.featureSize;
        b.boundingRadius = b.mesh->empty() ? 0.0 : sdk::radiusAbout(*b.mesh, b.centerOfMass);
    }
}

std::vector<std::string> builderKeys(const PluginRegistry& registry) {
    std::vector<std::string> keys = registry.names(sdk::ProviderKind::RobotBuilder);
    std::sort(keys.begin(), keys.end());
    return keys;
}

}  // namespace

void readRobot(StudyCompilation& c, const nlohmann::json& j, const std::string& ptr, std::size_t index) {
    std::string name = "robot " + std::to_string(index);
    if (j.is_object() && j.contains("name") && j["name"].is_string()) name = j["name"].get<std::string>();
    const std::string owner = "robot \"" + name + "\"";
    if (!j.is_object()) {
        c.diag.error(ptr, owner + ": a robot entry is an object, got " + std::string(j.type_name()));
        return;
    }
    // The builder whose key the entry holds.
    const sdk::RobotBuilderProvider* builder = nullptr;
    std::vector<std::string> held;
    for (const ProviderEntry* e : c.registry.all(sdk::ProviderKind::RobotBuilder)) {
        auto* b = dynamic_cast<const sdk::RobotBuilderProvider*>(e->provider);
        if (b && j.contains(e->name)) {
            held.push_back(e->name);
            if (!builder) builder = b;
        }
    }
    const std::vector<std::string> keys = builderKeys(c.registry);
    if (held.size() > 1) {
        std::sort(held.begin(), held.end());
        c.diag.error(ptr, owner + ": the entry holds the keys of " + std::to_string(held.size()) + " robot kinds (" +
                              sdk::joinNames(held) + "); a robot is of one kind: " + sdk::joinNames(keys));
        c.names.bodies.push_back(name);
        return;
    }
    if (!builder) {
        c.diag.error(ptr, owner + " needs one of the keys that say what kind of robot it is: " + sdk::joinNames(keys) +
                              " (\"mesh\": a rigid or deformable part)");
        c.names.bodies.push_back(name);
        return;
    }
    auto& m = *c.model;
    const sdk::RobotBuildRequest request{j,       ptr,     name,   int(m.robots.size()), int(m.bodies.size()), int(m.joints.size()),
                                         std::filesystem::path(c.doc.dir), c.names, c.imports, c.diag};
    std::optional<sdk::RobotBuild> built = builder->build(request);
    if (!built) {
        // Later references to the robot by name are not errors of their own.
        c.names.bodies.push_back(name);
        return;
    }
    finishBodies(built->bodies);
    const int robot = int(m.robots.size());
    for (auto& b : built->bodies) {
        c.addName(b.name, childPointer(ptr, "name"));
        m.bodies.push_back(std::move(b));
    }
    for (auto& jt : built->joints) m.joints.push_back(std::move(jt));
    for (const auto& [a, b] : built->allowedPairs) c.allowed.insert(std::minmax(a, b));
    for (auto& a : built->attachments) c.attachments.push_back({robot, std::move(a)});
    m.robots.push_back(std::move(built->robot));
    c.robotPointers.push_back(ptr);
}

void resolveAttachments(StudyCompilation& c) {
    for (const auto& [r, a] : c.attachments) {
        auto& robot = c.model->robots[r];
        const int b = c.model->findBody(a.body);
        if (b < 0) {
            c.diag.error(a.pointer, "no body named \"" + a.body + "\"; valid: " + sdk::joinNames(c.names.bodies));
            continue;
        }
        if (c.model->bodies[b].robot == r) {
            c.diag.error(a.pointer, "robot \"" + robot.name + "\" cannot be attached to its own body \"" + a.body + "\"");
            continue;
        }
        const sdk::Pose carrier = c.model->bodies[b].initialPose;
        if (a.base) {
            if (robot.joints.empty()) {
                c.diag.error(a.pointer, "robot \"" + robot.name + "\" has no base joint to attach to \"" + a.body + "\"");
                continue;
            }
            // The base was placed as if in the world: carry the whole robot by the body's pose.
            c.model->joints[robot.joints.front()].parent = b;
            for (int rb : robot.bodies) c.model->bodies[rb].initialPose = carrier * c.model->bodies[rb].initialPose;
            robot.start = carrier * robot.start;
            if (robot.goal.attachedTo < 0 && !robot.goal.configuration.empty()) {
                robot.goal.position = carrier.transformPoint(robot.goal.position);
                robot.goal.orientation = carrier.orientation * robot.goal.orientation;
            }
        } else {
            robot.goal.attachedTo = b;
            const sdk::Pose g = carrier * robot.goal.local;
            robot.goal.position = g.position;
            if (robot.goal.hasOrientation) robot.goal.orientation = g.orientation;
        }
    }
}

}  // namespace protoplan::app
