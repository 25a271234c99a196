#pragma once

// Contact-space roadmaps for a cable head as a point robot (SPEC §2, Kabul, Gayle & Lin 2007):
// planes extracted from the obstacle meshes by coplanar triangle clustering, milestone
// candidates at corners (three planes) and edges (two planes) pushed off the walls by a distance
// d, ray shooting onto the wall planes when start and goal are not yet joined, a radius local
// planner checked for a sphere of the cable radius, and Dijkstra. The uniform random baseline
// ("prm_random") shares the roadmap and the local planner. Everything here is Qt-free and
// deterministic: the only randomness is the Rng passed in.

#include "protoplan/util/graph.h"
#include "protoplan/geometry.h"
#include "protoplan/mesh.h"
#include "protoplan/util/mesh_query.h"
#include "protoplan/rng.h"
#include "protoplan/termination.h"

#include <memory>
#include <string>
#include <vector>

namespace protoplan::plugins::sampler_prm_contact {

// ---- planes ---------------------------------------------------------------------------------

struct PlaneOptions {
    double angleTolerance = 0.017453292519943295;  ///< rad: normals agree within this angle
    double distanceTolerance = 1e-4;               ///< m: plane offsets agree within this
    double minArea = 0;  ///< m^2: planes with less area are dropped; 0 = 1e-3 of the largest
};

/// A plane n·x = offset with the triangles (its patch, possibly several disjoint pieces) that
/// lie in it. The normal is the area-weighted mean of the triangles' outward normals.
struct Plane {
    sdk::Vec3 normal = sdk::Vec3::UnitZ();
    double offset = 0;
    double area = 0;
    sdk::Mesh patch;
    sdk::Aabb bounds;  ///< of the patch
};

/// Clusters the triangles of `mesh` (world frame) into planes: a triangle joins the first
/// plane whose normal agrees within the angle tolerance and whose offset at the triangle's
/// centroid agrees within the distance tolerance (triangles taken largest first); then planes
/// that agree with each other are merged until none do; planes under the minimum area are
/// dropped. Sorted by decreasing area (ties by normal and offset), so the order is stable.
/// O(n log n) in the triangles (groups are found through a grid of their normals). `triangles`,
/// when given, gets each plane's triangle indices into `mesh`, ascending.
std::vector<Plane> extractPlanes(const sdk::Mesh& mesh, const PlaneOptions& o = {}, std::vector<std::vector<std::int32_t>>* triangles = nullptr);

/// Planes with a distance query on each patch.
class PlaneSet {
public:
    explicit PlaneSet(std::vector<Plane> planes);
    const std::vector<Plane>& planes() const { return planes_; }
    std::size_t size() const { return planes_.size(); }
    /// Distance from p to plane i's patch (its triangles), m.
    double patchDistance(int i, const sdk::Vec3& p) const;

private:
    std::vector<Plane> planes_;
    std::vector<std::unique_ptr<sdk::MeshDistance>> query_;
};

// ---- obstacles ----------------------------------------------------------------------------

/// The obstacles at their initial poses, in world coordinates, for point clearance.
class Obstacles {
public:
    /// `closed` meshes also count points inside them as colliding (clearance 0).
    void add(const sdk::Mesh& worldMesh, bool closed);
    /// Distance from p to the nearest obstacle surface (0 inside a closed obstacle), looking no
    /// farther than `limit` (inf beyond it).
    double clearance(const sdk::Vec3& p, double limit = std::numeric_limits<double>::infinity()) const;
    /// Every obstacle in one mesh (for plane extraction).
    const sdk::Mesh& combined() const { return combined_; }
    sdk::Aabb bounds() const;
    bool empty() const { return meshes_.empty(); }

private:
    std::vector<sdk::Mesh> meshes_;
    std::vector<bool> closed_;
    std::vector<sdk::Aabb> boxes_;
    std::vector<std::unique_ptr<sdk::MeshDistance>> query_;
    sdk::Mesh combined_;
};

// ---- candidates ---------------------------------------------------------------------------

enum class MilestoneKind { Corner, Edge, Ray, Random, Query };

struct Candidate {
    sdk::Vec3 point;
    MilestoneKind kind;
};

/// Corners: for every triple of planes whose normals are independent and whose patches' boxes
/// overlap (grown by `tolerance`), the common point, kept when it lies within `tolerance` of all
/// three patches, then moved by `offset` along the normalised sum of the three normals.
std::vector<Candidate> cornerCandidates(const PlaneSet& planes, double offset, double tolerance);

/// Edges: for every pair of non-parallel planes with overlapping patch boxes, points every
/// `spacing` (at most) along their intersection line, clipped to both patch boxes, kept where
/// they lie within `tolerance` of both patches, moved by `offset` along the normalised sum of
/// the two normals.
std::vector<Candidate> edgeCandidates(const PlaneSet& planes, double offset, double spacing, double tolerance);

/// The nearest hit of the ray origin + t·dir (t > 0) on a plane's patch (within `tolerance`),
/// moved back by `offset` along the plane normal toward the ray's side. False when none.
bool shootRay(const PlaneSet& planes, const sdk::Vec3& origin, const sdk::Vec3& dir, double offset, double tolerance,
              sdk::Vec3& out);

// ---- roadmap ------------------------------------------------------------------------------

/// The SDK's roadmap (the one prm shares) with each milestone's kind.
struct Roadmap : sdk::Roadmap {
    std::vector<MilestoneKind> kinds;  ///< one per node
    int count(MilestoneKind k) const;
};

struct LocalPlannerOptions {
    double cableRadius = 0.01;  ///< m: the sphere the segments must be free for
    double clearance = 0.01;    ///< m: d', the clearance a milestone needs
    double radius = 0.2;        ///< m: connection radius
    double resolution = 0.005;  ///< m: segment sample spacing
    sdk::Aabb bounds;           ///< milestones must lie in it
};

/// Milestone validity and the straight-line local planner against the obstacles.
class LocalPlanner {
public:
    LocalPlanner(const Obstacles& obstacles, const LocalPlannerOptions& o) : obstacles_(obstacles), o_(o) {}
    const LocalPlannerOptions& options() const { return o_; }
    /// In the bounds with clearance ≥ d'.
    bool milestoneFree(const sdk::Vec3& p) const;
    /// Whether a sphere of the cable radius is free along a–b: samples at most `resolution`
    /// apart, farther only where the clearance at a sample proves the gap free.
    bool segmentFree(const sdk::Vec3& a, const sdk::Vec3& b) const;
    /// Adds p and joins it to every node within the radius by a free segment; returns its index.
    int add(Roadmap& map, const sdk::Vec3& p, MilestoneKind kind) const;
    /// Whether a node lies within `distance` of p.
    static bool near(const Roadmap& map, const sdk::Vec3& p, double distance);

private:
    const Obstacles& obstacles_;
    LocalPlannerOptions o_;
};

/// Shortest path of node indices from `from` to `to` (Dijkstra, edge weight = length); empty when none.
inline std::vector<int> shortestPath(const Roadmap& map, int from, int to) { return map.shortestPath(from, to); }
bool joined(const Roadmap& map, int a, int b);

// ---- whole plans --------------------------------------------------------------------------

struct ContactOptions {
    LocalPlannerOptions local;
    PlaneOptions planes;
    double offset = 0.03;          ///< m: d, how far candidates are pushed off the surfaces
    double edgeSpacing = 0.1;      ///< m: spacing of edge candidates
    double patchTolerance = 1e-3;  ///< m: how near a point must be to a patch to be on it
    int rayRounds = 3;             ///< rounds of ray shooting while start and goal are apart
    int rayCount = 8;              ///< random directions per source per round (plus 26 fixed)
    double mergeDistance = 0.05;   ///< m: a ray milestone this near an existing node is dropped
};

struct RandomOptions {
    LocalPlannerOptions local;
    int samples = 500;
};

enum class PlanStatus { Found, NotFound, Interrupted };

struct PlanReport {
    PlanStatus status = PlanStatus::NotFound;
    std::vector<sdk::Vec3> path;  ///< when found: milestones after the start, the last the goal
    std::string message;
    Roadmap roadmap;
    int planes = 0;
    bool planesCached = false;  ///< the planes came from the on-disk cache (plane_cache.h)
    double planeSeconds = 0;
    int rayRoundsUsed = 0;
    double seconds = 0;
};

/// More planes than this and the "prm_contact" plan stops after clustering, saying which
/// parameters give fewer (corner and edge candidates look at pairs and triples of planes).
inline constexpr int kMaxPlanes = 5000;

/// The "prm_contact" plan: planes, corners, edges, local planner, ray shooting, Dijkstra.
PlanReport planContact(const Obstacles& obstacles, const sdk::Vec3& start, const sdk::Vec3& goal, const ContactOptions& o,
                       sdk::Rng& rng, const sdk::Termination& termination);

/// The "prm_random" plan: uniform samples in the bounds, same local planner, Dijkstra.
PlanReport planRandom(const Obstacles& obstacles, const sdk::Vec3& start, const sdk::Vec3& goal, const RandomOptions& o,
                      sdk::Rng& rng, const sdk::Termination& termination);

/// The 26 directions to the neighbours of a cube cell (axes, face and body diagonals), unit.
std::vector<sdk::Vec3> latticeDirections();

}  // namespace protoplan::plugins::sampler_prm_contact
