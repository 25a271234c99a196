#pragma once

// Position-level constraints of a mass-spring robot (SPEC §4), written as plain functions on the
// point positions; the hard-constraint plugins of deformable_constraints.h and the reference
// MassSpringSimulator both use them. Each moves points with inverse-mass weights (w_i = 1 / m_i),
// as position-based dynamics does (Müller et al. 2007); the callers turn the corrections into
// velocities.
//
//  - volume preservation: |V - V0| <= eps V0 (the PBD volume constraint on the surface points,
//    moving them along their area-weighted vertex normals, the gradient of V);
//  - surface tension: the dihedral angle of every surface hinge towards its rest angle (PBD
//    bending constraint, angle gradients of Bridson, Marino & Fedkiw 2003);
//  - material limits: every spring's stress (strain) at most its threshold;
//  - non-penetration: points out of obstacle meshes (ObstacleSet), then no approach velocity.

#include "mass_spring_model.h"

#include "protoplan/util/mesh_query.h"

#include <cstdint>
#include <limits>
#include <memory>
#include <span>
#include <vector>

namespace protoplan::plugins::dynamics_mass_spring {

/// d(dihedralAngle)/dx for the hinge's four points (a, b, c, d), written to g[0..3].
void dihedralGradient(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, std::array<Vec3, 4>& g);

/// Projects the surface points so that |V - V0| <= eps V0 (V0 = model.restVolume, eps >= 0):
/// Newton steps on C = V - (nearest bound), at most `iterations`. Returns |V - V0| / V0 after.
double projectVolume(const MassSpringModel& m, std::span<Vec3> x, double eps, int iterations = 8);
/// How far the volume is outside the band: max(0, |V - V0| - eps V0) / V0 (dimensionless; 0
/// without a rest volume). V by enclosedVolume().
double volumeExcess(const MassSpringModel& m, std::span<const Vec3> x, double eps);

/// One sweep of the bending (surface tension) constraints: each hinge angle moves the fraction
/// `stiffness` in [0, 1] of the way back to its rest angle. Returns the largest |angle - rest|
/// (rad) seen before the corrections.
double projectBending(const MassSpringModel& m, std::span<Vec3> x, double stiffness);
/// One sweep of the bending constraints with a dead band of `tolerance` rad (>= 0): only hinges
/// whose angle is more than `tolerance` from its rest angle move, each the fraction `stiffness`
/// in (0, 1] of the way back to just inside the band (to 0.99 tolerance from the rest angle),
/// so that a few sweeps put every hinge within the band. Returns bendingExcess() before the
/// sweep, rad.
double projectBendingBand(const MassSpringModel& m, std::span<Vec3> x, double stiffness, double tolerance);
/// Sum over the hinges of max(0, |angle - rest| - tolerance), rad (angle differences taken in
/// (-pi, pi]).
double bendingExcess(const MassSpringModel& m, std::span<const Vec3> x, double tolerance);

/// Gauss-Seidel sweeps over the springs with a stress limit, moving each spring beyond its limit
/// back to a length just inside it (L (1 +- 0.999 limit)), until no spring is beyond its limit or
/// `maxSweeps` sweeps ran. Returns maxStressRatio() after (<= 1 when satisfied).
double projectMaterialLimits(const MassSpringModel& m, std::span<Vec3> x, int maxSweeps = 50);
/// Sum over all springs of max(0, stress - limit) (dimensionless strain; limit > 0).
double strainExcess(const MassSpringModel& m, std::span<const Vec3> x, double limit);

/// A static bounding-volume tree of axis-aligned boxes over items 0..n-1 (median splits on the
/// longest axis of the item centres, leaves of at most 4 items). The topology is fixed at
/// build(); refit() recomputes the boxes for moved items (a deforming surface). Queries visit
/// items in the tree's (spatial, deterministic) order.
class BoxTree {
public:
    struct Node {
        sdk::Aabb box;
        int left = -1, right = -1;  ///< children (-1: a leaf)
        int first = 0, count = 0;   ///< leaf: items()[first, first + count)
    };
    void build(std::span<const sdk::Aabb> boxes);
    /// New boxes for the same items (same count as at build()).
    void refit(std::span<const sdk::Aabb> boxes);
    bool empty() const { return nodes_.empty(); }
    const sdk::Aabb& bounds() const { return nodes_.front().box; }
    const std::vector<Node>& nodes() const { return nodes_; }
    const std::vector<int>& items() const { return items_; }
    const sdk::Aabb& box(int item) const { return boxes_[std::size_t(item)]; }
    /// Calls visit(item) for every item whose box overlaps `box`.
    template <class F>
    void query(const sdk::Aabb& box, F&& visit) const {
        if (nodes_.empty()) return;
        int stack[96];
        int top = 0;
        stack[top++] = 0;
        while (top > 0) {
            const Node& n = nodes_[std::size_t(stack[--top])];
            if (!n.box.overlaps(box)) continue;
            if (n.left < 0) {
                for (int k = n.first; k < n.first + n.count; ++k)
                    if (boxes_[std::size_t(items_[std::size_t(k)])].overlaps(box)) visit(items_[std::size_t(k)]);
            } else {
                stack[top++] = n.right;
                stack[top++] = n.left;
            }
        }
    }

private:
    int split(int first, int count, std::vector<Vec3>& centres);
    std::vector<Node> nodes_;   ///< parents before their children
    std::vector<int> items_;
    std::vector<sdk::Aabb> boxes_;
};

/// The closed, outward-oriented surface of a robot (the model's triangles over its first
/// surfaceCount points) at its current points, for the two-sided contact tests: signed distance
/// of a point with the angle-weighted pseudo-normal of the closest feature (Bærentzen & Aanæs
/// 2005; exact for a closed 2-manifold that does not intersect itself) and the crossings of a
/// segment. A BoxTree over the triangles is built once from the rest shape and refitted by
/// update(); triangle indices are the model's.
class RobotSurface {
public:
    explicit RobotSurface(const MassSpringModel& m);
    /// Takes the current points (the first surfaceCount of x) and refits the tree.
    void update(std::span<const Vec3> x);
    /// World box of the surface at the last update().
    const sdk::Aabb& bounds() const { return tree_.bounds(); }
    const std::array<int, 3>& triangle(int t) const { return tri_[std::size_t(t)]; }
    const Vec3& point(int i) const { return x_[std::size_t(i)]; }

    struct Closest {
        double signedDistance = std::numeric_limits<double>::infinity();  ///< m, negative inside
        Vec3 point = Vec3::Zero();   ///< the closest surface point
        Vec3 normal = Vec3::UnitZ(); ///< unit, outward at the closest point (along p - point outside)
        int triangle = -1;
        std::array<double, 3> bary{1, 0, 0};  ///< of `point` in the triangle
    };
    /// Closest point and signed distance of p; `hint` (a triangle, or -1) seeds the search.
    Closest closest(const Vec3& p, int hint = -1) const;

    struct Crossing {
        double t = 0;      ///< along a + t (b - a), in [0, 1]
        int triangle = -1;
        bool entering = false;  ///< the segment goes from outside to inside there
    };
    /// Where segment a-b crosses the surface's triangles (Möller-Trumbore), sorted by t.
    void crossings(const Vec3& a, const Vec3& b, std::vector<Crossing>& out) const;
    struct RayHit {
        double t = std::numeric_limits<double>::infinity();  ///< of the first crossing
        int triangle = -1;                     ///< crossed first (-1: none)
        std::array<double, 3> bary{1, 0, 0};  ///< of the first crossing in it
        bool exiting = false;                  ///< the ray leaves the surface there
        int winding = 0;  ///< over all crossings within reach: leaving minus entering
    };
    /// The crossings of the ray o + t dir, t in [0, maxT], with the surface's triangles.
    RayHit raycast(const Vec3& o, const Vec3& dir, double maxT) const;
    /// The triangle across edge k = (t[k], t[k+1]) of triangle t.
    int neighbour(int t, int k) const { return neighbour_[std::size_t(t)][std::size_t(k)]; }
    /// Unit outward normal of triangle t (zero when degenerate).
    Vec3 faceNormal(int t) const;

private:
    Vec3 pseudoNormal(int t, const std::array<double, 3>& bary) const;
    std::vector<std::array<int, 3>> tri_;
    std::vector<std::array<int, 3>> neighbour_;  ///< triangle across edge k = (t[k], t[k+1])
    std::vector<int> aroundStart_, around_;      ///< per point: its triangles (CSR)
    std::vector<Vec3> x_;
    std::vector<sdk::Aabb> boxes_;
    BoxTree tree_;
};

/// Obstacle meshes the points must stay out of, each with its world pose and velocity. Closed
/// obstacles are solids: a point inside is moved to the closest surface point (plus `margin`
/// outward). Inside-ness comes from the angle-weighted pseudo-normal of the closest feature
/// (Bærentzen & Aanæs 2005), exact for closed 2-manifolds (after welding); closed meshes with
/// T-junctions use sdk::containsPoint (three-ray parity) instead, slower. Open obstacles are
/// two-sided sheets of half-thickness sheetHalfThickness (default 1 mm).
class ObstacleSet {
public:
    struct Contact {
        int point = -1;
        int obstacle = -1;
        Vec3 normal = Vec3::UnitZ();  ///< world, pointing out of the obstacle
        double depth = 0;             ///< how far inside it was, m (> 0)
    };
    /// A point that project() would move for one obstacle: inside it or within the margin.
    struct Hit {
        int point = -1;
        double signedDistance = 0;    ///< before the move, m (< margin; negative inside)
        Vec3 normal = Vec3::UnitZ();  ///< world, outward at the closest surface point
        Vec3 target = Vec3::Zero();   ///< world: the closest surface point + margin along normal
    };

    /// An obstacle feature inside the robot's surface (or within the margin of it), for the
    /// two-sided test: a convex vertex of the obstacle, or the deepest point found on a convex
    /// obstacle edge that crosses the robot's surface.
    struct SurfaceHit {
        int feature = -1;             ///< obstacle vertex index, or vertexCount + edge index
        Vec3 point = Vec3::Zero();    ///< world: the obstacle point that must end outside the robot
        double signedDistance = 0;    ///< of `point` to the robot's surface (< margin; negative inside)
        int triangle = -1;            ///< the robot triangle to push (model index)
        std::array<double, 3> bary{1, 0, 0};  ///< of the robot's point q in it that is pushed
        /// World, unit: the push is along -normal, until normal·(point - q) = target. Minus the
        /// obstacle's outward normal m at the feature (q: where the line through `point` along m
        /// meets the robot's surface), or, for a point outside within the margin with no face
        /// on that line within it, the robot's outward normal at its closest point q.
        Vec3 normal = Vec3::UnitZ();
    };
    /// Reusable per-call memory of detectSurface().
    struct SurfaceScratch {
        std::vector<double> bound;          ///< per obstacle vertex: lower bound of its distance
        std::vector<std::uint32_t> stamp;   ///< when `bound` was written
        std::uint32_t generation = 0;
        std::vector<RobotSurface::Crossing> crossings;
    };

    /// Adds an obstacle (mesh in its own frame); returns its index. `closed` asks for the solid
    /// treatment; a mesh that is not a closed manifold after welding is treated as a sheet.
    int add(const sdk::Mesh& mesh, const sdk::Pose& pose, bool closed = true);
    std::size_t size() const { return obstacles_.size(); }
    bool isSolid(int i) const { return obstacles_[i]->mode != Mode::Sheet; }
    /// A closed solid, whose contact a collision backend reports however deep the robot is in it
    /// (not a sheet, not a facing sheet: a robot wholly behind one touches none of its triangles).
    bool isClosedSolid(int i) const { return obstacles_[i]->mode == Mode::Pseudonormal || obstacles_[i]->mode == Mode::Parity; }
    /// Makes open obstacle i a facing sheet when its triangles are consistently oriented: solid
    /// behind the side the points `x` (world) mostly lie on, free in front, with its convex features
    /// for the two-sided test; no side near its open boundary. Flips the triangles when the points
    /// lie behind them. Returns false (it stays a two-sided slab) for a closed or unorientable
    /// mesh, or when the points give no majority.
    bool faceTowards(int i, std::span<const Vec3> x);
    /// True for a facing sheet (faceTowards()).
    bool isFacing(int i) const { return obstacles_[i]->mode == Mode::Facing; }
    /// Pose and velocity (of the mesh-frame point `velocityOrigin`, angular velocity about it).
    void setPose(int i, const sdk::Pose& pose, const Vec3& linearVelocity = Vec3::Zero(),
                 const Vec3& angularVelocity = Vec3::Zero(), const Vec3& velocityOrigin = Vec3::Zero());

    void setMargin(double m) { margin_ = m; }
    double margin() const { return margin_; }
    void setSheetHalfThickness(double t) { sheet_ = t; }
    /// Extra distance (m, >= 0, default 0) beyond the margin that the projections aim at, so
    /// that with margin 0 projected points end strictly outside rather than on the surface.
    void setSkin(double s) { skin_ = s; }
    double skin() const { return skin_; }

    /// Signed distance of a world point to obstacle i (negative inside), looking no farther
    /// than `maxDistance` (returns +inf beyond). `normal` (world, outward at the closest point)
    /// and `closest` (world) are filled when finite.
    double signedDistance(int i, const Vec3& p, Vec3* normal = nullptr, Vec3* closest = nullptr,
                          double maxDistance = std::numeric_limits<double>::infinity()) const;

    /// Moves every point that is inside an obstacle (or within the margin of it) to the
    /// obstacle's surface plus the margin along the outward normal; appends what it did to
    /// `contacts` (if given). Returns the largest depth found (0 when none).
    double project(std::span<Vec3> x, std::vector<Contact>* contacts = nullptr) const;
    /// project() for obstacle i alone.
    double projectObstacle(int i, std::span<Vec3> x, std::vector<Contact>* contacts = nullptr) const;
    /// The points of x that project() would move for obstacle i (appended to `hits`, in point
    /// order), without moving them.
    void detect(int i, std::span<const Vec3> x, std::vector<Hit>& hits) const;
    /// Obstacle i's world box grown by how far project() reaches beyond its surface (the
    /// margin, plus the half-thickness for sheets): no point outside it is ever moved.
    sdk::Aabb reachBox(int i) const;
    /// Two-sided test of solid obstacle i against the robot's surface `s` (updated to the
    /// current points): appends (in a deterministic order) every convex vertex of the obstacle
    /// inside the surface or within the margin of it, and for every convex obstacle edge that
    /// crosses the surface with both ends outside, the deepest point found on it inside the
    /// surface. Only features in the surface's box grown by the margin are tested (trees over
    /// the obstacle's convex vertices and edges, in its frame; vertices provably farther than
    /// the margin by the 1-Lipschitz bound from the last one measured, and edges whose ends are
    /// together farther than its length, need no query). Each hit names the robot face to push
    /// along the obstacle's outward normal m (see SurfaceHit). Nothing for sheets.
    void detectSurface(int i, const RobotSurface& s, std::vector<SurfaceHit>& hits, SurfaceScratch& scratch) const;
    /// Convex vertices and edges of obstacle i that detectSurface() tests.
    std::pair<std::size_t, std::size_t> convexFeatures(int i) const {
        return {obstacles_[i]->convexVertices.size(), obstacles_[i]->convexEdges.size()};
    }
    /// Largest depth of any point inside any obstacle (no margin, no changes), m.
    double penetration(std::span<const Vec3> x) const;
    /// Velocity of obstacle i's material at world point p.
    Vec3 velocityAt(int i, const Vec3& p) const;

private:
    /// Pseudonormal: closed 2-manifold after welding; Parity: closed only with T-junctions
    /// (sdk::isClosed), inside-ness by sdk::containsPoint; Sheet: open, a slab of sheet_ either
    /// side; Facing: open and consistently oriented, solid behind its triangles (pseudo-normal
    /// sign, none at the open boundary: outside there).
    enum class Mode { Pseudonormal, Parity, Sheet, Facing };
    struct Obstacle {
        sdk::Mesh mesh;  ///< welded
        std::unique_ptr<sdk::MeshDistance> distance;
        Mode mode = Mode::Pseudonormal;
        std::vector<Vec3> faceNormal, vertexNormal;
        std::vector<std::array<Vec3, 3>> edgeNormal;  ///< per triangle, edge k = (v_k, v_k+1)
        std::vector<char> boundaryVertex;              ///< on an edge of one triangle only
        std::vector<std::array<char, 3>> boundaryEdge; ///< per triangle, edge k in no other triangle
        std::vector<std::array<Vec3, 2>> boundarySegments;  ///< the boundary edges, mesh frame
        /// MeshDistance::Closest::triangle indexes its own (reordered) copy of the triangles:
        /// this maps it back to the mesh's triangle (-1 where the centroid probe was ambiguous).
        std::vector<int> triangleOf;
        /// Two-sided test: the vertices with a convex edge and the convex edges (all of them
        /// for Parity meshes, none for sheets), each with a tree in the obstacle's frame.
        std::vector<int> convexVertices;
        std::vector<std::array<int, 2>> convexEdges;
        std::vector<Vec3> convexVertexNormal, convexEdgeNormal;  ///< unit outward pseudo-normals
        BoxTree vertexTree, edgeTree;  ///< items index convexVertices / convexEdges
        sdk::Pose pose;
        Vec3 linearVelocity = Vec3::Zero(), angularVelocity = Vec3::Zero(), origin = Vec3::Zero();
        sdk::Aabb worldBox;
        /// Per point of the last detect(): where it was (obstacle frame) and a lower bound of its
        /// signed distance there (-1: none; inside points keep none).
        mutable std::vector<std::pair<Vec3, double>> seen;
    };
    /// `onBoundary` (optional): whether the closest point lies on the mesh's open boundary.
    double localSigned(const Obstacle& o, const Vec3& local, Vec3& normal, Vec3& closest, double maxDistance,
                       bool* onBoundary = nullptr) const;
    double reach(const Obstacle& o) const { return margin_ + (o.mode == Mode::Sheet ? sheet_ : 0.0); }
    /// detect() for points whose box is `box` (skips the obstacle when its reach box misses it).
    void detectIn(int i, std::span<const Vec3> x, const sdk::Aabb& box, std::vector<Hit>& hits) const;
    static int meshTriangle(const Obstacle& o, const Vec3& p, const sdk::MeshDistance::Closest& q);
    static void findConvexFeatures(Obstacle& o);
    /// Face, vertex and edge pseudo-normals and the boundary flags of o.mesh.
    static void computeNormals(Obstacle& o);
    /// Distance from a mesh-frame point to o's open boundary (inf when closed).
    static double boundaryDistance(const Obstacle& o, const Vec3& local);
    std::vector<std::unique_ptr<Obstacle>> obstacles_;
    double margin_ = 0;
    double sheet_ = 1e-3;
    double skin_ = 0;
};

/// The PBD point-triangle constraint of a SurfaceHit with an immovable obstacle point o:
/// C = n·(o - Σ b_i x_i) - target >= 0 for triangle `tri` with barycentric weights b and the
/// robot's outward normal n. When C < 0, moves each of the triangle's points by
/// Δx_i = w_i b_i C n / Σ_j w_j b_j² (w = 1 / mass), so that the triangle's point at b ends
/// `target` behind o along n. Returns -C (0 when it already held).
double pushTriangleOff(const MassSpringModel& m, std::span<Vec3> x, int tri, const std::array<double, 3>& bary,
                       const Vec3& normal, const Vec3& o, double target);

/// After the positions were projected: removes every contact point's velocity component into
/// its obstacle (relative to the obstacle's motion) and, with Coulomb friction coefficient `mu`,
/// reduces its tangential relative velocity by at most mu times the normal approach speed
/// (taken from `before`, the velocities before the projection, or from `v`, whichever is
/// larger). `contacts` should hold one entry per (point, obstacle).
void respondToContacts(const ObstacleSet& obstacles, std::span<const ObstacleSet::Contact> contacts,
                       std::span<const Vec3> x, std::span<Vec3> v, std::span<const Vec3> before, double mu);

}  // namespace protoplan::plugins::dynamics_mass_spring
