#pragma once

// metrics.json of a run: outcome, counts, times (per step and per phase), clearance,
// penetration, residuals, per-robot results and provenance. docs/cli.md lists the fields.

#include "engine/engine.h"

#include <nlohmann/json.hpp>

namespace protoplan::app {

nlohmann::json metricsJson(const sdk::SceneModel& model, const RunResult& result,
                           const nlohmann::json& provenance, const nlohmann::json& startup);

/// metrics.json while the run is planning: status "running" (replaced when the run ends), the
/// study, its size, provenance and start-up times; `protoplan report` reads it like any other.
nlohmann::json runningMetricsJson(const sdk::SceneModel& model, const nlohmann::json& provenance, const nlohmann::json& startup);

/// The same with status "interrupted" and `reason`: what a second Ctrl-C leaves.
nlohmann::json interruptedMetricsJson(const sdk::SceneModel& model, const nlohmann::json& provenance, const nlohmann::json& startup,
                                      const std::string& reason);

/// metrics.json "verification": the run's own check of its trajectory (docs/cli.md).
nlohmann::json verificationJson(const VerifyReport& report, bool complete, double waitSeconds);

/// The q-quantile (0..1) of `values` by linear interpolation; 0 for an empty set.
double quantile(std::vector<float> values, double q);

}  // namespace protoplan::app
