#pragma once

// sweep.html: the comparison page of a sweep, built from its summary (collect.h). One
// self-contained page: the outcome counts, the success rate per axis value (bars and a table),
// planning time and minimum clearance against each numeric axis (inline SVG), the timing of
// each sweep session, and a table of every variant linking its own report.html. Element ids
// for tools: `overview`, `success-<i>`, `plot-time-<i>`, `plot-clearance-<i>` (axis i),
// `sessions`, `variants`.

#include <nlohmann/json.hpp>

#include <string>

namespace protoplan::app::sweep {

std::string sweepPage(const nlohmann::json& summary);

}  // namespace protoplan::app::sweep
