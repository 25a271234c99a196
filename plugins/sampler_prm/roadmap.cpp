#include "roadmap.h"

#include <algorithm>
#include <limits>

namespace protoplan::plugins::sampler_prm {

bool segmentValid(const sdk::Vec3& a, const sdk::Vec3& b, double resolution, const PointValid& valid) {
    const int n = std::max(1, int(std::ceil((b - a).norm() / resolution)));
    for (int i = 0; i <= n; ++i)
        if (!valid(a + (b - a) * (double(i) / n))) return false;
    return true;
}

namespace {

std::vector<int> nearest(const Roadmap& map, const sdk::Vec3& p, const RoadmapOptions& o, int self) {
    std::vector<std::pair<double, int>> d;
    for (int i = 0; i < int(map.nodes.size()); ++i) {
        if (i == self) continue;
        const double dist = (map.nodes[i] - p).norm();
        if (o.radius <= 0 || dist <= o.radius) d.emplace_back(dist, i);
    }
    const std::size_t k = std::min<std::size_t>(d.size(), std::size_t(o.neighbours));
    std::partial_sort(d.begin(), d.begin() + k, d.end());
    std::vector<int> out;
    for (std::size_t i = 0; i < k; ++i) out.push_back(d[i].second);
    return out;
}

}  // namespace

int connect(Roadmap& map, const sdk::Vec3& p, const RoadmapOptions& o, const PointValid& valid) {
    const int self = map.addNode(p);
    for (int n : nearest(map, p, o, self))
        if (segmentValid(p, map.nodes[n], o.resolution, valid)) map.addEdge(self, n);
    return self;
}

std::optional<Roadmap> buildRoadmap(const sdk::Aabb& box, const RoadmapOptions& o, sdk::Rng& rng, const PointValid& valid,
                                    const sdk::Termination& termination) {
    Roadmap map;
    for (int i = 0; i < o.samples; ++i) {
        if (termination.shouldStop()) return std::nullopt;
        const sdk::Vec3 p = rng.uniformIn(box);
        if (!valid(p)) continue;
        connect(map, p, o, valid);
    }
    return map;
}

std::vector<sdk::Vec3> shortcut(const std::vector<sdk::Vec3>& path, double resolution, const PointValid& valid) {
    if (path.size() < 3) return path;
    std::vector<sdk::Vec3> out{path.front()};
    std::size_t i = 0;
    while (i + 1 < path.size()) {
        std::size_t j = path.size() - 1;
        while (j > i + 1 && !segmentValid(path[i], path[j], resolution, valid)) --j;
        out.push_back(path[j]);
        i = j;
    }
    return out;
}

}  // namespace protoplan::plugins::sampler_prm
