#pragma once

// The local executor: at most `jobs` `protoplan run` child processes at a time (QProcess),
// each writing its console output to RUN_DIR/console.txt. A stop request sends SIGTERM to the
// running children (they end at the end of their step and write `interrupted` outputs) and
// starts no more.

#include "sweep/executor.h"

#include <string>
#include <vector>

namespace protoplan::app::sweep {

class LocalPool : public Executor {
public:
    /// `executable`: the protoplan binary; `pluginDirs`: passed on as --plugin-dir.
    LocalPool(std::string executable, std::vector<std::string> pluginDirs, int jobs);
    std::string run(const std::vector<Task>& tasks, TaskObserver& observer) override;
    int parallelism() const override { return jobs_; }
    std::string name() const override;

private:
    std::string executable_;
    std::vector<std::string> pluginDirs_;
    int jobs_;
};

}  // namespace protoplan::app::sweep
