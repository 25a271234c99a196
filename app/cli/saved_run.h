#pragma once

// A study and a trajectory saved from it, loaded together for the commands that work on a
// finished run (verify, render): plugins from the search path, the study compiled, the
// trajectory read and matched to the study; problems printed to stderr.
//
// What "matched" means: the same bodies in the same order (and the same joints and deformable
// bodies), every pose within the study's position bound (study/limits.h: 1,000 scene sizes).
// For `verify` also the same study file: the SHA-256 the run recorded in the trajectory must be
// the study's, unless forced (a study edited since, on purpose); `render` may use an edited
// study (other cameras, colours) as long as the bodies match.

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

struct SavedRunChecks {
    bool sameStudyFile = false;  ///< the recorded SHA-256 must be the study's (verify)
    bool force = false;          ///< --force: a missing or other SHA-256 is a warning only
};

/// Fills `run`; false (diagnostics already on stderr) when either file is bad or they do not
/// belong together.
bool loadSavedRun(const std::string& studyPath, const std::string& trajectoryPath, const std::vector<std::string>& pluginDirs,
                  SavedRun& run, const SavedRunChecks& checks = {});

}  // namespace protoplan::app::cli
