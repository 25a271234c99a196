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

enum class SolverStatus { Converged, IterationCap, Infeasible };

/// "converged", "iteration_cap", "infeasible".
const char* statusName(SolverStatus status);

struct SolverResult {
    SolverStatus status = SolverStatus::Converged;
    double residual = 0;  ///< sum of hard residuals after relaxation
    int iterations = 0;   ///< outer relaxation iterations used
    int innerSweeps = 0;  ///< point-constraint sweeps, over all outer iterations
    std::string detail;   ///< for Infeasible: which constraint and why
};

/// The relaxation's inputs. With point-level constraints the solver places the points from
/// the bodies (constraints.points->placeFromBodies), relaxes them together with the rigid
/// structures (projectStructures), and reads the bodies back (updateBodies).
struct SolverContext {
    ConstraintContext constraints;               ///< model, previous and tentative state, points
    std::span<HardConstraint* const> hard;       ///< the run's hard constraints
};

/// Per-run solver. Not thread-safe; one per run, called by the host's loop only.
///
/// relax() is non-virtual: it checks the context against the model (states sized to it, a
/// positive time step, a point system), calls doRelax(), and checks the result (a finite,
/// non-negative residual; a reason for Infeasible), reporting a broken contract as
/// std::logic_error.
class Solver {
public:
    virtual ~Solver();
    /// Relaxes the hard constraints of `ctx.constraints.state` (the tentative state after the
    /// dynamics step) so that they hold at the end of the step, within the solver's budget.
    SolverResult relax(SolverContext& ctx);

protected:
    virtual SolverResult doRelax(SolverContext& ctx) = 0;
};

class SolverProvider : public Provider {
public:
    ProviderKind kind() const final { return ProviderKind::Solver; }
    /// Creates the solver for `model` (which must outlive it) with validated `params`;
    /// problems go to `diag`, null then.
    virtual std::unique_ptr<Solver> create(const SceneModel& model, const ParamValues& params,
                                           Diagnostics& diag) const = 0;
};

}  // namespace protoplan::sdk
