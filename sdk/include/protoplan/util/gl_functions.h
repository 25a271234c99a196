#pragma once

/// @file
/// The OpenGL functions the workbench calls, in one table resolved at run time through the
/// context's own proc-address function (OSMesaGetProcAddress, eglGetProcAddress). Nothing links
/// libGL or libOpenGL: with either first in symbol lookup every gl* call silently goes to no
/// context (TOOLCHAIN.md, trap 1). Header-only; needs <GL/glcorearb.h> (Debian libgl-dev).
/// Used by the host's OSMesa renderer and the overlap25d collision backend, one table per GL
/// context; not thread-safe beyond what the context allows.

#include <GL/glcorearb.h>

#include <string>

namespace protoplan::sdk {

/// Pointers to the GL 3.3 core functions of protoplan/util/gl_functions.inc, named without the
/// "gl" prefix (`gl.DrawArrays(...)`); null until load(). A plain aggregate: one per GL
/// context, owned by whoever owns the context; the pointers are valid while that context is.
struct GlFunctions {
#define PP_GL(ret, name, args) ret(APIENTRY* name) args = nullptr;
#include "protoplan/util/gl_functions.inc"
#undef PP_GL

    /// Resolves every function through `procAddress`, called with the full name ("glDrawArrays")
    /// and returning a function pointer or null, with the context current. False, with the first
    /// name that did not resolve in `missing`, when one is missing (the functions before it are
    /// then set, the rest still null).
    template <class ProcAddress>
    bool load(ProcAddress procAddress, std::string& missing) {
#define PP_GL(ret, name, args)                                                   \
    name = reinterpret_cast<ret(APIENTRY*) args>(procAddress("gl" #name));      \
    if (!name) {                                                                 \
        missing = "gl" #name;                                                    \
        return false;                                                            \
    }
#include "protoplan/util/gl_functions.inc"
#undef PP_GL
        return true;
    }
};

}  // namespace protoplan::sdk
