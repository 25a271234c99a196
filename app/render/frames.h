#pragma once

// Renders a recorded trajectory into the pictures a study asks for: PNG frames every N steps
// (and the last state) for each view, named frames/<view>/step_<NNNNNN>.png, a set of key frames
// for the report, and an MP4 video of one view at a chosen frame rate and playback speed.

#include "render/render_scene.h"
#include "report/trajectory.h"
#include "protoplan/scene_model.h"

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

namespace protoplan::app {

struct PictureOutputs {
    bool frames = false;
    std::int64_t every = 100;  ///< steps between frames
    bool video = false;
    double fps = 30;
    double speed = 1;  ///< simulated seconds per second of video
    std::string videoView;  ///< empty: the first view
    RenderSettings settings;
};

/// The pictures part of a study's validated "outputs" object.
PictureOutputs pictureOutputs(const nlohmann::json& outputs);

struct PictureResult {
    std::vector<std::string> frames;     ///< paths relative to the output directory
    std::vector<std::int64_t> frameSteps;
    std::vector<std::string> keyframes;  ///< a few of `frames`: first, last and evenly between
    std::string video;                   ///< relative path, empty when none
    std::string codec;
    int videoFrames = 0;
    double renderSeconds = 0, encodeSeconds = 0;
    int rendered = 0;  ///< images rendered (frames and video)
    std::string error;  ///< why pictures are missing, empty when all were made
};

/// Renders into `outDir`; `view` restricts frames to one view, `every` overrides the stride.
PictureResult renderPictures(const sdk::SceneModel& model, const Trajectory& trajectory, const PictureOutputs& outputs,
                             const std::string& outDir, const std::optional<std::string>& view = std::nullopt,
                             std::optional<std::int64_t> every = std::nullopt);

/// The result as the "outputs" entry of metrics.json.
nlohmann::json pictureJson(const PictureResult& r);

/// The cameras a study's settings give for `bounds` (its views, or one framed automatically).
std::vector<Camera> cameras(const RenderSettings& settings, const sdk::Aabb& bounds);

}  // namespace protoplan::app
