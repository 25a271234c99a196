#pragma once

// Everything `protoplan validate` checks, as one call shared by validate, sweep and margin:
// the study format and every provider's parameters (loadStudy), the components' own checks of
// the model, and the checks a run makes before its first step (start collisions, goals,
// sampler budgets).

#include "plugins/plugin_registry.h"
#include "study/study_loader.h"

#include <string>

namespace protoplan::app {

/// Checks the study file `path`; `study.diagnostics` holds every problem, located in the file.
LoadedStudy checkStudy(const std::string& path, const PluginRegistry& registry);

/// The same for study text in memory (as if it were the file `path`). Problems found after
/// loading keep their JSON pointers but no line (there is no file to read them from).
LoadedStudy checkStudyText(const std::string& path, std::string text, const PluginRegistry& registry);

}  // namespace protoplan::app
