#pragma once

// Shortest paths on the weighted graphs samplers build (roadmaps).

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <utility>
#include <vector>

namespace protoplan::sdk {

/// Adjacency list: edges[u] holds (v, length) for every edge u -> v; lengths >= 0.
using Adjacency = std::vector<std::vector<std::pair<int, double>>>;

/// Dijkstra: the nodes of a shortest path from `from` to `to`, both included, in order; empty
/// when `to` cannot be reached. Ties go to the first path found in edge order (deterministic).
inline std::vector<int> shortestPath(const Adjacency& edges, int from, int to) {
    const int n = int(edges.size());
    std::vector<double> dist(std::size_t(n), std::numeric_limits<double>::infinity());
    std::vector<int> prev(std::size_t(n), -1);
    using Item = std::pair<double, int>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
    dist[std::size_t(from)] = 0;
    queue.emplace(0.0, from);
    while (!queue.empty()) {
        const auto [d, u] = queue.top();
        queue.pop();
        if (d > dist[std::size_t(u)]) continue;
        if (u == to) break;
        for (const auto& [v, len] : edges[std::size_t(u)])
            if (d + len < dist[std::size_t(v)]) {
                dist[std::size_t(v)] = d + len;
                prev[std::size_t(v)] = u;
                queue.emplace(dist[std::size_t(v)], v);
            }
    }
    if (!std::isfinite(dist[std::size_t(to)])) return {};
    std::vector<int> path;
    for (int v = to; v >= 0; v = prev[std::size_t(v)]) path.push_back(v);
    std::reverse(path.begin(), path.end());
    return path;
}

}  // namespace protoplan::sdk
