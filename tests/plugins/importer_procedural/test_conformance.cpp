// The SDK's importer conformance suite on the "procedural" importer: a lid of one box, a
// cylinder of negative radius (data/negative_radius.shape.json), and an STL (not a shape file).
#include "procedural_importer.h"

#include "protoplan/testing/importer_conformance.h"

namespace {

const std::filesystem::path kData = PROTOPLAN_TEST_DATA_DIR;
const std::filesystem::path kHere =
    std::filesystem::path(PROTOPLAN_SOURCE_DIR) / "tests/plugins/importer_procedural/data";

protoplan::testing::ImporterUnderTest procedural() {
    return {"procedural",
            [] {
                return std::make_unique<
                    protoplan::plugins::importer_procedural::ProceduralImporterProvider>();
            },
            {},
            kData / "studies/lid.shape.json",
            kHere / "negative_radius.shape.json",
            kData / "stl_robustness/polytopes/unitCube.ascii.stl"};
}

}  // namespace

PROTOPLAN_IMPORTER_CONFORMANCE(Procedural, procedural())
