#pragma once

/// @file
/// Solver kind: relaxes the hard constraints of a tentative state within a budget, so that
/// they hold at the end of every step. Outcomes are status values (shaped after OMPL's
/// PlannerStatus): Converged, IterationCap (the step proceeds with small, reported
/// violations) or Infeasible (the state cannot be repaired, e.g. it started in collision).

#include "protoplan/constraint.h"
#include "protoplan/plugin.h"

#include <memory>
#include <span>
#include <string>

namespace protoplan::sdk {

/// Converged: the summed residual is within the solver's tolerance. IterationCap: the budget
/// ran out first; the host goes on, counts the step and ends the run ("non-convergent
/// constraints") after 200 capped steps in a row. Infeasible: a constraint said it cannot be
/// satisfied (HardConstraint::infeasibility()); the run fails (or backtracks) at that step.
enum class SolverStatus { Converged, IterationCap, Infeasible };

/// "converged", "iteration_cap", "infeasible" ("?" for a value outside the enum).
const char* statusName(SolverStatus status);

/// What one relaxation did. relax() checks it (see Solver).
struct SolverResult {
    SolverStatus status = SolverStatus::Converged;  ///< how the relaxation ended
    double residual = 0;  ///< sum of hard residuals after relaxation
    int iterations = 0;   ///< outer relaxation iterations used
    int innerSweeps = 0;  ///< point-constraint sweeps, over all outer iterations
    std::string detail;   ///< for Infeasible: which constraint and why
};

/// The relaxation's inputs. With point-level constraints the solver places the points from
/// the bodies (constraints.points->placeFromBodies), relaxes them together with the rigid
/// structures (projectStructures), and reads the bodies back (updateBodies).
/// Built once by the host for the run and passed to every relax() call.
struct SolverContext {
    ConstraintContext constraints;               ///< model, previous and tentative state, points
    std::span<HardConstraint* const> hard;       ///< the run's hard constraints (borrowed), study order
};

/// Per-run solver. Not thread-safe; one per run, called by the host's loop only.
///
/// relax() is non-virtual: it checks the context against the model (states sized to it, a
/// positive time step, a point system), calls doRelax(), and checks the result (a finite,
/// non-negative residual; non-negative counts; a reason for Infeasible), reporting a broken
/// contract as std::logic_error whose message names the check ("Solver::relax: ...").
class Solver {
public:
    virtual ~Solver();
    /// Relaxes the hard constraints of `ctx.constraints.state` (the tentative state after the
    /// dynamics step) so that they hold at the end of the step, within the solver's budget.
    /// Called once per step by the host, after the dynamics step and the obstacles' update to
    /// the new time.
    SolverResult relax(SolverContext& ctx);

protected:
    /// Implements relax(): correct ctx.constraints.state through the hard constraints'
    /// project() (and the point system's sweeps and read-back), never touching `previous`.
    /// The collision world's poses are unspecified on entry (as for every hard constraint).
    virtual SolverResult doRelax(SolverContext& ctx) = 0;
};

/// A solver ("gauss_seidel"). Created once per process; const and thread-safe.
class SolverProvider : public Provider {
public:
    ProviderKind kind() const final { return ProviderKind::Solver; }  ///< Solver
    /// Creates the solver for `model` (which must outlive it) with validated `params`;
    /// problems go to `diag`, null then.
    virtual std::unique_ptr<Solver> create(const SceneModel& model, const ParamValues& params,
                                           Diagnostics& diag) const = 0;
};

}  // namespace protoplan::sdk
