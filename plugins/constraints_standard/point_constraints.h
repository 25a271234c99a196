#pragma once

// Point-level hard constraints of SPEC §1 (Garber & Lin §4.2.2-4.2.4), on the run's point
// system:
//   point_distance      two points (world- or body-fixed) at a distance d; residual
//                       |(|p1 - p2|) - d|; each point moves half the error along their line.
//   point_planar_angle  the angle from (p1 - o) to (p2 - o) about an axis, both projected on
//                       the plane normal to it, stays in [min, max]; p1 turns by +delta/2 and p2
//                       by -delta/2 about the axis through o.
//   joints              every joint of the scene built from those: ball = coincident points;
//                       revolute = two ball joints on the axis plus the redundant distance
//                       between their centres, limits as a planar angle; fixed = three;
//                       prismatic = two child points on the parent's axis line, a planar
//                       angle held at 0 against turning about it, limits as a range along it.

#include "protoplan/constraint.h"
#include "protoplan/residual_explanation.h"

#include <optional>

namespace protoplan::plugins::constraints_standard {

/// A point of a constraint before registration: fixed in the world or in a body's mesh frame.
struct PointSpec {
    int body = -1;
    sdk::Vec3 point = sdk::Vec3::Zero();
};

/// Reads {"body": <name> | "world", "point": [x, y, z]} at `pointer`; problems go to `diag`.
std::optional<PointSpec> readPointSpec(const sdk::SceneModel& model, const nlohmann::json& j,
                                       const std::string& pointer, sdk::Diagnostics& diag);

/// Angle from u1 to u2 about `axis` (rad, in (-pi, pi]), after projecting both on the plane
/// normal to the axis; 0 when either projection vanishes.
double planarAngle(const sdk::Vec3& u1, const sdk::Vec3& u2, const sdk::Vec3& axis);

/// The shared pieces: distance pairs and planar angles over registered point indices.
class PointConstraintSet {
public:
    void addDistance(int a, int b, double d) { distances_.push_back({a, b, d}); }
    /// Angle of p2 relative to p1 about the axis axisA -> axisB through `origin`, plus `offset`
    /// (wrapped to (-pi, pi]), within [lo, hi]; outside, it is turned to the nearer limit.
    void addAngle(int p1, int p2, int origin, int axisA, int axisB, double lo, double hi, double offset = 0) {
        angles_.push_back({p1, p2, origin, axisA, axisB, lo, hi, offset});
    }
    /// Point q on the line through a and b.
    void addOnLine(int q, int a, int b) { lines_.push_back({q, a, b}); }
    double residual(const sdk::PointSystem& ps) const;
    /// The residual's parts in their units: metres of distance and line error, radians of angle.
    std::string explain(const sdk::PointSystem& ps) const;
    void project(sdk::PointSystem& ps) const;
    std::size_t size() const { return distances_.size() + angles_.size() + lines_.size(); }

private:
    struct Distance {
        int a, b;
        double d;
    };
    struct Angle {
        int p1, p2, origin, axisA, axisB;
        double lo, hi, offset;
    };
    struct OnLine {
        int q, a, b;
    };
    static double angleOf(const sdk::PointSystem& ps, const Angle& a);
    /// Signed turn that brings the angle back to its nearer limit (0 inside).
    static double angleExcess(const sdk::PointSystem& ps, const Angle& a);
    std::vector<Distance> distances_;
    std::vector<Angle> angles_;
    std::vector<OnLine> lines_;
};

class PointDistance final : public sdk::HardConstraint, public sdk::ResidualExplanation {
public:
    PointDistance(PointSpec a, PointSpec b, double d) : a_(a), b_(b), d_(d) {}
    std::string type() const override { return "point_distance"; }
    sdk::ConstraintLevel level() const override { return sdk::ConstraintLevel::Point; }
    void registerPoints(sdk::PointSystem& ps) override;
    double residual(sdk::ConstraintContext& ctx) override { return set_.residual(*ctx.points); }
    std::string explainResidual(sdk::ConstraintContext& ctx) override { return set_.explain(*ctx.points); }
    void project(sdk::ConstraintContext& ctx) override { set_.project(*ctx.points); }

private:
    PointSpec a_, b_;
    double d_;
    PointConstraintSet set_;
};

class PointPlanarAngle final : public sdk::HardConstraint, public sdk::ResidualExplanation {
public:
    PointPlanarAngle(PointSpec p1, PointSpec p2, PointSpec origin, PointSpec axisTo, double lo, double hi)
        : p1_(p1), p2_(p2), origin_(origin), axisTo_(axisTo), lo_(lo), hi_(hi) {}
    std::string type() const override { return "point_planar_angle"; }
    sdk::ConstraintLevel level() const override { return sdk::ConstraintLevel::Point; }
    void registerPoints(sdk::PointSystem& ps) override;
    double residual(sdk::ConstraintContext& ctx) override { return set_.residual(*ctx.points); }
    std::string explainResidual(sdk::ConstraintContext& ctx) override { return set_.explain(*ctx.points); }
    void project(sdk::ConstraintContext& ctx) override { set_.project(*ctx.points); }

private:
    PointSpec p1_, p2_, origin_, axisTo_;
    double lo_, hi_;
    PointConstraintSet set_;
};

class Joints final : public sdk::HardConstraint, public sdk::ResidualExplanation {
public:
    Joints(const sdk::SceneModel& model, double span) : model_(model), span_(span) {}
    std::string type() const override { return "joints"; }
    std::string describe() const override;
    sdk::ConstraintLevel level() const override { return sdk::ConstraintLevel::Point; }
    void registerPoints(sdk::PointSystem& ps) override;
    double residual(sdk::ConstraintContext& ctx) override { return set_.residual(*ctx.points); }
    std::string explainResidual(sdk::ConstraintContext& ctx) override { return set_.explain(*ctx.points); }
    void project(sdk::ConstraintContext& ctx) override { set_.project(*ctx.points); }

private:
    const sdk::SceneModel& model_;
    double span_;
    PointConstraintSet set_;
};

class PointDistanceProvider final : public sdk::ConstraintProvider {
public:
    sdk::ProviderInfo info() const override;
    bool hard() const override { return true; }
    std::unique_ptr<sdk::Constraint> create(const sdk::SceneModel& model, const sdk::ParamValues& params,
                                            sdk::Diagnostics& diag) const override;
};

class PointPlanarAngleProvider final : public sdk::ConstraintProvider {
public:
    sdk::ProviderInfo info() const override;
    bool hard() const override { return true; }
    std::unique_ptr<sdk::Constraint> create(const sdk::SceneModel& model, const sdk::ParamValues& params,
                                            sdk::Diagnostics& diag) const override;
};

class JointsProvider final : public sdk::ConstraintProvider {
public:
    sdk::ProviderInfo info() const override;
    bool hard() const override { return true; }
    std::unique_ptr<sdk::Constraint> create(const sdk::SceneModel& model, const sdk::ParamValues& params,
                                            sdk::Diagnostics& diag) const override;
};

}  // namespace protoplan::plugins::constraints_standard
