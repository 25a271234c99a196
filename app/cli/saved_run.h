#pragma once

// A study and a trajectory saved from it, loaded together for the commands that work on a
// finished run (verify, render): plugins from the search path, the study compiled, the
// trajectory read and matched to the study's bodies; problems printed to stderr.

#include "plugins/plugin_registry.h"
#include "report/trajectory.h"
#include "study/study_loader.h"

#include <optional>
#include <string>
#include <vector>

namespace protoplan::app::cli {

struct SavedRun {
    PluginRegistry registry;  ///< keeps the plugins the model's components come from loaded
    LoadedStudy study;
    std::optional<Trajectory> trajectory;
};

/// Fills `run`; false (diagnostics already on stderr) when either file is bad or they do not
/// belong together.
bool loadSavedRun(const std::string& studyPath, const std::string& trajectoryPath, const std::vector<std::string>& pluginDirs,
                  SavedRun& run);

}  // namespace protoplan::app::cli
