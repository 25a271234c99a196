#pragma once

// OUT/sweep.json, the manifest `protoplan sweep` writes before running anything and
// `protoplan collect` reads: the sweep's axes and values, and each variant's id, axis values
// and study hash. OUT/sessions.json records each sweep command run on the folder (backend,
// wall time, summed run time) for the overhead figures.

#include "sweep/batch.h"
#include "sweep/variants.h"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace protoplan::app::sweep {

inline constexpr const char* kManifestFormat = "protoplan-sweep";

nlohmann::json manifestJson(const SweepFile& f, const std::vector<Variant>& variants);

/// Appends this command's session to OUT/sessions.json; an error text or empty.
std::string recordSession(const std::string& outDir, const std::string& backend, int slots, std::size_t variants,
                          const BatchSummary& s, const std::vector<BatchResult>& results, const std::string& started);

}  // namespace protoplan::app::sweep
