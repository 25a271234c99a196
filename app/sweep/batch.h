#pragma once

// Runs a batch of run folders through an executor until each is complete or has used its
// attempts (1 + retries): the ones already complete are skipped, each attempt is recorded in
// its folder's attempts.json, and a progress line (done / running / failed, ETA) goes to
// stderr as tasks end. Sweeps and margin probes share it.

#include "sweep/executor.h"
#include "sweep/run_folder.h"

#include <atomic>
#include <string>
#include <vector>

namespace protoplan::app::sweep {

struct BatchItem {
    Task task;
    std::string studySha256;  ///< of the study file in the run folder
    bool wantsReport = false;
};

struct BatchResult {
    RunFolder folder;        ///< as read after its last attempt (or before, when skipped)
    bool skipped = false;    ///< complete before this batch
    int attempts = 0;        ///< made in this batch
    std::string lastEnd;     ///< how the last attempt's process ended
    bool badInput = false;   ///< the run refused its study (exit 2): not retried
    std::string badInputText;  ///< the first error line of its console output
};

struct BatchSummary {
    double wallSeconds = 0;  ///< of the whole batch
    double taskSeconds = 0;  ///< the attempts' process times, summed
    int ran = 0;             ///< attempts made
    bool stopped = false;    ///< a stop request (Ctrl-C) ended it early
    std::string error;       ///< the executor failed (sbatch refused the job)
};

/// Runs `items` through `executor`, `retries` more attempts for each that ends incomplete.
/// `label` starts the progress lines ("sweep", "margin"); `stop` is the Ctrl-C flag.
BatchSummary runBatch(Executor& executor, const std::vector<BatchItem>& items, int retries, const std::string& label,
                      const std::atomic<bool>& stop, std::vector<BatchResult>& results, bool quiet = false);

/// "1 min 5 s", "42 s".
std::string durationText(double seconds);

}  // namespace protoplan::app::sweep
