#pragma once

// The Slurm executor: one sbatch job-array script per batch (one task per study, at most
// `maxRunning` at once: `#SBATCH --array=0-N%K`; batches over 1000 tasks as several arrays,
// each throttled so), submitted with sbatch and followed with
// squeue until every task has left the queue. Each task writes RUN_DIR/slurm_task.json (exit
// code, start and end, host) when its run ends; a task that died before (killed, out of time,
// node failure) has none, and its final state comes from sacct, or from scontrol where
// accounting is off. Submitted jobs are recorded in OUT/slurm/jobs.json, so that a rerun
// follows a job still in the queue instead of submitting its tasks again.

#include "sweep/executor.h"

#include <set>
#include <string>
#include <vector>

namespace protoplan::app::sweep {

struct SlurmOptions {
    std::string outDir;                   ///< absolute; the scripts and logs go to OUT/slurm/
    std::string jobName = "protoplan";
    std::string executable;               ///< protoplan as the compute nodes see it
    std::vector<std::string> pluginDirs;  ///< passed on as --plugin-dir
    std::string partition, time, mem, account;  ///< #SBATCH values; empty: the cluster's default
    int cpusPerTask = 1;
    int maxRunning = 0;                   ///< K of --array=0-N%K; 0: the number of tasks
    std::vector<std::string> setup;       ///< shell lines before the run (module load ...)
    std::vector<std::string> sbatchArgs;  ///< more #SBATCH lines, as given
    double pollSeconds = 5;
    /// Tasks per job array; more are submitted as several arrays (Slurm's MaxArraySize is 1001
    /// by default).
    std::size_t maxArrayTasks = 1000;
    bool dryRun = false;                  ///< write the script only
};

/// Why Slurm cannot be used from here ("sbatch is not on PATH ..."); empty when it can.
std::string slurmMissing();

class SlurmBackend : public Executor {
public:
    explicit SlurmBackend(SlurmOptions options) : o_(std::move(options)) {}
    std::string run(const std::vector<Task>& tasks, TaskObserver& observer) override;
    int parallelism() const override;
    std::string name() const override;
    /// Follows the jobs an earlier sweep into this folder submitted that still have tasks in
    /// the queue, telling `observer` about those of `tasks`; an error text or empty.
    std::string resume(const std::vector<Task>& tasks, TaskObserver& observer) override;
    /// The script run() writes for `tasks`.
    std::string script(const std::vector<Task>& tasks) const;
    /// Writes it as OUT/slurm/array_<n>.sh (the next free n); an error text or empty.
    std::string writeScript(const std::vector<Task>& tasks);
    /// The scripts written so far (for --dry-run's message).
    const std::vector<std::string>& scripts() const { return scripts_; }

private:
    struct Submission {
        std::string job;
        std::vector<Task> tasks;
        std::set<std::size_t> started, ended;
    };
    /// Polls squeue for every submission until each task has left the queue.
    std::string follow(std::vector<Submission>& subs, TaskObserver& observer);
    TaskEnd endOf(const std::string& job, std::size_t index, const Task& task) const;

    SlurmOptions o_;
    std::string lastScript_;
    std::vector<std::string> scripts_;
    int submittedTasks_ = 0;
};

/// One line of `squeue -h -r -o "%i|%T"`: ("123_4", "RUNNING"); false for another shape.
bool parseSqueueLine(const std::string& line, std::string& job, std::size_t& index, std::string& state);

/// "JobState=FAILED ... ExitCode=0:9" from `scontrol -o show job`, or "FAILED|0:9" from sacct:
/// the state and exit code; false when neither is there.
bool parseFinalState(const std::string& text, std::string& state, std::string& exitCode);

/// Single-quoted for bash.
std::string shellQuote(const std::string& s);

}  // namespace protoplan::app::sweep
