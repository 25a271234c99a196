// The study loader and validator: `protoplan validate` on the input as a study file (its
// relative paths lead from tests/data/bad_studies, as the corpus's seeds are written), with
// the plugins of this build: parse, every section, imports, compile, components, the checks
// before the first step.
#include "engine/study_check.h"
#include "plugins/plugin_registry.h"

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
    // Every check `validate` makes, on the text as if it were the file (never written).
    checkStudyText(PROTOPLAN_SOURCE_DIR "/tests/data/bad_studies/fuzz.json",
                   std::string(reinterpret_cast<const char*>(data), size), *registry);
    return 0;
}
