#include "render/framing.h"

#include "protoplan/util/mesh_query.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

namespace protoplan::app {
namespace {

bool finitePose(const sdk::Pose& p) { return p.position.allFinite() && p.orientation.coeffs().allFinite(); }

// The bodies of robot `r` the camera frames.
std::vector<int> framedBodies(const sdk::SceneModel& model, std::size_t r) {
    const auto& robot = model.robots[r];
    if (robot.bodies.size() > kFramedBodiesMax && robot.referenceBody >= 0) return {robot.referenceBody};
    return robot.bodies;
}

sdk::Aabb everyBody(const sdk::SceneModel& model) {
    sdk::Aabb box;
    for (const auto& b : model.bodies)
        if (!b.localBounds.empty()) box.extend(b.localBounds.transformed(b.initialPose));
    return box;
}

// The eye distance along `dir` at which every corner of `box` is inside a view of vertical
// field `fovDeg` (8 % margin).
double fitDistance(const sdk::Aabb& box, const sdk::Vec3& dir, const sdk::Vec3& upHint, double fovDeg, double aspect) {
    const sdk::Vec3 target = box.center(), f = -dir;
    sdk::Vec3 side = f.cross(upHint);
    if (side.norm() < 1e-9) side = f.cross(sdk::Vec3::UnitY());
    side.normalize();
    const sdk::Vec3 up = side.cross(f);
    const double tanV = std::tan(fovDeg * M_PI / 360.0) * 0.92, tanH = tanV * aspect;
    auto fits = [&](double d) {
        const sdk::Vec3 eye = target + dir * d;
        for (int k = 0; k < 8; ++k) {
            const sdk::Vec3 p((k & 1) ? box.max.x() : box.min.x(), (k & 2) ? box.max.y() : box.min.y(), (k & 4) ? box.max.z() : box.min.z());
            const sdk::Vec3 v = p - eye;
            const double depth = v.dot(f);
            if (depth <= 0 || std::abs(v.dot(side)) > tanH * depth || std::abs(v.dot(up)) > tanV * depth) return false;
        }
        return true;
    };
    double lo = 0, hi = std::max(box.extents().norm(), 1e-6);
    while (!fits(hi)) hi *= 2;
    for (int i = 0; i < 60; ++i) {
        const double mid = 0.5 * (lo + hi);
        (fits(mid) ? hi : lo) = mid;
    }
    return hi;
}

// Obstacles that can hide a robot: drawn, opaque, with triangles; each with its hierarchy.
struct Blocker {
    int body;
    sdk::Pose pose;
    std::unique_ptr<sdk::MeshDistance> mesh;
};

std::vector<Blocker> blockers(const sdk::SceneModel& model) {
    std::vector<Blocker> out;
    for (std::size_t i = 0; i < model.bodies.size(); ++i) {
        const auto& b = model.bodies[i];
        const auto& mesh = b.visualMesh ? b.visualMesh : b.mesh;
        if (b.role != sdk::BodyRole::Obstacle || !mesh || mesh->empty() || b.color[3] < 1) continue;
        out.push_back({int(i), b.initialPose, std::make_unique<sdk::MeshDistance>(*mesh)});
    }
    return out;
}

// Points of the region the camera must see: its centre and its corners halfway in.
std::vector<sdk::Vec3> sightTargets(const sdk::Aabb& region) {
    std::vector<sdk::Vec3> out{region.center()};
    for (int k = 0; k < 8; ++k) {
        const sdk::Vec3 corner((k & 1) ? region.max.x() : region.min.x(), (k & 2) ? region.max.y() : region.min.y(),
                               (k & 4) ? region.max.z() : region.min.z());
        out.push_back(region.center() + 0.5 * (corner - region.center()));
    }
    return out;
}

// The obstacles that cut a sight line from `eye` to one of `targets`.
std::vector<int> hiding(const std::vector<Blocker>& bs, const sdk::Vec3& eye, const std::vector<sdk::Vec3>& targets) {
    std::vector<int> out;
    for (const auto& b : bs)
        for (const auto& t : targets) {
            const auto c = b.mesh->closestToSegment(b.pose.inverseTransformPoint(eye), b.pose.inverseTransformPoint(t), 1e-12);
            if (c.distance <= 0) {
                out.push_back(b.body);
                break;
            }
        }
    return out;
}

}  // namespace

sdk::Aabb predictedRobotRegion(const sdk::SceneModel& model, const std::vector<std::vector<sdk::Vec3>>& guides) {
    sdk::Aabb box;
    for (std::size_t r = 0; r < model.robots.size(); ++r) {
        const auto& robot = model.robots[r];
        sdk::Aabb start;
        for (int b : framedBodies(model, r))
            if (!model.bodies[b].localBounds.empty()) start.extend(model.bodies[b].localBounds.transformed(model.bodies[b].initialPose));
        if (start.empty()) continue;
        box.extend(start);
        // Where the reference point goes (goal, guiding path): the robot's start box carried
        // there, grown by half the reference body's radius for turns on the way.
        if (robot.referenceBody < 0) continue;
        const sdk::Vec3 from = robot.reference(model.bodies[robot.referenceBody].initialPose).position;
        const double slack = 0.5 * model.bodies[robot.referenceBody].boundingRadius;
        std::vector<sdk::Vec3> points{robot.goal.position};
        if (r < guides.size()) points.insert(points.end(), guides[r].begin(), guides[r].end());
        for (const auto& p : points)
            if (p.allFinite()) box.extend(sdk::Aabb{start.min + (p - from), start.max + (p - from)}.grown(slack));
    }
    return box;
}

sdk::Aabb sweptRobotRegion(const sdk::SceneModel& model, const Trajectory& t, const sdk::Aabb& around) {
    sdk::Aabb box;
    const double far = around.empty() ? std::numeric_limits<double>::infinity() : 100 * std::max(around.extents().norm(), 1e-6);
    std::vector<int> bodies;
    for (std::size_t r = 0; r < model.robots.size(); ++r)
        for (int b : framedBodies(model, r)) bodies.push_back(b);
    for (const auto& s : t.states) {
        sdk::Aabb state;
        bool usable = true;
        for (int b : bodies) {
            if (std::size_t(b) >= s.poses.size() || model.bodies[b].localBounds.empty()) continue;
            if (!finitePose(s.poses[b])) {
                usable = false;
                break;
            }
            state.extend(model.bodies[b].localBounds.transformed(s.poses[b]));
        }
        if (!usable || state.empty()) continue;
        if (!around.empty() && (state.center() - around.center()).norm() > far) continue;
        box.extend(state);
    }
    return box;
}

bool staysInPrediction(const sdk::SceneModel& model, const Trajectory& t) {
    const sdk::Aabb predicted = predictedRobotRegion(model, t.guides);
    if (predicted.empty()) return true;
    const sdk::Aabb swept = sweptRobotRegion(model, t, predicted);
    return predicted.grown(0.1 * predicted.extents().norm()).contains(swept);
}

sdk::Aabb framingRegion(const sdk::SceneModel& model, const Trajectory& t) {
    const sdk::Aabb predicted = predictedRobotRegion(model, t.guides);
    if (predicted.empty()) return everyBody(model);
    if (staysInPrediction(model, t)) return predicted;
    sdk::Aabb swept = sweptRobotRegion(model, t, predicted);
    swept.extend(predicted);
    return swept;
}

Framing autoFraming(const sdk::SceneModel& model, const sdk::Aabb& regionIn, double aspect, double fovDeg) {
    Framing f;
    sdk::Aabb region = regionIn.empty() ? everyBody(model) : regionIn;
    if (region.empty()) region = sdk::Aabb{sdk::Vec3::Zero(), sdk::Vec3::Zero()};
    // A flat or point-like region still gets a frame of some size.
    const double size = std::max(region.extents().maxCoeff(), 1e-3);
    region = region.grown(0.02 * size);
    f.region = region;
    f.camera.name = "main";
    f.camera.fovDeg = fovDeg;
    f.camera.target = region.center();
    const sdk::Vec3 outsideDir = sdk::Vec3(1.0, -1.6, 0.9).normalized();  // from the front right, above
    const double dOut = fitDistance(region, outsideDir, sdk::Vec3::UnitZ(), fovDeg, aspect);
    f.camera.eye = region.center() + outsideDir * dOut;
    const auto bs = blockers(model);
    // Inside: the eye and the region both within an obstacle's box (a room, a cave, a vessel).
    auto enclosed = [&](const sdk::Vec3& eye) {
        for (const auto& b : bs) {
            const sdk::Aabb box = model.bodies[b.body].localBounds.transformed(b.pose);
            if (box.contains(sdk::Aabb{eye, eye}) && box.contains(sdk::Aabb{region.center(), region.center()})) return true;
        }
        return false;
    };
    f.viewpoint = enclosed(f.camera.eye) ? "inside" : "outside";
    const auto targets = sightTargets(region);
    const std::vector<int> hidden = hiding(bs, f.camera.eye, targets);
    if (hidden.empty()) return f;
    // From inside: nearer, along the outside direction and five others, the farthest eye with
    // every sight line clear, its field widened (up to 100 degrees) to hold the region.
    const sdk::Vec3 dirs[] = {outsideDir,
                              sdk::Vec3(0.15, -0.25, 1).normalized(),
                              sdk::Vec3(1, 0, 0.35).normalized(),
                              sdk::Vec3(-1, 0, 0.35).normalized(),
                              sdk::Vec3(0, 1, 0.35).normalized(),
                              sdk::Vec3(0, -1, 0.35).normalized()};
    const double radius = 0.5 * region.extents().norm();
    for (double s : {0.8, 0.65, 0.5, 0.4, 0.3, 0.22, 0.16}) {
        for (const auto& dir : dirs) {
            const double d = s * dOut;
            if (d < 1.15 * radius) continue;
            const sdk::Vec3 eye = region.center() + dir * d;
            if (!hiding(bs, eye, targets).empty()) continue;
            double fov = fovDeg;
            while (fov < 100 && fitDistance(region, dir, sdk::Vec3::UnitZ(), fov, aspect) > d) fov += 5;
            f.camera.eye = eye;
            f.camera.fovDeg = fov;
            f.viewpoint = enclosed(eye) ? "inside" : "outside";
            return f;
        }
    }
    // No clear view from anywhere tried: from outside, through what hides the robots.
    f.seeThrough = hidden;
    return f;
}

}  // namespace protoplan::app
