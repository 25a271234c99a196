#include "render/render_scene.h"

#include "render/framing.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

namespace protoplan::app {

sdk::Aabb sceneBounds(const sdk::SceneModel& model, const Trajectory& t) {
    sdk::Aabb box;
    for (const auto& s : t.states)
        for (std::size_t i = 0; i < model.bodies.size() && i < s.poses.size(); ++i)
            if (!model.bodies[i].localBounds.empty()) box.extend(model.bodies[i].localBounds.transformed(s.poses[i]));
    if (box.empty())
        for (const auto& b : model.bodies)
            if (!b.localBounds.empty()) box.extend(b.localBounds.transformed(b.initialPose));
    return box;
}

Camera autoCamera(const sdk::Aabb& bounds, double aspect, double fovDeg) {
    Camera c;
    c.fovDeg = fovDeg;
    c.target = bounds.center();
    const sdk::Vec3 dir = sdk::Vec3(1.0, -1.6, 0.9).normalized();  // from the front right, above
    const sdk::Vec3 f = -dir, side = f.cross(c.up).normalized(), up = side.cross(f);
    const double tanV = std::tan(fovDeg * M_PI / 360.0) * 0.92, tanH = tanV * aspect;  // 8 % margin
    // The nearest eye distance at which every corner of the box is inside the view.
    auto fits = [&](double d) {
        const sdk::Vec3 eye = c.target + dir * d;
        for (int k = 0; k < 8; ++k) {
            const sdk::Vec3 p((k & 1) ? bounds.max.x() : bounds.min.x(), (k & 2) ? bounds.max.y() : bounds.min.y(),
                              (k & 4) ? bounds.max.z() : bounds.min.z());
            const sdk::Vec3 v = p - eye;
            const double depth = v.dot(f);
            if (depth <= 0 || std::abs(v.dot(side)) > tanH * depth || std::abs(v.dot(up)) > tanV * depth) return false;
        }
        return true;
    };
    double lo = 0, hi = std::max(bounds.extents().norm(), 1e-6);
    while (!fits(hi)) hi *= 2;
    for (int i = 0; i < 60; ++i) {
        const double mid = 0.5 * (lo + hi);
        (fits(mid) ? hi : lo) = mid;
    }
    c.eye = c.target + dir * hi;
    return c;
}

namespace {

double niceStep(double span) {
    const double raw = span / 16;
    const double p = std::pow(10.0, std::floor(std::log10(raw)));
    for (double m : {1.0, 2.0, 5.0, 10.0})
        if (raw <= m * p) return m * p;
    return 10 * p;
}

}  // namespace

GridLayout gridLayout(const sdk::Aabb& bounds) {
    GridLayout g;
    g.step = niceStep(std::max(bounds.extents().x(), bounds.extents().y()) * 1.4);
    g.half = g.step * 12;
    g.z = bounds.min.z() - 1e-4 * bounds.extents().norm();
    const sdk::Vec3 c = bounds.center();
    g.x0 = std::round(c.x() / g.step) * g.step;
    g.y0 = std::round(c.y() / g.step) * g.step;
    return g;
}

void setClipPlanes(Camera& cam, const sdk::Aabb& bounds) {
    if (bounds.empty()) return;
    sdk::Aabb all = bounds;
    const GridLayout g = gridLayout(bounds);
    all.extend(sdk::Vec3(g.x0 - g.half, g.y0 - g.half, g.z));
    all.extend(sdk::Vec3(g.x0 + g.half, g.y0 + g.half, g.z));
    const sdk::Vec3 f = (cam.target - cam.eye).normalized();
    double lo = std::numeric_limits<double>::infinity(), hi = 0;
    for (int k = 0; k < 8; ++k) {
        const sdk::Vec3 p((k & 1) ? all.max.x() : all.min.x(), (k & 2) ? all.max.y() : all.min.y(),
                          (k & 4) ? all.max.z() : all.min.z());
        const double depth = (p - cam.eye).dot(f);
        lo = std::min(lo, depth);
        hi = std::max(hi, depth);
    }
    cam.farPlane = std::max(hi, 1e-6) * 1.05;
    cam.nearPlane = std::max(lo * 0.95, cam.farPlane * 1e-4);
}

RenderScene snapshot(const sdk::SceneModel& model, const Trajectory& t, std::size_t index,
                     const RenderSettings& settings, const sdk::Aabb& bounds) {
    std::vector<std::vector<sdk::Vec3>> traces(model.robots.size());
    for (std::size_t r = 0; r < model.robots.size(); ++r) {
        const int body = model.robots[r].referenceBody;
        for (std::size_t k = 0; k <= index; ++k) traces[r].push_back(model.robots[r].reference(t.states[k].poses[body]).position);
    }
    return snapshot(model, t.deformable, t.states.at(index), traces, t.guides, settings, bounds);
}

RenderScene seenBy(RenderScene scene, const Camera& camera) {
    if (camera.seeThrough.empty()) return scene;
    for (auto& o : scene.objects)
        if (std::find(camera.seeThrough.begin(), camera.seeThrough.end(), o.body) != camera.seeThrough.end()) {
            o.color[3] = std::min(o.color[3], kSeeThroughAlpha);
            o.still = false;
        }
    return scene;
}

RenderScene snapshot(const sdk::SceneModel& model, const std::vector<std::string>& deformable, const TrajectoryState& s,
                     const std::vector<std::vector<sdk::Vec3>>& traces, const std::vector<std::vector<sdk::Vec3>>& guides,
                     const RenderSettings& settings, const sdk::Aabb& bounds) {
    RenderScene scene;
    scene.background = settings.background;
    std::map<const sdk::Mesh*, int> meshIds;
    for (std::size_t i = 0; i < model.bodies.size(); ++i) {
        const auto& b = model.bodies[i];
        std::shared_ptr<const sdk::Mesh> drawn = b.visualMesh ? b.visualMesh : b.mesh;
        // A deforming body is drawn with the vertices recorded for this state.
        const auto d = std::find(deformable.begin(), deformable.end(), b.name);
        if (d != deformable.end() && b.mesh && std::size_t(d - deformable.begin()) < s.vertices.size()) {
            const auto& world = s.vertices[std::size_t(d - deformable.begin())];
            if (world.size() == b.mesh->vertices.size()) {
                auto deformed = std::make_shared<sdk::Mesh>(*b.mesh);
                for (std::size_t k = 0; k < world.size(); ++k) deformed->vertices[k] = s.poses[i].inverseTransformPoint(world[k]);
                drawn = std::move(deformed);
            }
        }
        if (!drawn || drawn->empty()) continue;
        if (i >= s.poses.size() || !s.poses[i].position.allFinite() || !s.poses[i].orientation.coeffs().allFinite()) continue;
        auto [it, inserted] = meshIds.emplace(drawn.get(), int(scene.meshes.size()));
        if (inserted) scene.meshes.push_back(drawn);
        if (b.color[3] <= 0) continue;
        const bool still = b.role == sdk::BodyRole::Obstacle && b.motion.isStatic() && b.color[3] >= 1;
        scene.objects.push_back({it->second, s.poses[i], b.color, b.material.specular, b.material.shininess, still, int(i)});
    }
    if (settings.grid && !bounds.empty()) {
        const GridLayout g = gridLayout(bounds);
        const double step = g.step, half = g.half, z = g.z, x0 = g.x0, y0 = g.y0;
        Polyline grid;
        grid.strip = false;
        grid.color = {0.78f, 0.78f, 0.76f, 1};
        for (int k = -12; k <= 12; ++k) {
            grid.points.push_back({x0 + k * step, y0 - half, z});
            grid.points.push_back({x0 + k * step, y0 + half, z});
            grid.points.push_back({x0 - half, y0 + k * step, z});
            grid.points.push_back({x0 + half, y0 + k * step, z});
        }
        scene.lines.push_back(std::move(grid));
    }
    for (std::size_t r = 0; r < model.robots.size(); ++r) {
        if (settings.traces && r < traces.size() && traces[r].size() >= 2) scene.lines.push_back({traces[r], {0.85f, 0.15f, 0.1f, 1}, true});
        if (settings.guides && r < guides.size() && !guides[r].empty()) {
            Polyline guide;
            guide.color = {0.15f, 0.45f, 0.85f, 1};
            guide.points.push_back(model.robots[r].start.position);
            for (const auto& m : guides[r]) guide.points.push_back(m);
            scene.lines.push_back(guide);
            scene.markers.push_back({guides[r], {0.15f, 0.45f, 0.85f, 1}, 7});
        }
    }
    if (settings.contacts && !s.contacts.empty()) scene.markers.push_back({s.contacts, {0.95f, 0.1f, 0.6f, 1}, 8});
    return scene;
}

}  // namespace protoplan::app
