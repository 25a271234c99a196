#pragma once

/// @file
/// Triangle meshes and the geometry utilities every plugin needs: bounds, closedness,
/// point containment, mass properties, content hashes and a few exact primitives.
/// Meshes are plain values in their own frame (the body's mesh frame), in metres.
///
/// The functions are pure (no state, no I/O) and may be called from any thread. None of them
/// checks that triangle indices lie within `vertices`: an index out of range is undefined
/// behaviour, so a plugin that builds meshes from files validates them first.

#include "protoplan/geometry.h"

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace protoplan::sdk {

/// An indexed triangle mesh. Triangles are counter-clockwise seen from outside when the mesh
/// is a closed surface (outward normals).
struct Mesh {
    std::vector<Vec3> vertices;                          ///< mesh frame, m
    std::vector<std::array<std::int32_t, 3>> triangles;  ///< indices into `vertices`

    /// Number of triangles.
    std::size_t triangleCount() const { return triangles.size(); }
    /// True when the mesh has no triangles (it may still have vertices).
    bool empty() const { return triangles.empty(); }
};

/// Mass properties of a solid bounded by a closed mesh, for a uniform density.
/// `centerOfMass` and `inertia` are uninitialised in a default-constructed value; they are
/// meaningful only as returned by massProperties().
struct MassProperties {
    double volume = 0;       ///< m^3, positive for outward-oriented meshes
    double mass = 0;         ///< kg
    Vec3 centerOfMass = Vec3::Zero();  ///< in the mesh frame, m
    Mat3 inertia = Mat3::Zero();       ///< about the centre of mass, mesh-frame axes, kg m^2
};

/// Bounding box of the vertices in the mesh frame (every vertex, used by a triangle or not);
/// an empty box when there are no vertices.
Aabb bounds(const Mesh& mesh);

/// Bounding box of the mesh placed at `pose` (exact over the vertices, not a transformed box).
Aabb worldBounds(const Mesh& mesh, const Pose& pose);

/// True when the mesh bounds a volume, so containment and mass properties are meaningful:
/// every edge is shared by two triangles with opposite orientation, or, at T-junctions, is
/// covered by collinear edges running the other way (within 1e-9 of the bounding-box diagonal).
/// Non-manifold edges (used twice in the same direction), a triangle that repeats a vertex
/// index, and a mesh without triangles make a mesh not closed.
bool isClosed(const Mesh& mesh);

/// What keeps a mesh from bounding a volume, for messages: counts and one place of each defect
/// (the same tests as isClosed(), on the welded mesh).
struct SurfaceReport {
    std::size_t triangles = 0;  ///< in the mesh as given
    /// Edges of the welded mesh used by one triangle only and not covered by collinear edges
    /// running the other way (holes).
    std::size_t boundaryEdges = 0;
    /// Edges of the welded mesh used twice in the same direction (folds, flipped triangles).
    std::size_t nonManifoldEdges = 0;
    /// Triangles with repeated corners or no area, and those welding collapses.
    std::size_t degenerate = 0;
    /// The midpoint of one such edge, the centroid of one such triangle (mesh frame, m).
    std::optional<Vec3> boundaryAt, nonManifoldAt, degenerateAt;
    /// No boundary and no non-manifold edge: what isClosed() says (degenerate triangles aside).
    bool closed() const { return triangles > 0 && boundaryEdges == 0 && nonManifoldEdges == 0; }
    /// One line: "12 boundary edges (holes: ...) (one at [x, y, z]); 2 non-manifold edges ...".
    std::string describe() const;
};

/// The defects of `mesh` (O(n log n) in its triangles). For messages; isClosed() decides.
SurfaceReport surfaceReport(const Mesh& mesh);

/// The area-weighted centroid of the surface (mesh frame, m): where a thin shell of the mesh's
/// shape has its centre of mass; the box centre for a mesh without area.
Vec3 surfaceCentroid(const Mesh& mesh);

/// Mass properties for a closed mesh (divergence theorem, exact for polyhedra) of uniform
/// `density` (kg/m^3; not checked: mass and inertia are simply proportional to it). Returns
/// nothing when the mesh is not closed or its volume is not positive (an inside-out mesh).
std::optional<MassProperties> massProperties(const Mesh& mesh, double density);

/// Whether `point` (mesh frame) lies strictly inside the closed mesh. Uses ray parity with
/// three fixed, non-axis-aligned rays and takes the majority, so a ray grazing an edge does
/// not decide alone; a point outside the mesh's bounding box is outside without any ray.
/// O(triangles). Undefined for meshes that are not closed.
bool containsPoint(const Mesh& mesh, const Vec3& point);

/// Closest point on the mesh surface to `point` (mesh frame), brute force over triangles
/// (O(triangles); MeshDistance in protoplan/util/mesh_query.h answers many queries faster).
/// Returns `point` itself for a mesh without triangles.
Vec3 closestSurfacePoint(const Mesh& mesh, const Vec3& point);

/// Closest point on triangle (a, b, c) to p (Ericson, Real-Time Collision Detection 5.1.5).
Vec3 closestPointOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);
/// The same, also giving the closest point's barycentric coordinates (weights of a, b, c; SDK 2.1).
Vec3 closestPointOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c, std::array<double, 3>& bary);

/// The smallest extent of the mesh's bounding box, m: the scale of its thinnest feature
/// as far as motion sub-sampling is concerned. 0 for a mesh without vertices.
double smallestExtent(const Mesh& mesh);

/// Largest distance of a vertex from `center`, m (bounding-sphere radius about it); 0 for a
/// mesh without vertices.
double radiusAbout(const Mesh& mesh, const Vec3& center);

/// SHA-256 (64 lowercase hex digits) of the vertex and triangle data, independent of where the
/// mesh came from: the counts and the raw bytes of every coordinate and index, so any change of
/// a bit, of the vertex order or of the triangle order changes it. Used as the key of the
/// on-disk caches and in provenance.
std::string contentHash(const Mesh& mesh);

/// Applies `scale` and then `pose` to every vertex. A negative scale also reverses every
/// triangle's winding, so an outward-oriented mesh stays outward.
Mesh transformed(const Mesh& mesh, const Pose& pose, double scale = 1.0);

/// Appends `other` to `into` (indices shifted).
void append(Mesh& into, const Mesh& other);

/// Merges vertices with identical positions and drops triangles that become degenerate.
/// File formats split vertices at normal and texture seams; welding restores the topology
/// that isClosed() and containsPoint() need. Positions must be equal exactly (-0 and +0 count
/// as equal); the first occurrence of a position keeps its place in the vertex order.
Mesh weldVertices(const Mesh& mesh);

/// An axis-aligned box centred on the origin with the given full extents (m): 8 vertices, 12
/// outward triangles.
Mesh makeBox(const Vec3& extents);
/// A sphere of `radius` (m) centred on the origin: an icosahedron subdivided `subdivisions`
/// times (20 * 4^subdivisions triangles), every vertex on the sphere.
Mesh makeIcosphere(double radius, int subdivisions);
/// A closed cylinder along +z from z = 0 to z = height (m) with `segments` sides: the two cap
/// centres and 2 * segments rim vertices, 4 * segments triangles. `segments` is not checked:
/// fewer than 3 gives no volume (0, no triangles at all).
Mesh makeCylinder(double radius, double height, int segments);

}  // namespace protoplan::sdk
