#pragma once

// The rendering module: OSMesa and OpenCV's image and video codecs live in a library of their
// own (lib/protoplan/protoplan_render.so), loaded the first time a picture is asked for. Their
// ~230 shared libraries then cost nothing to the commands and runs that make no pictures
// (docs/architecture.md, "Rendering").

#include "render/frames.h"
#include "render/pictures.h"
#include "report/trajectory.h"
#include "protoplan/abi.h"
#include "protoplan/scene_model.h"
#include "protoplan/version.h"
#include "build_info.h"

#include <atomic>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace protoplan::app {

struct RenderRequest {
    const sdk::SceneModel& model;
    const Trajectory& trajectory;
    const PictureOutputs& outputs;
    std::string outDir;
    std::optional<std::string> view;
    std::optional<std::int64_t> every;
    const std::atomic<bool>* stop = nullptr;  ///< raised by a signal: stop after the current image
};

/// The module's entry points (extern "C"): its build identity, and renderPictures().
using RenderBuildFn = const char* (*)();
using RenderPicturesFn = void (*)(const RenderRequest&, PictureResult&);
inline constexpr const char* kRenderBuildSymbol = "protoplan_render_build";
inline constexpr const char* kRenderPicturesSymbol = "protoplan_render_pictures";
/// A PictureSession (frames.h) made by the module, owned by the caller; null with `error` set.
using StartPicturesFn = PictureSession* (*)(const sdk::SceneModel&, const PictureOutputs&, const std::string& outDir,
                                            const std::atomic<bool>* stop, std::string& error);
inline constexpr const char* kStartPicturesSymbol = "protoplan_start_pictures";
/// Host and module exchange C++ objects, so they must come from one build: both compile this.
inline std::string renderBuildIdentity() {
    return std::string(PROTOPLAN_PROGRAM_VERSION_STRING " sdk " PROTOPLAN_SDK_VERSION_STRING " " PROTOPLAN_ABI_TAG " git ") +
           kGitRevision;
}

/// renderPictures() through the module; when the module cannot be loaded the result's `error`
/// says which file and why.
PictureResult renderPicturesInModule(const RenderRequest& request);

/// startPictures() through the module: a session that draws while the run records states;
/// null with `error` saying why (the module cannot be loaded). `stop`: as startPictures().
std::unique_ptr<PictureSession> startPicturesInModule(const sdk::SceneModel& model, const PictureOutputs& outputs,
                                                      const std::string& outDir, const std::atomic<bool>* stop, std::string& error);

/// Where the module is looked for, in order (next to the executable: ../lib/protoplan/).
std::vector<std::string> renderModuleCandidates();

}  // namespace protoplan::app
