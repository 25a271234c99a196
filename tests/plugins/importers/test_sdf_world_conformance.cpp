// The SDK's importer conformance suite on the "sdf_world" importer (built into
// test_importer_sdf_world; importer_sdf_world/ holds the importer's own tests): a world of
// primitives and included models (found under the models folder, their meshes read by assimp),
// a world that is not well-formed XML, and a URDF (not an SDF file).
#include "assimp_importer.h"
#include "sdf_world_importer.h"

#include "protoplan/testing/importer_conformance.h"

namespace {

const std::filesystem::path kData = PROTOPLAN_TEST_DATA_DIR;

protoplan::testing::ImporterUnderTest sdfWorld() {
    return {"sdf_world",
            [] {
                return std::make_unique<
                    protoplan::plugins::importer_sdf_world::SdfWorldImporterProvider>();
            },
            {},
            kData / "sdf/worlds/shapes.world",
            kData / "sdf/worlds/malformed.world",
            kData / "urdf/primitives.urdf",
            {kData / "sdf/models"},
            [](const protoplan::sdk::ImportRequest& r) {
                return protoplan::plugins::importer_assimp::AssimpImporter().import(r);
            }};
}

}  // namespace

PROTOPLAN_IMPORTER_CONFORMANCE(SdfWorld, sdfWorld())
