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

/// Per-run solver. Not thread-safe.
class Solver {
public:
    virtual ~Solver();
    virtual SolverResult relax(SolverContext& ctx) = 0;
};

class SolverProvider : public Provider {
public:
    ProviderKind kind() const final { return ProviderKind::Solver; }
    virtual std::unique_ptr<Solver> create(const SceneModel& model, const ParamValues& params,
                                           Diagnostics& diag) const = 0;
};

}  // namespace protoplan::sdk
