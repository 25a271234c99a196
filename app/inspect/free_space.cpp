// The free space inside a mesh on a voxel grid: each cell centre's distance to the surface and
// whether it lies inside (the majority of three rays' crossing parities, with every opening
// capped by a fan of triangles for that test only: exact for closed meshes, and a tunnel or a
// vessel open at its ends counts as closed there), the largest ball, and the
// widest path between two openings (a maximin path: its narrowest cell is the narrowest
// passage along the medial axis, which the widest path follows).
#include "inspect/mesh_inspection.h"

#include "protoplan/util/mesh_query.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <queue>

namespace protoplan::app {

std::optional<FreeSpace> freeSpace(const sdk::Mesh& mesh, const std::vector<Opening>& openings, int cells) {
    if (mesh.empty()) return std::nullopt;
    const sdk::Aabb box = sdk::bounds(mesh);
    const double longest = box.extents().maxCoeff();
    if (!(longest > 0)) return std::nullopt;
    double cell = longest / std::max(cells, 4);
    Eigen::Vector3i n;
    for (;;) {
        for (int a = 0; a < 3; ++a) n[a] = std::max(1, int(std::ceil(box.extents()[a] / cell)));
        if (double(n[0]) * n[1] * n[2] <= 400'000) break;
        cell *= 1.25;
    }
    const sdk::MeshDistance md(mesh);
    // Openings capped for the inside test: a fan from each opening's centre over its edges.
    sdk::Mesh capped = mesh;
    {
        std::map<std::pair<int, int>, int> directed;
        for (const auto& t : mesh.triangles)
            for (int k = 0; k < 3; ++k) ++directed[{t[k], t[(k + 1) % 3]}];
        std::vector<std::pair<int, int>> boundary;
        for (const auto& [e, c] : directed)
            if (!directed.count({e.second, e.first})) boundary.push_back(e);
        for (const auto& o : openings) capped.vertices.push_back(o.center);
        // Each boundary edge joins the centre of the opening nearest its midpoint.
        for (const auto& [a, b] : boundary) {
            const sdk::Vec3 mid = 0.5 * (mesh.vertices[a] + mesh.vertices[b]);
            std::size_t best = 0;
            for (std::size_t k = 1; k < openings.size(); ++k)
                if ((openings[k].center - mid).squaredNorm() < (openings[best].center - mid).squaredNorm()) best = k;
            if (!openings.empty()) capped.triangles.push_back({a, b, std::int32_t(mesh.vertices.size() + best)});
        }
    }
    const sdk::MeshDistance insideTest(capped);
    const std::size_t total = std::size_t(n[0]) * n[1] * n[2];
    auto centre = [&](std::size_t v) {
        const int x = int(v % n[0]), y = int((v / n[0]) % n[1]), z = int(v / (std::size_t(n[0]) * n[1]));
        return sdk::Vec3(box.min + sdk::Vec3((x + 0.5) * cell, (y + 0.5) * cell, (z + 0.5) * cell));
    };
    std::vector<float> dist(total, 0);
    std::vector<char> inside(total, 0);
    FreeSpace f;
    f.cell = cell;
    for (std::size_t v = 0; v < total; ++v) {
        const sdk::Vec3 p = centre(v);
        if (!insideTest.inside(p)) continue;
        const double d = md.closest(p).distance;
        if (!(d > 0.5 * cell)) continue;  // a wall crosses the cell
        inside[v] = 1;
        dist[v] = float(d);
        if (d > f.largestRadius) {
            f.largestRadius = d;
            f.largestAt = p;
        }
    }
    if (f.largestRadius <= 0) return std::nullopt;
    if (openings.size() < 2) return f;
    // The inside cells nearest the two largest openings' centres.
    auto nearest = [&](const sdk::Vec3& c) {
        std::size_t best = total;
        double bd = std::numeric_limits<double>::infinity();
        for (std::size_t v = 0; v < total; ++v)
            if (inside[v] && (centre(v) - c).squaredNorm() < bd) {
                bd = (centre(v) - c).squaredNorm();
                best = v;
            }
        return best;
    };
    const std::size_t a = nearest(openings[0].center), b = nearest(openings[1].center);
    if (a == total || b == total || a == b) return f;
    // Widest path from a: each cell's best bottleneck, cells taken widest first.
    std::vector<float> width(total, -1);
    std::vector<std::size_t> from(total, total);
    std::priority_queue<std::pair<float, std::size_t>> open;
    width[a] = dist[a];
    open.push({dist[a], a});
    while (!open.empty()) {
        const auto [w, v] = open.top();
        open.pop();
        if (w < width[v]) continue;
        if (v == b) break;
        const int x = int(v % n[0]), y = int((v / n[0]) % n[1]), z = int(v / (std::size_t(n[0]) * n[1]));
        for (int dz = -1; dz <= 1; ++dz)
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx) {
                    const int X = x + dx, Y = y + dy, Z = z + dz;
                    if ((!dx && !dy && !dz) || X < 0 || Y < 0 || Z < 0 || X >= n[0] || Y >= n[1] || Z >= n[2]) continue;
                    const std::size_t u = std::size_t(X) + std::size_t(n[0]) * (std::size_t(Y) + std::size_t(n[1]) * std::size_t(Z));
                    if (!inside[u]) continue;
                    const float through = std::min(w, dist[u]);
                    if (through > width[u]) {
                        width[u] = through;
                        from[u] = v;
                        open.push({through, u});
                    }
                }
    }
    if (width[b] < 0) return f;
    f.passage = true;
    f.narrowestRadius = std::numeric_limits<double>::infinity();
    for (std::size_t v = b; v != total; v = from[v]) {
        if (dist[v] < f.narrowestRadius) {
            f.narrowestRadius = dist[v];
            f.narrowestAt = centre(v);
        }
        if (from[v] != total) f.passageLength += (centre(v) - centre(from[v])).norm();
    }
    return f;
}

}  // namespace protoplan::app
