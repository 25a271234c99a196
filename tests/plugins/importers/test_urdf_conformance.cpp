// The SDK's importer conformance suite on the "urdf" importer (built into test_importer_urdf;
// importer_urdf/ holds the importer's own tests): a URDF of primitives, a URDF that is not
// well-formed XML, and an STL (not a URDF).
#include "urdf_importer.h"

#include "protoplan/testing/importer_conformance.h"

namespace {

const std::filesystem::path kData = PROTOPLAN_TEST_DATA_DIR;

protoplan::testing::ImporterUnderTest urdf() {
    return {
        "urdf",
        [] { return std::make_unique<protoplan::plugins::importer_urdf::UrdfImporterProvider>(); },
        {},
        kData / "urdf/primitives.urdf",
        kData / "urdf/malformed.urdf",
        kData / "stl_robustness/polytopes/unitCube.ascii.stl"};
}

}  // namespace

PROTOPLAN_IMPORTER_CONFORMANCE(Urdf, urdf())
