#pragma once

// The voxelised free workspace of the "medial_axis" sampler: a regular grid of voxel centres
// over a box, the exact Euclidean distance from each centre to the obstacles (the distance
// transform of the free space, sampled at the centres) with the direction away from the nearest
// obstacle point, and the θ-simplified medial axis (Foskey, Lin & Manocha 2003) read off it:
// a voxel is medial when the directions to the nearest obstacle at it and at a face neighbour
// differ by more than θ and it is at least as deep as that neighbour. Everything is computed
// lazily, voxel by voxel, as the path search reaches it.

#include "protoplan/collision.h"
#include "protoplan/util/mesh_query.h"
#include "protoplan/termination.h"

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace protoplan::plugins::sampler_medial_axis {

/// The obstacles at fixed world poses, for point queries: bodies of the model through the
/// run's collision world (its one hierarchy per mesh), cross-sections through their own.
class ObstacleSet {
public:
    /// The body `body` of the world's model at `pose`; its point queries go to `world`, which
    /// must outlive the set.
    void add(sdk::CollisionWorld& world, int body, const sdk::Pose& pose);
    /// The cross-section of `mesh` at `pose` with the plane x[axis] = value, for planar grids:
    /// each cut segment becomes a strip standing on the plane (extruded by `height` along +axis),
    /// whose distance from a point of the plane is the point's distance to the segment. Nothing
    /// is added when the plane misses the mesh.
    void addCrossSection(const sdk::Mesh& mesh, const sdk::Pose& pose, int axis, double value, double height,
                         std::string name);

    struct Nearest {
        double distance = std::numeric_limits<double>::infinity();  ///< m
        sdk::Vec3 point = sdk::Vec3::Zero();                         ///< world
        int obstacle = -1;
    };
    /// Nearest obstacle surface point to the world point `p`.
    Nearest nearest(const sdk::Vec3& p) const;
    /// Index of a closed obstacle whose volume strictly contains `p`, -1 if none.
    int containing(const sdk::Vec3& p) const;
    const std::string& name(int i) const { return items_[std::size_t(i)].name; }
    std::size_t size() const { return items_.size(); }
    /// World bounds of all obstacles (empty box when there are none).
    sdk::Aabb bounds() const;

private:
    struct Item {
        sdk::CollisionWorld* world = nullptr;   ///< a body's: the world answers, for `body`
        int body = -1;
        std::unique_ptr<sdk::MeshDistance> query;  ///< a cross-section's own
        std::shared_ptr<const sdk::Mesh> owned;  ///< cross-sections
        const sdk::Mesh* mesh;
        sdk::Pose pose;
        sdk::Aabb worldBox;
        bool closed;
        std::string name;
    };
    std::vector<Item> items_;
};

/// A regular grid of cubic voxels of side `voxel` starting at `origin`. An axis with one layer
/// is "flat" (a planar problem): no neighbours and no box faces along it.
struct VoxelGrid {
    sdk::Vec3 origin = sdk::Vec3::Zero();  ///< corner of voxel (0, 0, 0)
    double voxel = 1;
    std::array<int, 3> n{1, 1, 1};

    /// The grid of side `voxel` centred on `box`, with ceil(extent / voxel) layers per axis
    /// (at least one).
    static VoxelGrid covering(const sdk::Aabb& box, double voxel);
    /// Voxel count the grid over `box` would have (without building it; may be huge).
    static double countFor(const sdk::Aabb& box, double voxel);

    std::int64_t count() const { return std::int64_t(n[0]) * n[1] * n[2]; }
    std::int64_t index(int i, int j, int k) const { return (std::int64_t(k) * n[1] + j) * n[0] + i; }
    std::array<int, 3> cell(std::int64_t idx) const {
        return {int(idx % n[0]), int((idx / n[0]) % n[1]), int(idx / (std::int64_t(n[0]) * n[1]))};
    }
    bool inside(int i, int j, int k) const { return i >= 0 && j >= 0 && k >= 0 && i < n[0] && j < n[1] && k < n[2]; }
    sdk::Vec3 centre(std::int64_t idx) const;
    /// The voxel containing `p` (clamped into the grid).
    std::array<int, 3> cellOf(const sdk::Vec3& p) const;
    sdk::Aabb box() const;
    bool flat(int axis) const { return n[std::size_t(axis)] == 1; }
};

/// Lazily evaluated distance field and medial-axis test over a grid. Not thread-safe.
class MedialField {
public:
    struct Options {
        /// A voxel is free when its centre is farther than this from every obstacle, m.
        double clearance = 0;
        /// θ of the simplified medial axis, rad.
        double angle = 100 * M_PI / 180;
    };
    MedialField(const VoxelGrid& grid, const ObstacleSet& obstacles, const Options& options,
                const sdk::Termination& termination);

    const VoxelGrid& grid() const { return grid_; }
    /// Distance from the voxel centre to the nearest obstacle, m.
    double obstacleDistance(std::int64_t idx);
    bool isFree(std::int64_t idx) { return obstacleDistance(idx) > options_.clearance; }
    /// Both voxels free and the straight segment between their centres (length `length`)
    /// provably clear of every obstacle surface: D(a) + D(b) > length, since the distance
    /// is 1-Lipschitz, keeps every point of the segment at least (D(a) + D(b) - length) / 2 away.
    /// The sum must beat the length by more than rounding: centres half a voxel either side of a
    /// face (a wall on voxel boundaries) give D(a) + D(b) = length exactly, and a sum rounded up
    /// would link them through the face.
    bool linked(std::int64_t a, std::int64_t b, double length) {
        return isFree(a) && isFree(b) && obstacleDistance(a) + obstacleDistance(b) > length * (1 + 1e-9);
    }
    /// On the θ-simplified medial axis of the free space bounded by the obstacles and the
    /// grid's box faces (see the file comment); false for blocked voxels.
    bool isMedial(std::int64_t idx);

    /// Distance queries made so far (one per voxel evaluated).
    std::int64_t evaluated() const { return evaluated_; }
    /// Voxels found medial so far.
    std::int64_t medialCount() const { return medialCount_; }
    /// Set once the termination condition asked to stop (polled every 1024 queries).
    bool interrupted() const { return interrupted_; }

private:
    void evaluate(std::int64_t idx);
    /// Distance to the nearest wall of the free space (obstacles and the box faces on axes
    /// that are not flat) and the unit direction away from it.
    double depth(std::int64_t idx, sdk::Vec3& away);

    const VoxelGrid& grid_;
    const ObstacleSet& obstacles_;
    Options options_;
    double cosAngle_;
    const sdk::Termination& termination_;
    std::vector<double> distance_;          ///< NaN until evaluated
    std::vector<std::array<float, 3>> away_;  ///< unit direction away from the nearest obstacle point
    std::vector<std::int8_t> medial_;        ///< -1 unknown, 0 no, 1 yes
    std::int64_t evaluated_ = 0;
    std::int64_t medialCount_ = 0;
    bool interrupted_ = false;
};

}  // namespace protoplan::plugins::sampler_medial_axis
