// The SDK's robot-builder conformance suite on the "mesh" robot kind: a rigid part of one mesh
// (a box, from the test's build services), and a negative density.
#include "mesh_robot_builder.h"

#include "protoplan/testing/robot_builder_conformance.h"

namespace {

protoplan::testing::RobotBuilderUnderTest mesh() {
    return {"mesh",
            [] { return std::make_unique<protoplan::plugins::robot_mesh::MeshRobotBuilder>(); },
            {{"name", "peg"},
             {"mesh", "peg.stl"},
             {"start", {{"position", {0, 0, 0.1}}}},
             {"goal", {{"position", {0.3, 0, 0.1}}}}},
            "density",
            -5,
            "\"density\" must be in (0, inf)"};
}

}  // namespace

PROTOPLAN_ROBOT_BUILDER_CONFORMANCE(Mesh, mesh())
