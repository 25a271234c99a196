#pragma once

// Mass-spring models of deformable robots (SPEC §4, Gayle, Segars, Lin & Manocha 2005): point
// masses joined by springs, built from a closed triangle surface mesh. Two layouts:
//
//  - Surface: one mass per mesh vertex; a spring on every mesh edge and a bending spring across
//    every edge (between the two vertices opposite it).
//  - Lattice: the surface model plus a regular cubic lattice of interior masses (spacing s)
//    inside the closed surface, springs between lattice neighbours (6-, 18- or 26-
//    neighbourhood), and every surface vertex tied to its nearest lattice masses by springs.
//
// In both, the first `surfaceCount` points are the mesh's vertices in the mesh's vertex order
// (the host deforms the drawn mesh from them); lattice points follow. Positions are in the
// mesh frame at rest. Everything is plain data; no function here keeps state.

#include "protoplan/geometry.h"
#include "protoplan/mesh.h"

#include <array>
#include <span>
#include <string>
#include <vector>

namespace protoplan::plugins::dynamics_mass_spring {

using sdk::Vec3;

enum class SpringKind { Edge, Bending, Lattice, Attachment };

/// "edge", "bending", "lattice", "attachment".
const char* springKindName(SpringKind k);

/// A linear spring with a dashpot along it. With u = (x_b - x_a) / l, the force on `a` is
/// (k (l - L) + c (v_b - v_a)·u) u and the opposite on `b`. Its stress is the engineering
/// strain |l - L| / L (dimensionless); see springStress().
struct Spring {
    int a = 0, b = 0;
    double rest = 0;         ///< L, m (> 0)
    double stiffness = 0;    ///< k, N/m
    double damping = 0;      ///< c, N s/m, along the spring
    double stressLimit = 0;  ///< largest allowed stress (strain), 0 = no limit
    SpringKind kind = SpringKind::Edge;
};

/// An interior edge (a, b) of the surface with its two triangles (a, b, c) and (b, a, d), as
/// the mesh orients them (outward); `restAngle` is dihedralAngle() at rest, rad.
struct Hinge {
    int a = 0, b = 0, c = 0, d = 0;
    double restAngle = 0;
};

struct MassSpringModel {
    std::vector<Vec3> rest;    ///< rest positions, mesh frame, m
    std::vector<double> mass;  ///< kg, > 0 each
    std::vector<Spring> springs;
    /// The surface triangles (indices of points, all < surfaceCount), outward oriented.
    std::vector<std::array<int, 3>> triangles;
    std::vector<Hinge> hinges;  ///< one per mesh edge
    int surfaceCount = 0;       ///< the first surfaceCount points are the mesh vertices
    double restVolume = 0;      ///< enclosed by the surface at rest, m^3
    double spacing = 0;         ///< lattice spacing (0 for the surface model), m

    std::size_t size() const { return rest.size(); }
    double totalMass() const;
    std::size_t countSprings(SpringKind k) const;
};

enum class ModelLayout { Surface, Lattice };
/// How the total mass is shared among the points.
enum class MassDistribution {
    /// Surface model: a third of the area of each incident triangle. Lattice model: lattice
    /// points s^3 each, surface vertices their area share times s/2 (a half-cell shell);
    /// then scaled to the total.
    Voronoi,
    Equal,  ///< every point the same
};

struct ModelOptions {
    ModelLayout layout = ModelLayout::Surface;
    double totalMass = 1;          ///< kg
    double spacing = 0;            ///< lattice spacing, m (> 0 for the lattice layout)
    int neighbourhood = 18;        ///< lattice neighbours: 6 (faces), 18 (+ edges), 26 (+ corners)
    int attachCount = 4;           ///< lattice points each surface vertex is tied to
    double stiffness = 100;        ///< k of edge, lattice and attachment springs, N/m
    double bendingStiffness = 10;  ///< k of bending springs, N/m (0: none)
    double damping = 0.05;         ///< c of every spring, N s/m
    double stressLimit = 0.5;      ///< strain limit of every spring (0: none; the plugin builds with 0, see material_limits)
    MassDistribution masses = MassDistribution::Voronoi;
};

/// Builds the model. Throws std::invalid_argument with a message that says what is wrong: a mesh
/// that is not a closed, consistently oriented 2-manifold (every edge in exactly two triangles,
/// once each way), non-positive volume, a degenerate edge, bad options, or a lattice spacing
/// that leaves no lattice point inside the surface.
MassSpringModel buildModel(const sdk::Mesh& mesh, const ModelOptions& options);

/// Signed dihedral angle at hinge edge a-b between the outward normals of (a, b, c) and (b, a, d),
/// in (-pi, pi]: 0 when flat, positive where the surface is convex.
double dihedralAngle(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

// ---- measures -------------------------------------------------------------------------------

double springLength(const Spring& s, std::span<const Vec3> x);
/// Stress of a spring: the strain |l - L| / L.
double springStress(const Spring& s, std::span<const Vec3> x);
/// Largest stress / stressLimit over the springs that have a limit (0 when none has).
double maxStressRatio(const MassSpringModel& m, std::span<const Vec3> x);
/// Sum over springs of k (l - L)^2 / 2, J.
double elasticEnergy(const MassSpringModel& m, std::span<const Vec3> x);
/// Sum of m v^2 / 2, J.
double kineticEnergy(const MassSpringModel& m, std::span<const Vec3> v);
/// Volume enclosed by the surface triangles at x (divergence theorem), m^3.
double enclosedVolume(const MassSpringModel& m, std::span<const Vec3> x);
/// Mass-weighted mean of x.
Vec3 centroid(const MassSpringModel& m, std::span<const Vec3> x);

}  // namespace protoplan::plugins::dynamics_mass_spring
