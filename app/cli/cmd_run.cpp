#include "cli/cli.h"
#include "cli/options.h"
#include "cli/out_dir.h"
#include "cli/run_outputs.h"
#include "cli/signals.h"

#include "engine/components.h"
#include "engine/engine.h"
#include "engine/sampler_comparison.h"
#include "plugins/plugin_registry.h"
#include "protoplan/util/io.h"
#include "render/render_module.h"
#include "report/html_report.h"
#include "report/coverage.h"
#include "report/metrics.h"
#include "study/study_document.h"
#include "report/series.h"
#include "report/provenance.h"
#include "report/run_log.h"
#include "study/study_loader.h"

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <limits>

namespace protoplan::app::cli {
namespace {

double msSince(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

std::string joinArgs(const QStringList& args) { return ("protoplan " + args.join(' ')).toStdString(); }

bool parseUnsigned(const QString& s, std::uint64_t& out) {
    bool ok = false;
    out = s.toULongLong(&ok);
    return ok && !s.trimmed().startsWith('-');
}

// Bad input: the diagnostics go to stderr and into run.log, and nothing else is written.
int badInput(const sdk::Diagnostics& diag, RunLog& log, const std::string& logPath) {
    const std::string text = formatDiagnostics(diag);
    std::fputs(text.c_str(), stderr);
    log.line("study: " + std::to_string(diag.errorCount()) + " error(s); nothing was run:");
    log.line(text);
    log.write(logPath);
    return kExitBadInput;
}

// --seed and --max-steps into `ro`; false (said on stderr) when one is not a non-negative integer.
bool parseOverrides(const Options& o, RunOptions& ro) {
    std::uint64_t n = 0;
    if (o.isSet("seed")) {
        if (!parseUnsigned(o.value("seed"), n)) {
            std::fprintf(stderr, "protoplan run: --seed must be a non-negative integer, got \"%s\"\n", qPrintable(o.value("seed")));
            return false;
        }
        ro.seed = n;
    }
    if (o.isSet("max-steps")) {
        if (!parseUnsigned(o.value("max-steps"), n) || n > std::uint64_t(std::numeric_limits<std::int64_t>::max())) {
            std::fprintf(stderr, "protoplan run: --max-steps must be an integer in [0, 9223372036854775807], got \"%s\"\n",
                         qPrintable(o.value("max-steps")));
            return false;
        }
        ro.maxSteps = std::int64_t(n);
    }
    return true;
}

void logPlugins(const PluginRegistry& registry, RunLog& log) {
    for (const auto& e : registry.providers())
        log.line("plugins: " + std::string(sdk::kindName(e.kind)) + " \"" + e.name + "\" " + e.version + " from " + e.library);
    for (const auto& r : registry.rejections()) log.line("plugins: rejected " + r.path + ": " + r.reason);
}

// The planning loop with its progress lines (stderr unless quiet, and run.log); false, with the
// failure in `result`, when something inside threw (an internal error: a broken contract).
bool plan(Engine& engine, RunLog& log, bool quiet, RunResult& result) {
    try {
        result = engine.run([&](const Progress& p) {
            char buf[256];
            std::snprintf(buf, sizeof buf, "step %lld  t %.3f s  to goal %.4g m  %.0f steps/s  ETA %s",
                          (long long)p.step, p.simTime, p.distanceToGoal, p.stepsPerSecond,
                          p.etaSeconds < 0 ? "?" : (std::to_string(int(p.etaSeconds + 0.5)) + " s").c_str());
            log.line(std::string("engine: ") + buf);
            if (!quiet) std::fprintf(stderr, "%s\n", buf);
        });
        return true;
    } catch (const std::exception& e) {
        const std::string why = std::string("internal error: ") + e.what();
        std::fprintf(stderr, "protoplan: %s\n", why.c_str());
        log.line("engine: " + why);
        result = RunResult{};
        result.status = "failed";
        result.reason = why;
        return false;
    }
}

}  // namespace

int cmdRun(const QStringList& args) {
    Options o("run STUDY --out DIR [--quiet] [--seed N] [--max-steps N] [--no-cache] [--plugin-dir DIR]", {"STUDY"});
    o.add({"out", "Directory for metrics.json, trajectory.json/.csv and run.log.", "DIR"});
    o.add({{"q", "quiet"}, "No progress on stderr."});
    o.add({"seed", "Overrides the study's seed.", "N"});
    o.add({"max-steps", "Overrides simulation.max_steps.", "N"});
    o.add({"no-cache", "Neither read nor write cached distance fields, roadmaps and shaders."});
    // Ctrl-C from now on stops the run cleanly (a second one at once; cli/signals.h).
    setGraceful();
    if (!o.parse(args)) return o.helped() ? kExitOk : kExitBadInput;
    if (!o.isSet("out") || o.value("out").isEmpty()) {
        std::fprintf(stderr, "protoplan run: --out DIR is required\n");
        return kExitBadInput;
    }
    RunOptions ro;
    if (!parseOverrides(o, ro)) return kExitBadInput;
    const bool quiet = o.isSet("quiet");
    const std::string out = o.value("out").toStdString();
    const std::string studyPath = o.positional(0);
    const std::string logPath = (std::filesystem::path(out) / "run.log").string();
    const std::string metricsPath = (std::filesystem::path(out) / "metrics.json").string();
    if (o.isSet("no-cache")) sdk::setCacheEnabled(false);
    // The run folder before anything is loaded or planned: a bad one is bad input, now.
    if (const std::string why = prepareOutputDirectory(out); !why.empty()) {
        std::fprintf(stderr, "protoplan run: %s; nothing was run\n", why.c_str());
        return kExitBadInput;
    }
    RunLog log;
    log.line("protoplan: " + versionLine());
    log.line("protoplan: " + joinArgs(args));
    log.line("protoplan: started " + utcNow());

    const auto t0 = std::chrono::steady_clock::now();
    PluginRegistry registry;
    registry.loadDirectories(PluginRegistry::searchPath(o.pluginDirs()));
    const double pluginsMs = msSince(t0);
    logPlugins(registry, log);

    const auto t1 = std::chrono::steady_clock::now();
    LoadedStudy study = loadStudy(studyPath, registry);
    if (!study.ok()) return badInput(study.diagnostics, log, logPath);
    std::fputs(formatDiagnostics(study.diagnostics).c_str(), stderr);  // warnings
    const sdk::SceneModel& model = *study.model;
    log.line("study: \"" + model.name + "\" from " + studyPath + " (sha256 " + model.studySha256 + "), " +
             std::to_string(model.bodies.size()) + " bodies, " + std::to_string(model.triangleCount()) +
             " triangles, " + std::to_string(model.collisionPairs.size()) + " collision pairs");
    sdk::Diagnostics diag;
    auto components = createComponents(model, registry, diag);
    locateInStudy(studyPath, diag);
    if (!components) return badInput(diag, log, logPath);
    const double loadMs = msSince(t1);

    const auto t2 = std::chrono::steady_clock::now();
    ro.stop = &stopFlag();
    ro.maxBacktracks = study.engine.maxBacktracks;
    ro.clearanceEvery = study.engine.clearanceEvery;
    ro.route = study.engine.route;
    // Pictures are drawn while the run plans, from each state as it is recorded.
    const PictureOutputs pictureSpec = pictureOutputs(study.outputs);
    std::unique_ptr<PictureSession> pictures;
    std::string pictureError;
    if (pictureSpec.frames || pictureSpec.video) {
        pictures = startPicturesInModule(model, pictureSpec, out, &stopFlag(), pictureError);
        if (pictures) ro.onRecord = [p = pictures.get()](const Trajectory& header, const TrajectoryState& s) { p->push(header, s); };
    }
    Engine engine(model, *components, ro);
    std::vector<std::string> prepLog;
    if (!engine.prepare(diag, prepLog)) {
        locateInStudy(studyPath, diag);
        return badInput(diag, log, logPath);
    }
    log.lines(prepLog);
    for (auto* c : components->soft) log.line("engine: soft " + c->describe() + ", priority " + std::to_string(c->priority()));
    for (auto* c : components->hard) log.line("engine: hard " + c->describe());
    const double prepareMs = msSince(t2);
    const nlohmann::json startup = {{"plugins", pluginsMs}, {"study_load", loadMs}, {"prepare", prepareMs},
                                    {"total", pluginsMs + loadMs + prepareMs}};
    const std::uint64_t seed = ro.seed.value_or(model.seed);
    nlohmann::json prov = provenance(model, registry, components->provenance, seed, joinArgs(args));
    prov["files_read"] = study.filesRead;

    // metrics.json first, as "running" (replaced at the end): whatever happens from here, the
    // folder holds a metrics.json that says what became of the run. It doubles as the check
    // that the folder takes files (a full disk is bad input now, not after the planning).
    if (const std::string e = sdk::writeFileAtomically(metricsPath, runningMetricsJson(model, prov, startup).dump(2) + "\n"); !e.empty()) {
        std::fprintf(stderr, "protoplan run: %s; nothing was run\n", e.c_str());
        return kExitBadInput;
    }
    setEmergencyExitCode(kExitFailed);
    armEmergency(metricsPath, interruptedMetricsJson(model, prov, startup,
                                                     "stopped at once by a second signal during planning; no trajectory or "
                                                     "other output of this run was written")
                                      .dump(2) + "\n");
    RunResult result;
    if (!plan(engine, log, quiet, result)) {
        sdk::writeFileAtomically(metricsPath, metricsJson(model, result, prov, startup).dump(2) + "\n");
        disarmEmergency();
        log.write(logPath);
        return kExitInternal;
    }
    for (const auto& b : result.backtracks)
        log.line("engine: backtrack at step " + std::to_string(b.step) + " for robot \"" + b.robot + "\": " + b.reason +
                 "; new guiding path of " + std::to_string(b.path.size()) + " milestones from the last valid one");
    if (const auto& v = result.verification) {
        char b[320];
        std::snprintf(b, sizeof b, "verify: %zu states and %zu motions, %zu collision checks at resolution %.3g m (%s), %.2f s beside the loop, "
                                   "%.2f s waited after it: %s",
                      v->states, v->motions, v->samples, v->resolution, v->resolutionRule.c_str(), v->seconds, result.verificationWait,
                      !result.verificationComplete ? "not checked to the end" : v->valid() ? "valid"
                                                                                           : (std::to_string(v->violations.size()) + " violation(s)").c_str());
        log.line(b);
        for (std::size_t i = 0; i < v->violations.size() && i < 10; ++i) log.line("verify: " + v->violations[i]);
        for (const auto& e : v->errors) log.line("verify: error: " + e);
    }
    log.line("engine: " + result.status + ": " + result.reason);
    log.line("engine: " + std::to_string(result.steps) + " steps, " + std::to_string(result.simTime) +
             " s simulated, " + std::to_string(result.wallSeconds) + " s wall");

    const int written = writeRunOutputs({model, study, registry, ro, prov, startup, out, logPath, quiet, log, pictures.get(), pictureError}, result);
    disarmEmergency();
    if (written != kExitOk) return written;
    if (!quiet || result.status != "reached_goal")
        std::fprintf(stderr, "%s: %s (%lld steps, %.3f s simulated, %.2f s wall)\n", result.status.c_str(),
                     result.reason.c_str(), (long long)result.steps, result.simTime, result.wallSeconds);
    return result.status == "reached_goal" ? kExitOk : kExitFailed;
}

}  // namespace protoplan::app::cli
