#pragma once

// What `protoplan run` writes after planning, in this order: trajectory.json (and .csv),
// replay.glb, series.json, the sampler comparison and coverage (into metrics), the pictures
// (drawn from the recorded states while the run went on, never from the physics state; here
// the last of them are waited for), metrics.json, report.html, run.log.
// Each file is written atomically; the first failure stops the writes that follow.

#include "engine/engine.h"
#include "render/frames.h"
#include "plugins/plugin_registry.h"
#include "report/run_log.h"
#include "study/study_loader.h"

#include <nlohmann/json.hpp>

#include <string>

namespace protoplan::app::cli {

struct RunWrite {
    const sdk::SceneModel& model;
    const LoadedStudy& study;
    const PluginRegistry& registry;
    const RunOptions& options;
    const nlohmann::json& provenance;
    const nlohmann::json& startup;
    const std::string& out;      ///< the run folder
    const std::string& logPath;  ///< run.log in it
    bool quiet;
    RunLog& log;
    /// The pictures drawn while the run went on (null when none were asked for or the rendering
    /// module could not be loaded: `pictureError` then says why).
    PictureSession* pictures = nullptr;
    std::string pictureError = {};
};

/// Writes the run's outputs; kExitOk, kExitFailed when a signal stopped the rendering (the
/// outputs then say `interrupted`), or kExitInternal when a file could not be written (said on
/// stderr and in run.log). Keeps the emergency metrics (cli/signals.h) up to date as it goes.
int writeRunOutputs(const RunWrite& w, const RunResult& result);

}  // namespace protoplan::app::cli
