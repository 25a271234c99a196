#pragma once

// The hard constraints of a deformable (mass-spring) robot (SPEC §4), as constraint providers
// of this plugin: volume_preservation, surface_tension, material_limits and
// deformable_non_penetration. All are point level (ConstraintLevel::Point): the solver
// relaxes them in its inner loop, in study order, after the "mass_spring" dynamics integrated
// the points. They act on the robot's points in the RunState (state.robots[r].points / qd,
// see mass_spring_dynamics.h), not on the run's PointSystem (they register no points).
//
// Every projection moves points with inverse-mass weights (position-based dynamics), adds
// Δx / h to the velocity of every moved point (h = ConstraintContext::timeStep), then derives
// the body's pose (mass-weighted centroid, identity orientation) and velocities from the
// points exactly as the dynamics does (deriveBodyState()). Each constraint rebuilds the
// robot's MassSpringModel at create() time with buildDeformableRobot(), the function the
// dynamics uses, so both see the same points, masses, springs and hinges.
//
// Residuals (summed by the solver and compared with its tolerance):
//  - volume_preservation: max(0, |V - V0| - eps V0) / V0, dimensionless;
//  - surface_tension: sum over hinges of max(0, |theta - theta0| - angle_tolerance), rad;
//  - material_limits: sum over springs of max(0, |l - L| / L - stress_limit), dimensionless;
//  - deformable_non_penetration: sum of the depths of the points inside obstacles (and, two-sided,
//    of the obstacles' convex features inside the robot's surface), m.
// Each projection aims just inside its band, so a residual reaches exactly 0.

#include "mass_spring_constraints.h"
#include "mass_spring_robot.h"

#include "protoplan/constraint.h"
#include "protoplan/phase_timing.h"

#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <tuple>
#include <utility>

namespace protoplan::plugins::dynamics_mass_spring {

/// What the four share: the bound robot, its model and the bookkeeping of a projection.
class DeformableConstraint : public sdk::HardConstraint, public sdk::PhaseTiming {
public:
    DeformableConstraint(const sdk::SceneModel& scene, DeformableRobot robot);
    sdk::ConstraintLevel level() const override { return sdk::ConstraintLevel::Point; }
    /// "<type>(<robot name>)".
    std::string describe() const override;
    /// Non-empty when the run state does not hold this robot's points (another dynamics than
    /// "mass_spring", or a model that differs).
    std::string infeasibility(sdk::ConstraintContext& ctx) override;

    const MassSpringModel& model() const { return robot_.model; }
    int robot() const { return robot_.robot; }
    int body() const { return robot_.body; }

protected:
    /// The robot's points in ctx.state, or null when their count (or qd's) is not the model's.
    std::vector<Vec3>* points(sdk::ConstraintContext& ctx) const;
    /// Before moving points: remembers their positions and reads their velocities (qd).
    void beginProjection(const std::vector<Vec3>& x, const sdk::ConstraintContext& ctx);
    /// After: v += (x - before) / h for every point that moved (velocities alone when h <= 0);
    /// returns whether any moved.
    bool addCorrectionVelocities(const std::vector<Vec3>& x, const sdk::ConstraintContext& ctx);
    /// Writes the velocities to qd and derives the body state from points and velocities.
    void commit(sdk::ConstraintContext& ctx);

    const sdk::SceneModel& scene_;
    DeformableRobot robot_;
    std::vector<Vec3> before_, v_;
};

/// |V - V0| <= eps V0 (projectVolume()).
class VolumePreservation final : public DeformableConstraint {
public:
    VolumePreservation(const sdk::SceneModel& scene, DeformableRobot robot, double tolerance);
    std::string type() const override { return "volume_preservation"; }
    /// max(0, |V - V0| - eps V0) / V0.
    double residual(sdk::ConstraintContext& ctx) override;
    void project(sdk::ConstraintContext& ctx) override;
    std::vector<std::pair<std::string, double>> phaseSeconds() const override { return {{"projection", projection_}}; }
    double tolerance() const { return tolerance_; }

private:
    double tolerance_;
    double projection_ = 0;
};

/// Every surface hinge within angle_tolerance of its rest angle (projectBendingBand()).
class SurfaceTension final : public DeformableConstraint {
public:
    SurfaceTension(const sdk::SceneModel& scene, DeformableRobot robot, double stiffness, double angleTolerance);
    std::string type() const override { return "surface_tension"; }
    /// Sum over hinges of max(0, |theta - theta0| - angle_tolerance), rad.
    double residual(sdk::ConstraintContext& ctx) override;
    void project(sdk::ConstraintContext& ctx) override;
    std::vector<std::pair<std::string, double>> phaseSeconds() const override { return {{"projection", projection_}}; }

private:
    double stiffness_, angleTolerance_;
    double projection_ = 0;
};

/// No spring strained beyond stress_limit (projectMaterialLimits() on a copy of the model whose
/// springs all carry that limit).
class MaterialLimits final : public DeformableConstraint {
public:
    MaterialLimits(const sdk::SceneModel& scene, DeformableRobot robot, double stressLimit);
    std::string type() const override { return "material_limits"; }
    /// Sum over springs of max(0, |l - L| / L - stress_limit).
    double residual(sdk::ConstraintContext& ctx) override;
    void project(sdk::ConstraintContext& ctx) override;
    std::vector<std::pair<std::string, double>> phaseSeconds() const override { return {{"projection", projection_}}; }
    double stressLimit() const { return limit_; }

private:
    double limit_;
    double projection_ = 0;
};

struct DeformableNonPenetrationOptions {
    double contactMargin = 0;          ///< m: points are kept this far outside obstacles
    double friction = 0;               ///< Coulomb coefficient
    double sheetHalfThickness = 1e-3;  ///< m: half-thickness of open obstacle meshes
    /// Also keep the solid obstacles' convex vertices and edges out of the robot's surface
    /// (false: the robot's points alone, the behaviour before version 2 of this constraint).
    bool twoSided = true;
    /// m: projections aim this far beyond the margin, so that with margin 0 the surfaces end
    /// apart rather than touching (exact triangle tests count touching as a collision).
    double contactSkin = 1e-7;
};

/// The robot's points out of the solid obstacles of its body's collision pairs.
///
/// Detection: the run's collision world is the broad and mid phase. The robot body's mesh is
/// deformed to its points (updateVertices with vertex i = pose^-1 points[i], i < N_s, and
/// updateBody), the obstacles are placed at their poses in ctx.state, and collide() tests the
/// robot's pairs (no contacts computed). Only obstacles it reports colliding, and obstacles whose
/// box is within reach of the points' box (contact_margin > 0; open, sheet obstacles always,
/// with reach margin + sheet_half_thickness, since the backend sees a sheet without thickness),
/// get the exact tests (ObstacleSet: signed distance by pseudo-normal). An obstacle found in
/// contact by an evaluation in this step or the previous one (ctx.previous.step) gets the exact
/// tests without asking the backend: surfaces kept contact_skin apart are the backend's most
/// expensive case to prove separate, and the exact tests would follow anyway. Pairs still in
/// state.suspendedPairs (an allowed initial contact) are skipped.
///
/// Two-sided (two_sided, default): besides the robot's points, the solid obstacles' convex
/// features must stay out of the robot's deformed closed surface (RobotSurface, refitted to the
/// points at each evaluation; ObstacleSet::detectSurface()): every convex obstacle vertex in the
/// robot's box (+ margin) that is inside the surface or within the margin of it, and every convex
/// obstacle edge crossing the surface with both ends outside (at the deepest point found on it),
/// is an obstacle point o with the obstacle's outward pseudo-normal m there. project() pushes
/// the robot face that the line through o along m meets (q, barycentric b) along m by the PBD
/// point-triangle constraint (pushTriangleOff(): Δx_i = w_i b_i C (-m) / Σ w_j b_j²,
/// C = -m·(o - q) - margin - skin < 0) until o is margin + skin outside it: the robot gives way
/// in the direction the point contacts push too, so the two kinds never fight.
///
/// Response (project): every point inside an obstacle (or within the margin) moves to the
/// closest surface point + margin + skin along the outward normal; its velocity gets Δx / h,
/// then loses its approach velocity relative to the obstacle (the obstacle's velocity from
/// ctx.state) and, with friction mu, tangential relative velocity up to mu times the approach
/// speed (respondToContacts()); the points of a pushed face get the same treatment along m (one
/// response per (point, obstacle): its own contact first, else the push where it weighed most).
/// One sdk::Contact per (point, obstacle) and per (obstacle feature, obstacle) of the step goes
/// to state.contacts (point contacts first): bodyA < bodyB (the collision pair's order), normal
/// from A to B, point = the projected point (for a feature: the robot's surface point at b),
/// depth = how far inside it was.
///
/// residual() remembers its evaluation: a second call (or a project()) on unchanged points and
/// obstacle poses reuses it instead of querying the backend again.
///
/// Needs a backend with capabilities().deformable; infeasibility() says so otherwise (residual()
/// then falls back to box culling alone, so that it still measures correctly). A deformable
/// backend without containment detection or with Approximate accuracy could miss a point inside
/// an obstacle: then too the boxes alone cull (correct, slower), and the backend is not asked.
class DeformableNonPenetration final : public DeformableConstraint {
public:
    DeformableNonPenetration(const sdk::SceneModel& scene, DeformableRobot robot, const DeformableNonPenetrationOptions& o,
                             ObstacleSet obstacles, std::vector<int> obstacleBodies);
    std::string type() const override { return "deformable_non_penetration"; }
    /// Sum over the points inside an obstacle of their depth, plus (two-sided) the depths of the
    /// obstacle features inside the robot's surface, m.
    double residual(sdk::ConstraintContext& ctx) override;
    void project(sdk::ConstraintContext& ctx) override;
    std::string infeasibility(sdk::ConstraintContext& ctx) override;
    /// "detection": time in the collision world's update and collide calls; "response": the
    /// exact tests (points and, two-sided, obstacle features) and the projection.
    std::vector<std::pair<std::string, double>> phaseSeconds() const override {
        return {{"detection", detection_}, {"response", response_}};
    }

    /// Body index of each obstacle (in ObstacleSet order).
    const std::vector<int>& obstacleBodies() const { return obstacleBodies_; }
    const ObstacleSet& obstacles() const { return obstacles_; }
    const DeformableNonPenetrationOptions& options() const { return o_; }
    /// Evaluations that queried the collision world / that were answered from the last one.
    std::int64_t evaluations() const { return evaluations_; }
    std::int64_t reused() const { return reused_; }

private:
    struct Evaluation {
        bool valid = false;
        std::vector<Vec3> x;
        std::vector<sdk::Pose> poses;  ///< of the obstacles
        std::vector<char> active;      ///< per obstacle: not suspended
        std::vector<int> candidates;   ///< obstacles given the exact test
        std::vector<std::vector<ObstacleSet::Hit>> hits;  ///< per candidate
        std::vector<std::vector<ObstacleSet::SurfaceHit>> surface;  ///< per candidate (two-sided)
        double residual = 0;
    };
    /// A pushed robot triangle: obstacle feature, obstacle, the triangle and where on it.
    struct SurfaceContact {
        int feature = -1, obstacle = -1, triangle = -1;
        std::array<double, 3> bary{1, 0, 0};
        Vec3 normal = Vec3::UnitZ();  ///< world, the direction the robot was pushed (-n)
        double depth = 0;
    };
    bool twoSided(int obstacle) const { return o_.twoSided && obstacles_.isSolid(obstacle); }
    void detectSurface(int obstacle, const std::vector<Vec3>& x, std::vector<ObstacleSet::SurfaceHit>& out);
    /// Poses and velocities of the obstacles from ctx.state; which are not suspended.
    void placeObstacles(const sdk::ConstraintContext& ctx);
    const Evaluation& evaluate(sdk::ConstraintContext& ctx, const std::vector<Vec3>& x);
    void findCandidates(sdk::ConstraintContext& ctx, const std::vector<Vec3>& x, std::vector<int>& out);
    void publishContacts(sdk::ConstraintContext& ctx, const std::vector<Vec3>& x);

    DeformableNonPenetrationOptions o_;
    ObstacleSet obstacles_;
    std::vector<int> obstacleBodies_;
    std::vector<sdk::Pose> poses_;
    std::vector<char> active_;
    /// Per obstacle: the step (ctx.previous.step) of the last evaluation that found it in
    /// contact, or kNever.
    static constexpr std::int64_t kNever = std::numeric_limits<std::int64_t>::min();
    std::vector<std::int64_t> lastContact_;
    Evaluation eval_;
    std::vector<Vec3> vertices_, vEntry_;
    std::vector<ObstacleSet::Hit> hits_;
    std::vector<ObstacleSet::Contact> contacts_, responses_;
    RobotSurface surface_;
    bool surfaceCurrent_ = false;  ///< surface_ holds the points detectSurface() was last given
    ObstacleSet::SurfaceScratch scratch_;
    std::vector<ObstacleSet::SurfaceHit> surfaceHits_;
    std::vector<SurfaceContact> surfaceContacts_;
    sdk::CollisionRequest request_;
    sdk::CollisionResult result_;
    /// This step's contacts, per (0, point, obstacle) and (1, obstacle feature, obstacle), and
    /// the block of them last written.
    std::pair<std::int64_t, double> contactStep_{-1, -1.0};
    std::map<std::tuple<int, int, int>, sdk::Contact> stepContacts_;
    std::vector<sdk::Contact> written_;
    double detection_ = 0, response_ = 0;
    std::int64_t evaluations_ = 0, reused_ = 0;
};

// ---- providers ------------------------------------------------------------------------------

class VolumePreservationProvider final : public sdk::ConstraintProvider {
public:
    sdk::ProviderInfo info() const override;
    bool hard() const override { return true; }
    std::unique_ptr<sdk::Constraint> create(const sdk::SceneModel& model, const sdk::ParamValues& params,
                                            sdk::Diagnostics& diag) const override;
};

class SurfaceTensionProvider final : public sdk::ConstraintProvider {
public:
    sdk::ProviderInfo info() const override;
    bool hard() const override { return true; }
    std::unique_ptr<sdk::Constraint> create(const sdk::SceneModel& model, const sdk::ParamValues& params,
                                            sdk::Diagnostics& diag) const override;
};

class MaterialLimitsProvider final : public sdk::ConstraintProvider {
public:
    sdk::ProviderInfo info() const override;
    bool hard() const override { return true; }
    std::unique_ptr<sdk::Constraint> create(const sdk::SceneModel& model, const sdk::ParamValues& params,
                                            sdk::Diagnostics& diag) const override;
};

class DeformableNonPenetrationProvider final : public sdk::ConstraintProvider {
public:
    sdk::ProviderInfo info() const override;
    bool hard() const override { return true; }
    std::unique_ptr<sdk::Constraint> create(const sdk::SceneModel& model, const sdk::ParamValues& params,
                                            sdk::Diagnostics& diag) const override;
};

/// The deformable robot named by params "robot", with its model; errors at "/robot" (no such
/// robot, not of type deformable, a model that cannot be built), each starting with `type`.
std::optional<DeformableRobot> bindDeformableRobot(const sdk::SceneModel& model, const sdk::ParamValues& params,
                                                   const std::string& type, sdk::Diagnostics& diag);

}  // namespace protoplan::plugins::dynamics_mass_spring
