#include "cli/cli.h"
#include "cli/executor_options.h"
#include "cli/options.h"

#include "plugins/plugin_registry.h"
#include "protoplan/util/io.h"
#include "report/provenance.h"
#include "sweep/batch.h"
#include "sweep/collect.h"
#include "sweep/manifest.h"
#include "sweep/slurm_backend.h"
#include "sweep/sweep_file.h"
#include "sweep/variants.h"

#include <QLockFile>

#include <cstdio>
#include <filesystem>

namespace protoplan::app::cli {
namespace {

namespace fs = std::filesystem;

// Nothing runs when a variant is bad: every problem, then how many.
int refuse(const sdk::Diagnostics& diag, const std::string& what) {
    std::fputs(formatDiagnostics(diag).c_str(), stderr);
    std::fprintf(stderr, "protoplan sweep: %s: %d error(s); nothing was run\n", what.c_str(), diag.errorCount());
    return kExitBadInput;
}

// --dry-run runs nothing: nothing to tell.
class NoObserver : public sweep::TaskObserver {
public:
    void started(const sweep::Task&) override {}
    void ended(const sweep::Task&, const sweep::TaskEnd&) override {}
    bool stopRequested() const override { return false; }
};

}  // namespace

int cmdSweep(const QStringList& args) {
    Options o("sweep SWEEP --out DIR [--backend local|slurm] [--jobs N] [--retries N] [--dry-run] [slurm options] [--plugin-dir DIR]",
              {"SWEEP"});
    o.add({"out", "Directory of the sweep: one run folder per variant, the manifest, the summary.", "DIR"});
    o.add({{"q", "quiet"}, "No progress lines."});
    addExecutorOptions(o);
    if (!o.parse(args)) return o.helped() ? kExitOk : kExitBadInput;
    if (!o.isSet("out") || o.value("out").isEmpty()) {
        std::fprintf(stderr, "protoplan sweep: --out DIR is required\n");
        return kExitBadInput;
    }
    const std::string path = o.positional(0);
    const std::string out = fs::absolute(o.value("out").toStdString()).lexically_normal().string();
    sdk::Diagnostics diag;
    const auto sweep = sweep::readSweepFile(path, diag);
    if (!sweep) return refuse(diag, path);
    std::fputs(formatDiagnostics(diag).c_str(), stderr);  // warnings
    auto choice = makeExecutor(o, "sweep", out, "protoplan-" + fs::path(path).stem().string());
    if (!choice.executor) return kExitBadInput;

    PluginRegistry registry;
    registry.loadDirectories(PluginRegistry::searchPath(o.pluginDirs()));
    const auto variants = sweep::buildVariants(*sweep, out);
    std::fprintf(stderr, "sweep: \"%s\": %zu variants of %s; checking each...\n", sweep->name.c_str(), variants.size(),
                 sweep->studyPath.c_str());
    sdk::Diagnostics vdiag;
    if (!sweep::validateVariants(*sweep, variants, registry, vdiag)) return refuse(vdiag, path);
    std::fputs(formatDiagnostics(vdiag).c_str(), stderr);  // warnings

    std::error_code ec;
    fs::create_directories(out, ec);
    QLockFile lock(QString::fromStdString((fs::path(out) / ".sweep.lock").string()));
    lock.setStaleLockTime(0);
    if (!lock.tryLock(0)) {
        qint64 pid = 0;
        QString host, app;
        lock.getLockInfo(&pid, &host, &app);
        std::fprintf(stderr, "protoplan sweep: %s is in use by another sweep (pid %lld on %s); wait for it or use another --out\n",
                     out.c_str(), (long long)pid, qPrintable(host));
        return kExitBadInput;
    }
    if (std::string e = sweep::writeVariantStudies(variants); !e.empty()) {
        std::fprintf(stderr, "protoplan sweep: %s\n", e.c_str());
        return kExitInternal;
    }
    if (std::string e = sdk::writeFileAtomically((fs::path(out) / "sweep.json").string(),
                                                 sweep::manifestJson(*sweep, variants).dump(2) + "\n");
        !e.empty()) {
        std::fprintf(stderr, "protoplan sweep: %s\n", e.c_str());
        return kExitInternal;
    }
    std::vector<sweep::BatchItem> items;
    for (const auto& v : variants) items.push_back({{v.id, v.studyPath, v.dir}, v.studySha256, v.wantsReport});

    if (choice.dryRun) {
        std::size_t todo = 0;
        for (const auto& it : items) todo += !sweep::readRunFolder(it.task.runDir, it.studySha256, it.wantsReport).complete;
        std::printf("dry run: %zu variants valid, %zu to run; studies and manifest in %s\n", variants.size(), todo, out.c_str());
        if (choice.backend == "slurm") {
            std::vector<sweep::Task> tasks;
            for (const auto& it : items)
                if (!sweep::readRunFolder(it.task.runDir, it.studySha256, it.wantsReport).complete) tasks.push_back(it.task);
            auto& slurm = static_cast<sweep::SlurmBackend&>(*choice.executor);
            NoObserver none;
            if (std::string e = slurm.run(tasks, none); !e.empty()) {
                std::fprintf(stderr, "protoplan sweep: %s\n", e.c_str());
                return kExitInternal;
            }
            for (const auto& script : slurm.scripts()) std::printf("wrote %s; submit it with: sbatch %s\n", script.c_str(), script.c_str());
        }
        return kExitOk;
    }

    setGraceful();  // the first Ctrl-C stops starting runs (cli/signals.h)
    const std::string started = utcNow();
    std::vector<sweep::BatchResult> results;
    const sweep::BatchSummary s = sweep::runBatch(*choice.executor, items, choice.retries, "sweep", stopFlag(), results, o.isSet("quiet"));
    if (std::string e = sweep::recordSession(out, choice.backend, choice.executor->parallelism(), items.size(), s, results, started); !e.empty())
        std::fprintf(stderr, "protoplan sweep: %s\n", e.c_str());
    if (!s.error.empty()) std::fprintf(stderr, "protoplan sweep: %s\n", s.error.c_str());

    sweep::CollectResult c;
    if (std::string e = sweep::collect(out, c); !e.empty()) {
        std::fprintf(stderr, "protoplan sweep: collect: %s\n", e.c_str());
        return kExitInternal;
    }
    std::size_t skipped = 0;
    for (const auto& r : results) skipped += r.skipped;
    std::printf("sweep: %zu variants (%zu already complete): %zu succeeded, %zu ran without success, %zu without a result; "
                "%s wall for %s of runs; summary %s\n",
                variants.size(), skipped, c.succeeded, c.complete - c.succeeded, variants.size() - c.complete,
                sweep::durationText(s.wallSeconds).c_str(), sweep::durationText(s.taskSeconds).c_str(), c.html.c_str());
    if (s.stopped) std::fprintf(stderr, "protoplan sweep: stopped; rerun the same command to go on where it stopped\n");
    for (std::size_t i = 0; i < results.size(); ++i)
        if (!results[i].folder.complete)
            std::fprintf(stderr, "sweep: %s has no result: %s\n", variants[i].id.c_str(),
                         results[i].badInput ? results[i].badInputText.c_str()
                                             : (results[i].lastEnd.empty() ? results[i].folder.why : results[i].lastEnd + "; " + results[i].folder.why).c_str());
    if (s.error.rfind("sbatch ", 0) == 0 && s.ran == 0) return kExitBadInput;  // sbatch refused the job
    return c.complete == variants.size() ? kExitOk : kExitFailed;
}

}  // namespace protoplan::app::cli
