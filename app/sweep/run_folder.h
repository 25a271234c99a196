#pragma once

// What a sweep knows about one run folder: whether its outputs are complete for the study it
// holds now (so a rerun skips it), whether it succeeded, and the record of its attempts
// (RUN_DIR/attempts.json: how each process ended, how long it took, where it ran).

#include "sweep/executor.h"

#include <nlohmann/json.hpp>

#include <string>

namespace protoplan::app::sweep {

struct RunFolder {
    bool complete = false;  ///< metrics.json of a finished run of this very study, with its outputs
    std::string why;        ///< when not complete: "never ran", "interrupted at step 40", ...
    nlohmann::json metrics; ///< when complete (or readable)
};

/// Reads RUN_DIR: complete when metrics.json has an outcome (not "interrupted", not an
/// internal error), the trajectory is there (and report.html when `wantsReport`), and the
/// metrics' study_sha256 is `studySha256` (else the study changed since: stale).
RunFolder readRunFolder(const std::string& runDir, const std::string& studySha256, bool wantsReport);

/// Reached the goal along a path the run's own check verified.
bool succeeded(const nlohmann::json& metrics);
/// The run's verification verdict: true / false, or null when the run has none.
nlohmann::json verified(const nlohmann::json& metrics);

/// Appends one attempt to RUN_DIR/attempts.json (atomically); an error text or empty.
std::string recordAttempt(const std::string& runDir, const std::string& backend, const TaskEnd& end, const std::string& result);
/// RUN_DIR/attempts.json's list (empty when there is none).
nlohmann::json readAttempts(const std::string& runDir);

}  // namespace protoplan::app::sweep
