#pragma once

// Loading a study: read and parse the file, check every section against the study format
// (docs/study_format.md) and every component and constraint against its provider's declared
// parameters, import the meshes, and compile the result into an immutable SceneModel.
// Every problem found is reported (not only the first), each with file, line:column, JSON
// pointer, what was wrong and the valid choices.

#include "plugins/plugin_registry.h"
#include "protoplan/diagnostics.h"
#include "protoplan/scene_model.h"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace protoplan::app {

/// How a chain robot (a cable) lies at the end of a run is measured against these
/// (outputs.route).
struct RouteQualityOptions {
    double supportDistance = 0.01;  ///< m: a cable surface point this close to an obstacle is supported
    double spanThreshold = 0.25;    ///< m: unsupported spans longer than this are counted
};

/// Settings of the host's planning loop that plugins never see (so not in the SceneModel).
struct EngineSettings {
    int maxBacktracks = 0;  ///< simulation.max_backtracks
    std::int64_t clearanceEvery = 1;  ///< outputs.clearance_every: steps between clearance measurements, 0 never
    RouteQualityOptions route;        ///< outputs.route
    /// outputs.sampler_comparison: samplers planned (and, with compareSimulate, run) after the
    /// study's own, for the report's comparison (SPEC 2's contact-space vs random sampling).
    std::vector<sdk::ComponentSpec> compareSamplers;
    bool compareSimulate = true;
    double guideSupportDistance = 0.1;  ///< m: a guiding-path point this near a surface counts as along it
};

struct LoadedStudy {
    std::unique_ptr<sdk::SceneModel> model;  ///< null when there were errors
    EngineSettings engine;
    /// The study's "outputs", validated, defaults filled in: what the run writes (trajectory CSV,
    /// frames, video, report, coverage, ...), read by the host only.
    nlohmann::json outputs = nlohmann::json::object();
    sdk::Diagnostics diagnostics;            ///< errors and warnings, located
    /// Every file the study's importers read, absolute (provenance `files_read`).
    std::vector<std::string> filesRead;
    bool ok() const { return model && !diagnostics.hasErrors(); }
};

LoadedStudy loadStudy(const std::string& path, const PluginRegistry& registry);
/// The same for a study's text in memory, as if it were the file `path` (study_document.h).
LoadedStudy loadStudyText(const std::string& path, std::string text, const PluginRegistry& registry);

/// The study format version this program reads ("protoplan": 1).
inline constexpr int kStudyFormatVersion = 1;

}  // namespace protoplan::app
