// An EGL context without a window for the 2.5D overlap tester (gl_context.h).
//
// libEGL.so.1 (libglvnd's dispatcher, or a driver's own libEGL) is loaded at run time with
// dlopen(RTLD_LOCAL): the backend neither links libEGL nor libGL/libOpenGL, so a machine
// without EGL still runs the OSMesa context, and no gl* symbol of another library can come
// first in the process's symbol lookup (TOOLCHAIN.md, gotcha 1). The few EGL types and
// constants used are declared here (values from the Khronos registry), so that building needs
// no EGL headers either.
//
// Displays tried, in order, until one gives a core-profile context of the version asked for:
//  1. EGL_EXT_platform_device: the devices of eglQueryDevicesEXT, those that are not Mesa's
//     software device (EGL_MESA_device_software) first, in the order the driver lists them;
//  2. EGL_MESA_platform_surfaceless (Mesa: a render node, else llvmpipe);
//  3. eglGetDisplay(EGL_DEFAULT_DISPLAY) (needs a window system on most drivers).
// The context is made current with EGL_NO_SURFACE (EGL_KHR_surfaceless_context); the tester
// renders into its own framebuffer object, as on OSMesa.
#include "gl_context.h"

#include <dlfcn.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <type_traits>
#include <vector>

namespace protoplan::plugins::collision_overlap25d {
namespace {

// ---- the EGL API subset (EGL 1.4/1.5 and the EXT/KHR/MESA extensions named above) ---------

using EGLBoolean = unsigned int;
using EGLenum = unsigned int;
using EGLint = std::int32_t;
using EGLDisplay = void*;
using EGLConfig = void*;
using EGLContext = void*;
using EGLSurface = void*;
using EGLDeviceEXT = void*;
using EGLNativeDisplayType = void*;

constexpr EGLint EGL_SUCCESS = 0x3000;
constexpr EGLint EGL_NONE = 0x3038;
constexpr EGLint EGL_VENDOR = 0x3053;
constexpr EGLint EGL_VERSION = 0x3054;
constexpr EGLint EGL_EXTENSIONS = 0x3055;
constexpr EGLint EGL_CLIENT_APIS = 0x308D;
constexpr EGLint EGL_SURFACE_TYPE = 0x3033;
constexpr EGLint EGL_PBUFFER_BIT = 0x0001;
constexpr EGLint EGL_RENDERABLE_TYPE = 0x3040;
constexpr EGLint EGL_OPENGL_BIT = 0x0008;
constexpr EGLenum EGL_OPENGL_API = 0x30A2;
constexpr EGLint EGL_CONTEXT_MAJOR_VERSION = 0x3098;  // = EGL_CONTEXT_MAJOR_VERSION_KHR
constexpr EGLint EGL_CONTEXT_MINOR_VERSION = 0x30FB;  // = EGL_CONTEXT_MINOR_VERSION_KHR
constexpr EGLint EGL_CONTEXT_OPENGL_PROFILE_MASK = 0x30FD;
constexpr EGLint EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT = 0x0001;
constexpr EGLenum EGL_PLATFORM_DEVICE_EXT = 0x313F;
constexpr EGLenum EGL_PLATFORM_SURFACELESS_MESA = 0x31DD;
constexpr EGLint EGL_DRM_DEVICE_FILE_EXT = 0x3233;
constexpr EGLint EGL_DRM_RENDER_NODE_FILE_EXT = 0x3377;
EGLDisplay const EGL_NO_DISPLAY = nullptr;
EGLContext const EGL_NO_CONTEXT = nullptr;
EGLSurface const EGL_NO_SURFACE = nullptr;
EGLConfig const EGL_NO_CONFIG_KHR = nullptr;
EGLNativeDisplayType const EGL_DEFAULT_DISPLAY = nullptr;

const char* eglErrorName(EGLint e) {
    switch (e) {
        case 0x3000: return "EGL_SUCCESS";
        case 0x3001: return "EGL_NOT_INITIALIZED";
        case 0x3002: return "EGL_BAD_ACCESS";
        case 0x3003: return "EGL_BAD_ALLOC";
        case 0x3004: return "EGL_BAD_ATTRIBUTE";
        case 0x3005: return "EGL_BAD_CONFIG";
        case 0x3006: return "EGL_BAD_CONTEXT";
        case 0x3007: return "EGL_BAD_CURRENT_SURFACE";
        case 0x3008: return "EGL_BAD_DISPLAY";
        case 0x3009: return "EGL_BAD_MATCH";
        case 0x300A: return "EGL_BAD_NATIVE_PIXMAP";
        case 0x300B: return "EGL_BAD_NATIVE_WINDOW";
        case 0x300C: return "EGL_BAD_PARAMETER";
        case 0x300D: return "EGL_BAD_SURFACE";
        case 0x300E: return "EGL_CONTEXT_LOST";
        case 0x322B: return "EGL_BAD_DEVICE_EXT";
        default: return nullptr;
    }
}

std::string errorText(EGLint e) {
    if (const char* n = eglErrorName(e)) return n;
    char buf[32];
    std::snprintf(buf, sizeof buf, "EGL error 0x%04X", unsigned(e));
    return buf;
}

bool hasExtension(const char* list, const char* name) {
    if (!list) return false;
    const std::size_t n = std::strlen(name);
    for (const char* p = list; (p = std::strstr(p, name)); p += n)
        if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
    return false;
}

// The entry points, loaded once per process; libEGL stays loaded (drivers do not like being
// unloaded), which is also why nothing here is ever dlclose'd — and why a display, once
// initialised, is never terminated: eglTerminate of the last display makes Mesa's libEGL unload
// its driver, whose allocations then look leaked to LeakSanitizer (the driver's globals that
// point at them are unmapped; found by the suite under asan) and which the next context would
// load and initialise again. A display is one object per device and process, shared by every
// context on it; eglInitialize on one already initialised only returns its version.
struct EglApi {
    void* lib = nullptr;
    std::string loadError;  // empty when loaded
    void* (*GetProcAddress)(const char*) = nullptr;
    EGLint (*GetError)() = nullptr;
    const char* (*QueryString)(EGLDisplay, EGLint) = nullptr;
    EGLDisplay (*GetDisplay)(EGLNativeDisplayType) = nullptr;
    EGLBoolean (*Initialize)(EGLDisplay, EGLint*, EGLint*) = nullptr;
    EGLBoolean (*BindAPI)(EGLenum) = nullptr;
    EGLBoolean (*ChooseConfig)(EGLDisplay, const EGLint*, EGLConfig*, EGLint, EGLint*) = nullptr;
    EGLContext (*CreateContext)(EGLDisplay, EGLConfig, EGLContext, const EGLint*) = nullptr;
    EGLBoolean (*DestroyContext)(EGLDisplay, EGLContext) = nullptr;
    EGLBoolean (*MakeCurrent)(EGLDisplay, EGLSurface, EGLSurface, EGLContext) = nullptr;
    EGLContext (*GetCurrentContext)() = nullptr;
    // Extensions (null when the library lacks them).
    EGLBoolean (*QueryDevicesEXT)(EGLint, EGLDeviceEXT*, EGLint*) = nullptr;
    const char* (*QueryDeviceStringEXT)(EGLDeviceEXT, EGLint) = nullptr;
    EGLDisplay (*GetPlatformDisplayEXT)(EGLenum, void*, const EGLint*) = nullptr;

    EglApi() {
        lib = dlopen("libEGL.so.1", RTLD_NOW | RTLD_LOCAL);
        if (!lib) {
            const char* e = dlerror();
            loadError = std::string("libEGL.so.1 cannot be loaded (") + (e ? e : "dlopen failed") +
                        "); install libglvnd's libEGL (Debian: libegl1) and an EGL vendor library (Mesa: "
                        "libegl-mesa0, or the GPU driver's)";
            return;
        }
        auto sym = [&](auto& fn, const char* name) {
            fn = reinterpret_cast<std::remove_reference_t<decltype(fn)>>(dlsym(lib, name));
            if (!fn && loadError.empty()) loadError = std::string("libEGL.so.1 has no ") + name;
        };
        sym(GetProcAddress, "eglGetProcAddress");
        sym(GetError, "eglGetError");
        sym(QueryString, "eglQueryString");
        sym(GetDisplay, "eglGetDisplay");
        sym(Initialize, "eglInitialize");
        sym(BindAPI, "eglBindAPI");
        sym(ChooseConfig, "eglChooseConfig");
        sym(CreateContext, "eglCreateContext");
        sym(DestroyContext, "eglDestroyContext");
        sym(MakeCurrent, "eglMakeCurrent");
        sym(GetCurrentContext, "eglGetCurrentContext");
        if (!loadError.empty()) return;
        auto ext = [&](auto& fn, const char* name) {
            fn = reinterpret_cast<std::remove_reference_t<decltype(fn)>>(GetProcAddress(name));
        };
        ext(QueryDevicesEXT, "eglQueryDevicesEXT");
        ext(QueryDeviceStringEXT, "eglQueryDeviceStringEXT");
        ext(GetPlatformDisplayEXT, "eglGetPlatformDisplayEXT");
    }

    std::string lastError() { return errorText(GetError()); }

};

EglApi& egl() {
    static EglApi api;  // thread-safe initialisation
    return api;
}

class EglContext final : public GlContext {
public:
    ~EglContext() override {
        auto& api = egl();
        if (ctx_) {
            if (api.GetCurrentContext() == ctx_) api.MakeCurrent(dpy_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
            api.DestroyContext(dpy_, ctx_);
        }
    }

    // Initialises `dpy` (already obtained) and creates the context on it; false with the reason.
    bool create(EGLDisplay dpy, const std::string& platform, int major, int minor, std::string& error) {
        auto& api = egl();
        EGLint eglMajor = 0, eglMinor = 0;
        if (!api.Initialize(dpy, &eglMajor, &eglMinor)) {
            error = "eglInitialize failed: " + api.lastError();
            return false;
        }
        dpy_ = dpy;
        const char* exts = api.QueryString(dpy_, EGL_EXTENSIONS);
        const char* apis = api.QueryString(dpy_, EGL_CLIENT_APIS);
        const char* vendor = api.QueryString(dpy_, EGL_VENDOR);
        const char* version = api.QueryString(dpy_, EGL_VERSION);
        const std::string where = std::string("EGL ") + (version ? version : "?") + ", vendor \"" +
                                  (vendor ? vendor : "?") + "\"";
        if (!hasExtension(apis, "OpenGL")) {  // the token "OpenGL" itself, not only "OpenGL_ES"
            error = where + " offers no desktop OpenGL (client APIs: " + (apis ? apis : "none") + ")";
            return false;
        }
        if (!hasExtension(exts, "EGL_KHR_surfaceless_context")) {
            error = where + " lacks EGL_KHR_surfaceless_context (a context without a window or pbuffer)";
            return false;
        }
        if (!(eglMajor > 1 || (eglMajor == 1 && eglMinor >= 5)) && !hasExtension(exts, "EGL_KHR_create_context")) {
            error = where + " can create neither EGL 1.5 nor EGL_KHR_create_context contexts (no core profile)";
            return false;
        }
        if (!api.BindAPI(EGL_OPENGL_API)) {
            error = "eglBindAPI(EGL_OPENGL_API) failed on " + where + ": " + api.lastError();
            return false;
        }
        // A config for desktop OpenGL (the tester draws into its own framebuffer, so nothing
        // about its colour or depth matters); configless when the display has no such config.
        const EGLint configAttribs[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_NONE};
        EGLConfig config = EGL_NO_CONFIG_KHR;
        EGLint count = 0;
        if (!api.ChooseConfig(dpy_, configAttribs, &config, 1, &count) || count < 1) {
            if (!hasExtension(exts, "EGL_KHR_no_config_context")) {
                error = where + " has no config for desktop OpenGL (eglChooseConfig: " + api.lastError() +
                        ", " + std::to_string(count) + " configs) and no EGL_KHR_no_config_context";
                return false;
            }
            config = EGL_NO_CONFIG_KHR;
        }
        const EGLint contextAttribs[] = {EGL_CONTEXT_MAJOR_VERSION,       major,
                                         EGL_CONTEXT_MINOR_VERSION,       minor,
                                         EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                         EGL_NONE};
        ctx_ = api.CreateContext(dpy_, config, EGL_NO_CONTEXT, contextAttribs);
        if (!ctx_) {
            error = "eglCreateContext for a core-profile OpenGL " + std::to_string(major) + "." + std::to_string(minor) +
                    " context failed on " + where + ": " + api.lastError();
            return false;
        }
        info.api = "egl";
        info.platform = platform + ", " + where;
        std::string why;
        if (!makeCurrent(why)) {
            error = why;
            return false;
        }
        return true;
    }

    bool makeCurrent(std::string& error) override {
        auto& api = egl();
        // Mesa's EGL and OSMesa share one current context per thread (libglapi): an
        // OSMesaMakeCurrent (another tester, the renderer) replaces ours behind EGL's back, and
        // eglMakeCurrent of the context EGL believes current then changes nothing (measured on
        // Mesa 22.3: the GL calls went on to the OSMesa context). So when ours is EGL's current
        // context, release it and bind it anew: 0.7 us on llvmpipe, once per culled body pair.
        // Done on every driver: a non-Mesa EGL is not affected by OSMesa, but a stale binding
        // would silently break the conservativeness, and one extra flush per pair is cheap.
        if (api.GetCurrentContext() == ctx_) api.MakeCurrent(dpy_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
        if (!api.MakeCurrent(dpy_, EGL_NO_SURFACE, EGL_NO_SURFACE, ctx_)) {
            error = "eglMakeCurrent with EGL_NO_SURFACE failed (" + info.platform + "): " + api.lastError();
            return false;
        }
        return true;
    }

    void* procAddress(const char* name) override { return egl().GetProcAddress(name); }

private:
    EGLDisplay dpy_ = EGL_NO_DISPLAY;
    EGLContext ctx_ = EGL_NO_CONTEXT;
};

}  // namespace

std::unique_ptr<GlContext> createEglContext(int major, int minor, std::string& error) {
    auto& api = egl();
    if (!api.loadError.empty()) {
        error = api.loadError;
        return nullptr;
    }
    std::vector<std::string> tried;
    auto attempt = [&](EGLDisplay dpy, const std::string& platform) -> std::unique_ptr<GlContext> {
        if (dpy == EGL_NO_DISPLAY) {
            tried.push_back(platform + ": no display (" + api.lastError() + ")");
            return nullptr;
        }
        auto ctx = std::make_unique<EglContext>();
        std::string why;
        if (ctx->create(dpy, platform, major, minor, why)) return ctx;
        tried.push_back(platform + ": " + why);
        return nullptr;
    };
    const char* clientExts = api.QueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);  // null without EGL_EXT_client_extensions
    api.GetError();  // that query sets EGL_BAD_DISPLAY where client extensions are unsupported
    const bool platformBase = api.GetPlatformDisplayEXT && hasExtension(clientExts, "EGL_EXT_platform_base");
    // 1. Devices: hardware first, then Mesa's software device.
    if (platformBase && hasExtension(clientExts, "EGL_EXT_platform_device") && api.QueryDevicesEXT &&
        api.QueryDeviceStringEXT) {
        EGLint n = 0;
        std::vector<EGLDeviceEXT> devices;
        if (api.QueryDevicesEXT(0, nullptr, &n) && n > 0) {
            devices.resize(std::size_t(n));
            if (!api.QueryDevicesEXT(n, devices.data(), &n)) n = 0;
            devices.resize(std::size_t(std::max<EGLint>(n, 0)));
        }
        if (devices.empty()) tried.push_back("EGL_EXT_platform_device: no devices (" + api.lastError() + ")");
        std::vector<std::pair<int, bool>> order;  // (index, software)
        for (int i = 0; i < int(devices.size()); ++i)
            order.emplace_back(i, hasExtension(api.QueryDeviceStringEXT(devices[i], EGL_EXTENSIONS), "EGL_MESA_device_software"));
        std::stable_partition(order.begin(), order.end(), [](const auto& o) { return !o.second; });
        for (const auto& [i, software] : order) {
            std::string name = "EGL_EXT_platform_device, device " + std::to_string(i);
            if (software) {
                name += " (Mesa software)";
            } else {
                const char* file = api.QueryDeviceStringEXT(devices[i], EGL_DRM_RENDER_NODE_FILE_EXT);
                if (!file) file = api.QueryDeviceStringEXT(devices[i], EGL_DRM_DEVICE_FILE_EXT);
                api.GetError();
                if (file) name += std::string(" ") + file;
            }
            if (auto c = attempt(api.GetPlatformDisplayEXT(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr), name)) return c;
        }
    } else {
        tried.push_back("EGL_EXT_platform_device: not among EGL's client extensions");
    }
    // 2. Mesa's surfaceless platform.
    if (platformBase && hasExtension(clientExts, "EGL_MESA_platform_surfaceless")) {
        if (auto c = attempt(api.GetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr),
                             "EGL_MESA_platform_surfaceless"))
            return c;
    } else {
        tried.push_back("EGL_MESA_platform_surfaceless: not among EGL's client extensions");
    }
    // 3. The default display.
    if (auto c = attempt(api.GetDisplay(EGL_DEFAULT_DISPLAY), "eglGetDisplay(EGL_DEFAULT_DISPLAY)")) return c;
    error = "no EGL display gave a core-profile OpenGL " + std::to_string(major) + "." + std::to_string(minor) +
            " context without a surface; tried ";
    for (std::size_t i = 0; i < tried.size(); ++i) error += (i ? "; " : "") + tried[i];
    return nullptr;
}

}  // namespace protoplan::plugins::collision_overlap25d
