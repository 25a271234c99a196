// The rendering module's entry points (render_module.h).
#include "render/frames.h"
#include "render/render_module.h"

#include <exception>

extern "C" {

__attribute__((visibility("default"))) const char* protoplan_render_build() {
    static const std::string id = protoplan::app::renderBuildIdentity();
    return id.c_str();
}

__attribute__((visibility("default"))) void protoplan_render_pictures(const protoplan::app::RenderRequest& q,
                                                                      protoplan::app::PictureResult& out) {
    try {
        out = protoplan::app::renderPictures(q.model, q.trajectory, q.outputs, q.outDir, q.view, q.every, q.stop);
    } catch (const std::exception& e) {
        out = {};
        out.error = std::string("rendering failed: ") + e.what();
    }
}

__attribute__((visibility("default"))) protoplan::app::PictureSession* protoplan_start_pictures(
    const protoplan::sdk::SceneModel& model, const protoplan::app::PictureOutputs& outputs, const std::string& outDir,
    const std::atomic<bool>* stop, std::string& error) {
    try {
        return protoplan::app::startPictures(model, outputs, outDir, std::nullopt, std::nullopt, true, stop).release();
    } catch (const std::exception& e) {
        error = std::string("rendering failed: ") + e.what();
        return nullptr;
    }
}

}  // extern "C"
