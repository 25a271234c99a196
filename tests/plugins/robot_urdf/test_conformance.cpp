// The SDK's robot-builder conformance suite on the "urdf" robot kind: the two-joint arm of
// tests/data/urdf/primitives.urdf (read by the urdf importer), and an end effector it lacks.
#include "urdf_importer.h"
#include "urdf_robot_builder.h"

#include "protoplan/testing/robot_builder_conformance.h"

namespace {

protoplan::testing::RobotBuilderUnderTest urdf() {
    return {"urdf",
            [] { return std::make_unique<protoplan::plugins::robot_urdf::UrdfRobotBuilder>(); },
            {{"name", "arm"},
             {"urdf", "primitives.urdf"},
             {"end_effector", "tip"},
             {"goal", {{"position", {0.2, 0.1, 0.3}}}}},
            "end_effector",
            "no_such_link",
            "no link named \"no_such_link\"",
            std::filesystem::path(PROTOPLAN_TEST_DATA_DIR) / "urdf",
            [](protoplan::testing::TestBuildServices& s) {
                s.importers.emplace_back(
                    "urdf", std::make_unique<protoplan::plugins::importer_urdf::UrdfImporter>());
            }};
}

}  // namespace

PROTOPLAN_ROBOT_BUILDER_CONFORMANCE(Urdf, urdf())
