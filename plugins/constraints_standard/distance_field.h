#pragma once

// A sampled distance field of one mesh in its own frame: unsigned distance to the surface on a
// regular grid over the mesh's box grown by a band, exact at the nodes within the band (every
// triangle writes the nodes of its grown box), clamped to the band beyond. Queries interpolate
// trilinearly; the gradient is that of the interpolant. Cached on disk by content hash.

#include "protoplan/mesh.h"

#include <optional>
#include <string>
#include <vector>

namespace protoplan::plugins::constraints_standard {

class DistanceField {
public:
    /// Builds the field with grid spacing `cell` (m) for distances up to `band` (m).
    static DistanceField build(const sdk::Mesh& mesh, double cell, double band);
    /// From the cache (keyed by mesh hash, cell and band), else built and stored there.
    /// `fromCache` tells which. A cache that cannot be written is not an error.
    static DistanceField cached(const sdk::Mesh& mesh, const std::string& meshHash, double cell, double band,
                                bool* fromCache = nullptr);

    struct Sample {
        double distance;     ///< m, clamped to band()
        sdk::Vec3 gradient;  ///< of the interpolated distance (mesh frame), not normalised
    };
    /// Distance and gradient at `p` (mesh frame); nothing outside the grid.
    std::optional<Sample> sample(const sdk::Vec3& p) const;

    double cell() const { return cell_; }
    double band() const { return band_; }
    const std::array<int, 3>& dims() const { return n_; }
    std::size_t nodeCount() const { return values_.size(); }

    std::string serialize() const;
    static std::optional<DistanceField> deserialize(const std::string& bytes);

private:
    float at(int i, int j, int k) const { return values_[(std::size_t(k) * n_[1] + j) * n_[0] + i]; }
    sdk::Vec3 origin_ = sdk::Vec3::Zero();
    double cell_ = 1, band_ = 0;
    std::array<int, 3> n_{0, 0, 0};
    std::vector<float> values_;
};

/// Points on a mesh surface about `spacing` apart: every triangle is split at the midpoint of
/// its longest edge until no edge exceeds the spacing, and each piece is sampled at its
/// centroid with its area. At most `maxSamples` (the spacing grows until they fit).
/// Deterministic.
struct SurfaceSamples {
    std::vector<sdk::Vec3> points;  ///< mesh frame
    std::vector<double> areas;      ///< m^2, sums to the surface area
};
SurfaceSamples sampleSurface(const sdk::Mesh& mesh, double spacing, std::size_t maxSamples = 20000);

/// Samples grouped for culling: each cluster a run of consecutive samples inside a sphere.
struct SampleCluster {
    sdk::Vec3 center;
    double radius;
    int first, count;
};
/// Reorders `samples` into clusters of at most 32, each no wider than `maxRadius` across
/// (recursive median splits along the longest axis). Deterministic.
std::vector<SampleCluster> clusterSamples(SurfaceSamples& samples, double maxRadius);

}  // namespace protoplan::plugins::constraints_standard
