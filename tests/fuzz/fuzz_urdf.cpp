// The URDF importer on the input as the file robot.urdf.
#include "fuzz_importer.h"
#include "urdf_importer.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const protoplan::plugins::importer_urdf::UrdfImporterProvider provider;
    protoplan::fuzz::importAs(provider, "robot.urdf", data, size);
    return 0;
}
