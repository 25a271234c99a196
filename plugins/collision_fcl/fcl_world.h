#pragma once

// FclWorld: one FCL collision object per body, geometry shared between bodies whose meshes
// have the same content hash; a body whose vertices are replaced (updateVertices) gets a BVH of
// its own, refitted on every update and rebuilt when refitting has degraded it. FCL types stay
// in fcl_world.cpp.

#include "protoplan/collision.h"

#include <memory>

namespace protoplan::plugins::collision_fcl {

struct FclOptions {
    /// Detect a body wholly inside another (closed meshes only).
    bool containment = true;
    /// How a deforming body's BVH follows its vertices.
    enum class DeformUpdate {
        Refit,   ///< refit bottom-up; rebuild when the tree's quality has degraded by rebuildFactor
        Rebuild  ///< rebuild the tree on every update (for comparison)
    };
    DeformUpdate deformUpdate = DeformUpdate::Refit;
    /// Rebuild when the tree's cost (see BvhQuality) exceeds this factor times its cost just
    /// after the last rebuild; >= 1.
    double rebuildFactor = 2;
};

/// The state of one deforming body's BVH, for tests and benchmarks.
struct FclDeformStats {
    bool deformed = false;  ///< updateVertices() was called for the body
    int updates = 0;        ///< updateVertices() calls
    int refits = 0;         ///< of them refitted
    int rebuilds = 0;       ///< trees built from the current vertices (the first update's included)
    /// Cost of the tree now and just after its last rebuild: the sum of the surface areas of
    /// the oriented boxes of all its nodes (the surface-area-heuristic cost of the hierarchy)
    /// divided by the surface area of the axis-aligned box of the vertices. Scale-free, so an
    /// inflating body keeps its cost; a refitted tree whose nodes hold triangles that moved
    /// apart grows it.
    double quality = 0;
    double baseline = 0;
};

/// The deformation statistics of `body` in a world made by makeFclWorld(); throws
/// std::invalid_argument for another world.
FclDeformStats fclDeformStats(const sdk::CollisionWorld& world, int body);

/// How many distances of `world` (made by makeFclWorld()) FCL answered 0 for while the two
/// surfaces did not meet, so that they were measured again exactly (sdk::meshPairDistance);
/// throws std::invalid_argument for another world.
std::int64_t fclExactRechecks(const sdk::CollisionWorld& world);

std::unique_ptr<sdk::CollisionWorld> makeFclWorld(const sdk::SceneModel& model,
                                                  const FclOptions& options);

}  // namespace protoplan::plugins::collision_fcl
