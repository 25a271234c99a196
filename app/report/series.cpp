#include "report/series.h"

namespace protoplan::app {

nlohmann::json seriesJson(const RunResult& r) {
    const auto& s = r.series;
    nlohmann::json clearance = nlohmann::json::array();
    for (double c : s.minClearance) clearance.push_back(c >= 0 ? nlohmann::json(c) : nlohmann::json(nullptr));
    nlohmann::json steps = nlohmann::json::array();
    for (std::size_t i = 0; i < s.time.size(); ++i) steps.push_back(std::int64_t(i) + 1);
    nlohmann::json out = {{"format", "protoplan-series"},
            {"version", 1},
            {"units",
             {{"step", ""}, {"time", "s"}, {"step_ms", "ms"}, {"distance_to_goal", "m"}, {"min_clearance", "m"},
              {"hard_residual", ""}, {"contacts", ""}}},
            {"series",
             {{"step", steps},
              {"time", s.time},
              {"step_ms", s.stepMs},
              {"distance_to_goal", s.distanceToGoal},
              {"min_clearance", clearance},
              {"hard_residual", s.residual},
              {"contacts", s.contacts}}},
            {"titles", nlohmann::json::object()}};
    for (const auto& e : s.extra) {
        out["series"][e.name] = e.values;
        out["units"][e.name] = e.unit;
        out["titles"][e.name] = e.title;
    }
    return out;
}

}  // namespace protoplan::app
