// Out-of-line destructors and small helpers of the SDK interfaces, so that their vtables and
// type information live in libprotoplan_sdk (one copy shared by host and plugins).
#include "protoplan/collision.h"
#include "protoplan/constraint.h"
#include "protoplan/dynamics.h"
#include "protoplan/importer.h"
#include "protoplan/phase_timing.h"
#include "protoplan/plan_figures.h"
#include "protoplan/plugin.h"
#include "protoplan/residual_explanation.h"
#include "protoplan/sampler.h"
#include "protoplan/step_values.h"
#include "protoplan/solver.h"

#include <algorithm>

namespace protoplan::sdk {

Provider::~Provider() = default;
PluginFactory::~PluginFactory() = default;
Importer::~Importer() = default;
Dynamics::~Dynamics() = default;
Solver::~Solver() = default;
Sampler::~Sampler() = default;
Constraint::~Constraint() = default;
PhaseTiming::~PhaseTiming() = default;
StepValues::~StepValues() = default;
PlanFigures::~PlanFigures() = default;
ResidualExplanation::~ResidualExplanation() = default;

const char* kindName(ProviderKind kind) {
    switch (kind) {
        case ProviderKind::Importer: return "importer";
        case ProviderKind::Collision: return "collision";
        case ProviderKind::Dynamics: return "dynamics";
        case ProviderKind::Solver: return "solver";
        case ProviderKind::Constraint: return "constraint";
        case ProviderKind::Sampler: return "sampler";
        case ProviderKind::RobotBuilder: return "robot";
    }
    return "?";
}

bool kindFromName(const std::string& name, ProviderKind& kind) {
    for (ProviderKind k : {ProviderKind::Importer, ProviderKind::Collision, ProviderKind::Dynamics,
                           ProviderKind::Solver, ProviderKind::Constraint, ProviderKind::Sampler,
                           ProviderKind::RobotBuilder})
        if (name == kindName(k)) {
            kind = k;
            return true;
        }
    return false;
}

const char* statusName(SolverStatus status) {
    switch (status) {
        case SolverStatus::Converged: return "converged";
        case SolverStatus::IterationCap: return "iteration_cap";
        case SolverStatus::Infeasible: return "infeasible";
    }
    return "?";
}

void SoftConstraint::addForces(const ForceContext& ctx, std::span<Wrench> wrenches) {
    scratch_.assign(wrenches.size(), Wrench{});
    computeForces(ctx, scratch_);
    for (std::size_t i = 0; i < wrenches.size(); ++i) {
        wrenches[i].force += priority_ * scratch_[i].force;
        wrenches[i].torque += priority_ * scratch_[i].torque;
    }
}

}  // namespace protoplan::sdk
