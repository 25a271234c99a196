// The SDF world importer on the input as the file world.world.
#include "fuzz_importer.h"
#include "sdf_world_importer.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const protoplan::plugins::importer_sdf_world::SdfWorldImporterProvider provider;
    protoplan::fuzz::importAs(provider, "world.world", data, size);
    return 0;
}
