#pragma once

// The sections of report.html, each from the run's metrics.json (and series.json), appended to
// the page in the order writeReport() calls them: the title and outcome, the numbers and robots,
// how chains lie (routes), the sampler comparison, where a step goes, backtracks, key frames and
// video, charts over time, provenance.

#include <nlohmann/json.hpp>

#include <optional>
#include <string>

namespace protoplan::app::report {

/// Whether `rel` (from metrics.json) names a file inside the run folder: plain names, no "..",
/// not absolute, and still inside once every link is resolved; else `why` says why not.
bool insideRunFolder(const std::string& runDir, const std::string& rel, std::string& why);
/// A key frame to embed: inside the run folder, a regular file of at most 64 MiB, a PNG.
std::optional<std::string> readRunFile(const std::string& runDir, const std::string& rel, std::string& why);

void addHeader(std::string& html, const nlohmann::json& metrics);
void addNumbers(std::string& html, const nlohmann::json& metrics);
/// The run's own check of its trajectory (metrics.json "verification").
void addVerification(std::string& html, const nlohmann::json& metrics);
void addRoutes(std::string& html, const nlohmann::json& metrics);
void addSamplerComparison(std::string& html, const nlohmann::json& metrics);
void addTiming(std::string& html, const nlohmann::json& metrics);
void addBacktracks(std::string& html, const nlohmann::json& metrics);
/// Each guiding path as numbers: the sampler's figures and the milestones (metrics.json "plans").
void addGuides(std::string& html, const nlohmann::json& metrics);
/// Key frames (embedded) and the video beside the report; an error when a key frame is missing.
std::string addPictures(std::string& html, const nlohmann::json& metrics, const std::string& runDir);
void addPlots(std::string& html, const nlohmann::json& series);
void addProvenance(std::string& html, const nlohmann::json& metrics);

}  // namespace protoplan::app::report
