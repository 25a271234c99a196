#pragma once

// Renders a recorded trajectory into the pictures a study asks for: PNG frames every N steps
// (and the last state) for each view, named frames/<view>/step_<NNNNNN>.png, a set of key frames
// for the report, and an MP4 video of one view at a chosen frame rate and playback speed.
// Part of the rendering module; the host reaches it through render_module.h.

#include "render/pictures.h"
#include "report/trajectory.h"
#include "protoplan/scene_model.h"

#include <atomic>
#include <optional>
#include <string>
#include <vector>

namespace protoplan::app {

/// Renders into `outDir`; `view` restricts frames to one view, `every` overrides the stride.
/// Polls `stop` before every image: once it is raised no more are made (the result says
/// `interrupted`; frames written so far are listed, the unfinished video is removed). More than
/// kMaxImages images (study/limits.h) are refused before any is drawn.
PictureResult renderPictures(const sdk::SceneModel& model, const Trajectory& trajectory, const PictureOutputs& outputs,
                             const std::string& outDir, const std::optional<std::string>& view = std::nullopt,
                             std::optional<std::int64_t> every = std::nullopt, const std::atomic<bool>* stop = nullptr);

/// The cameras a study's settings give for `bounds` (its views, or one framed automatically).
std::vector<Camera> cameras(const RenderSettings& settings, const sdk::Aabb& bounds);

}  // namespace protoplan::app
