// The procedural shape importer on the input as the file part.shape.json.
#include "fuzz_importer.h"
#include "procedural_importer.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const protoplan::plugins::importer_procedural::ProceduralImporterProvider provider;
    protoplan::fuzz::importAs(provider, "part.shape.json", data, size);
    return 0;
}
