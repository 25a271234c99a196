#include "protoplan/mesh.h"

#include "protoplan/util/hash.h"

#include <algorithm>
#include <cstdio>
#include <cmath>
#include <map>
#include <unordered_map>

namespace protoplan::sdk {

Aabb bounds(const Mesh& mesh) {
    Aabb b;
    for (const auto& v : mesh.vertices) b.extend(v);
    return b;
}

Aabb worldBounds(const Mesh& mesh, const Pose& pose) {
    Aabb b;
    for (const auto& v : mesh.vertices) b.extend(pose.transformPoint(v));
    return b;
}

namespace {

using Edge = std::pair<std::int32_t, std::int32_t>;

// Boundary edges indexed by the grid cells their (grown) boxes touch, so that the edges that
// may run along a given edge are found without comparing all pairs.
class EdgeGrid {
public:
    EdgeGrid(const Mesh& mesh, const std::vector<Edge>& edges, double tol) : mesh_(mesh), tol_(tol) {
        double total = 0;
        for (const auto& e : edges) total += (mesh.vertices[e.second] - mesh.vertices[e.first]).norm();
        cell_ = std::max(total / double(std::max<std::size_t>(1, edges.size())), 1e3 * tol);
        for (std::size_t i = 0; i < edges.size(); ++i)
            forCells(edges[i], [&](std::uint64_t c) { cells_[c].push_back(std::int32_t(i)); });
    }
    std::vector<std::int32_t> near(const Edge& e) {
        std::vector<std::int32_t> out;
        forCells(e, [&](std::uint64_t c) {
            auto it = cells_.find(c);
            if (it != cells_.end()) out.insert(out.end(), it->second.begin(), it->second.end());
        });
        std::sort(out.begin(), out.end());
        out.erase(std::unique(out.begin(), out.end()), out.end());
        return out;
    }

private:
    template <class F>
    void forCells(const Edge& e, F&& f) const {
        const Vec3 a = mesh_.vertices[e.first], b = mesh_.vertices[e.second];
        const Eigen::Array3d lo = (a.cwiseMin(b).array() - tol_) / cell_;
        const Eigen::Array3d hi = (a.cwiseMax(b).array() + tol_) / cell_;
        for (auto x = std::int64_t(std::floor(lo.x())); x <= std::int64_t(std::floor(hi.x())); ++x)
            for (auto y = std::int64_t(std::floor(lo.y())); y <= std::int64_t(std::floor(hi.y())); ++y)
                for (auto z = std::int64_t(std::floor(lo.z())); z <= std::int64_t(std::floor(hi.z())); ++z)
                    f((std::uint64_t(x) * 73856093u) ^ (std::uint64_t(y) * 19349663u) ^ (std::uint64_t(z) * 83492791u));
    }
    const Mesh& mesh_;
    double tol_, cell_ = 1;
    std::unordered_map<std::uint64_t, std::vector<std::int32_t>> cells_;
};

// A boundary edge a -> b is still closed off when edges running the other way along the same
// line cover it (a T-junction: one face's long edge against another face's split edges, or an
// unwelded mesh whose coincident edges were never merged).
bool coveredByOpposite(const Mesh& mesh, const std::vector<Edge>& boundary, const std::vector<std::int32_t>& near,
                       std::size_t e, double tol) {
    const Vec3& a = mesh.vertices[boundary[e].first];
    const Vec3& b = mesh.vertices[boundary[e].second];
    const double len = (b - a).norm();
    if (len <= tol) return true;
    const Vec3 u = (b - a) / len;
    auto offLine = [&](const Vec3& p) { return ((p - a) - u * (p - a).dot(u)).norm(); };
    std::vector<std::pair<double, double>> spans;
    for (std::int32_t f : near) {
        if (std::size_t(f) == e) continue;
        const Vec3& c = mesh.vertices[boundary[f].first];
        const Vec3& d = mesh.vertices[boundary[f].second];
        if ((d - c).dot(u) >= 0 || offLine(c) > tol || offLine(d) > tol) continue;
        spans.emplace_back((d - a).dot(u) / len, (c - a).dot(u) / len);
    }
    std::sort(spans.begin(), spans.end());
    double reach = 0;
    const double slack = tol / len;
    for (const auto& [lo, hi] : spans) {
        if (lo > reach + slack) break;
        reach = std::max(reach, hi);
    }
    return reach >= 1 - slack;
}

}  // namespace

SurfaceReport surfaceReport(const Mesh& mesh) {
    SurfaceReport r;
    r.triangles = mesh.triangles.size();
    if (mesh.triangles.empty()) return r;
    const double extent = bounds(mesh).extents().norm();
    const double tiny = 1e-12 * std::max(1e-300, extent * extent);  // area below this is degenerate
    std::unordered_map<std::uint64_t, int> directed;
    directed.reserve(mesh.triangles.size() * 3);
    auto key = [](std::int32_t a, std::int32_t b) { return (std::uint64_t(std::uint32_t(a)) << 32) | std::uint32_t(b); };
    // Degenerate: collapsed by welding (corners at one place), or without area (collinear corners).
    for (const auto& t : mesh.triangles) {
        const Vec3 &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
        if (a == b || b == c || a == c || 0.5 * (b - a).cross(c - a).norm() <= tiny) {
            ++r.degenerate;
            if (!r.degenerateAt) r.degenerateAt = (a + b + c) / 3.0;
        }
    }
    const Mesh welded = weldVertices(mesh);
    for (const auto& t : welded.triangles)
        for (int e = 0; e < 3; ++e)
            if (++directed[key(t[e], t[(e + 1) % 3])] == 2) {
                ++r.nonManifoldEdges;
                if (!r.nonManifoldAt) r.nonManifoldAt = 0.5 * (welded.vertices[t[e]] + welded.vertices[t[(e + 1) % 3]]);
            }
    std::vector<Edge> boundary;
    for (const auto& [k, n] : directed) {
        const auto a = std::int32_t(k >> 32), b = std::int32_t(k & 0xffffffffu);
        if (!directed.count(key(b, a))) boundary.emplace_back(a, b);
    }
    std::sort(boundary.begin(), boundary.end());  // deterministic order
    const double tol = 1e-9 * std::max(1e-300, extent);
    EdgeGrid grid(welded, boundary, tol);
    for (std::size_t e = 0; e < boundary.size(); ++e)
        if (!coveredByOpposite(welded, boundary, grid.near(boundary[e]), e, tol)) {
            ++r.boundaryEdges;
            if (!r.boundaryAt) r.boundaryAt = 0.5 * (welded.vertices[boundary[e].first] + welded.vertices[boundary[e].second]);
        }
    return r;
}

std::string SurfaceReport::describe() const {
    auto at = [](const std::optional<Vec3>& p) {
        char b[96];
        std::snprintf(b, sizeof b, " (one at [%.6g, %.6g, %.6g])", p->x(), p->y(), p->z());
        return std::string(b);
    };
    std::vector<std::string> parts;
    if (triangles == 0) return "it has no triangles";
    if (boundaryEdges) parts.push_back(std::to_string(boundaryEdges) + " boundary edge" + (boundaryEdges == 1 ? "" : "s") +
                                       " (holes: an edge of one triangle only)" + at(boundaryAt));
    if (nonManifoldEdges) parts.push_back(std::to_string(nonManifoldEdges) + " non-manifold edge" + (nonManifoldEdges == 1 ? "" : "s") +
                                          " (used twice the same way: folds or flipped triangles)" + at(nonManifoldAt));
    if (degenerate) parts.push_back(std::to_string(degenerate) + " degenerate triangle" + (degenerate == 1 ? "" : "s") +
                                    " after welding" + (degenerateAt ? at(degenerateAt) : ""));
    if (parts.empty()) return "it is closed";
    std::string out;
    for (std::size_t i = 0; i < parts.size(); ++i) out += (i ? "; " : "") + parts[i];
    return out + " (mesh frame, m)";
}

Vec3 surfaceCentroid(const Mesh& mesh) {
    Vec3 sum = Vec3::Zero();
    double area = 0;
    for (const auto& t : mesh.triangles) {
        const Vec3 &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
        const double w = 0.5 * (b - a).cross(c - a).norm();
        sum += w * (a + b + c) / 3.0;
        area += w;
    }
    return area > 0 ? Vec3(sum / area) : bounds(mesh).center();
}

bool isClosed(const Mesh& mesh) {
    if (mesh.triangles.empty()) return false;
    std::unordered_map<std::uint64_t, int> directed;
    directed.reserve(mesh.triangles.size() * 3);
    auto key = [](std::int32_t a, std::int32_t b) {
        return (std::uint64_t(std::uint32_t(a)) << 32) | std::uint32_t(b);
    };
    for (const auto& t : mesh.triangles)
        for (int e = 0; e < 3; ++e) {
            if (t[e] == t[(e + 1) % 3]) return false;
            if (++directed[key(t[e], t[(e + 1) % 3])] > 1) return false;  // non-manifold
        }
    std::vector<Edge> boundary;
    for (const auto& [k, n] : directed) {
        const auto a = std::int32_t(k >> 32), b = std::int32_t(k & 0xffffffffu);
        if (!directed.count(key(b, a))) boundary.emplace_back(a, b);
    }
    if (boundary.empty()) return true;
    std::sort(boundary.begin(), boundary.end());  // deterministic order
    const double tol = 1e-9 * std::max(1e-300, bounds(mesh).extents().norm());
    EdgeGrid grid(mesh, boundary, tol);
    for (std::size_t e = 0; e < boundary.size(); ++e)
        if (!coveredByOpposite(mesh, boundary, grid.near(boundary[e]), e, tol)) return false;
    return true;
}

namespace {

void subexpressions(double w0, double w1, double w2, double& f1, double& f2, double& f3,
                    double& g0, double& g1, double& g2) {
    const double t0 = w0 + w1;
    f1 = t0 + w2;
    const double t1 = w0 * w0;
    const double t2 = t1 + w1 * t0;
    f2 = t2 + w2 * f1;
    f3 = w0 * t1 + w1 * t2 + w2 * f2;
    g0 = f2 + w0 * (f1 + w0);
    g1 = f2 + w1 * (f1 + w1);
    g2 = f2 + w2 * (f1 + w2);
}

}  // namespace

std::optional<MassProperties> massProperties(const Mesh& mesh, double density) {
    if (!isClosed(mesh)) return std::nullopt;
    // Eberly, "Polyhedral Mass Properties (Revisited)": volume integrals by the divergence
    // theorem. Coordinates are taken relative to the box centre for accuracy.
    const Vec3 ref = bounds(mesh).center();
    double intg[10] = {0};
    for (const auto& t : mesh.triangles) {
        const Vec3 p0 = mesh.vertices[t[0]] - ref, p1 = mesh.vertices[t[1]] - ref,
                   p2 = mesh.vertices[t[2]] - ref;
        const Vec3 d = (p1 - p0).cross(p2 - p0);
        double f1x, f2x, f3x, g0x, g1x, g2x, f1y, f2y, f3y, g0y, g1y, g2y, f1z, f2z, f3z, g0z,
            g1z, g2z;
        subexpressions(p0.x(), p1.x(), p2.x(), f1x, f2x, f3x, g0x, g1x, g2x);
        subexpressions(p0.y(), p1.y(), p2.y(), f1y, f2y, f3y, g0y, g1y, g2y);
        subexpressions(p0.z(), p1.z(), p2.z(), f1z, f2z, f3z, g0z, g1z, g2z);
        intg[0] += d.x() * f1x;
        intg[1] += d.x() * f2x;
        intg[2] += d.y() * f2y;
        intg[3] += d.z() * f2z;
        intg[4] += d.x() * f3x;
        intg[5] += d.y() * f3y;
        intg[6] += d.z() * f3z;
        intg[7] += d.x() * (p0.y() * g0x + p1.y() * g1x + p2.y() * g2x);
        intg[8] += d.y() * (p0.z() * g0y + p1.z() * g1y + p2.z() * g2y);
        intg[9] += d.z() * (p0.x() * g0z + p1.x() * g1z + p2.x() * g2z);
    }
    const double mult[10] = {1.0 / 6,  1.0 / 24, 1.0 / 24,  1.0 / 24,  1.0 / 60,
                             1.0 / 60, 1.0 / 60, 1.0 / 120, 1.0 / 120, 1.0 / 120};
    for (int i = 0; i < 10; ++i) intg[i] *= mult[i];
    const double volume = intg[0];
    if (!(volume > 0)) return std::nullopt;
    const Vec3 c(intg[1] / volume, intg[2] / volume, intg[3] / volume);
    Mat3 I;
    I(0, 0) = intg[5] + intg[6] - volume * (c.y() * c.y() + c.z() * c.z());
    I(1, 1) = intg[4] + intg[6] - volume * (c.z() * c.z() + c.x() * c.x());
    I(2, 2) = intg[4] + intg[5] - volume * (c.x() * c.x() + c.y() * c.y());
    I(0, 1) = I(1, 0) = -(intg[7] - volume * c.x() * c.y());
    I(1, 2) = I(2, 1) = -(intg[8] - volume * c.y() * c.z());
    I(0, 2) = I(2, 0) = -(intg[9] - volume * c.z() * c.x());
    MassProperties mp;
    mp.volume = volume;
    mp.mass = volume * density;
    mp.centerOfMass = c + ref;
    mp.inertia = I * density;
    return mp;
}

namespace {

// Möller-Trumbore; counts hits with t > 0.
int rayHits(const Mesh& mesh, const Vec3& o, const Vec3& dir) {
    int hits = 0;
    for (const auto& t : mesh.triangles) {
        const Vec3& a = mesh.vertices[t[0]];
        const Vec3 e1 = mesh.vertices[t[1]] - a, e2 = mesh.vertices[t[2]] - a;
        const Vec3 p = dir.cross(e2);
        const double det = e1.dot(p);
        if (std::abs(det) < 1e-300) continue;
        const double inv = 1.0 / det;
        const Vec3 s = o - a;
        const double u = s.dot(p) * inv;
        if (u < 0 || u > 1) continue;
        const Vec3 q = s.cross(e1);
        const double v = dir.dot(q) * inv;
        if (v < 0 || u + v > 1) continue;
        if (e2.dot(q) * inv > 0) ++hits;
    }
    return hits;
}

}  // namespace

bool containsPoint(const Mesh& mesh, const Vec3& point) {
    if (!bounds(mesh).overlaps(Aabb{point, point})) return false;
    static const Vec3 dirs[3] = {Vec3(0.5773502691896258, 0.5773502691896258, 0.5773502691896258),
                                 Vec3(-0.3129470971, 0.8408963796, 0.4415472271).normalized(),
                                 Vec3(0.7205331231, -0.2411987511, -0.6500412318).normalized()};
    int inside = 0;
    for (const auto& d : dirs) inside += rayHits(mesh, point, d) % 2;
    return inside >= 2;
}

Vec3 closestPointOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c, std::array<double, 3>& bc) {
    const Vec3 ab = b - a, ac = c - a, ap = p - a;
    const double d1 = ab.dot(ap), d2 = ac.dot(ap);
    if (d1 <= 0 && d2 <= 0) {
        bc = {1, 0, 0};
        return a;
    }
    const Vec3 bp = p - b;
    const double d3 = ab.dot(bp), d4 = ac.dot(bp);
    if (d3 >= 0 && d4 <= d3) {
        bc = {0, 1, 0};
        return b;
    }
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0) {
        const double v = d1 / (d1 - d3);
        bc = {1 - v, v, 0};
        return a + v * ab;
    }
    const Vec3 cp = p - c;
    const double d5 = ab.dot(cp), d6 = ac.dot(cp);
    if (d6 >= 0 && d5 <= d6) {
        bc = {0, 0, 1};
        return c;
    }
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0) {
        const double w = d2 / (d2 - d6);
        bc = {1 - w, 0, w};
        return a + w * ac;
    }
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
        const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        bc = {0, 1 - w, w};
        return b + w * (c - b);
    }
    const double denom = 1.0 / (va + vb + vc);
    const double v = vb * denom, w = vc * denom;
    bc = {1 - v - w, v, w};
    return a + ab * v + ac * w;
}

Vec3 closestPointOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
    std::array<double, 3> bc;
    return closestPointOnTriangle(p, a, b, c, bc);
}

Vec3 closestSurfacePoint(const Mesh& mesh, const Vec3& point) {
    Vec3 best = point;
    double bestD = std::numeric_limits<double>::infinity();
    for (const auto& t : mesh.triangles) {
        const Vec3 q = closestPointOnTriangle(point, mesh.vertices[t[0]], mesh.vertices[t[1]],
                                              mesh.vertices[t[2]]);
        const double d = (q - point).squaredNorm();
        if (d < bestD) {
            bestD = d;
            best = q;
        }
    }
    return best;
}

double smallestExtent(const Mesh& mesh) {
    if (mesh.vertices.empty()) return 0;
    return bounds(mesh).extents().minCoeff();
}

double radiusAbout(const Mesh& mesh, const Vec3& center) {
    double r = 0;
    for (const auto& v : mesh.vertices) r = std::max(r, (v - center).norm());
    return r;
}

std::string contentHash(const Mesh& mesh) {
    Sha256 h;
    const std::uint64_t nv = mesh.vertices.size(), nt = mesh.triangles.size();
    h.update(&nv, sizeof nv);
    h.update(&nt, sizeof nt);
    for (const auto& v : mesh.vertices) h.update(v.data(), 3 * sizeof(double));
    for (const auto& t : mesh.triangles) h.update(t.data(), 3 * sizeof(std::int32_t));
    return h.hexDigest();
}

Mesh transformed(const Mesh& mesh, const Pose& pose, double scale) {
    Mesh out = mesh;
    for (auto& v : out.vertices) v = pose.transformPoint(scale * v);
    if (scale < 0)
        for (auto& t : out.triangles) std::swap(t[1], t[2]);
    return out;
}

void append(Mesh& into, const Mesh& other) {
    const auto base = std::int32_t(into.vertices.size());
    into.vertices.insert(into.vertices.end(), other.vertices.begin(), other.vertices.end());
    for (const auto& t : other.triangles) into.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
}

Mesh weldVertices(const Mesh& mesh) {
    Mesh out;
    std::map<std::array<double, 3>, std::int32_t> index;
    std::vector<std::int32_t> remap(mesh.vertices.size());
    for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
        const auto& v = mesh.vertices[i];
        if (!v.allFinite()) {  // NaN is no key of an ordered map: kept apart, for the caller to refuse
            remap[i] = std::int32_t(out.vertices.size());
            out.vertices.push_back(v);
            continue;
        }
        const std::array<double, 3> k{v.x() + 0.0, v.y() + 0.0, v.z() + 0.0};  // -0 == +0
        auto [it, inserted] = index.emplace(k, std::int32_t(out.vertices.size()));
        if (inserted) out.vertices.push_back(v);
        remap[i] = it->second;
    }
    for (const auto& t : mesh.triangles) {
        const std::array<std::int32_t, 3> r{remap[t[0]], remap[t[1]], remap[t[2]]};
        if (r[0] == r[1] || r[1] == r[2] || r[0] == r[2]) continue;
        out.triangles.push_back(r);
    }
    return out;
}

Mesh makeBox(const Vec3& e) {
    Mesh m;
    const Vec3 h = 0.5 * e;
    for (int i = 0; i < 8; ++i)
        m.vertices.emplace_back((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(),
                                (i & 4) ? h.z() : -h.z());
    m.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                   {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
    return m;
}

Mesh makeIcosphere(double radius, int subdivisions) {
    const double t = (1.0 + std::sqrt(5.0)) / 2.0;
    Mesh m;
    m.vertices = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                  {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
    m.triangles = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                   {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                   {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                   {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
    for (auto& v : m.vertices) v.normalize();
    for (int s = 0; s < subdivisions; ++s) {
        std::map<std::pair<int, int>, int> mid;
        auto midpoint = [&](int a, int b) {
            const auto k = std::minmax(a, b);
            auto it = mid.find(k);
            if (it != mid.end()) return it->second;
            m.vertices.push_back((m.vertices[a] + m.vertices[b]).normalized());
            const int idx = int(m.vertices.size()) - 1;
            mid.emplace(k, idx);
            return idx;
        };
        std::vector<std::array<std::int32_t, 3>> next;
        for (const auto& tr : m.triangles) {
            const int a = midpoint(tr[0], tr[1]), b = midpoint(tr[1], tr[2]),
                      c = midpoint(tr[2], tr[0]);
            next.push_back({tr[0], a, c});
            next.push_back({tr[1], b, a});
            next.push_back({tr[2], c, b});
            next.push_back({a, b, c});
        }
        m.triangles = std::move(next);
    }
    for (auto& v : m.vertices) v *= radius;
    return m;
}

Mesh makeCylinder(double radius, double height, int segments) {
    Mesh m;
    m.vertices.emplace_back(0, 0, 0);
    m.vertices.emplace_back(0, 0, height);
    for (int i = 0; i < segments; ++i) {
        const double a = 2 * M_PI * i / segments;
        m.vertices.emplace_back(radius * std::cos(a), radius * std::sin(a), 0);
        m.vertices.emplace_back(radius * std::cos(a), radius * std::sin(a), height);
    }
    for (int i = 0; i < segments; ++i) {
        const int j = (i + 1) % segments;
        const int b0 = 2 + 2 * i, t0 = b0 + 1, b1 = 2 + 2 * j, t1 = b1 + 1;
        m.triangles.push_back({0, b1, b0});
        m.triangles.push_back({1, t0, t1});
        m.triangles.push_back({b0, b1, t1});
        m.triangles.push_back({b0, t1, t0});
    }
    return m;
}

}  // namespace protoplan::sdk
