#include "cli/executor_options.h"

#include "sweep/local_pool.h"
#include "sweep/slurm_backend.h"

#include <QCoreApplication>
#include <QThread>

#include <cstdio>

namespace protoplan::app::cli {
namespace {

bool positiveInt(const Options& o, const char* name, const std::string& command, int& out, int minimum) {
    if (!o.isSet(name)) return true;
    bool ok = false;
    const int v = o.value(name).toInt(&ok);
    if (!ok || v < minimum) {
        std::fprintf(stderr, "protoplan %s: --%s must be an integer >= %d, got \"%s\"\n", command.c_str(), name, minimum,
                     qPrintable(o.value(name)));
        return false;
    }
    out = v;
    return true;
}

}  // namespace

void addExecutorOptions(Options& o) {
    o.add({"backend", "Where the runs go: local (a pool of processes, default) or slurm (one sbatch job array).", "local|slurm"});
    o.add({"jobs", "Runs at once: local processes (default: one per core), or K of Slurm's --array=0-N%K.", "N"});
    o.add({"retries", "Attempts more for a run that dies without a result (default 1).", "N"});
    o.add({"dry-run", "Check and write the studies (and the Slurm script), run nothing."});
    o.add({"partition", "Slurm partition.", "NAME"});
    o.add({"time", "Slurm time limit per task (--time).", "LIMIT"});
    o.add({"mem", "Slurm memory per task (--mem).", "SIZE"});
    o.add({"account", "Slurm account.", "NAME"});
    o.add({"cpus-per-task", "Slurm CPUs per task (default 1).", "N"});
    o.add({"setup", "A shell line the Slurm task runs first, e.g. \"module load protoplan\" (repeatable).", "LINE"});
    o.add({"sbatch-option", "One more #SBATCH line, e.g. --qos=short (repeatable).", "OPTION"});
    o.add({"poll", "Seconds between squeue polls (default 5).", "S"});
    o.add({"protoplan", "The protoplan the Slurm tasks run (default: this one's absolute path).", "PATH"});
}

ExecutorChoice makeExecutor(const Options& o, const std::string& command, const std::string& outDir, const std::string& jobName) {
    ExecutorChoice c;
    c.backend = o.isSet("backend") ? o.value("backend").toStdString() : "local";
    c.dryRun = o.isSet("dry-run");
    int jobs = 0, cpus = 1;
    if (!positiveInt(o, "jobs", command, jobs, 1) || !positiveInt(o, "retries", command, c.retries, 0) ||
        !positiveInt(o, "cpus-per-task", command, cpus, 1))
        return c;
    const std::string exe = QCoreApplication::applicationFilePath().toStdString();
    if (c.backend == "local") {
        for (const char* slurmOnly : {"partition", "time", "mem", "account", "cpus-per-task", "setup", "sbatch-option", "poll", "protoplan"})
            if (o.isSet(slurmOnly)) {
                std::fprintf(stderr, "protoplan %s: --%s is for --backend slurm\n", command.c_str(), slurmOnly);
                return c;
            }
        c.executor = std::make_unique<sweep::LocalPool>(exe, o.pluginDirs(), jobs > 0 ? jobs : std::max(1, QThread::idealThreadCount()));
        return c;
    }
    if (c.backend != "slurm") {
        std::fprintf(stderr, "protoplan %s: unknown --backend \"%s\"; backends: local, slurm\n", command.c_str(), c.backend.c_str());
        return c;
    }
    sweep::SlurmOptions s;
    s.outDir = outDir;
    s.jobName = jobName;
    s.executable = o.isSet("protoplan") ? o.value("protoplan").toStdString() : exe;
    s.pluginDirs = o.pluginDirs();
    s.partition = o.value("partition").toStdString();
    s.time = o.value("time").toStdString();
    s.mem = o.value("mem").toStdString();
    s.account = o.value("account").toStdString();
    s.cpusPerTask = cpus;
    s.maxRunning = jobs;
    s.dryRun = c.dryRun;
    for (const QString& l : o.values("setup")) s.setup.push_back(l.toStdString());
    for (const QString& l : o.values("sbatch-option")) s.sbatchArgs.push_back(l.toStdString());
    if (o.isSet("poll")) {
        bool ok = false;
        s.pollSeconds = o.value("poll").toDouble(&ok);
        if (!ok || !(s.pollSeconds >= 0.2 && s.pollSeconds <= 3600)) {
            std::fprintf(stderr, "protoplan %s: --poll must be a number of seconds in [0.2, 3600], got \"%s\"\n", command.c_str(),
                         qPrintable(o.value("poll")));
            return c;
        }
    }
    if (!c.dryRun)
        if (const std::string why = sweep::slurmMissing(); !why.empty()) {
            std::fprintf(stderr, "protoplan %s: %s\n", command.c_str(), why.c_str());
            return c;
        }
    c.executor = std::make_unique<sweep::SlurmBackend>(std::move(s));
    return c;
}

}  // namespace protoplan::app::cli
