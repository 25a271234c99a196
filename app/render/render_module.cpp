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

PictureResult renderPicturesInModule(const RenderRequest& request) {
    // Loaded once per process and never unloaded (the QLibrary is left alive on purpose):
    // OSMesa and the codecs stay mapped until exit.
    static RenderPicturesFn render = nullptr;
    static std::string loadError;
    PictureResult result;
    const auto start = std::chrono::steady_clock::now();
    if (!render && loadError.empty()) {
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
            if (!build || !fn || build() != renderBuildIdentity()) {
                tried += (tried.empty() ? "" : ", ") + path + " (from another build: " + (build ? build() : "no identity") +
                         "; this protoplan is " + renderBuildIdentity() + ")";
                lib->unload();
                delete lib;
                continue;
            }
            render = fn;
            break;
        }
        if (!render) loadError = "the rendering module could not be loaded: " + (tried.empty() ? std::string("no candidates") : tried);
    }
    if (!render) {
        result.error = loadError;
        return result;
    }
    const double load = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    render(request, result);
    result.setupSeconds += load;
    return result;
}

}  // namespace protoplan::app
