#pragma once

// The OpenGL contexts the 2.5D overlap tester can render on (internal to the backend): an
// OSMesa off-screen context (gpu_overlap.cpp) or an EGL context without a window
// (egl_context.cpp, libEGL loaded at run time). The tester itself (gpu_overlap.cpp) only needs
// the two things below from a context, so the shaders and passes are the same on both.

#include "gpu_overlap.h"

#include <memory>
#include <string>

namespace protoplan::plugins::collision_overlap25d {

class GlContext {
public:
    virtual ~GlContext();
    /// Makes the context current on this thread, with the tester's framebuffer (not the
    /// context's default one, which may not exist) as the render target. False with a reason.
    virtual bool makeCurrent(std::string& error) = 0;
    /// A GL function of this context ("glDrawArrays"), null when it has none.
    virtual void* procAddress(const char* name) = 0;
    /// api and platform filled in by the context; renderer and version by the tester.
    GlContextInfo info;
};

/// An EGL display without a window and a core-profile context of at least major.minor on it,
/// made current with EGL_NO_SURFACE. Null with a precise reason when libEGL.so.1 is missing or
/// no display or context can be made.
std::unique_ptr<GlContext> createEglContext(int major, int minor, std::string& error);

}  // namespace protoplan::plugins::collision_overlap25d
