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
///
/// Lifetime and threads: the host creates one object per entry and run (after the dynamics,
/// collision world, solver and sampler), keeps it for the run and calls it from the loop's
/// thread only; a constraint object is not thread-safe and may keep scratch between calls.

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
    const SceneModel& model;    ///< the run's model
    const RunState& state;      ///< the state to evaluate at (an integrator's intermediate one)
    CollisionWorld& collision;  ///< the run's world, placed at `state`'s poses
};

/// What a hard constraint sees during relaxation: the state at the start of the step
/// (`previous`, which satisfied every hard constraint as far as the last relaxation got) and the
/// tentative state it corrects.
/// The collision world's poses are unspecified on entry; a constraint updates what it queries.
/// `points` is the run's point system (never null; empty when no constraint uses points).
struct ConstraintContext {
    const SceneModel& model;    ///< the run's model
    const RunState& previous;   ///< the state at the start of the step (read only)
    RunState& state;            ///< the tentative state at the end of the step, corrected in place
    CollisionWorld& collision;  ///< the run's world; place what you query
    double timeStep;            ///< h of the step, s (> 0; Solver::relax() checks it)
    PointSystem* points;        ///< the run's point system, owned by the host
};

/// Base of every constraint object. Destroyed by the host at the end of the run.
class Constraint {
public:
    virtual ~Constraint();
    /// The provider name, e.g. "goal_attraction".
    virtual std::string type() const = 0;
    /// One line for logs: type and what it binds ("goal_attraction(peg)"). Also the label of
    /// its PhaseTiming phases and the start of a solver's Infeasible detail.
    virtual std::string describe() const { return type(); }
};

/// A penalty force. The host's ForceField sums addForces() of every soft constraint each time
/// the dynamics evaluates the forces (twice per step for the midpoint rule), so computeForces()
/// sees intermediate states and must not assume one call per step.
class SoftConstraint : public Constraint {
public:
    /// `priority` scales every force (the providers declare it in [0, 1]; not checked here).
    explicit SoftConstraint(double priority) : priority_(priority) {}
    /// The scale given at construction.
    double priority() const { return priority_; }
    /// Adds this constraint's forces, scaled by priority(), to `wrenches` (one per body, world
    /// frame: force at the centre of mass, N; torque about it, N m): computeForces() into zeroed
    /// scratch of the same size, then the scaled sum. Called by the host's force field.
    void addForces(const ForceContext& ctx, std::span<Wrench> wrenches);

protected:
    /// Adds the unscaled forces to `wrenches` (zeroed scratch, one per body of the model, world
    /// frame as in addForces()). Obstacles are kinematic: a force on one moves nothing.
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

/// A residual and a projection, relaxed by the run's Solver after every dynamics step (and
/// asked nothing else by the host).
class HardConstraint : public Constraint {
public:
    /// Where it sits in the relaxation (constant for the object's life).
    virtual ConstraintLevel level() const = 0;
    /// How far the tentative state violates the constraint (0 = satisfied). Dimensionless or
    /// in metres as the type documents; the solver compares the sum against its tolerance.
    virtual double residual(ConstraintContext& ctx) = 0;
    /// One projection: modifies ctx.state to reduce the residual. Contacts it resolves are
    /// appended to ctx.state.contacts.
    virtual void project(ConstraintContext& ctx) = 0;
    /// Point-level constraints: called once before the run to add the points they act on to
    /// the run's point system (and remember their indices). The host calls it for every hard
    /// constraint, point or body level, after the start check; the default adds nothing.
    virtual void registerPoints(PointSystem& points) { (void)points; }
    /// Non-empty when the constraint knows it cannot be satisfied from this state (say why);
    /// the solver then reports Infeasible. The gauss_seidel solver asks it of every hard
    /// constraint before each outer iteration. The default: never infeasible.
    virtual std::string infeasibility(ConstraintContext& ctx) {
        (void)ctx;
        return {};
    }
};

/// One constraint type ("goal_attraction"). Created once per process; const and thread-safe.
class ConstraintProvider : public Provider {
public:
    ProviderKind kind() const final { return ProviderKind::Constraint; }  ///< Constraint
    /// True when this type is hard (residual + projection), false when soft (forces). The host
    /// does not call it in SDK 3.0: it goes by the class of the object create() returns (a
    /// SoftConstraint or a HardConstraint; anything else is an error at the entry).
    virtual bool hard() const = 0;
    /// Creates the constraint for one study entry (params already validated against info();
    /// the entry's "type" key is the host's and not in `params`). Called once per entry and
    /// run (`run`, `validate`, each sampler compared). Problems with the model go to `diag`,
    /// at pointers within the entry; returns null then.
    virtual std::unique_ptr<Constraint> create(const SceneModel& model, const ParamValues& params,
                                               Diagnostics& diag) const = 0;
};

}  // namespace protoplan::sdk
