#include "inspect/mesh_inspection.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numeric>

namespace protoplan::app {
namespace {

std::string num(double x) {
    char b[32];
    std::snprintf(b, sizeof b, "%.4g", x);
    return b;
}

std::string vec(const sdk::Vec3& p) { return "[" + num(p.x()) + ", " + num(p.y()) + ", " + num(p.z()) + "]"; }

nlohmann::json vecJson(const sdk::Vec3& p) { return {p.x(), p.y(), p.z()}; }

std::string unitsGuess(double largest) {
    if (!(largest > 0)) return "no extent: no vertices";
    if (largest >= 200) return "millimetres, likely (largest extent " + num(largest) + "; as metres it would be " + num(largest) +
                               " m): use \"scale\": 0.001";
    if (largest >= 20) return "metres for a building or a site, else centimetres or millimetres (largest extent " + num(largest) +
                              "): \"scale\": 0.01 or 0.001";
    if (largest >= 0.001) return "metres (largest extent " + num(largest) + " m)";
    return "metres of something very small, or a scale applied twice (largest extent " + num(largest) + ")";
}

// Holes: the welded mesh's directed edges without a reverse, grouped by shared vertices.
std::vector<Opening> openings(const sdk::Mesh& m) {
    std::map<std::pair<int, int>, int> directed;
    for (const auto& t : m.triangles)
        for (int k = 0; k < 3; ++k) ++directed[{t[k], t[(k + 1) % 3]}];
    std::vector<std::pair<int, int>> boundary;
    for (const auto& [e, count] : directed)
        if (!directed.count({e.second, e.first})) boundary.push_back(e);
    std::map<int, int> parent;
    auto find = [&](int v) {
        if (!parent.count(v)) parent[v] = v;
        while (parent[v] != v) v = parent[v] = parent[parent[v]];
        return v;
    };
    for (const auto& [a, b] : boundary) parent[find(a)] = find(b);
    std::map<int, std::vector<int>> groups;
    std::map<int, std::size_t> edges;
    for (const auto& [a, b] : boundary) ++edges[find(a)];
    for (auto& [v, p] : parent) groups[find(v)].push_back(v);
    std::vector<Opening> out;
    for (const auto& [root, vs] : groups) {
        Opening o;
        o.edges = edges[root];
        for (int v : vs) o.center += m.vertices[v];
        o.center /= double(vs.size());
        for (int v : vs) o.radius += (m.vertices[v] - o.center).norm();
        o.radius /= double(vs.size());
        out.push_back(o);
    }
    std::sort(out.begin(), out.end(), [](const Opening& a, const Opening& b) {
        return a.radius != b.radius ? a.radius > b.radius : a.edges > b.edges;
    });
    return out;
}

// Where the inward ray from a triangle's centroid meets the surface again (Möller–Trumbore).
double rayHit(const sdk::Mesh& m, const sdk::Vec3& o, const sdk::Vec3& d, std::size_t skip) {
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t t = 0; t < m.triangles.size(); ++t) {
        if (t == skip) continue;
        const auto& tr = m.triangles[t];
        const sdk::Vec3 &a = m.vertices[tr[0]], &b = m.vertices[tr[1]], &c = m.vertices[tr[2]];
        const sdk::Vec3 e1 = b - a, e2 = c - a, p = d.cross(e2);
        const double det = e1.dot(p);
        if (std::abs(det) < 1e-300) continue;
        const sdk::Vec3 s = o - a;
        const double u = s.dot(p) / det;
        if (u < 0 || u > 1) continue;
        const sdk::Vec3 q = s.cross(e1);
        const double v = d.dot(q) / det;
        if (v < 0 || u + v > 1) continue;
        const double tt = e2.dot(q) / det;
        if (tt > 1e-12 && tt < best) best = tt;
    }
    return best;
}

std::optional<ThinPart> thinnest(const sdk::Mesh& m) {
    if (m.triangles.empty()) return std::nullopt;
    std::vector<std::size_t> order(m.triangles.size());
    std::iota(order.begin(), order.end(), 0);
    auto area = [&](std::size_t t) {
        const auto& tr = m.triangles[t];
        return (m.vertices[tr[1]] - m.vertices[tr[0]]).cross(m.vertices[tr[2]] - m.vertices[tr[0]]).norm();
    };
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return area(a) > area(b); });
    // At most 4,000 samples and 40 million ray-triangle tests.
    const std::size_t samples = std::min<std::size_t>({order.size(), 4000, std::max<std::size_t>(1, 40'000'000 / m.triangles.size())});
    std::optional<ThinPart> best;
    for (std::size_t k = 0; k < samples; ++k) {
        const auto& tr = m.triangles[order[k]];
        const sdk::Vec3 &a = m.vertices[tr[0]], &b = m.vertices[tr[1]], &c = m.vertices[tr[2]];
        const sdk::Vec3 n = (b - a).cross(c - a);
        if (n.norm() <= 0) continue;
        const sdk::Vec3 o = (a + b + c) / 3;
        const double t = rayHit(m, o, -n.normalized(), order[k]);
        if (std::isfinite(t) && (!best || t < best->thickness)) best = ThinPart{t, o};
    }
    return best;
}

}  // namespace

MeshInspection inspectMesh(const sdk::Mesh& mesh, int cells) {
    MeshInspection i;
    i.vertices = mesh.vertices.size();
    i.triangles = mesh.triangles.size();
    i.bounds = sdk::bounds(mesh);
    i.unitsGuess = unitsGuess(i.bounds.empty() ? 0 : i.bounds.extents().maxCoeff());
    i.surface = sdk::surfaceReport(mesh);
    const sdk::Mesh welded = sdk::weldVertices(mesh);
    i.closed = sdk::isClosed(welded);
    if (i.closed)
        if (auto mp = sdk::massProperties(welded, 1.0)) {
            i.volume = mp->volume;
            i.centerOfMass = mp->centerOfMass;
        }
    if (!i.centerOfMass && !mesh.empty()) {
        i.centerOfMass = sdk::surfaceCentroid(mesh);
        i.centerOfSurface = true;
    }
    if (!i.closed) i.openings = openings(welded);
    if (i.closed) i.thinnest = thinnest(welded);
    i.freeSpace = freeSpace(welded, i.openings, cells);
    return i;
}

nlohmann::json inspectionJson(const MeshInspection& i) {
    nlohmann::json j = {{"vertices", i.vertices},
                        {"triangles", i.triangles},
                        {"units_guess", i.unitsGuess},
                        {"closed", i.closed},
                        {"boundary_edges", i.surface.boundaryEdges},
                        {"non_manifold_edges", i.surface.nonManifoldEdges},
                        {"degenerate_triangles", i.surface.degenerate}};
    if (!i.bounds.empty())
        j["bounds"] = {{"min", vecJson(i.bounds.min)}, {"max", vecJson(i.bounds.max)}, {"extents", vecJson(i.bounds.extents())}};
    if (i.surface.boundaryAt) j["boundary_edge_at"] = vecJson(*i.surface.boundaryAt);
    if (i.surface.nonManifoldAt) j["non_manifold_edge_at"] = vecJson(*i.surface.nonManifoldAt);
    if (i.surface.degenerateAt) j["degenerate_triangle_at"] = vecJson(*i.surface.degenerateAt);
    j["volume_m3"] = i.volume ? nlohmann::json(*i.volume) : nlohmann::json();
    if (i.centerOfMass) j[i.centerOfSurface ? "surface_centroid" : "center_of_mass"] = vecJson(*i.centerOfMass);
    nlohmann::json ops = nlohmann::json::array();
    for (const auto& o : i.openings) ops.push_back({{"edges", o.edges}, {"center", vecJson(o.center)}, {"radius", o.radius}});
    j["openings"] = ops;
    if (i.thinnest) j["thinnest_wall"] = {{"thickness", i.thinnest->thickness}, {"at", vecJson(i.thinnest->at)}};
    if (i.freeSpace) {
        const FreeSpace& f = *i.freeSpace;
        j["free_space"] = {{"cell", f.cell}, {"largest_sphere_radius", f.largestRadius}, {"largest_sphere_at", vecJson(f.largestAt)}};
        if (f.passage)
            j["free_space"]["narrowest_passage"] = {{"radius", f.narrowestRadius}, {"at", vecJson(f.narrowestAt)}, {"path_length", f.passageLength}};
    }
    return j;
}

std::string describeInspection(const MeshInspection& i) {
    std::string s;
    auto line = [&](const std::string& l) { s += "  " + l + "\n"; };
    line(std::to_string(i.triangles) + " triangles, " + std::to_string(i.vertices) + " vertices");
    if (!i.bounds.empty()) line("bounds " + vec(i.bounds.min) + " to " + vec(i.bounds.max) + ", extents " + vec(i.bounds.extents()));
    line("units: " + i.unitsGuess);
    line(i.closed ? std::string("closed: bounds a volume") : "open: " + i.surface.describe());
    if (i.closed && i.surface.degenerate) line(std::to_string(i.surface.degenerate) + " degenerate triangles after welding");
    if (i.volume) line("volume " + num(*i.volume) + " m^3, centre of mass " + vec(*i.centerOfMass));
    else if (i.centerOfMass) line("no volume (open); surface centroid " + vec(*i.centerOfMass));
    if (!i.openings.empty()) {
        std::string o = std::to_string(i.openings.size()) + " opening(s):";
        for (std::size_t k = 0; k < i.openings.size() && k < 5; ++k)
            o += " radius " + num(i.openings[k].radius) + " at " + vec(i.openings[k].center) + (k + 1 < std::min<std::size_t>(i.openings.size(), 5) ? ";" : "");
        line(o);
    }
    if (i.thinnest) line("thinnest wall " + num(i.thinnest->thickness) + " at " + vec(i.thinnest->at));
    if (i.freeSpace) {
        const FreeSpace& f = *i.freeSpace;
        line(std::string(i.closed ? "largest sphere inside (the solid's; a closed vessel's lumen)" : "largest free sphere inside") + ": radius " + num(f.largestRadius) + " at " + vec(f.largestAt) + " (voxels of " + num(f.cell) + ")");
        if (f.passage)
            line("narrowest passage between the two largest openings: radius " + num(f.narrowestRadius) + " at " + vec(f.narrowestAt) +
                 " (medial path " + num(f.passageLength) + " long)");
    }
    return s;
}

}  // namespace protoplan::app
