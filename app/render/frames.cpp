#include "render/frames.h"

#include "render/image_io.h"
#include "render/renderer.h"
#include "report/output_names.h"
#include "study/limits.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>

namespace protoplan::app {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

}  // namespace

std::vector<Camera> cameras(const RenderSettings& settings, const sdk::Aabb& bounds) {
    std::vector<Camera> out = settings.views;
    if (out.empty()) {
        out.push_back(autoCamera(bounds, double(settings.width) / settings.height));
        out.back().name = "main";
    }
    for (auto& c : out) setClipPlanes(c, bounds);
    return out;
}

PictureResult renderPictures(const sdk::SceneModel& model, const Trajectory& t, const PictureOutputs& o,
                             const std::string& outDir, const std::optional<std::string>& view,
                             std::optional<std::int64_t> everyOverride, const std::atomic<bool>* stop) {
    PictureResult r;
    if ((!o.frames && !o.video && !everyOverride) || t.states.empty()) return r;
    auto stopped = [&] { return stop && stop->load(); };
    std::string error;
    const auto setup = Clock::now();
    auto renderer = Renderer::create(o.settings.width, o.settings.height, o.settings.samples, error);
    r.setupSeconds = since(setup);
    if (!renderer) {
        r.error = error;
        return r;
    }
    const sdk::Aabb bounds = sceneBounds(model, t);
    std::vector<Camera> cams = cameras(o.settings, bounds);
    if (view) {
        std::erase_if(cams, [&](const Camera& c) { return c.name != *view; });
        if (cams.empty()) {
            r.error = "no view named \"" + *view + "\"";
            return r;
        }
    }
    for (const auto& cam : cams)
        if (!isPlainOutputName(cam.name)) {
            r.error = "view name \"" + cam.name + "\" is not a plain name (frames/<name>/)";
            return r;
        }
    // The cost, before anything is drawn.
    const std::int64_t every = std::max<std::int64_t>(1, everyOverride.value_or(o.every));
    const double dt = t.states.size() > 1 ? (t.states.back().time - t.states.front().time) / double(t.states.size() - 1) : 1.0;
    // One video frame per `stride` recorded states: `speed` simulated seconds a second.
    const double strideD = std::round(o.speed / (o.fps * std::max(dt, 1e-12)));
    const std::size_t stride = strideD >= double(t.states.size()) ? t.states.size() : std::max<std::size_t>(1, std::size_t(std::max(strideD, 1.0)));
    std::uint64_t images = 0;
    if (o.frames || everyOverride)
        for (std::size_t i = 0; i < t.states.size(); ++i)
            if (t.states[i].step % every == 0 || i + 1 == t.states.size()) images += cams.size();
    if (o.video && !view) images += (t.states.size() + stride - 1) / stride;
    if (images > kMaxImages) {
        r.error = "these settings make " + std::to_string(images) + " images; at most " + std::to_string(kMaxImages) +
                  " are rendered in one go (a larger frames.every, --every N, or a lower video fps)";
        return r;
    }
    Image image;
    auto draw = [&](std::size_t index, const Camera& cam) {
        const auto t0 = Clock::now();
        const RenderScene scene = snapshot(model, t, index, o.settings, bounds);
        const bool ok = renderer->render(scene, cam, image, error);
        r.renderSeconds += since(t0);
        ++r.rendered;
        return ok;
    };
    namespace fs = std::filesystem;
    if (o.frames || everyOverride) {
        for (std::size_t i = 0; i < t.states.size() && !r.interrupted; ++i) {
            const bool last = i + 1 == t.states.size();
            if (t.states[i].step % every != 0 && !last) continue;
            for (const auto& cam : cams) {
                if (stopped()) {
                    r.interrupted = true;
                    break;
                }
                if (!draw(i, cam)) {
                    r.error = error;
                    return r;
                }
                char name[64];
                std::snprintf(name, sizeof name, "step_%06lld.png", (long long)t.states[i].step);
                const std::string rel = "frames/" + cam.name + "/" + name;
                const auto t0 = Clock::now();
                if (const std::string e = writePngInside(outDir, rel, image); !e.empty()) {
                    r.error = e;
                    return r;
                }
                r.encodeSeconds += since(t0);
                if (cam.name == cams.front().name) {
                    r.frames.push_back(rel);
                    r.frameSteps.push_back(t.states[i].step);
                }
            }
        }
        // Key frames: the first, the last and up to four between, evenly.
        const std::size_t n = r.frames.size();
        for (std::size_t k = 0; k < std::min<std::size_t>(n, 6); ++k) {
            const std::size_t idx = n <= 6 ? k : std::size_t(std::llround(double(k) * double(n - 1) / 5.0));
            r.keyframes.push_back(r.frames[idx]);
        }
    }
    if (o.video && !view && !r.interrupted) {
        const Camera* cam = &cams.front();
        for (const auto& c : cams)
            if (c.name == o.videoView) cam = &c;
        r.video = "video.mp4";
        VideoWriter writer((fs::path(outDir) / r.video).string(), o.settings.width, o.settings.height, o.fps);
        if (!writer.ok()) {
            r.error = writer.error();
            r.video.clear();
            return r;
        }
        r.codec = writer.codec();
        for (std::size_t i = 0; i < t.states.size(); i += stride) {
            if (stopped()) {  // the writer's destructor removes the unfinished file
                r.interrupted = true;
                r.video.clear();
                r.codec.clear();
                return r;
            }
            if (!draw(i, *cam)) {
                r.error = error;
                r.video.clear();
                return r;
            }
            const auto t0 = Clock::now();
            writer.write(image);
            r.encodeSeconds += since(t0);
        }
        const auto t0 = Clock::now();
        if (const std::string e = writer.close(); !e.empty()) {
            r.error = e;
            r.video.clear();
            return r;
        }
        r.encodeSeconds += since(t0);
        r.videoFrames = writer.frames();
    }
    return r;
}

}  // namespace protoplan::app
