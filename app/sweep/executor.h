#pragma once

// Runs `protoplan run` for a batch of study files, each into its own run folder: a bounded
// pool of local processes (local_pool.h) or one Slurm job array (slurm_backend.h). Sweeps and
// margin searches go through the same executors.

#include <string>
#include <vector>

namespace protoplan::app::sweep {

/// One `protoplan run STUDY --out DIR`.
struct Task {
    std::string id;         ///< "v0003", "p02"
    std::string studyPath;  ///< absolute
    std::string runDir;     ///< absolute
};

/// How a task's process ended (what the run itself found is in its metrics.json).
struct TaskEnd {
    bool exited = false;    ///< the process ran and exited (else it was killed, or never started)
    int exitCode = -1;      ///< when exited
    std::string how;        ///< "exit 0", "killed by signal 9", "Slurm task 12_3 ended FAILED (exit code 0:9)"
    double seconds = 0;     ///< wall time of the process
    std::string host, job;  ///< where it ran; the Slurm task ("12_3"), else empty
    std::string log;        ///< the task's console output, relative to the run folder's parent
};

/// Told as tasks start and end; polled for a stop request (Ctrl-C) by long waits.
class TaskObserver {
public:
    virtual ~TaskObserver() = default;
    virtual void started(const Task& task) = 0;
    virtual void ended(const Task& task, const TaskEnd& end) = 0;
    virtual bool stopRequested() const = 0;
};

class Executor {
public:
    virtual ~Executor() = default;
    /// Runs every task (or as many as it can before a stop request), telling `observer`.
    /// Returns an error text when the executor itself failed (sbatch refused the job); the
    /// tasks told as ended until then keep their results.
    virtual std::string run(const std::vector<Task>& tasks, TaskObserver& observer) = 0;
    /// Follows tasks an earlier process started that are still running (a Slurm job still in
    /// the queue), telling `observer` about them; an error text or empty. Locally there are none.
    virtual std::string resume(const std::vector<Task>& tasks, TaskObserver& observer) {
        (void)tasks;
        (void)observer;
        return {};
    }
    /// Slots run at once (for the ETA).
    virtual int parallelism() const = 0;
    /// "local pool of 2", "Slurm (partition debug)".
    virtual std::string name() const = 0;
};

/// The `protoplan run` command line for a task (after the executable).
std::vector<std::string> runArguments(const Task& task, const std::vector<std::string>& pluginDirs);

}  // namespace protoplan::app::sweep
