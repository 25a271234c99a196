#include "render/frames.h"

#include "render/framing.h"
#include "render/image_io.h"
#include "render/renderer.h"
#include "report/output_names.h"
#include "study/limits.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <mutex>
#include <thread>

#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

namespace protoplan::app {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

sdk::Aabb startBox(const sdk::SceneModel& model) {
    sdk::Aabb box;
    for (const auto& b : model.bodies)
        if (!b.localBounds.empty()) box.extend(b.localBounds.transformed(b.initialPose));
    return box;
}

// One state to draw: as a frame of every view, as a video frame, or both.
struct Job {
    TrajectoryState state;
    std::vector<std::vector<sdk::Vec3>> traces;
    bool frame = false, video = false;
};

class Session final : public PictureSession {
public:
    Session(const sdk::SceneModel& model, const PictureOutputs& o, std::string outDir, std::optional<std::string> view,
            std::optional<std::int64_t> every, bool threaded, std::optional<sdk::Aabb> region, const std::atomic<bool>* stop)
        : model_(model), o_(o), out_(std::move(outDir)), view_(std::move(view)), threaded_(threaded), forcedRegion_(region), stop_(stop) {
        framesOn_ = o.frames || every.has_value();
        videoOn_ = o.video && !view_;
        everyOverride_ = every;
        every_ = std::max<std::int64_t>(1, every.value_or(o.every));
    }

    ~Session() override {
        stopThread();
        stopEncoder();
    }

    void push(const Trajectory& header, const TrajectoryState& s) override {
        if (!framesOn_ && !videoOn_) return;
        if (stopped()) {
            skipped_ = true;
            return;
        }
        if (!started_) start(header);
        for (std::size_t r = 0; r < model_.robots.size(); ++r) {
            const int body = model_.robots[r].referenceBody;
            if (std::size_t(body) < s.poses.size()) traces_[r].push_back(model_.robots[r].reference(s.poses[body]).position);
        }
        Job job;
        job.frame = framesOn_ && s.step % every_ == 0;
        job.video = videoOn_ && wantVideo(s);
        if (job.frame) lastFrameStep_ = s.step;
        if (!job.frame && !job.video) return;
        job.state = s;
        job.traces = traces_;
        submit(std::move(job));
    }

    PictureResult finish(const Trajectory& full) override {
        const auto t0 = Clock::now();
        if (stopped()) skipped_ = true;
        else if (started_ && !full.states.empty()) {
            // The last state: always a frame, a video frame when it moved.
            const TrajectoryState& last = full.states.back();
            Job job;
            job.frame = framesOn_ && lastFrameStep_ != last.step;
            job.video = videoOn_ && lastVideoStep_ != last.step && moved(last);
            if (job.frame || job.video) {
                job.state = last;
                job.traces = traces_;
                submit(std::move(job));
            }
        }
        stopThread();
        closeVideo();
        r_.setupSeconds += setupSeconds_;
        r_.waitSeconds = since(t0);
        if (skipped_) {
            // Stopped by a signal: the frames written so far, no video (closeVideo() removed it).
            r_.interrupted = true;
            r_.video.clear();
            r_.codec.clear();
            r_.videoFrames = 0;
        }
        if (started_ && !skipped_ && !forcedRegion_ && !staysInPrediction(model_, full) && r_.error.empty()) {
            // The robots left the predicted region: everything again, framed on where they went.
            const auto t1 = Clock::now();
            Session again(model_, o_, out_, view_, everyOverride_, false, framingRegion(model_, full), stop_);
            for (const auto& s : full.states) again.push(full, s);
            PictureResult r = again.finish(full);
            r.reframed = true;
            r.waitSeconds = r_.waitSeconds + since(t1);
            r.renderSeconds += r_.renderSeconds;
            r.encodeSeconds += r_.encodeSeconds;
            r.rendered += r_.rendered;
            return r;
        }
        // Key frames: the first, the last and up to four between, evenly.
        const std::size_t n = r_.frames.size();
        for (std::size_t k = 0; k < std::min<std::size_t>(n, 6); ++k) {
            const std::size_t idx = n <= 6 ? k : std::size_t(std::llround(double(k) * double(n - 1) / 5.0));
            r_.keyframes.push_back(r_.frames[idx]);
        }
        r_.viewpoint = viewpoint_;
        r_.videoStillSkipped = stillSkipped_;
        return r_;
    }

private:
    void start(const Trajectory& header) {
        started_ = true;
        header_.bodies = header.bodies;
        header_.deformable = header.deformable;
        header_.guides = header.guides;
        traces_.assign(model_.robots.size(), {});
        region_ = forcedRegion_ ? *forcedRegion_ : predictedRobotRegion(model_, header.guides);
        sdk::Aabb scene = startBox(model_);
        scene.extend(region_);
        cams_ = cameras(model_, o_.settings, region_, scene, &viewpoint_);
        if (view_) std::erase_if(cams_, [&](const Camera& c) { return c.name != *view_; });
        if (view_ && cams_.empty()) {
            r_.error = "no view named \"" + *view_ + "\"";
            framesOn_ = videoOn_ = false;
            return;
        }
        for (const auto& cam : cams_)
            if (!isPlainOutputName(cam.name)) {
                r_.error = "view name \"" + cam.name + "\" is not a plain name (frames/<name>/)";
                framesOn_ = videoOn_ = false;
                return;
            }
        videoCam_ = 0;
        for (std::size_t i = 0; i < cams_.size(); ++i)
            if (cams_[i].name == o_.videoView) videoCam_ = i;
        grid_ = region_.empty() ? scene : region_;
        moveTolerance_ = std::max(region_.empty() ? scene.extents().norm() : region_.extents().norm(), 1e-9) / 2000;
        if (threaded_) worker_ = std::thread([this] { work(); });
    }

    // Video frames every speed / fps simulated seconds, those where something moved.
    bool wantVideo(const TrajectoryState& s) {
        const double period = o_.speed / std::max(o_.fps, 1e-9);
        if (!videoStarted_) {
            videoStarted_ = true;
            nextVideoTime_ = s.time + period;
            lastVideo_ = s.poses;
            lastVideoVertices_ = s.vertices;
            lastVideoStep_ = s.step;
            return true;
        }
        if (s.time + 1e-12 * std::max(1.0, std::abs(s.time)) < nextVideoTime_) return false;
        while (nextVideoTime_ <= s.time + 1e-12 * std::max(1.0, std::abs(s.time))) nextVideoTime_ += period;
        if (!moved(s)) {
            ++stillSkipped_;
            return false;
        }
        lastVideo_ = s.poses;
        lastVideoVertices_ = s.vertices;
        lastVideoStep_ = s.step;
        return true;
    }

    bool moved(const TrajectoryState& s) const {
        if (s.poses.size() != lastVideo_.size() || s.vertices.size() != lastVideoVertices_.size()) return true;
        for (std::size_t i = 0; i < s.poses.size(); ++i) {
            if ((s.poses[i].position - lastVideo_[i].position).norm() > moveTolerance_) return true;
            if (s.poses[i].orientation.angularDistance(lastVideo_[i].orientation) > 0.05 * M_PI / 180) return true;
        }
        for (std::size_t d = 0; d < s.vertices.size(); ++d) {
            if (s.vertices[d].size() != lastVideoVertices_[d].size()) return true;
            for (std::size_t k = 0; k < s.vertices[d].size(); ++k)
                if ((s.vertices[d][k] - lastVideoVertices_[d][k]).norm() > moveTolerance_) return true;
        }
        return false;
    }

    void submit(Job job) {
        if (!threaded_) {
            draw(job);
            return;
        }
        std::lock_guard lock(mutex_);
        queue_.push_back(std::move(job));
        ready_.notify_one();
    }

    void work() {
        // Below the planner: the pictures take the time the run leaves over, and the run's
        // step times stay what they are without pictures. The GL context (and llvmpipe's
        // threads, which inherit it) is made on this thread.
        setpriority(PRIO_PROCESS, pid_t(syscall(SYS_gettid)), 10);
        for (;;) {
            Job job;
            {
                std::unique_lock lock(mutex_);
                ready_.wait(lock, [&] { return done_ || !queue_.empty(); });
                if (queue_.empty()) return;
                job = std::move(queue_.front());
                queue_.pop_front();
            }
            try {
                draw(job);
            } catch (const std::exception& e) {
                if (r_.error.empty()) r_.error = std::string("rendering failed: ") + e.what();
            }
        }
    }

    void stopThread() {
        if (!worker_.joinable()) return;
        {
            std::lock_guard lock(mutex_);
            done_ = true;
            ready_.notify_one();
        }
        worker_.join();
    }

    bool ensureRenderer() {
        if (renderer_) return true;
        if (!r_.error.empty()) return false;
        const auto t0 = Clock::now();
        std::string error;
        renderer_ = Renderer::create(o_.settings.width, o_.settings.height, o_.settings.samples, error);
        setupSeconds_ += since(t0);
        if (!renderer_) r_.error = error;
        return renderer_ != nullptr;
    }

    // On the session's thread (or the caller's when not threaded): the job's pictures, drawn
    // here and handed to the encoder (PNG and video on a thread of their own: after the run
    // the drawing and the encoding share the two cores).
    void draw(const Job& job) {
        if (!r_.error.empty() || !ensureRenderer()) return;
        const auto t0 = Clock::now();
        const RenderScene scene = snapshot(model_, header_.deformable, job.state, job.traces, header_.guides, o_.settings, grid_);
        r_.renderSeconds += since(t0);
        std::string error;
        bool videoDone = false;
        if (job.frame) {
            for (std::size_t c = 0; c < cams_.size(); ++c) {
                if (!render(scene, cams_[c], error)) return;
                char name[64];
                std::snprintf(name, sizeof name, "step_%06lld.png", (long long)job.state.step);
                const std::string rel = "frames/" + cams_[c].name + "/" + name;
                if (c == 0) {
                    r_.frames.push_back(rel);
                    r_.frameSteps.push_back(job.state.step);
                }
                const bool video = job.video && c == videoCam_;
                videoDone = videoDone || video;
                encode({image_, rel, video});
            }
        }
        if (job.video && !videoDone) {
            if (!render(scene, cams_[videoCam_], error)) return;
            encode({image_, "", true});
        }
    }

    bool render(const RenderScene& scene, const Camera& cam, std::string& error) {
        if (stopped()) {
            skipped_ = true;
            return false;
        }
        if (std::uint64_t(r_.rendered) >= kMaxImages) {
            r_.error = "these settings make more than " + std::to_string(kMaxImages) +
                       " images; at most that many are rendered in one go (a larger frames.every, --every N, or a lower video fps)";
            return false;
        }
        const auto t0 = Clock::now();
        const bool ok = renderer_->render(cam.seeThrough.empty() ? scene : seenBy(scene, cam), cam, image_, error);
        r_.renderSeconds += since(t0);
        ++r_.rendered;
        if (!ok) r_.error = error;
        return ok;
    }

    // One image to encode: as a PNG at `png` (relative; empty: none), as a video frame.
    struct Encoding {
        Image image;
        std::string png;
        bool video = false;
    };

    void encode(Encoding e) {
        if (!threaded_) {
            write(e);
            return;
        }
        std::lock_guard lock(encodeMutex_);
        if (!encoder_.joinable()) encoder_ = std::thread([this] { encodeLoop(); });
        encodeQueue_.push_back(std::move(e));
        encodeReady_.notify_one();
    }

    void encodeLoop() {
        setpriority(PRIO_PROCESS, pid_t(syscall(SYS_gettid)), 10);
        for (;;) {
            Encoding e;
            {
                std::unique_lock lock(encodeMutex_);
                encodeReady_.wait(lock, [&] { return encodeDone_ || !encodeQueue_.empty(); });
                if (encodeQueue_.empty()) return;
                e = std::move(encodeQueue_.front());
                encodeQueue_.pop_front();
            }
            try {
                write(e);
            } catch (const std::exception& x) {
                if (encodeError_.empty()) encodeError_ = std::string("encoding failed: ") + x.what();
            }
        }
    }

    // On the encoder's thread (the caller's when not threaded): its own fields only.
    void write(const Encoding& e) {
        if (!encodeError_.empty()) return;
        if (stopped()) {  // drawn but not written: left out of the result's frames
            skipped_ = true;
            return;
        }
        const auto t0 = Clock::now();
        if (!e.png.empty()) {
            if (const std::string err = writePngInside(out_, e.png, e.image); !err.empty()) encodeError_ = err;
            else written_.push_back(e.png);
        }
        if (e.video && encodeError_.empty()) {
            if (!writer_) {
                writer_ = std::make_unique<VideoWriter>((std::filesystem::path(out_) / "video.mp4").string(), o_.settings.width, o_.settings.height, o_.fps);
                if (!writer_->ok()) encodeError_ = writer_->error();
            }
            if (encodeError_.empty()) writer_->write(e.image);
        }
        encodeSeconds_ += since(t0);
    }

    void stopEncoder() {
        if (encoder_.joinable()) {
            {
                std::lock_guard lock(encodeMutex_);
                encodeDone_ = true;
                encodeReady_.notify_one();
            }
            encoder_.join();
        }
    }

    // After both threads: the video finished and the encoder's results in r_.
    void closeVideo() {
        stopEncoder();
        const auto t0 = Clock::now();
        if (skipped_) {
            // Only what was written; the writer's destructor removes the unfinished video.
            std::vector<std::string> frames;
            std::vector<std::int64_t> steps;
            for (std::size_t i = 0; i < r_.frames.size(); ++i)
                if (std::find(written_.begin(), written_.end(), r_.frames[i]) != written_.end()) {
                    frames.push_back(r_.frames[i]);
                    steps.push_back(r_.frameSteps[i]);
                }
            r_.frames = std::move(frames);
            r_.frameSteps = std::move(steps);
        } else if (writer_ && encodeError_.empty()) {
            if (const std::string e = writer_->close(); !e.empty()) encodeError_ = e;
            else {
                r_.video = "video.mp4";
                r_.codec = writer_->codec();
                r_.videoFrames = writer_->frames();
            }
        }
        writer_.reset();
        encodeSeconds_ += since(t0);
        r_.encodeSeconds += encodeSeconds_;
        if (r_.error.empty() && !encodeError_.empty()) r_.error = encodeError_;
    }

    const sdk::SceneModel& model_;
    const PictureOutputs o_;
    const std::string out_;
    const std::optional<std::string> view_;
    const bool threaded_;
    const std::optional<sdk::Aabb> forcedRegion_;
    const std::atomic<bool>* const stop_;
    // Something was left undrawn or unwritten because `stop_` was raised (any thread).
    std::atomic<bool> skipped_{false};
    bool stopped() const { return stop_ && stop_->load(); }
    bool framesOn_ = false, videoOn_ = false;
    std::int64_t every_ = 1;
    // The caller's side.
    bool started_ = false;
    Trajectory header_;
    std::vector<std::vector<sdk::Vec3>> traces_;
    sdk::Aabb region_, grid_;
    std::vector<Camera> cams_;
    std::size_t videoCam_ = 0;
    std::string viewpoint_;
    std::optional<std::int64_t> everyOverride_;
    int stillSkipped_ = 0;
    bool videoStarted_ = false;
    double nextVideoTime_ = 0, moveTolerance_ = 0;
    std::vector<sdk::Pose> lastVideo_;
    std::vector<std::vector<sdk::Vec3>> lastVideoVertices_;
    std::int64_t lastFrameStep_ = -1, lastVideoStep_ = -1;
    // The drawing side.
    std::unique_ptr<Renderer> renderer_;
    std::unique_ptr<VideoWriter> writer_;
    Image image_;
    double setupSeconds_ = 0;
    PictureResult r_;
    std::thread worker_;
    // The encoder's side.
    std::thread encoder_;
    std::mutex encodeMutex_;
    std::condition_variable encodeReady_;
    std::deque<Encoding> encodeQueue_;
    bool encodeDone_ = false;
    std::string encodeError_;
    std::vector<std::string> written_;  // the PNGs written, relative
    double encodeSeconds_ = 0;
    std::mutex mutex_;
    std::condition_variable ready_;
    std::deque<Job> queue_;
    bool done_ = false;
};

}  // namespace

std::vector<Camera> cameras(const sdk::SceneModel& model, const RenderSettings& settings, const sdk::Aabb& region, const sdk::Aabb& scene,
                            std::string* viewpoint) {
    std::vector<Camera> out = settings.views;
    if (out.empty()) {
        Framing f = autoFraming(model, region, double(settings.width) / settings.height);
        out.push_back(f.camera);
        out.back().seeThrough = f.seeThrough;
        if (viewpoint) *viewpoint = f.viewpoint + (f.seeThrough.empty() ? "" : ", see-through");
    }
    sdk::Aabb clip = scene;
    clip.extend(region);
    for (auto& c : out) setClipPlanes(c, clip);
    return out;
}

std::unique_ptr<PictureSession> startPictures(const sdk::SceneModel& model, const PictureOutputs& outputs, const std::string& outDir,
                                              const std::optional<std::string>& view, std::optional<std::int64_t> every, bool threaded,
                                              const std::atomic<bool>* stop) {
    return std::make_unique<Session>(model, outputs, outDir, view, every, threaded, std::nullopt, stop);
}

PictureResult renderPictures(const sdk::SceneModel& model, const Trajectory& t, const PictureOutputs& o, const std::string& outDir,
                             const std::optional<std::string>& view, std::optional<std::int64_t> every, const std::atomic<bool>* stop) {
    if ((!o.frames && !o.video && !every) || t.states.empty()) return {};
    // The cost, before anything is drawn: frames of every view, and at most one video frame
    // per `speed / fps` simulated seconds.
    const std::uint64_t views = view ? 1 : std::max<std::size_t>(1, o.settings.views.size());
    const std::int64_t stride = std::max<std::int64_t>(1, every.value_or(o.every));
    std::uint64_t images = 0;
    if (o.frames || every)
        for (std::size_t i = 0; i < t.states.size(); ++i)
            if (t.states[i].step % stride == 0 || i + 1 == t.states.size()) images += views;
    if (o.video && !view) {
        const double span = std::max(0.0, t.states.back().time - t.states.front().time);
        const double perVideo = span * std::max(o.fps, 1e-9) / std::max(o.speed, 1e-12) + 2;
        images += std::uint64_t(std::min(double(t.states.size()), perVideo));
    }
    if (images > kMaxImages) {
        PictureResult r;
        r.error = "these settings make " + std::to_string(images) + " images; at most " + std::to_string(kMaxImages) +
                  " are rendered in one go (a larger frames.every, --every N, or a lower video fps)";
        return r;
    }
    Session s(model, o, outDir, view, every, false, framingRegion(model, t), stop);
    for (const auto& state : t.states) s.push(t, state);
    return s.finish(t);
}

}  // namespace protoplan::app
