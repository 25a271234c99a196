#pragma once

// The per-run objects a study's components and constraints become: dynamics, collision
// world, solver, sampler and the constraint instances, created from their providers.

#include "plugins/plugin_registry.h"
#include "protoplan/collision.h"
#include "protoplan/constraint.h"
#include "protoplan/dynamics.h"
#include "protoplan/sampler.h"
#include "protoplan/solver.h"

#include <nlohmann/json.hpp>

#include <memory>
#include <vector>

namespace protoplan::app {

struct RunComponents {
    std::unique_ptr<sdk::Dynamics> dynamics;
    std::unique_ptr<sdk::CollisionWorld> collision;
    /// A second world of the same backend and parameters, for the run's own check of its
    /// trajectory (verify/verifier.h), which runs beside the loop on a thread of its own.
    std::unique_ptr<sdk::CollisionWorld> verification;
    std::unique_ptr<sdk::Solver> solver;
    std::unique_ptr<sdk::Sampler> sampler;
    std::vector<std::unique_ptr<sdk::Constraint>> constraints;
    std::vector<sdk::SoftConstraint*> soft;
    std::vector<sdk::HardConstraint*> hard;
    /// Every component and constraint with provider, version, library and parameters.
    nlohmann::json provenance = nlohmann::json::array();
};

/// Creates the components; problems (a provider refusing the model) go to `diag` with the
/// pointer of the component in the study. Returns null when any failed.
std::unique_ptr<RunComponents> createComponents(const sdk::SceneModel& model,
                                                const PluginRegistry& registry,
                                                sdk::Diagnostics& diag);

}  // namespace protoplan::app
