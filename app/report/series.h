#pragma once

// series.json of a run: per-step time series for the report's plots — simulated time, wall
// time of the step, distance of the farthest robot to its goal, the minimum clearance so far,
// the hard-constraint residual left by the relaxation, contacts resolved.

#include "engine/engine.h"

#include <nlohmann/json.hpp>

#include <optional>
#include <string>

namespace protoplan::app {

nlohmann::json seriesJson(const RunResult& result);

}  // namespace protoplan::app
