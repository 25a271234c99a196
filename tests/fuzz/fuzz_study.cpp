// The study loader and validator: `protoplan validate` on the input as a study file (its
// relative paths lead from tests/data/bad_studies, as the corpus's seeds are written), with
// the plugins of this build: parse, every section, imports, compile, components, the checks
// before the first step.
#include "engine/components.h"
#include "engine/engine.h"
#include "plugins/plugin_registry.h"
#include "study/study_loader.h"

#include <QCoreApplication>

#include <cstdint>
#include <memory>

namespace {

protoplan::app::PluginRegistry* registry = nullptr;

}  // namespace

extern "C" int LLVMFuzzerInitialize(int* argc, char*** argv) {
    static QCoreApplication app(*argc, *argv);
    registry = new protoplan::app::PluginRegistry;
    registry->loadDirectories({PROTOPLAN_PLUGIN_DIR});
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace protoplan::app;
    LoadedStudy study = loadStudyText(std::string(reinterpret_cast<const char*>(data), size),
                                      PROTOPLAN_SOURCE_DIR "/tests/data/bad_studies/fuzz.json", *registry);
    if (!study.ok()) return 0;
    protoplan::sdk::Diagnostics diag;
    auto components = createComponents(*study.model, *registry, diag);
    if (!components) return 0;
    RunOptions ro = runOptionsOf(study.engine);
    ro.checksOnly = true;
    Engine engine(*study.model, *components, ro);
    std::vector<std::string> log;
    engine.prepare(diag, log);
    return 0;
}
