#pragma once

// `protoplan collect DIR`: one row per variant of a sweep folder (its axis values, status,
// reason, steps, wall time, clearance, penetration, verified), the success rate per axis
// value, and the sessions' timing (overhead per variant), as OUT/summary.csv,
// OUT/summary.json and the comparison page OUT/sweep.html. Everything from the files alone.

#include <nlohmann/json.hpp>

#include <string>

namespace protoplan::app::sweep {

struct CollectResult {
    std::size_t variants = 0, complete = 0, succeeded = 0;
    std::string csv, json, html;  ///< the files written
};

/// The summary of sweep folder `dir` as JSON (rows, per-axis rates, sessions); an error text in
/// `error` when `dir` holds no readable sweep.json.
nlohmann::json summarize(const std::string& dir, std::string& error);

/// Writes summary.csv, summary.json and sweep.html into `dir`; an error text or empty.
std::string collect(const std::string& dir, CollectResult& out);

/// The CSV text of a summary (one header line, one line per variant).
std::string summaryCsv(const nlohmann::json& summary);

}  // namespace protoplan::app::sweep
