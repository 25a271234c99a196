#pragma once

// What a study asks for in pictures and what making them gave: parsed from the validated
// "outputs" object and reported in metrics.json. Plain data, shared by the host and the
// rendering module (render_module.h), which does the drawing and encoding.

#include "render/render_scene.h"

#include <nlohmann/json.hpp>

#include <cstdint>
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
    double setupSeconds = 0;  ///< loading the module and creating the renderer
    int rendered = 0;  ///< images rendered (frames and video)
    /// s the run waited for the pictures after planning (they are drawn while it plans).
    double waitSeconds = 0;
    bool reframed = false;  ///< the robots left the predicted region: drawn again after the run
    int videoStillSkipped = 0;  ///< video frames left out because nothing moved
    std::string viewpoint;  ///< of the automatic view: outside / inside (framing.h), "" with study views
    std::string error;  ///< why pictures are missing, empty when all were made
    bool interrupted = false;  ///< stopped by a signal: the frames listed were made, no video
};

/// The result as the "outputs" entry of metrics.json.
nlohmann::json pictureJson(const PictureResult& r);

}  // namespace protoplan::app
