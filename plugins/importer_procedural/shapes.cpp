#include "shapes.h"

#include <algorithm>
#include <cmath>

namespace protoplan::plugins::importer_procedural {
namespace {

using Tri = std::array<std::int32_t, 3>;

// Extrudes a closed ring of 2D points (counter-clockwise seen from +z) between z0 and z1 into a
// wall with outward normals (inward when `inward`).
void wall(sdk::Mesh& m, const std::vector<Eigen::Vector2d>& ring, double z0, double z1, bool inward) {
    const auto base = std::int32_t(m.vertices.size());
    const int n = int(ring.size());
    for (const auto& p : ring) {
        m.vertices.emplace_back(p.x(), p.y(), z0);
        m.vertices.emplace_back(p.x(), p.y(), z1);
    }
    for (int i = 0; i < n; ++i) {
        const int j = (i + 1) % n;
        const std::int32_t b0 = base + 2 * i, t0 = b0 + 1, b1 = base + 2 * j, t1 = b1 + 1;
        if (!inward) {
            m.triangles.push_back({b0, b1, t1});
            m.triangles.push_back({b0, t1, t0});
        } else {
            m.triangles.push_back({b0, t1, b1});
            m.triangles.push_back({b0, t0, t1});
        }
    }
}

std::vector<Eigen::Vector2d> circle(double r, int n, const Eigen::Vector2d& c = Eigen::Vector2d::Zero()) {
    std::vector<Eigen::Vector2d> out;
    for (int i = 0; i < n; ++i) {
        const double a = 2 * M_PI * i / n;
        out.push_back(c + r * Eigen::Vector2d(std::cos(a), std::sin(a)));
    }
    return out;
}

// Caps between two rings of equal size (outer ring, inner ring; both counter-clockwise) at z,
// facing +z (`up`) or -z. Vertices are shared with nothing: welding joins them to the walls.
void annulus(sdk::Mesh& m, const std::vector<Eigen::Vector2d>& outer, const std::vector<Eigen::Vector2d>& inner,
             double z, bool up) {
    const auto base = std::int32_t(m.vertices.size());
    const int n = int(outer.size());
    for (int i = 0; i < n; ++i) {
        m.vertices.emplace_back(outer[i].x(), outer[i].y(), z);
        m.vertices.emplace_back(inner[i].x(), inner[i].y(), z);
    }
    for (int i = 0; i < n; ++i) {
        const int j = (i + 1) % n;
        const std::int32_t o0 = base + 2 * i, i0 = o0 + 1, o1 = base + 2 * j, i1 = o1 + 1;
        if (up) {
            m.triangles.push_back({o0, o1, i1});
            m.triangles.push_back({o0, i1, i0});
        } else {
            m.triangles.push_back({o0, i1, o1});
            m.triangles.push_back({o0, i0, i1});
        }
    }
}

// A fan over a convex ring at z, facing +z or -z.
void disc(sdk::Mesh& m, const std::vector<Eigen::Vector2d>& ring, double z, bool up) {
    const auto base = std::int32_t(m.vertices.size());
    Eigen::Vector2d c = Eigen::Vector2d::Zero();
    for (const auto& p : ring) c += p;
    c /= double(ring.size());
    m.vertices.emplace_back(c.x(), c.y(), z);
    for (const auto& p : ring) m.vertices.emplace_back(p.x(), p.y(), z);
    const int n = int(ring.size());
    for (int i = 0; i < n; ++i) {
        const std::int32_t a = base + 1 + i, b = base + 1 + (i + 1) % n;
        if (up) m.triangles.push_back({base, a, b});
        else m.triangles.push_back({base, b, a});
    }
}

sdk::Mesh prism(const std::vector<Eigen::Vector2d>& ring, double height) {
    sdk::Mesh m;
    wall(m, ring, -height / 2, height / 2, false);
    disc(m, ring, height / 2, true);
    disc(m, ring, -height / 2, false);
    return sdk::weldVertices(m);
}

}  // namespace

sdk::Mesh box(const sdk::Vec3& size) { return sdk::makeBox(size); }

sdk::Mesh cylinder(double radius, double height, int segments, int rings) {
    if (rings <= 1) return prism(circle(radius, segments), height);
    // The side split into `rings` bands of equal height (a deformable robot's points along it).
    const auto ring = circle(radius, segments);
    sdk::Mesh m;
    for (int k = 0; k < rings; ++k)
        wall(m, ring, -height / 2 + height * k / rings, -height / 2 + height * (k + 1) / rings, false);
    disc(m, ring, height / 2, true);
    disc(m, ring, -height / 2, false);
    return sdk::weldVertices(m);
}

sdk::Mesh hexPrism(double acrossFlats, double height) {
    return prism(circle(acrossFlats / std::sqrt(3.0), 6), height);
}

sdk::Mesh tube(double innerRadius, double outerRadius, double height, int segments) {
    const auto outer = circle(outerRadius, segments), inner = circle(innerRadius, segments);
    sdk::Mesh m;
    wall(m, outer, -height / 2, height / 2, false);
    wall(m, inner, -height / 2, height / 2, true);
    annulus(m, outer, inner, height / 2, true);
    annulus(m, outer, inner, -height / 2, false);
    return sdk::weldVertices(m);
}

sdk::Mesh plateWithHole(const Eigen::Vector2d& size, double thickness, double radius, const Eigen::Vector2d& center,
                        int segments) {
    const Eigen::Vector2d half = 0.5 * size;
    // Rays from the hole's centre at uniform angles plus the four corners; each ray meets the
    // hole and the plate's edge, so consecutive rays bound convex quads of the face.
    std::vector<double> angles;
    for (int i = 0; i < segments; ++i) angles.push_back(2 * M_PI * i / segments);
    for (const Eigen::Vector2d& corner : {Eigen::Vector2d(half.x(), half.y()), Eigen::Vector2d(-half.x(), half.y()),
                                         Eigen::Vector2d(-half.x(), -half.y()), Eigen::Vector2d(half.x(), -half.y())}) {
        double a = std::atan2(corner.y() - center.y(), corner.x() - center.x());
        if (a < 0) a += 2 * M_PI;
        angles.push_back(a);
    }
    std::sort(angles.begin(), angles.end());
    angles.erase(std::unique(angles.begin(), angles.end(), [](double a, double b) { return b - a < 1e-12; }), angles.end());
    std::vector<Eigen::Vector2d> outer, inner;
    for (double a : angles) {
        const Eigen::Vector2d d(std::cos(a), std::sin(a));
        double t = std::numeric_limits<double>::infinity();
        for (int k = 0; k < 2; ++k) {
            if (std::abs(d[k]) < 1e-15) continue;
            const double bound = d[k] > 0 ? half[k] : -half[k];
            t = std::min(t, (bound - center[k]) / d[k]);
        }
        outer.push_back(center + t * d);
        inner.push_back(center + radius * d);
    }
    sdk::Mesh m;
    wall(m, outer, -thickness / 2, thickness / 2, false);
    wall(m, inner, -thickness / 2, thickness / 2, true);
    annulus(m, outer, inner, thickness / 2, true);
    annulus(m, outer, inner, -thickness / 2, false);
    return sdk::weldVertices(m);
}

sdk::Mesh sphere(double radius, int subdivisions) { return sdk::makeIcosphere(radius, subdivisions); }

}  // namespace protoplan::plugins::importer_procedural
