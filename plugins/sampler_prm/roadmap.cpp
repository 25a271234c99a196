#include "roadmap.h"

#include <nlohmann/json.hpp>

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

void link(Roadmap& map, int a, int b) {
    for (const auto& [n, l] : map.edges[a])
        if (n == b) return;
    const double len = (map.nodes[a] - map.nodes[b]).norm();
    map.edges[a].emplace_back(b, len);
    map.edges[b].emplace_back(a, len);
}

}  // namespace

int connect(Roadmap& map, const sdk::Vec3& p, const RoadmapOptions& o, const PointValid& valid) {
    map.nodes.push_back(p);
    map.edges.emplace_back();
    const int self = int(map.nodes.size()) - 1;
    for (int n : nearest(map, p, o, self))
        if (segmentValid(p, map.nodes[n], o.resolution, valid)) link(map, self, n);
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

std::string Roadmap::serialize() const {
    nlohmann::json j;
    j["format"] = "protoplan-roadmap";
    j["version"] = 1;
    auto& nodesJ = j["nodes"] = nlohmann::json::array();
    for (const auto& p : nodes) nodesJ.push_back({p.x(), p.y(), p.z()});
    auto& edgesJ = j["edges"] = nlohmann::json::array();
    for (std::size_t a = 0; a < edges.size(); ++a)
        for (const auto& [b, len] : edges[a])
            if (int(a) < b) edgesJ.push_back({a, b});
    return j.dump() + "\n";
}

std::optional<Roadmap> Roadmap::deserialize(const std::string& text) {
    try {
        const auto j = nlohmann::json::parse(text);
        if (j.value("format", "") != "protoplan-roadmap" || j.value("version", 0) != 1) return std::nullopt;
        Roadmap m;
        for (const auto& p : j.at("nodes")) m.nodes.emplace_back(p[0].get<double>(), p[1].get<double>(), p[2].get<double>());
        m.edges.resize(m.nodes.size());
        for (const auto& e : j.at("edges")) {
            const int a = e[0].get<int>(), b = e[1].get<int>();
            if (a < 0 || b < 0 || a >= int(m.nodes.size()) || b >= int(m.nodes.size())) return std::nullopt;
            link(m, a, b);
        }
        return m;
    } catch (const nlohmann::json::exception&) {
        return std::nullopt;
    }
}

}  // namespace protoplan::plugins::sampler_prm
