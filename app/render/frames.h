#pragma once

// Renders recorded states into the pictures a study asks for: PNG frames every N steps (and the
// last state) for each view, named frames/<view>/step_<NNNNNN>.png, a set of key frames for the
// report, and an MP4 video of one view. A PictureSession takes the states one by one as they
// are recorded — during the run, on a thread of its own, so pictures cost little wall time —
// or from a saved trajectory; either way a frame is a pure function of the model and the
// recorded states. Part of the rendering module; the host reaches it through render_module.h.
//
// Video frames are taken every `speed / fps` simulated seconds, and a frame in which nothing
// moved since the last one (no body by more than 1/2000 of the framed region, no turn over
// 0.05 degrees) is left out: the video follows the motion and skips where nothing happens.

#include "render/pictures.h"
#include "report/trajectory.h"
#include "protoplan/scene_model.h"

#include <atomic>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace protoplan::app {

class PictureSession {
public:
    virtual ~PictureSession() = default;
    /// The next recorded state, in order; `header` holds the trajectory's bodies, deformable
    /// bodies and guiding paths (its states need not be filled in). Cheap for the caller: the
    /// drawing happens on the session's thread.
    virtual void push(const Trajectory& header, const TrajectoryState& state) = 0;
    /// Draws what is left (the last state's frame), waits for the thread and returns what was
    /// made. `full` is the whole trajectory pushed; where its robots left the region the frames
    /// were framed on (framing.h), everything is drawn again framed on their real region.
    virtual PictureResult finish(const Trajectory& full) = 0;
};

/// A session writing into `outDir`; `view` restricts frames to one view, `every` overrides the
/// stride; `threaded`: draw on a thread of the session's (false: inside push() and finish()).
/// `stop` (a signal's flag) is polled before every image: once it is raised no more are made
/// (the result says `interrupted`; the frames written so far are listed; the unfinished video
/// is removed). View names must be plain names (frames/<name>/), and a session draws at most
/// kMaxImages images (study/limits.h): the rest is refused with an error.
std::unique_ptr<PictureSession> startPictures(const sdk::SceneModel& model, const PictureOutputs& outputs, const std::string& outDir,
                                              const std::optional<std::string>& view = std::nullopt,
                                              std::optional<std::int64_t> every = std::nullopt, bool threaded = true,
                                              const std::atomic<bool>* stop = nullptr);

/// Renders a saved trajectory into `outDir` (a session fed with its states); more than
/// kMaxImages images are refused before any is drawn.
PictureResult renderPictures(const sdk::SceneModel& model, const Trajectory& trajectory, const PictureOutputs& outputs,
                             const std::string& outDir, const std::optional<std::string>& view = std::nullopt,
                             std::optional<std::int64_t> every = std::nullopt, const std::atomic<bool>* stop = nullptr);

/// The cameras a study's settings give for the framed region (its views, or one framed
/// automatically: autoFraming(), whose viewpoint goes to `viewpoint`); `scene` (every body's
/// box) sets the clip planes.
std::vector<Camera> cameras(const sdk::SceneModel& model, const RenderSettings& settings, const sdk::Aabb& region, const sdk::Aabb& scene,
                            std::string* viewpoint = nullptr);

}  // namespace protoplan::app
