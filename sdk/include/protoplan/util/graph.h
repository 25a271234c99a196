#pragma once

/// @file
/// The roadmaps samplers build (milestones joined by straight edges) and shortest paths on
/// them. One Roadmap for every sampler (prm, prm_contact, prm_random): one adjacency layout, one
/// Dijkstra, one cache format. Header-only but for (de)serialisation. Node indices are not
/// range-checked: an index out of range is undefined behaviour.

#include "protoplan/geometry.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <queue>
#include <utility>
#include <vector>

namespace protoplan::sdk {

/// Adjacency list: edges[u] holds (v, length) for every edge u -> v; lengths >= 0 (Dijkstra
/// needs them so; not checked). An undirected edge is stored at both ends (Roadmap::addEdge).
using Adjacency = std::vector<std::vector<std::pair<int, double>>>;

/// Dijkstra: the nodes of a shortest path from `from` to `to`, both included, in order; empty
/// when `to` cannot be reached ({from} when from == to). Ties go to the first path found in edge
/// order (deterministic). Both indices must name nodes. O(E log V); stops once `to` is settled.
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

/// An undirected roadmap: milestones (world frame, m) and edges stored at both ends with their
/// length. Plain data (copyable; `edges` is parallel to `nodes`); not thread-safe for writing,
/// const use from several threads is fine. A sampler builds one per plan; sampler_prm also
/// stores it in its on-disk cache entry (serialize()).
struct Roadmap {
    std::vector<Vec3> nodes;  ///< milestones, world frame, m, in the order they were added
    Adjacency edges;  ///< per node: (neighbour, length), in the order the edges were added

    /// Appends a milestone with no edges; returns its index.
    int addNode(const Vec3& p) {
        nodes.push_back(p);
        edges.emplace_back();
        return int(nodes.size()) - 1;
    }
    /// Joins nodes a and b (existing, a != b) by an edge of their distance, stored at both ends;
    /// a repeated edge is ignored.
    void addEdge(int a, int b) {
        for (const auto& [n, l] : edges[std::size_t(a)])
            if (n == b) return;
        const double len = (nodes[std::size_t(a)] - nodes[std::size_t(b)]).norm();
        edges[std::size_t(a)].emplace_back(b, len);
        edges[std::size_t(b)].emplace_back(a, len);
    }
    /// Number of (undirected) edges.
    std::size_t edgeCount() const {
        std::size_t n = 0;
        for (const auto& e : edges) n += e.size();
        return n / 2;
    }
    /// shortestPath() over this roadmap's edges.
    std::vector<int> shortestPath(int from, int to) const { return sdk::shortestPath(edges, from, to); }
    /// As JSON text ({"format": "protoplan-roadmap", "version": 1, nodes: [[x, y, z], ...],
    /// edges: [[a, b], ...] each once with a < b}, newline-terminated), for caches. Lengths are
    /// not stored: deserialize() recomputes them.
    std::string serialize() const;
    /// Back from serialize()'s text; nothing when the text is not a well-formed roadmap (not
    /// JSON, another format or version, a node index out of range, an edge from a node to
    /// itself). Never throws.
    static std::optional<Roadmap> deserialize(const std::string& text);
};

}  // namespace protoplan::sdk
