#pragma once

// report.html: one self-contained page per run (frames and plots embedded, the video linked
// beside it): study and outcome, the numbers that matter, the phase breakdown, key frames, the
// video, plots over time (distance to goal, minimum clearance, hard-constraint residual, step
// time, contacts) and the full provenance with every component's parameters. Built from the
// run directory's files alone, so `protoplan report RUN_DIR` rebuilds it.

#include <string>

namespace protoplan::app {

/// Writes RUN_DIR/report.html from RUN_DIR's metrics.json, series.json, key frames and video.
/// Returns an error text (naming the file) or empty.
std::string writeReport(const std::string& runDir);

/// Standard base64 of bytes (for data: URIs).
std::string base64(const std::string& bytes);

}  // namespace protoplan::app
