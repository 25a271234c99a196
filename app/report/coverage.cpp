#include "report/coverage.h"

#include <algorithm>
#include <cmath>

namespace protoplan::app {

std::optional<CoverageSpec> coverageSpec(const nlohmann::json& outputs, const sdk::SceneModel& model) {
    if (!outputs.contains("coverage") || !outputs["coverage"].is_object()) return std::nullopt;
    const auto& c = outputs["coverage"];
    CoverageSpec s;
    s.robot = model.findRobot(c.at("robot").get<std::string>());
    s.target = model.findBody(c.at("target").get<std::string>());
    s.region = c.at("region").get<std::string>();
    const auto& a = c.at("axis");
    s.axis = sdk::Vec3(a[0].get<double>(), a[1].get<double>(), a[2].get<double>()).normalized();
    s.coneHalfAngle = c.at("cone_half_angle_deg").get<double>() * M_PI / 180;
    s.maxDistance = c.at("max_distance").get<double>();
    s.resolution = c.at("resolution").get<double>();
    return s;
}

namespace {

struct Sample {
    sdk::Vec3 point;  ///< target mesh frame
    double area;
};

// Each triangle split into k^2 equal sub-triangles (k from its longest edge); their centroids.
std::vector<Sample> samples(const sdk::Mesh& mesh, const std::vector<int>& triangles, double resolution) {
    std::vector<Sample> out;
    for (int t : triangles) {
        const auto& tri = mesh.triangles[t];
        const sdk::Vec3 &a = mesh.vertices[tri[0]], &b = mesh.vertices[tri[1]], &c = mesh.vertices[tri[2]];
        const double edge = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
        const int k = std::max(1, int(std::ceil(edge / resolution)));
        const double area = 0.5 * (b - a).cross(c - a).norm() / double(k * k);
        const sdk::Vec3 u = (b - a) / k, v = (c - a) / k;
        for (int i = 0; i < k; ++i)
            for (int j = 0; i + j < k; ++j) {
                const sdk::Vec3 o = a + double(i) * u + double(j) * v;
                out.push_back({o + (u + v) / 3, area});                                  // upright
                if (i + j + 1 < k) out.push_back({o + (2.0 * u + 2.0 * v) / 3, area});  // inverted
            }
    }
    return out;
}

}  // namespace

nlohmann::json sprayCoverage(const sdk::SceneModel& model, const Trajectory& trajectory, const CoverageSpec& spec) {
    const sdk::Body& target = model.bodies[spec.target];
    const sdk::SurfaceRegion* region = target.findRegion(spec.region);
    const std::vector<Sample> pts = samples(*target.mesh, sdk::regionTriangles(*target.mesh, *region), spec.resolution);
    const auto& robot = model.robots[spec.robot];
    std::vector<char> covered(pts.size(), 0);
    const double cosCone = std::cos(spec.coneHalfAngle);
    sdk::Aabb box;
    for (const auto& p : pts) box.extend(p.point);
    for (const auto& st : trajectory.states) {
        const sdk::Pose tool = robot.reference(st.poses[robot.referenceBody]);
        const sdk::Pose& tp = st.poses[spec.target];
        const sdk::Vec3 t = tp.inverseTransformPoint(tool.position);  // everything in the target's frame
        const sdk::Vec3 axis = tp.orientation.conjugate() * (tool.orientation * spec.axis);
        // The cone reaches at most maxDistance / cos(angle) from its apex.
        sdk::Aabb apex;
        apex.extend(t);
        if (box.distance(apex) > spec.maxDistance / cosCone) continue;
        for (std::size_t i = 0; i < pts.size(); ++i) {
            if (covered[i]) continue;
            const sdk::Vec3 v = pts[i].point - t;
            const double along = v.dot(axis);
            if (along <= 0 || along > spec.maxDistance) continue;
            if (along >= cosCone * v.norm()) covered[i] = 1;
        }
    }
    double area = 0, done = 0;
    for (std::size_t i = 0; i < pts.size(); ++i) {
        area += pts[i].area;
        if (covered[i]) done += pts[i].area;
    }
    return {{"robot", robot.name},
            {"target", target.name},
            {"region", spec.region},
            {"area_m2", area},
            {"covered_area_m2", done},
            {"fraction", area > 0 ? done / area : 0.0},
            {"samples", pts.size()},
            {"cone_half_angle_deg", spec.coneHalfAngle * 180 / M_PI},
            {"max_distance_m", spec.maxDistance},
            {"resolution_m", spec.resolution}};
}

}  // namespace protoplan::app
