#include "engine/study_check.h"

#include "engine/components.h"
#include "engine/engine.h"
#include "study/study_document.h"

namespace protoplan::app {
namespace {

// Components may refuse a model the format allows (a dynamics without a robot type); the
// engine's checks before the first step come last.
void checkModel(LoadedStudy& study, const PluginRegistry& registry, const std::string& path, bool onDisk) {
    if (!study.ok()) return;
    sdk::Diagnostics diag;
    if (auto components = createComponents(*study.model, registry, diag)) {
        RunOptions ro = runOptionsOf(study.engine);
        ro.checksOnly = true;
        Engine engine(*study.model, *components, ro);
        std::vector<std::string> log;
        engine.prepare(diag, log);
    }
    if (onDisk) locateInStudy(path, diag);
    else diag.setFile(path);
    study.diagnostics.append(diag);
}

}  // namespace

LoadedStudy checkStudy(const std::string& path, const PluginRegistry& registry) {
    LoadedStudy study = loadStudy(path, registry);
    checkModel(study, registry, path, true);
    return study;
}

LoadedStudy checkStudyText(const std::string& path, std::string text, const PluginRegistry& registry) {
    LoadedStudy study = loadStudyText(path, std::move(text), registry);
    checkModel(study, registry, path, false);
    return study;
}

}  // namespace protoplan::app
