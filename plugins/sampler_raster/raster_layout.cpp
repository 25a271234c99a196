#include "raster_layout.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace protoplan::plugins::sampler_raster {
namespace {

using sdk::Vec3;
using Vec2 = Eigen::Vector2d;

double cross2(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

std::string num(double x) {
    char b[32];
    std::snprintf(b, sizeof b, "%.4g", x);
    return b;
}

// Barycentric slack of the ray test: a sample on a shared edge or on the region's border (the
// first and last sample of every stroke) must hit despite rounding.
constexpr double kBarycentricSlack = 1e-9;

// A region triangle projected onto the (u, v) plane, for the ray test.
struct Projected {
    Vec2 p0, e1, e2;  // p1 - p0, p2 - p0
    double det = 0;   // cross2(e1, e2); 0: edge-on, never hit
    double uLo = 0, uHi = 0, vLo = 0, vHi = 0;
    double cv = 0;  // v of the centroid
};

}  // namespace

std::optional<Vec3> RegionSurface::meanNormal() const {
    if (triangles.empty() || !(area > 0)) return std::nullopt;
    const double norm = areaVector.norm();
    if (!(norm > 1e-6 * area)) return std::nullopt;
    return Vec3(areaVector / norm);
}

RegionSurface placeRegion(const sdk::Mesh& mesh, const std::vector<int>& ids, const sdk::Pose& pose) {
    RegionSurface s;
    s.triangles.reserve(ids.size());
    for (int id : ids) {
        const auto& t = mesh.triangles[std::size_t(id)];
        RegionSurface::Triangle w;
        w.a = pose.transformPoint(mesh.vertices[std::size_t(t[0])]);
        w.b = pose.transformPoint(mesh.vertices[std::size_t(t[1])]);
        w.c = pose.transformPoint(mesh.vertices[std::size_t(t[2])]);
        const Vec3 cr = (w.b - w.a).cross(w.c - w.a);
        const double len = cr.norm();
        if (!(len > 0)) continue;
        w.normal = cr / len;
        w.area = 0.5 * len;
        w.centroid = (w.a + w.b + w.c) / 3;
        s.area += w.area;
        s.areaVector += 0.5 * cr;
        s.triangles.push_back(w);
    }
    return s;
}

Vec3 planeAxis(const Vec3& normal) {
    int best = 0;
    for (int i = 1; i < 3; ++i)
        if (std::abs(normal[i]) < std::abs(normal[best])) best = i;
    const Vec3 axis = Vec3::Unit(best);
    return (axis - normal * normal.dot(axis)).normalized();
}

std::optional<Vec3> strokeDirection(const RegionSurface& surface, const Vec3& normal, const std::optional<Vec3>& requested) {
    if (requested) {
        const double len = requested->norm();
        const Vec3 inPlane = *requested - normal * normal.dot(*requested);
        if (!(len > 0) || !(inPlane.norm() > 1e-6 * len)) return std::nullopt;
        return Vec3(inPlane.normalized());
    }
    const Vec3 e1 = planeAxis(normal), e2 = normal.cross(e1);
    if (surface.triangles.empty()) return e1;
    // Area moments of the projection (relative to one vertex, against cancellation). For a
    // triangle with vertices q_i: integral of q q^T dA = A / 12 (sum q_i q_i^T + s s^T), s = sum q_i.
    const Vec3 o = surface.triangles.front().a;
    double area = 0;
    Vec2 first = Vec2::Zero();
    Eigen::Matrix2d second = Eigen::Matrix2d::Zero();
    for (const auto& t : surface.triangles) {
        const Vec2 q[3] = {{e1.dot(t.a - o), e2.dot(t.a - o)}, {e1.dot(t.b - o), e2.dot(t.b - o)}, {e1.dot(t.c - o), e2.dot(t.c - o)}};
        const double a = 0.5 * std::abs(cross2(q[1] - q[0], q[2] - q[0]));
        if (a == 0) continue;
        const Vec2 s = q[0] + q[1] + q[2];
        Eigen::Matrix2d m = s * s.transpose();
        for (const auto& qi : q) m += qi * qi.transpose();
        second += a / 12 * m;
        first += a * s / 3;
        area += a;
    }
    if (!(area > 0)) return e1;
    const Vec2 c = first / area;
    const Eigen::Matrix2d cov = second / area - c * c.transpose();
    const double diff = cov(0, 0) - cov(1, 1), off = 2 * cov(0, 1);
    // Equal principal moments: no long axis; keep the fixed one.
    if (std::hypot(diff, off) <= 1e-9 * (cov(0, 0) + cov(1, 1))) return e1;
    const double theta = 0.5 * std::atan2(off, diff);  // major axis, in (-pi/2, pi/2]
    return Vec3((std::cos(theta) * e1 + std::sin(theta) * e2).normalized());
}

std::vector<double> strokeLines(double vMin, double vMax, double spacing) {
    std::vector<double> out;
    for (int k = 0;; ++k) {
        const double vk = vMin + spacing / 2 + k * spacing;
        if (vk > vMax - spacing / 2 + 1e-12) break;
        out.push_back(vk);
    }
    if (out.empty()) out.push_back(0.5 * (vMin + vMax));
    return out;
}

RasterLayout layRasterStrokes(const RegionSurface& surface, const RasterOptions& o, const sdk::Termination& stop) {
    RasterLayout L;
    L.area = surface.area;
    const auto n = surface.meanNormal();
    if (!n) {
        L.message = surface.triangles.empty() ? "the region has no triangles"
                                              : "the region's normals cancel (a closed or folded surface): it has no mean normal to "
                                                "stand off along";
        return L;
    }
    const auto u = strokeDirection(surface, *n, o.direction);
    if (!u) {
        L.message = "the stroke direction is parallel to the region's mean normal [" + num(n->x()) + ", " + num(n->y()) + ", " +
                    num(n->z()) + "]";
        return L;
    }
    L.normal = *n;
    L.u = *u;
    L.v = n->cross(*u);

    // Projection onto (u, v), and heights along n for the ray test.
    std::vector<Projected> proj(surface.triangles.size());
    L.uMin = L.vMin = std::numeric_limits<double>::infinity();
    L.uMax = L.vMax = -std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < surface.triangles.size(); ++i) {
        const auto& t = surface.triangles[i];
        const Vec2 q[3] = {{L.u.dot(t.a), L.v.dot(t.a)}, {L.u.dot(t.b), L.v.dot(t.b)}, {L.u.dot(t.c), L.v.dot(t.c)}};
        auto& p = proj[i];
        p.p0 = q[0];
        p.e1 = q[1] - q[0];
        p.e2 = q[2] - q[0];
        p.det = cross2(p.e1, p.e2);
        // Edge-on (a wall seen from above): a ray along -n grazes it at most.
        if (std::abs(p.det) <= 1e-12 * p.e1.norm() * p.e2.norm()) p.det = 0;
        p.uLo = std::min({q[0].x(), q[1].x(), q[2].x()});
        p.uHi = std::max({q[0].x(), q[1].x(), q[2].x()});
        p.vLo = std::min({q[0].y(), q[1].y(), q[2].y()});
        p.vHi = std::max({q[0].y(), q[1].y(), q[2].y()});
        p.cv = L.v.dot(t.centroid);
        L.uMin = std::min(L.uMin, p.uLo);
        L.uMax = std::max(L.uMax, p.uHi);
        L.vMin = std::min(L.vMin, p.vLo);
        L.vMax = std::max(L.vMax, p.vHi);
    }
    const double scale = std::max({L.uMax - L.uMin, L.vMax - L.vMin, std::numeric_limits<double>::min()});
    const double slack = 2 * kBarycentricSlack * scale;  // the box test must not be tighter than the barycentric one

    const double length = L.uMax - L.uMin;
    const double lines = std::floor((L.vMax - L.vMin) / o.spacing) + 1;
    const double intervals = length > 0 ? std::max(1.0, std::ceil(length / o.step - 1e-9)) : 0.0;
    if (!(lines * (intervals + 1) <= double(o.maxSamples))) {
        L.message = "the strokes would take " + num(lines * (intervals + 1)) + " ray samples (limit " + num(double(o.maxSamples)) +
                    "); use a larger step or spray_width";
        return L;
    }
    const int samples = int(intervals) + 1;
    L.strokeV = strokeLines(L.vMin, L.vMax, o.spacing);

    // By value: `from` is the path's last milestone, and the path grows here.
    auto connect = [&](const Vec3 from, const Vec3 to) {
        const int pieces = int(std::ceil((to - from).norm() / o.step - 1e-9));
        for (int k = 1; k < pieces; ++k) L.milestones.push_back(from + (to - from) * (double(k) / pieces));
    };

    std::vector<int> rayCandidates, normalCandidates;
    const double r2 = o.normalRadius * o.normalRadius;
    for (std::size_t k = 0; k < L.strokeV.size(); ++k) {
        if (stop.shouldStop()) {
            L.status = RasterLayout::Status::Interrupted;
            L.message = "interrupted after " + std::to_string(k) + " of " + std::to_string(L.strokeV.size()) + " strokes";
            return L;
        }
        const double vk = L.strokeV[k];
        rayCandidates.clear();
        normalCandidates.clear();
        for (std::size_t i = 0; i < proj.size(); ++i) {
            if (proj[i].det != 0 && proj[i].vLo - slack <= vk && vk <= proj[i].vHi + slack) rayCandidates.push_back(int(i));
            if (std::abs(proj[i].cv - vk) <= o.normalRadius) normalCandidates.push_back(int(i));
        }
        StrokeSegment seg;
        seg.stroke = int(k);
        auto flush = [&] {
            if (seg.tool.empty()) return;
            if (!L.milestones.empty()) connect(L.milestones.back(), seg.tool.front());
            L.milestones.insert(L.milestones.end(), seg.tool.begin(), seg.tool.end());
            L.segments.push_back(std::move(seg));
            seg = StrokeSegment{};
            seg.stroke = int(k);
        };
        const bool forward = k % 2 == 0;
        bool hitAny = false;
        for (int j = 0; j < samples; ++j) {
            const int i = forward ? j : samples - 1 - j;
            const double uj = samples == 1 ? L.uMin : L.uMin + length * i / (samples - 1);
            const Vec2 q(uj, vk);
            // The outermost hit of a ray along -n: the highest point along n over (uj, vk).
            int hit = -1;
            double bestHeight = -std::numeric_limits<double>::infinity();
            Vec3 point = Vec3::Zero();
            for (int c : rayCandidates) {
                const auto& p = proj[std::size_t(c)];
                if (uj < p.uLo - slack || uj > p.uHi + slack) continue;
                const Vec2 d = q - p.p0;
                const double l1 = cross2(d, p.e2) / p.det, l2 = cross2(p.e1, d) / p.det;
                if (l1 < -kBarycentricSlack || l2 < -kBarycentricSlack || 1 - l1 - l2 < -kBarycentricSlack) continue;
                const auto& t = surface.triangles[std::size_t(c)];
                const Vec3 x = t.a + l1 * (t.b - t.a) + l2 * (t.c - t.a);
                const double h = L.normal.dot(x);
                if (h > bestHeight) {
                    bestHeight = h;
                    hit = c;
                    point = x;
                }
            }
            if (hit < 0) {
                flush();
                continue;
            }
            hitAny = true;
            // Area-weighted mean normal of the hit triangle and of those with their centroid
            // within the smoothing radius.
            const auto& ht = surface.triangles[std::size_t(hit)];
            Vec3 m = ht.area * ht.normal;
            for (int c : normalCandidates) {
                if (c == hit) continue;
                const auto& t = surface.triangles[std::size_t(c)];
                if ((t.centroid - point).squaredNorm() <= r2) m += t.area * t.normal;
            }
            if (!(m.norm() > 1e-12 * ht.area)) m = ht.normal;
            m.normalize();
            if (m.dot(L.normal) < 0) m = -m;
            seg.u.push_back(uj);
            seg.surface.push_back(point);
            seg.normals.push_back(m);
            seg.tool.push_back(point + o.standoff * m);
        }
        flush();
        if (hitAny) ++L.strokesHit;
    }
    if (L.milestones.empty()) {
        L.message = "no ray along the region's mean normal met the region";
        return L;
    }
    L.status = RasterLayout::Status::Laid;
    L.message = std::to_string(L.strokesHit) + " strokes (" + std::to_string(L.segments.size()) + " segments), " +
                std::to_string(L.milestones.size()) + " milestones, spacing " + num(o.spacing) + " m, region area " + num(L.area) +
                " m^2";
    return L;
}

}  // namespace protoplan::plugins::sampler_raster
