#pragma once

// The options `sweep` and `margin` share: --backend local|slurm, --jobs, --retries and the
// Slurm settings (partition, time, memory, account, setup lines, extra #SBATCH lines), and
// the executor they make. Also the Ctrl-C flag both commands poll.

#include "cli/options.h"
#include "cli/signals.h"
#include "sweep/executor.h"

#include <atomic>
#include <memory>
#include <string>

namespace protoplan::app::cli {

void addExecutorOptions(Options& o);

struct ExecutorChoice {
    std::unique_ptr<sweep::Executor> executor;
    std::string backend;  ///< "local" or "slurm"
    int retries = 1;
    bool dryRun = false;
};

/// Reads the options; null executor (after saying why on stderr) when one is wrong or Slurm's
/// commands are missing. `outDir` is absolute; `jobName` names the Slurm job.
ExecutorChoice makeExecutor(const Options& o, const std::string& command, const std::string& outDir, const std::string& jobName);

}  // namespace protoplan::app::cli
