#include "cli/cli.h"
#include "cli/options.h"

#include "engine/study_check.h"
#include "plugins/plugin_registry.h"

#include <cstdio>

namespace protoplan::app::cli {

int cmdValidate(const QStringList& args) {
    Options o("validate STUDY [--plugin-dir DIR]", {"STUDY"});
    if (!o.parse(args)) return o.helped() ? kExitOk : kExitBadInput;
    const std::string path = o.positional(0);
    PluginRegistry registry;
    registry.loadDirectories(PluginRegistry::searchPath(o.pluginDirs()));
    const LoadedStudy study = checkStudy(path, registry);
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
