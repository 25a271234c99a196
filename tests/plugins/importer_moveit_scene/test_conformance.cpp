// The SDK's importer conformance suite on the "moveit_scene" importer: a scene of primitives, a
// scene that is not valid YAML, and a URDF (not a planning scene).
#include "moveit_scene_importer.h"

#include "protoplan/testing/importer_conformance.h"

namespace {

const std::filesystem::path kData = PROTOPLAN_TEST_DATA_DIR;

protoplan::testing::ImporterUnderTest moveitScene() {
    return {"moveit_scene",
            [] {
                return std::make_unique<
                    protoplan::plugins::importer_moveit_scene::MoveitSceneImporterProvider>();
            },
            {},
            kData / "moveit/shapes.yaml",
            kData / "moveit/broken_syntax.yaml",
            kData / "urdf/primitives.urdf"};
}

}  // namespace

PROTOPLAN_IMPORTER_CONFORMANCE(MoveitScene, moveitScene())
