#include "cli/saved_run.h"

#include "cli/cli.h"
#include "study/limits.h"

#include <cmath>
#include <cstdio>

namespace protoplan::app::cli {
namespace {

// The first way the trajectory does not fit the study, or "".
std::string mismatch(const Trajectory& t, const sdk::SceneModel& model) {
    if (t.bodies.size() != model.bodies.size())
        return "the trajectory has " + std::to_string(t.bodies.size()) + " bodies, the study " + std::to_string(model.bodies.size()) +
               "; it was not made from this study";
    for (std::size_t i = 0; i < t.bodies.size(); ++i)
        if (t.bodies[i] != model.bodies[i].name)
            return "body " + std::to_string(i) + " is \"" + t.bodies[i] + "\" in the trajectory but \"" + model.bodies[i].name +
                   "\" in the study (the same bodies in the same order are needed)";
    for (const auto& d : t.deformable)
        if (model.findBody(d) < 0) return "deformable body \"" + d + "\" of the trajectory is no body of the study";
    const double bound = positionBound(model);
    for (const auto& s : t.states)
        for (std::size_t i = 0; i < s.poses.size(); ++i)
            if (!(s.poses[i].position.cwiseAbs().maxCoeff() <= bound)) {
                char b[256];
                std::snprintf(b, sizeof b, "step %lld: body \"%s\" is %.4g m from the origin, beyond the study's position bound of %.4g m "
                                           "(1,000 scene sizes); such a trajectory cannot be checked",
                              (long long)s.step, t.bodies[i].c_str(), s.poses[i].position.cwiseAbs().maxCoeff(), bound);
                return b;
            }
    return {};
}

}  // namespace

bool loadSavedRun(const std::string& studyPath, const std::string& trajectoryPath, const std::vector<std::string>& pluginDirs,
                  SavedRun& run, const SavedRunChecks& checks) {
    run.registry.loadDirectories(PluginRegistry::searchPath(pluginDirs));
    run.study = loadStudy(studyPath, run.registry);
    std::fputs(formatDiagnostics(run.study.diagnostics).c_str(), stderr);
    if (!run.study.ok()) return false;
    sdk::Diagnostics diag;
    run.trajectory = readTrajectory(trajectoryPath, diag);
    if (!run.trajectory) {
        std::fputs(formatDiagnostics(diag).c_str(), stderr);
        return false;
    }
    const auto& model = *run.study.model;
    if (const std::string why = mismatch(*run.trajectory, model); !why.empty()) {
        std::fprintf(stderr, "%s: error: %s\n", trajectoryPath.c_str(), why.c_str());
        return false;
    }
    if (checks.sameStudyFile && run.trajectory->studySha256 != model.studySha256) {
        const std::string why = run.trajectory->studySha256.empty()
                                    ? "records no study SHA-256 (written by an older protoplan), so it cannot be matched to " + studyPath
                                    : "was made from another study file (SHA-256 " + run.trajectory->studySha256.substr(0, 12) +
                                          "..., " + studyPath + " has " + model.studySha256.substr(0, 12) + "...)";
        if (!checks.force) {
            std::fprintf(stderr, "%s: error: /study_sha256: the trajectory %s; give --force to check it against this study anyway\n",
                         trajectoryPath.c_str(), why.c_str());
            return false;
        }
        std::fprintf(stderr, "%s: warning: /study_sha256: the trajectory %s; checked anyway (--force)\n", trajectoryPath.c_str(),
                     why.c_str());
    }
    return true;
}

}  // namespace protoplan::app::cli
