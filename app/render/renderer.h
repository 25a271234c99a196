#pragma once

// Off-screen rendering of a RenderScene into an RGB image. The OSMesa implementation makes a
// core-profile OpenGL 3.3 context with no window and no libGL in the process (every GL entry
// point is resolved through OSMesaGetProcAddress; TOOLCHAIN.md, trap 1). Built without OSMesa,
// the same interface exists and every request fails with one message saying so.

#include "render/render_scene.h"

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace protoplan::app {

/// 8-bit RGB, rows top to bottom.
struct Image {
    int width = 0, height = 0;
    std::vector<std::uint8_t> rgb;
};

class Renderer {
public:
    virtual ~Renderer() = default;
    /// A renderer for images of width x height with `samples`-fold multisampling; null with
    /// `error` set when rendering is unavailable.
    static std::unique_ptr<Renderer> create(int width, int height, int samples, std::string& error);
    /// True when this build can render at all (false when built without OSMesa).
    static bool available();

    /// Renders one frame; false with `error` set on failure.
    virtual bool render(const RenderScene& scene, const Camera& camera, Image& out, std::string& error) = 0;
};

/// The message every render request gets from a build without OSMesa.
inline constexpr const char* kNoRendererMessage =
    "rendering is not available: this protoplan was built without OSMesa (install libosmesa6-dev "
    "and rebuild; see .ci/packages.txt)";

}  // namespace protoplan::app
