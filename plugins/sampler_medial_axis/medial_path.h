#pragma once

// The path steps of the "medial_axis" sampler: Dijkstra over the free voxels (26-connected,
// edges whose segment is provably clear), cheap on the medial axis and dearer off it, so that
// the path joins the nearest medial voxels and follows the axis, bridging the gaps the
// simplified axis has; then Laplacian smoothing that keeps clearance, and Ramer-Douglas-Peucker
// simplification.

#include "voxel_field.h"

#include <functional>

namespace protoplan::plugins::sampler_medial_axis {

struct SearchOptions {
    /// Cost factor of an edge with an endpoint off the medial axis (>= 1).
    double offAxisPenalty = 10;
    /// Edge cost factor 1 + w * voxel / (smaller obstacle distance of its endpoints).
    double clearanceWeight = 0;
};

enum class SearchStatus { Found, Disconnected, Interrupted };

struct VoxelPath {
    std::vector<std::int64_t> voxels;  ///< from the start voxel to the goal voxel
    double cost = 0;
    std::int64_t settled = 0;  ///< voxels whose shortest cost was fixed (reached from the start)
    std::int64_t medialOnPath = 0;
};

/// Shortest path from voxel `start` to voxel `goal` (both free).
SearchStatus shortestVoxelPath(MedialField& field, std::int64_t start, std::int64_t goal,
                               const SearchOptions& options, VoxelPath& out);

/// Distance of a world point to the nearest obstacle, m.
using ClearanceFn = std::function<double(const sdk::Vec3&)>;

/// `passes` of Laplacian smoothing (each interior point moves halfway to the midpoint of its
/// neighbours; the ends stay). A move is kept only when the new point's clearance is above
/// `minClearance` and at most `slack` below that of the point's original position, so the
/// smoothed path loses at most `slack` of the clearance the voxel path had.
std::vector<sdk::Vec3> smoothPath(const std::vector<sdk::Vec3>& points, int passes, double minClearance,
                                  double slack, const ClearanceFn& clearance);

/// Ramer-Douglas-Peucker: the fewest of `points` (ends kept) such that every dropped point lies
/// within `tolerance` of the simplified polyline.
std::vector<sdk::Vec3> simplifyPath(const std::vector<sdk::Vec3>& points, double tolerance);

}  // namespace protoplan::plugins::sampler_medial_axis
