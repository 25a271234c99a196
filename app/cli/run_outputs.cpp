#include "cli/run_outputs.h"

#include "cli/cli.h"
#include "cli/signals.h"
#include "engine/sampler_comparison.h"
#include "protoplan/util/io.h"
#include "render/render_module.h"
#include "replay/replay_gltf.h"
#include "report/coverage.h"
#include "report/html_report.h"
#include "report/metrics.h"
#include "report/series.h"
#include "report/trajectory.h"

#include <cstdio>
#include <filesystem>

namespace protoplan::app::cli {

int writeRunOutputs(const RunWrite& w, const RunResult& result) {
    namespace fs = std::filesystem;
    std::string err;
    bool interrupted = false;
    auto write = [&](const std::string& name, const std::string& content) {
        if (!err.empty()) return;
        err = sdk::writeFileInside(w.out, name, content);
    };
    const std::string metricsPath = (fs::path(w.out) / "metrics.json").string();
    write("trajectory.json", trajectoryJson(result.trajectory));
    if (w.study.outputs.value("trajectory_csv", true)) write("trajectory.csv", trajectoryCsv(result.trajectory));
    ReplaySummary replay;
    write("replay.glb", replayGlb(w.model, result.trajectory, replay));
    write("series.json", seriesJson(result).dump() + "\n");
    // Pictures after planning, from the recorded trajectory (never from the physics state).
    const PictureOutputs pictures = pictureOutputs(w.study.outputs);
    nlohmann::json metrics = metricsJson(w.model, result, w.provenance, w.startup);
    metrics["replay"] = {{"file", "replay.glb"}, {"bytes", replay.bytes}, {"meshes", replay.meshes}, {"triangles", replay.triangles},
                         {"animated_bodies", replay.animatedBodies}, {"samples", replay.samples}, {"stride", replay.stride},
                         {"unusable_states", replay.unusable}, {"viewpoint", replay.viewpoint}};
    // A second Ctrl-C from here on leaves the planning's figures, as interrupted.
    auto arm = [&](const std::string& why) {
        nlohmann::json m = metrics;
        m["status"] = "interrupted";
        m["reason"] = why + "; planning had ended: " + result.status + ": " + result.reason;
        armEmergency(metricsPath, m.dump(2) + "\n");
    };
    if (err.empty()) arm("stopped at once by a second signal after trajectory.json and series.json were written");
    if (!w.study.engine.compareSamplers.empty() && result.status != "interrupted") {
        if (!w.quiet) std::fprintf(stderr, "comparing samplers (%zu more)...\n", w.study.engine.compareSamplers.size());
        std::vector<std::string> lines;
        metrics["sampler_comparison"] = compareSamplers(w.model, w.study.engine, w.registry, w.options, result, lines);
        w.log.lines(lines);
    }
    if (const auto cov = coverageSpec(w.study.outputs, w.model)) {
        metrics["coverage"] = sprayCoverage(w.model, result.trajectory, *cov);
        w.log.line("report: coverage of " + cov->region + ": " + std::to_string(metrics["coverage"]["fraction"].get<double>()));
    }
    if (err.empty() && (pictures.frames || pictures.video)) {
        if (!w.quiet) std::fprintf(stderr, "finishing frames and video...\n");
        arm("stopped at once by a second signal while rendering: frames made so far are on disk, no video");
        PictureResult pr;
        if (w.pictures) pr = w.pictures->finish(result.trajectory);
        else pr.error = w.pictureError;
        metrics["outputs"] = pictureJson(pr);
        if (pr.interrupted) {
            // Truthful: the run did not finish what it was asked for.
            interrupted = true;
            metrics["status"] = "interrupted";
            metrics["reason"] = "interrupted by a signal while rendering (" + std::to_string(pr.frames.size()) +
                                " frames made, no video); planning had ended: " + result.status + ": " + result.reason;
            metrics["outputs"]["render_error"] = "interrupted by a signal";
            w.log.line("render: interrupted by a signal after " + std::to_string(pr.frames.size()) + " frames");
        }
        w.log.line("render: " + std::to_string(pr.rendered) + " images in " + std::to_string(pr.renderSeconds) + " s, encoding " +
                   std::to_string(pr.encodeSeconds) + " s, beside the planning; " + std::to_string(pr.waitSeconds) + " s waited after it" +
                   (pr.reframed ? " (drawn again: the robots left the predicted region)" : "") +
                   (pr.video.empty() ? "" : ", video " + pr.video + " (" + pr.codec + ", " + std::to_string(pr.videoFrames) + " frames, " +
                                                std::to_string(pr.videoStillSkipped) + " left out where nothing moved)"));
        if (!pr.error.empty()) {
            std::fprintf(stderr, "protoplan: %s\n", pr.error.c_str());
            w.log.line("render: " + pr.error);
        }
    }
    // The final metrics are what a second signal writes from now on: nothing can undo them.
    if (err.empty()) armEmergency(metricsPath, metrics.dump(2) + "\n");
    write("metrics.json", metrics.dump(2) + "\n");
    if (err.empty() && w.study.outputs.value("report", false)) {
        if (const std::string e = writeReport(w.out); !e.empty()) {
            std::fprintf(stderr, "protoplan: report: %s\n", e.c_str());
            w.log.line("report: " + e);
        } else {
            w.log.line("report: wrote report.html");
        }
    }
    if (!err.empty()) {
        std::fprintf(stderr, "protoplan: %s\n", err.c_str());
        w.log.line("report: " + err);
        w.log.write(w.logPath);
        return kExitInternal;
    }
    w.log.line("report: wrote trajectory.json" + std::string(w.study.outputs.value("trajectory_csv", true) ? ", trajectory.csv" : "") +
             ", series.json, metrics.json to " + w.out);
    if (const std::string e = w.log.write(w.logPath); !e.empty()) {
        std::fprintf(stderr, "protoplan: %s\n", e.c_str());
        return kExitInternal;
    }
    if (interrupted) {
        std::fprintf(stderr, "interrupted: %s\n", metrics["reason"].get<std::string>().c_str());
        return kExitFailed;
    }
    return kExitOk;
}

}  // namespace protoplan::app::cli
