#pragma once

// Raster strokes over a surface region, the geometry behind the "raster_strokes" sampler: the
// region's triangles placed in the world, its area-weighted mean normal n, a stroke direction u
// in the plane perpendicular to n (given, or the region's long axis there), and parallel stroke
// lines across it at v = n x u. Each line is sampled along u; a ray along -n from far above
// each sample takes the outermost region triangle it meets, and the tool point stands off the
// surface along the (smoothed) normal there. Strokes run boustrophedon; straight connecting
// milestones join one stroke (or piece of a stroke) to the next. Deterministic.

#include "protoplan/geometry.h"
#include "protoplan/mesh.h"
#include "protoplan/termination.h"

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace protoplan::plugins::sampler_raster {

/// The triangles of a region placed in the world (degenerate ones dropped).
struct RegionSurface {
    struct Triangle {
        sdk::Vec3 a, b, c;  ///< world, in the mesh's winding
        sdk::Vec3 normal;   ///< unit, from the winding (outward for a closed mesh)
        sdk::Vec3 centroid;
        double area = 0;  ///< m^2
    };
    std::vector<Triangle> triangles;
    double area = 0;                          ///< total, m^2
    sdk::Vec3 areaVector = sdk::Vec3::Zero();  ///< sum of area * normal, m^2

    /// The unit area-weighted mean normal; nothing when there are no triangles or their normals
    /// (nearly) cancel (|areaVector| <= 1e-6 area: a closed surface, say).
    std::optional<sdk::Vec3> meanNormal() const;
};

/// Triangles `ids` of `mesh` placed at `pose`.
RegionSurface placeRegion(const sdk::Mesh& mesh, const std::vector<int>& ids, const sdk::Pose& pose);

/// The stroke direction: `requested` projected onto the plane perpendicular to the unit `normal`
/// (nothing when it is zero or within 1e-6 rad of parallel to the normal); without a request,
/// the major axis of the region's projection onto that plane (the eigenvector of the largest
/// eigenvalue of its area second moment, exact for triangles, so it does not depend on how a
/// face is split). When the axes tie (a square, a disc) the fixed axis of planeAxis() is used.
std::optional<sdk::Vec3> strokeDirection(const RegionSurface& surface, const sdk::Vec3& normal,
                                         const std::optional<sdk::Vec3>& requested);

/// A deterministic unit vector perpendicular to the unit `normal`: the world axis least aligned
/// with it (the first on ties), projected onto the plane.
sdk::Vec3 planeAxis(const sdk::Vec3& normal);

/// Where the stroke lines lie across a region spanning [vMin, vMax]: v_k = vMin + spacing / 2 +
/// k spacing while v_k <= vMax - spacing / 2 + 1e-12; one line at the middle when the region
/// is narrower than that.
std::vector<double> strokeLines(double vMin, double vMax, double spacing);

struct RasterOptions {
    double standoff = 0.2;      ///< tool point from the surface along its normal, m
    double spacing = 0.1;       ///< between stroke lines, m
    double step = 0.05;         ///< largest milestone spacing along u and on connections, m
    double normalRadius = 0.05;  ///< smoothing radius of the surface normal, m
    std::optional<sdk::Vec3> direction;  ///< requested stroke direction, world
    std::size_t maxSamples = 5'000'000;  ///< refuse layouts with more ray samples than this
};

/// A run of consecutive samples of one stroke line that hit the region, in path order.
struct StrokeSegment {
    int stroke = 0;                  ///< index into RasterLayout::strokeV
    std::vector<double> u;           ///< sample coordinates along the stroke direction, m
    std::vector<sdk::Vec3> surface;  ///< hit points, world
    std::vector<sdk::Vec3> normals;  ///< unit normal used at each (m . n > 0)
    std::vector<sdk::Vec3> tool;     ///< surface + standoff * normal
};

struct RasterLayout {
    enum class Status { Laid, Failed, Interrupted };
    Status status = Status::Failed;
    std::string message;  ///< Laid: a one-line summary; otherwise why not
    sdk::Vec3 normal = sdk::Vec3::Zero();  ///< n, unit
    sdk::Vec3 u = sdk::Vec3::Zero();       ///< stroke direction, unit, perpendicular to n
    sdk::Vec3 v = sdk::Vec3::Zero();       ///< n x u: across the strokes
    double uMin = 0, uMax = 0, vMin = 0, vMax = 0;  ///< the region's projection, m
    double area = 0;                      ///< of the region, m^2
    std::vector<double> strokeV;          ///< every stroke line, whether it hit or not
    int strokesHit = 0;                   ///< lines with at least one hit
    std::vector<StrokeSegment> segments;  ///< in path order
    std::vector<sdk::Vec3> milestones;    ///< the tool points of the segments and the connections
};

/// Lays the strokes over `surface` (polls `stop` once per stroke line).
RasterLayout layRasterStrokes(const RegionSurface& surface, const RasterOptions& options, const sdk::Termination& stop);

}  // namespace protoplan::plugins::sampler_raster
