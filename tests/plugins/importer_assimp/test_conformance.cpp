// The SDK's importer conformance suite on the "assimp" importer: an ASCII STL cube, an STL
// assimp rejects (a facet of two vertices), and a URDF (not a mesh format).
#include "assimp_importer.h"

#include "protoplan/testing/importer_conformance.h"

namespace {

const std::filesystem::path kData = PROTOPLAN_TEST_DATA_DIR;

protoplan::testing::ImporterUnderTest assimp() {
    return {
        "assimp",
        [] {
            return std::make_unique<protoplan::plugins::importer_assimp::AssimpImporterProvider>();
        },
        {},
        kData / "stl_robustness/polytopes/unitCube.ascii.stl",
        kData / "stl_robustness/broken/twoVertices.ascii.stl",
        kData / "urdf/primitives.urdf"};
}

}  // namespace

PROTOPLAN_IMPORTER_CONFORMANCE(Assimp, assimp())
