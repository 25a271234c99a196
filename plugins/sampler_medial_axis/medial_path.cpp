#include "medial_path.h"

#include <algorithm>
#include <cmath>
#include <queue>

namespace protoplan::plugins::sampler_medial_axis {

SearchStatus shortestVoxelPath(MedialField& field, std::int64_t start, std::int64_t goal,
                               const SearchOptions& options, VoxelPath& out) {
    const VoxelGrid& g = field.grid();
    out = {};
    // The 26 neighbour offsets and their lengths; offsets along a flat axis are left out.
    struct Step {
        int d[3];
        double length;
    };
    std::vector<Step> steps;
    for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
                if ((dx == 0 && dy == 0 && dz == 0) || (dx && g.flat(0)) || (dy && g.flat(1)) || (dz && g.flat(2)))
                    continue;
                steps.push_back({{dx, dy, dz}, g.voxel * std::sqrt(double(dx * dx + dy * dy + dz * dz))});
            }
    std::vector<double> cost(std::size_t(g.count()), std::numeric_limits<double>::infinity());
    std::vector<std::int64_t> parent(std::size_t(g.count()), -1);
    std::vector<bool> done(std::size_t(g.count()), false);
    // Ties broken by voxel index: the same inputs give the same path.
    using Entry = std::pair<double, std::int64_t>;
    std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
    cost[std::size_t(start)] = 0;
    open.emplace(0.0, start);
    while (!open.empty()) {
        const auto [c, v] = open.top();
        open.pop();
        if (done[std::size_t(v)]) continue;
        done[std::size_t(v)] = true;
        ++out.settled;
        if (v == goal) break;
        if (field.interrupted()) return SearchStatus::Interrupted;
        const auto cell = g.cell(v);
        const bool medialV = field.isMedial(v);
        const double dv = field.obstacleDistance(v);
        for (const auto& s : steps) {
            const int i = cell[0] + s.d[0], j = cell[1] + s.d[1], k = cell[2] + s.d[2];
            if (!g.inside(i, j, k)) continue;
            const std::int64_t w = g.index(i, j, k);
            if (done[std::size_t(w)] || !field.linked(v, w, s.length)) continue;
            double edge = s.length;
            if (!(medialV && field.isMedial(w))) edge *= options.offAxisPenalty;
            if (options.clearanceWeight > 0)
                edge *= 1 + options.clearanceWeight * g.voxel / std::min(dv, field.obstacleDistance(w));
            if (c + edge < cost[std::size_t(w)]) {
                cost[std::size_t(w)] = c + edge;
                parent[std::size_t(w)] = v;
                open.emplace(c + edge, w);
            }
        }
    }
    if (field.interrupted()) return SearchStatus::Interrupted;
    if (!done[std::size_t(goal)]) return SearchStatus::Disconnected;
    for (std::int64_t v = goal; v >= 0; v = parent[std::size_t(v)]) {
        out.voxels.push_back(v);
        if (field.isMedial(v)) ++out.medialOnPath;
    }
    std::reverse(out.voxels.begin(), out.voxels.end());
    out.cost = cost[std::size_t(goal)];
    return SearchStatus::Found;
}

std::vector<sdk::Vec3> smoothPath(const std::vector<sdk::Vec3>& points, int passes, double minClearance,
                                  double slack, const ClearanceFn& clearance) {
    std::vector<sdk::Vec3> p = points;
    if (p.size() < 3) return p;
    std::vector<double> floor(p.size());
    for (std::size_t i = 1; i + 1 < p.size(); ++i) floor[i] = std::max(minClearance, clearance(p[i]) - slack);
    std::vector<sdk::Vec3> next = p;
    for (int pass = 0; pass < passes; ++pass) {
        for (std::size_t i = 1; i + 1 < p.size(); ++i) {
            const sdk::Vec3 target = 0.5 * p[i] + 0.25 * (p[i - 1] + p[i + 1]);
            const double d = clearance(target);
            next[i] = d > minClearance && d >= floor[i] ? target : p[i];
        }
        std::swap(p, next);
        next.front() = p.front();
        next.back() = p.back();
    }
    return p;
}

namespace {

double distanceToSegment(const sdk::Vec3& p, const sdk::Vec3& a, const sdk::Vec3& b) {
    return (p - (a + sdk::closestOnSegment(p, a, b) * (b - a))).norm();
}

void rdp(const std::vector<sdk::Vec3>& p, std::size_t first, std::size_t last, double tol, std::vector<bool>& keep) {
    // Iterative over a stack of ranges: deep recursion on long voxel paths is avoided.
    std::vector<std::pair<std::size_t, std::size_t>> stack{{first, last}};
    while (!stack.empty()) {
        const auto [a, b] = stack.back();
        stack.pop_back();
        double worst = -1;
        std::size_t at = a;
        for (std::size_t i = a + 1; i < b; ++i) {
            const double d = distanceToSegment(p[i], p[a], p[b]);
            if (d > worst) {
                worst = d;
                at = i;
            }
        }
        if (worst > tol) {
            keep[at] = true;
            stack.emplace_back(a, at);
            stack.emplace_back(at, b);
        }
    }
}

}  // namespace

std::vector<sdk::Vec3> simplifyPath(const std::vector<sdk::Vec3>& points, double tolerance) {
    if (points.size() < 3) return points;
    std::vector<bool> keep(points.size(), false);
    keep.front() = keep.back() = true;
    rdp(points, 0, points.size() - 1, tolerance, keep);
    std::vector<sdk::Vec3> out;
    for (std::size_t i = 0; i < points.size(); ++i)
        if (keep[i]) out.push_back(points[i]);
    return out;
}

}  // namespace protoplan::plugins::sampler_medial_axis
