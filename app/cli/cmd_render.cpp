#include "cli/cli.h"
#include "cli/options.h"
#include "cli/out_dir.h"
#include "cli/saved_run.h"
#include "cli/signals.h"

#include "render/render_module.h"
#include "report/output_names.h"

#include <cstdio>

namespace protoplan::app::cli {

// protoplan render STUDY TRAJECTORY --out DIR [--view NAME] [--every N]: re-renders a saved
// trajectory with the study's picture settings, without planning again.
int cmdRender(const QStringList& args) {
    Options o("render STUDY TRAJECTORY --out DIR [--view NAME] [--every N] [--plugin-dir DIR]", {"STUDY", "TRAJECTORY"});
    o.add({"out", "Directory for frames/<view>/step_NNNNNN.png and video.mp4.", "DIR"});
    o.add({"view", "Only this view (no video).", "NAME"});
    o.add({"every", "Steps between frames (overrides outputs.frames.every; frames are made even if the study asks for none).", "N"});
    if (!o.parse(args)) return o.helped() ? kExitOk : kExitBadInput;
    if (!o.isSet("out") || o.value("out").isEmpty()) {
        std::fprintf(stderr, "protoplan render: --out DIR is required\n");
        return kExitBadInput;
    }
    std::optional<std::int64_t> every;
    if (o.isSet("every")) {
        bool ok = false;
        const long long n = o.value("every").toLongLong(&ok);
        if (!ok || n < 1) {
            std::fprintf(stderr, "protoplan render: --every must be a positive number of steps, got \"%s\"\n", qPrintable(o.value("every")));
            return kExitBadInput;
        }
        every = n;
    }
    const std::string out = o.value("out").toStdString();
    if (const std::string why = prepareOutputDirectory(out); !why.empty()) {
        std::fprintf(stderr, "protoplan render: %s\n", why.c_str());
        return kExitBadInput;
    }
    SavedRun saved;
    if (!loadSavedRun(o.positional(0), o.positional(1), o.pluginDirs(), saved)) return kExitBadInput;
    const auto& study = saved.study;
    const auto& trajectory = saved.trajectory;
    PictureOutputs pictures = pictureOutputs(study.outputs);
    if (every) pictures.frames = true;
    std::optional<std::string> view;
    if (o.isSet("view")) {
        view = o.value("view").toStdString();
        if (!isPlainOutputName(*view)) {
            std::fprintf(stderr, "protoplan render: --view \"%s\" is not a view name (1 to 64 letters, digits, '_', '-' or '.', not "
                                 "starting with '.')\n", view->c_str());
            return kExitBadInput;
        }
    }
    if (!pictures.frames && !pictures.video) {
        std::fprintf(stderr, "protoplan render: the study asks for no frames or video; give --every N\n");
        return kExitBadInput;
    }
    const PictureResult r = renderPicturesInModule({*study.model, *trajectory, pictures, out, view, every, &stopFlag()});
    if (r.interrupted) {
        std::fprintf(stderr, "protoplan render: interrupted by a signal after %zu frames (no video)\n", r.frames.size());
        return kExitFailed;
    }
    if (!r.error.empty()) {
        std::fprintf(stderr, "protoplan render: %s\n", r.error.c_str());
        const bool bad = r.error.rfind("no view named", 0) == 0 || r.error.rfind("these settings make", 0) == 0;
        return bad ? kExitBadInput : kExitInternal;
    }
    std::printf("rendered %d images (%zu frames%s) in %.2f s, encoding %.2f s\n", r.rendered, r.frames.size(),
                r.video.empty() ? "" : (", " + r.video + ", " + std::to_string(r.videoFrames) + " frames, " + r.codec).c_str(),
                r.renderSeconds, r.encodeSeconds);
    return kExitOk;
}

}  // namespace protoplan::app::cli
