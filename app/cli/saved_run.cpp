#include "cli/saved_run.h"

#include <cstdio>

namespace protoplan::app::cli {

bool loadSavedRun(const std::string& studyPath, const std::string& trajectoryPath, const std::vector<std::string>& pluginDirs,
                  SavedRun& run) {
    run.registry.loadDirectories(PluginRegistry::searchPath(pluginDirs));
    run.study = loadStudy(studyPath, run.registry);
    std::fputs(run.study.diagnostics.format().c_str(), stderr);
    if (!run.study.ok()) return false;
    sdk::Diagnostics diag;
    run.trajectory = readTrajectory(trajectoryPath, diag);
    if (!run.trajectory) {
        std::fputs(diag.format().c_str(), stderr);
        return false;
    }
    const auto& model = *run.study.model;
    if (run.trajectory->bodies.size() != model.bodies.size()) {
        std::fprintf(stderr, "%s: error: the trajectory has %zu bodies, the study %zu\n", trajectoryPath.c_str(),
                     run.trajectory->bodies.size(), model.bodies.size());
        return false;
    }
    return true;
}

}  // namespace protoplan::app::cli
