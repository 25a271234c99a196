#include "cli/cli.h"
#include "cli/options.h"

#include "engine/components.h"
#include "engine/engine.h"
#include "plugins/plugin_registry.h"
#include "study/study_document.h"
#include "study/study_loader.h"

#include <cstdio>

namespace protoplan::app::cli {

int cmdValidate(const QStringList& args) {
    Options o("validate STUDY [--plugin-dir DIR]", {"STUDY"});
    if (!o.parse(args)) return o.helped() ? kExitOk : kExitBadInput;
    const std::string path = o.positional(0);
    PluginRegistry registry;
    registry.loadDirectories(PluginRegistry::searchPath(o.pluginDirs()));
    LoadedStudy study = loadStudy(path, registry);
    if (study.ok()) {
        // Components may refuse a model the format allows (a dynamics without a robot type).
        sdk::Diagnostics diag;
        auto components = createComponents(*study.model, registry, diag);
        if (components) {
            // Every check the run makes before its first step (start collisions, goals, budgets).
            RunOptions ro = runOptionsOf(study.engine);
            ro.checksOnly = true;
            Engine engine(*study.model, *components, ro);
            std::vector<std::string> log;
            engine.prepare(diag, log);
        }
        locateInStudy(path, diag);
        study.diagnostics.append(diag);
    }
    std::fputs(formatDiagnostics(study.diagnostics).c_str(), stderr);
    if (study.diagnostics.hasErrors()) {
        std::fprintf(stderr, "%s: %d error(s)\n", path.c_str(), study.diagnostics.errorCount());
        return kExitBadInput;
    }
    std::printf("%s: valid (%zu robots, %zu bodies, %zu triangles, %zu constraints)\n", path.c_str(),
                study.model->robots.size(), study.model->bodies.size(), study.model->triangleCount(),
                study.model->constraints.size());
    return kExitOk;
}

}  // namespace protoplan::app::cli
