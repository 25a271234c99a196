#pragma once

// A probabilistic roadmap for a robot's reference point: milestones sampled uniformly in a box,
// kept where the robot fits, each joined to its nearest neighbours within a radius by straight
// segments the robot can travel, searched with Dijkstra. Validity is a callback, so the same
// roadmap serves a bounding-sphere check and a check of the actual geometry.

#include "protoplan/util/graph.h"
#include "protoplan/geometry.h"
#include "protoplan/rng.h"
#include "protoplan/termination.h"

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace protoplan::plugins::sampler_prm {

struct RoadmapOptions {
    int samples = 500;       ///< attempted samples
    int neighbours = 10;     ///< k nearest within the radius
    double radius = 0;       ///< connection radius, m; 0 = unbounded (k nearest only)
    double resolution = 0.01;  ///< segment check spacing, m
};

/// The SDK's one roadmap (protoplan/util/graph.h), which prm_contact and prm_random share.
using Roadmap = sdk::Roadmap;

using PointValid = std::function<bool(const sdk::Vec3&)>;

/// Samples and connects a roadmap in `box`. Returns nothing when stopped by `termination`.
std::optional<Roadmap> buildRoadmap(const sdk::Aabb& box, const RoadmapOptions& o, sdk::Rng& rng, const PointValid& valid,
                                    const sdk::Termination& termination);

/// Whether the straight segment a-b is valid at `resolution` spacing (ends included).
bool segmentValid(const sdk::Vec3& a, const sdk::Vec3& b, double resolution, const PointValid& valid);

/// Adds `p` to the roadmap joined like the samples; returns its index.
int connect(Roadmap& map, const sdk::Vec3& p, const RoadmapOptions& o, const PointValid& valid);

/// Shortest path of node indices from `from` to `to` (Dijkstra); empty when none.
inline std::vector<int> shortestPath(const Roadmap& map, int from, int to) { return map.shortestPath(from, to); }

/// Drops milestones while the straight segment that skips them stays valid.
std::vector<sdk::Vec3> shortcut(const std::vector<sdk::Vec3>& path, double resolution, const PointValid& valid);

}  // namespace protoplan::plugins::sampler_prm
