#include "render/render_module.h"

#include <QCoreApplication>
#include <QFileInfo>
#include <QLibrary>

#include <chrono>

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
                                                      const std::string& outDir, std::string& error) {
    const Module& m = module();
    if (!m.start) {
        error = m.error;
        return nullptr;
    }
    return std::unique_ptr<PictureSession>(m.start(model, outputs, outDir, error));
}

}  // namespace protoplan::app
