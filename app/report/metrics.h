#pragma once

// metrics.json of a run: outcome, counts, times (per step and per phase), clearance,
// penetration, residuals, per-robot results and provenance. docs/cli.md lists the fields.

#include "engine/engine.h"

#include <nlohmann/json.hpp>

namespace protoplan::app {

nlohmann::json metricsJson(const sdk::SceneModel& model, const RunResult& result,
                           const nlohmann::json& provenance, const nlohmann::json& startup);

/// metrics.json "verification": the run's own check of its trajectory (docs/cli.md).
nlohmann::json verificationJson(const VerifyReport& report, bool complete, double waitSeconds);

/// The q-quantile (0..1) of `values` by linear interpolation; 0 for an empty set.
double quantile(std::vector<float> values, double q);

}  // namespace protoplan::app
