#pragma once

// Provenance of a run (OMPL's benchmark-log preamble): program and SDK versions, git
// revision, host, CPU, date, seed, study file and its SHA-256, every component with its
// version and parameters, and the plugin rejections of this process.

#include "plugins/plugin_registry.h"
#include "protoplan/scene_model.h"

#include <nlohmann/json.hpp>

#include <string>

namespace protoplan::app {

nlohmann::json provenance(const sdk::SceneModel& model, const PluginRegistry& registry,
                          const nlohmann::json& components, std::uint64_t seed,
                          const std::string& commandLine);

/// The CPU model name from /proc/cpuinfo ("unknown" when unreadable).
std::string cpuModel();
/// Current UTC time as ISO 8601.
std::string utcNow();

}  // namespace protoplan::app
