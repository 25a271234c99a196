#pragma once

/// @file
/// Point queries against a triangle mesh: the closest surface point and its distance, through
/// a bounding-volume hierarchy of axis-aligned boxes over the triangles. Built once; const
/// queries are thread-safe. Used for distance fields, sphere-robot roadmaps and exact
/// repulsion, where a query point is not a body (collision backends answer body queries).

#include "protoplan/mesh.h"

#include <limits>
#include <vector>

namespace protoplan::sdk {

/// An immutable hierarchy over one mesh's triangles (mesh frame, m). Queries go in and come
/// out in the mesh frame: transform world points with the body's pose yourself (or use
/// CollisionWorld::closestPoint, which does). An empty mesh is allowed: nothing is ever found.
class MeshDistance {
public:
    /// Builds the hierarchy over a copy of the mesh's triangles (the mesh need not outlive it):
    /// median splits on the longest axis of the triangles' centroids, leaves of at most four
    /// triangles. O(n log n) time, O(n) memory; triangle indices must be valid.
    explicit MeshDistance(const Mesh& mesh);

    /// The answer of closest().
    struct Closest {
        double distance = std::numeric_limits<double>::infinity();  ///< m; inf: nothing within the limit
        Vec3 point = Vec3::Zero();  ///< closest surface point, mesh frame
        int triangle = -1;  ///< -1: none found; else an index in the hierarchy's own (reordered) triangle order, not the mesh's
    };
    /// Closest surface point to `p` (mesh frame), looking no farther than `maxDistance` (m; a
    /// surface at that distance or beyond is not found).
    Closest closest(const Vec3& p, double maxDistance = std::numeric_limits<double>::infinity()) const;

    /// True when some triangle's bounding box overlaps `box` (mesh frame). Conservative: false
    /// means no triangle touches the box, so no point inside it has a surface point closer than
    /// its distance to the box's boundary. A broad phase for sets of point queries (a chain's
    /// assembly-tree boxes, SPEC §2), O(log n) when the box is far from most triangles.
    bool overlapsAny(const Aabb& box) const;

    /// The mesh's index of the hierarchy's triangle `i` (Closest::triangle; not range-checked).
    int originalTriangle(int i) const { return tris_[std::size_t(i)].index; }
    /// The box of every triangle, mesh frame (empty for a mesh without triangles).
    const Aabb& bounds() const { return nodes_.front().box; }
    /// Number of triangles (the mesh's).
    std::size_t triangleCount() const { return tris_.size(); }

private:
    struct Node {
        Aabb box;
        int left = -1, right = -1;  ///< children; -1 for leaves
        int first = 0, count = 0;   ///< leaf triangle range in tris_
    };
    struct Tri {
        Vec3 a, b, c;
        int index;  ///< in the mesh's triangle list
    };
    int build(int first, int count, std::vector<Vec3>& centroids);
    void query(int node, const Vec3& p, Closest& best, double& best2) const;
    bool overlaps(int node, const Aabb& box) const;

    std::vector<Tri> tris_;
    std::vector<Node> nodes_;
};

}  // namespace protoplan::sdk
