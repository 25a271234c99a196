#include "render/render_module.h"

#include <QCoreApplication>
#include <QFileInfo>
#include <QLibrary>

#include "protoplan/util/io.h"

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <sys/stat.h>

namespace protoplan::app {

std::vector<std::string> renderModuleCandidates() {
    std::vector<std::string> out;
    const QString env = qEnvironmentVariable("PROTOPLAN_RENDER_MODULE");
    if (!env.isEmpty()) return {env.toStdString()};
    if (QCoreApplication::instance()) {
        const QString bin = QCoreApplication::applicationDirPath();
        out.push_back((bin + "/../lib/protoplan/protoplan_render.so").toStdString());
        if (QStringLiteral(PROTOPLAN_INSTALL_LIBDIR) != "lib")
            out.push_back((bin + "/../" PROTOPLAN_INSTALL_LIBDIR "/protoplan/protoplan_render.so").toStdString());
    }
    return out;
}

namespace {

// Mesa keeps compiled shaders in a disk cache, by default under HOME: here it goes into the
// user's protoplan cache folder (capped at 64 MB), or is off when caching is off. What the user
// set for Mesa is left alone.
void placeShaderCache() {
    if (std::getenv("MESA_SHADER_CACHE_DIR") || std::getenv("MESA_GLSL_CACHE_DIR") || std::getenv("MESA_SHADER_CACHE_DISABLE")) return;
    const std::string root = sdk::cacheDirectory();
    const std::string dir = root + "/mesa_shader";
    std::error_code ec;
    if (!root.empty()) std::filesystem::create_directories(root, ec);
    if (root.empty() || ec || (::mkdir(dir.c_str(), 0700) != 0 && errno != EEXIST)) {
        ::setenv("MESA_SHADER_CACHE_DISABLE", "true", 1);
        ::setenv("MESA_GLSL_CACHE_DISABLE", "true", 1);
        return;
    }
    ::setenv("MESA_SHADER_CACHE_DIR", dir.c_str(), 1);
    ::setenv("MESA_GLSL_CACHE_DIR", dir.c_str(), 1);
    if (!std::getenv("MESA_SHADER_CACHE_MAX_SIZE")) ::setenv("MESA_SHADER_CACHE_MAX_SIZE", "64M", 1);
}

// The loaded rendering module, alive until exit on purpose (kept reachable: not a leak).
QLibrary* gRenderModule = nullptr;

struct Module {
    RenderPicturesFn render = nullptr;
    StartPicturesFn start = nullptr;
    std::string error;
};

// Loaded once per process and never unloaded (the QLibrary is left alive on purpose): OSMesa
// and the codecs stay mapped until exit, and sessions made by the module may outlive a call.
const Module& module() {
    static const Module m = [] {
        Module out;
        placeShaderCache();
        std::string tried;
        for (const auto& path : renderModuleCandidates()) {
            if (!QFileInfo::exists(QString::fromStdString(path))) {
                tried += (tried.empty() ? "" : ", ") + path + " (missing)";
                continue;
            }
            auto* lib = new QLibrary(QString::fromStdString(path));
            if (!lib->load()) {
                tried += (tried.empty() ? "" : ", ") + path + " (" + lib->errorString().toStdString() + ")";
                delete lib;
                continue;
            }
            const auto build = reinterpret_cast<RenderBuildFn>(lib->resolve(kRenderBuildSymbol));
            const auto fn = reinterpret_cast<RenderPicturesFn>(lib->resolve(kRenderPicturesSymbol));
            const auto start = reinterpret_cast<StartPicturesFn>(lib->resolve(kStartPicturesSymbol));
            if (!build || !fn || !start || build() != renderBuildIdentity()) {
                tried += (tried.empty() ? "" : ", ") + path + " (from another build: " + (build ? build() : "no identity") +
                         "; this protoplan is " + renderBuildIdentity() + ")";
                lib->unload();
                delete lib;
                continue;
            }
            out.render = fn;
            out.start = start;
            gRenderModule = lib;
            break;
        }
        if (!out.render) out.error = "the rendering module could not be loaded: " + (tried.empty() ? std::string("no candidates") : tried);
        return out;
    }();
    return m;
}

}  // namespace

PictureResult renderPicturesInModule(const RenderRequest& request) {
    PictureResult result;
    const auto start = std::chrono::steady_clock::now();
    const Module& m = module();
    if (!m.render) {
        result.error = m.error;
        return result;
    }
    const double load = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    m.render(request, result);
    result.setupSeconds += load;
    return result;
}

std::unique_ptr<PictureSession> startPicturesInModule(const sdk::SceneModel& model, const PictureOutputs& outputs,
                                                      const std::string& outDir, const std::atomic<bool>* stop, std::string& error) {
    const Module& m = module();
    if (!m.start) {
        error = m.error;
        return nullptr;
    }
    return std::unique_ptr<PictureSession>(m.start(model, outputs, outDir, stop, error));
}

}  // namespace protoplan::app
