#pragma once

// Position-level constraints of a mass-spring robot (SPEC §4), written as plain functions on the
// point positions so that they can later become constraint plugins. Each moves points with
// inverse-mass weights (w_i = 1 / m_i), as position-based dynamics does (Müller et al. 2007);
// the simulator turns the corrections into velocities.
//
//  - volume preservation: |V - V0| <= eps V0 (the PBD volume constraint on the surface points,
//    moving them along their area-weighted vertex normals, the gradient of V);
//  - surface tension: the dihedral angle of every surface hinge towards its rest angle (PBD
//    bending constraint, angle gradients of Bridson, Marino & Fedkiw 2003);
//  - material limits: every spring's stress (strain) at most its threshold;
//  - non-penetration: points out of obstacle meshes (ObstacleSet), then no approach velocity.

#include "mass_spring_model.h"

#include "protoplan/mesh_query.h"

#include <memory>
#include <span>
#include <vector>

namespace protoplan::plugins::dynamics_mass_spring {

/// d(dihedralAngle)/dx for the hinge's four points (a, b, c, d), written to g[0..3].
void dihedralGradient(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, std::array<Vec3, 4>& g);

/// Projects the surface points so that |V - V0| <= eps V0 (V0 = model.restVolume, eps >= 0):
/// Newton steps on C = V - (nearest bound), at most `iterations`. Returns |V - V0| / V0 after.
double projectVolume(const MassSpringModel& m, std::span<Vec3> x, double eps, int iterations = 8);

/// One sweep of the bending (surface tension) constraints: each hinge angle moves the fraction
/// `stiffness` in [0, 1] of the way back to its rest angle. Returns the largest |angle - rest|
/// (rad) seen before the corrections.
double projectBending(const MassSpringModel& m, std::span<Vec3> x, double stiffness);

/// Gauss-Seidel sweeps over the springs with a stress limit, moving each spring beyond its limit
/// back to a length just inside it (L (1 +- 0.999 limit)), until no spring is beyond its limit or
/// `maxSweeps` sweeps ran. Returns maxStressRatio() after (<= 1 when satisfied).
double projectMaterialLimits(const MassSpringModel& m, std::span<Vec3> x, int maxSweeps = 50);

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

    /// Adds an obstacle (mesh in its own frame); returns its index. `closed` asks for the solid
    /// treatment; a mesh that is not a closed manifold after welding is treated as a sheet.
    int add(const sdk::Mesh& mesh, const sdk::Pose& pose, bool closed = true);
    std::size_t size() const { return obstacles_.size(); }
    bool isSolid(int i) const { return obstacles_[i]->mode != Mode::Sheet; }
    /// Pose and velocity (of the mesh-frame point `velocityOrigin`, angular velocity about it).
    void setPose(int i, const sdk::Pose& pose, const Vec3& linearVelocity = Vec3::Zero(),
                 const Vec3& angularVelocity = Vec3::Zero(), const Vec3& velocityOrigin = Vec3::Zero());

    void setMargin(double m) { margin_ = m; }
    double margin() const { return margin_; }
    void setSheetHalfThickness(double t) { sheet_ = t; }

    /// Signed distance of a world point to obstacle i (negative inside), looking no farther
    /// than `maxDistance` (returns +inf beyond). `normal` (world, outward at the closest point)
    /// and `closest` (world) are filled when finite.
    double signedDistance(int i, const Vec3& p, Vec3* normal = nullptr, Vec3* closest = nullptr,
                          double maxDistance = std::numeric_limits<double>::infinity()) const;

    /// Moves every point that is inside an obstacle (or within the margin of it) to the
    /// obstacle's surface plus the margin along the outward normal; appends what it did to
    /// `contacts` (if given). Returns the largest depth found (0 when none).
    double project(std::span<Vec3> x, std::vector<Contact>* contacts = nullptr) const;
    /// Largest depth of any point inside any obstacle (no margin, no changes), m.
    double penetration(std::span<const Vec3> x) const;
    /// Velocity of obstacle i's material at world point p.
    Vec3 velocityAt(int i, const Vec3& p) const;

private:
    /// Pseudonormal: closed 2-manifold after welding; Parity: closed only with T-junctions
    /// (sdk::isClosed), inside-ness by sdk::containsPoint; Sheet: open, two-sided.
    enum class Mode { Pseudonormal, Parity, Sheet };
    struct Obstacle {
        sdk::Mesh mesh;  ///< welded
        std::unique_ptr<sdk::MeshDistance> distance;
        Mode mode = Mode::Pseudonormal;
        std::vector<Vec3> faceNormal, vertexNormal;
        std::vector<std::array<Vec3, 3>> edgeNormal;  ///< per triangle, edge k = (v_k, v_k+1)
        /// MeshDistance::Closest::triangle indexes its own (reordered) copy of the triangles:
        /// this maps it back to the mesh's triangle (-1 where the centroid probe was ambiguous).
        std::vector<int> triangleOf;
        sdk::Pose pose;
        Vec3 linearVelocity = Vec3::Zero(), angularVelocity = Vec3::Zero(), origin = Vec3::Zero();
        sdk::Aabb worldBox;
    };
    double localSigned(const Obstacle& o, const Vec3& local, Vec3& normal, Vec3& closest, double maxDistance) const;
    static int meshTriangle(const Obstacle& o, const Vec3& p, const sdk::MeshDistance::Closest& q);
    std::vector<std::unique_ptr<Obstacle>> obstacles_;
    double margin_ = 0;
    double sheet_ = 1e-3;
};

/// After the positions were projected: removes every contact point's velocity component into
/// its obstacle (relative to the obstacle's motion) and, with Coulomb friction coefficient `mu`,
/// reduces its tangential relative velocity by at most mu times the normal approach speed
/// (taken from `before`, the velocities before the projection, or from `v`, whichever is
/// larger). `contacts` should hold one entry per (point, obstacle).
void respondToContacts(const ObstacleSet& obstacles, std::span<const ObstacleSet::Contact> contacts,
                       std::span<const Vec3> x, std::span<Vec3> v, std::span<const Vec3> before, double mu);

}  // namespace protoplan::plugins::dynamics_mass_spring
