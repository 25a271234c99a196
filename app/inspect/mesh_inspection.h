#pragma once

// What `protoplan inspect` says about a mesh before anyone builds a study on it: size and a
// guess at its units, the triangle soup's defects (holes, folds, degenerate triangles after
// welding), whether it bounds a volume (then volume and centre of mass), its thin parts, its
// openings, and the free space inside it (free_space.h). Plain functions of the mesh.

#include "protoplan/mesh.h"

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

namespace protoplan::app {

/// A hole in the surface: a loop (or chain) of boundary edges.
struct Opening {
    std::size_t edges = 0;
    sdk::Vec3 center = sdk::Vec3::Zero();  ///< mean of its vertices, m
    double radius = 0;                      ///< mean distance of its vertices from the centre, m
};

/// The narrowest place of the wall: a surface point whose inward ray meets the surface again
/// soon (of up to 4,000 sample points, the largest triangles').
struct ThinPart {
    double thickness = 0;  ///< m
    sdk::Vec3 at = sdk::Vec3::Zero();
};

/// The free space the mesh encloses (a solid's inside, or a tunnel's or vessel's lumen): the
/// largest ball inside it, and along the medial axis between its two largest openings the
/// narrowest passage (the largest ball that can pass). Voxel estimates: within one cell.
struct FreeSpace {
    double cell = 0;                 ///< m: voxel size of the estimate
    double largestRadius = 0;        ///< m
    sdk::Vec3 largestAt = sdk::Vec3::Zero();
    bool passage = false;            ///< a path between two openings was found
    double narrowestRadius = 0;      ///< m: the bottleneck of the widest such path
    sdk::Vec3 narrowestAt = sdk::Vec3::Zero();
    double passageLength = 0;        ///< m along the path
};

struct MeshInspection {
    std::size_t vertices = 0, triangles = 0;
    sdk::Aabb bounds;
    std::string unitsGuess;  ///< from the largest extent, with the scale that would give metres
    sdk::SurfaceReport surface;  ///< boundary, non-manifold and degenerate counts (after welding)
    bool closed = false;
    std::optional<double> volume;         ///< m^3, closed meshes
    std::optional<sdk::Vec3> centerOfMass;  ///< of the solid (closed), else of the surface
    bool centerOfSurface = false;         ///< centerOfMass is the surface's (open mesh)
    std::vector<Opening> openings;        ///< largest first
    std::optional<ThinPart> thinnest;     ///< closed meshes
    std::optional<FreeSpace> freeSpace;
};

/// Inspects `mesh` (metres as given; `freeSpaceCells` voxels along the box's longest side).
MeshInspection inspectMesh(const sdk::Mesh& mesh, int freeSpaceCells = 64);

nlohmann::json inspectionJson(const MeshInspection& i);
/// Lines for a terminal, each starting with two spaces.
std::string describeInspection(const MeshInspection& i);

/// The free space of `mesh` (voxels of the box's longest side / `cells`); nothing for a mesh
/// with no triangles or no inside.
std::optional<FreeSpace> freeSpace(const sdk::Mesh& welded, const std::vector<Opening>& openings, int cells);

}  // namespace protoplan::app
