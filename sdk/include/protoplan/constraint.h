#pragma once

/// @file
/// Constraint kind. A constraint type ("goal_attraction", "non_penetration", ...) is a
/// provider; each entry of a study's "constraints" list becomes one Constraint object for the
/// run. Constraints are either
///  - soft: penalty forces on robot bodies, scaled by a priority in [0, 1], summed by the host
///    into the ForceField the dynamics integrates; or
///  - hard: a residual that must be (near) zero at the end of every step and a projection
///    that reduces it, applied by the solver (Gauss-Seidel relaxation, SPEC §1).
/// The standard set ships as the constraints_standard plugin; users add their own the same way.

#include "protoplan/collision.h"
#include "protoplan/geometry.h"
#include "protoplan/plugin.h"
#include "protoplan/point_system.h"
#include "protoplan/run_state.h"
#include "protoplan/scene_model.h"

#include <memory>
#include <span>
#include <string>
#include <vector>

namespace protoplan::sdk {

/// What a soft constraint sees when computing forces at a (possibly intermediate) state.
/// The collision world has already been updated to `state`'s poses.
struct ForceContext {
    const SceneModel& model;
    const RunState& state;
    CollisionWorld& collision;
};

/// What a hard constraint sees during relaxation: the state at the start of the step
/// (`previous`, which satisfied every hard constraint) and the tentative state it corrects.
/// The collision world's poses are unspecified on entry; a constraint updates what it queries.
/// `points` is the run's point system (never null; empty when no constraint uses points).
struct ConstraintContext {
    const SceneModel& model;
    const RunState& previous;
    RunState& state;
    CollisionWorld& collision;
    double timeStep;
    PointSystem* points;
};

class Constraint {
public:
    virtual ~Constraint();
    /// The provider name, e.g. "goal_attraction".
    virtual std::string type() const = 0;
    /// One line for logs: type and what it binds ("goal_attraction(peg)").
    virtual std::string describe() const { return type(); }
};

class SoftConstraint : public Constraint {
public:
    explicit SoftConstraint(double priority) : priority_(priority) {}
    double priority() const { return priority_; }
    /// Adds this constraint's forces, scaled by priority(), to `wrenches` (one per body).
    void addForces(const ForceContext& ctx, std::span<Wrench> wrenches);

protected:
    /// Adds the unscaled forces to `wrenches` (zeroed scratch, one per body).
    virtual void computeForces(const ForceContext& ctx, std::span<Wrench> wrenches) = 0;

private:
    double priority_;
    std::vector<Wrench> scratch_;
};

/// Where a hard constraint sits in the relaxation loop of SPEC §1 (Algorithm 5.1): point
/// constraints move points of the PointSystem and are relaxed in the inner loop; then body poses
/// are read back from their rigid structures; then body-level constraints (non-penetration)
/// move bodies.
enum class ConstraintLevel { Point, Body };

class HardConstraint : public Constraint {
public:
    virtual ConstraintLevel level() const = 0;
    /// How far the tentative state violates the constraint (0 = satisfied). Dimensionless or
    /// in metres as the type documents; the solver compares the sum against its tolerance.
    virtual double residual(ConstraintContext& ctx) = 0;
    /// One projection: modifies ctx.state to reduce the residual. Contacts it resolves are
    /// appended to ctx.state.contacts.
    virtual void project(ConstraintContext& ctx) = 0;
    /// Point-level constraints: called once before the run to add the points they act on to
    /// the run's point system (and remember their indices).
    virtual void registerPoints(PointSystem& points) { (void)points; }
    /// Non-empty when the constraint knows it cannot be satisfied from this state (say why);
    /// the solver then reports Infeasible.
    virtual std::string infeasibility(ConstraintContext& ctx) {
        (void)ctx;
        return {};
    }
};

class ConstraintProvider : public Provider {
public:
    ProviderKind kind() const final { return ProviderKind::Constraint; }
    /// True when this type is hard (residual + projection), false when soft (forces).
    virtual bool hard() const = 0;
    /// Creates the constraint for one study entry (params already validated against info();
    /// the entry's "type" key is the host's and not in `params`).
    virtual std::unique_ptr<Constraint> create(const SceneModel& model, const ParamValues& params,
                                               Diagnostics& diag) const = 0;
};

}  // namespace protoplan::sdk
