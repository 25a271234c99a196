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

    /// The nearest surface point to a segment, and the segment's point nearest it.
    struct SegmentClosest {
        double distance = std::numeric_limits<double>::infinity();  ///< m; inf: nothing within the limit
        Vec3 onSegment = Vec3::Zero();  ///< the segment's point of the closest pair, mesh frame
        Vec3 point = Vec3::Zero();      ///< the surface's point of it, mesh frame
        int triangle = -1;              ///< as Closest::triangle
    };
    /// Closest surface point to the segment p-q (mesh frame), looking no farther than
    /// `maxDistance`: 0 where the segment crosses a triangle. Exact (segment–triangle distances
    /// through the hierarchy).
    SegmentClosest closestToSegment(const Vec3& p, const Vec3& q,
                                    double maxDistance = std::numeric_limits<double>::infinity()) const;
    /// How many triangles the ray o + t dir (t > 0, mesh frame) crosses: the same count as a
    /// brute-force test of every triangle (sdk::containsPoint's), in O(log n) for most rays.
    int rayCrossings(const Vec3& o, const Vec3& dir) const;
    /// sdk::containsPoint(mesh, p) without its bounds test: the majority of three fixed rays'
    /// crossing parities, through the hierarchy. Meaningful for closed meshes only.
    bool inside(const Vec3& p) const;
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
    static bool rayHitsTriangle(const Tri& t, const Vec3& o, const Vec3& dir);
    int rayCount(int node, const Vec3& o, const Vec3& dir, const Vec3& inv) const;
    void querySegment(int node, const Vec3& p, const Vec3& q, const Aabb& box, SegmentClosest& best, double& best2) const;
    bool overlaps(int node, const Aabb& box) const;

    std::vector<Tri> tris_;
    std::vector<Node> nodes_;
};

/// The distance between two triangle meshes that do not intersect.
struct MeshPairDistance {
    bool found = false;  ///< false: nothing within the limit
    double distance = std::numeric_limits<double>::infinity();  ///< m
    Vec3 pointA = Vec3::Zero(), pointB = Vec3::Zero();            ///< the closest pair, world frame
};

/// The exact distance between mesh `ma` at pose `pa` and mesh `mb` at `pb` (mesh-frame poses in
/// the world), with `qa`, `qb` hierarchies over them, looking no farther than `maxDistance`: the
/// least distance of A's edges to B's triangles and of B's vertices to A's triangles — the
/// closest pair of two disjoint triangle surfaces is an edge–triangle or a vertex–triangle pair.
/// 0 when an edge of A crosses a triangle of B (the surfaces intersect; an edge of B crossing A
/// with no edge of A crossing B is not seen: call it both ways for that). O(edges of A · log) +
/// O(vertices of B · log). Used to re-check a backend's near-zero distances.
MeshPairDistance meshPairDistance(const Mesh& ma, const MeshDistance& qa, const Pose& pa, const Mesh& mb, const MeshDistance& qb,
                                  const Pose& pb, double maxDistance = std::numeric_limits<double>::infinity());

}  // namespace protoplan::sdk
