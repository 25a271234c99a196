// The MoveIt planning-scene importer on the input as the file scene.yaml.
#include "fuzz_importer.h"
#include "moveit_scene_importer.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const protoplan::plugins::importer_moveit_scene::MoveitSceneImporterProvider provider;
    protoplan::fuzz::importAs(provider, "scene.yaml", data, size);
    return 0;
}
