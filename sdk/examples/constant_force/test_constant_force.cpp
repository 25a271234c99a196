// The SDK's soft-constraint conformance suite on constant_force, as a third-party plugin runs
// it: its provider, its parameters and a small scene of a 10 cm box and an obstacle.
#include "constant_force.h"

#include "protoplan/mesh.h"
#include "protoplan/testing/constraint_conformance.h"
#include "protoplan/testing/scene_builders.h"

namespace {

using namespace protoplan;

protoplan::testing::ConstraintScene scene() {
    protoplan::testing::ConstraintScene s;
    s.model.bodies.push_back(
        protoplan::testing::makeTestBody("peg", sdk::makeBox({0.1, 0.1, 0.1}), {}, true));
    s.model.bodies[0].robot = 0;
    s.model.bodies.push_back(protoplan::testing::makeTestBody(
        "block", sdk::makeBox({0.2, 0.2, 0.2}), protoplan::testing::at(1), false));
    sdk::Robot r;
    r.name = "peg";
    r.type = "rigid";
    r.bodies = {0};
    r.referenceBody = 0;
    s.model.robots.push_back(r);
    s.state.bodies.resize(2);
    for (std::size_t i = 0; i < 2; ++i) s.state.bodies[i].pose = s.model.bodies[i].initialPose;
    s.state.robots.resize(1);
    return s;
}

protoplan::testing::ConstraintUnderTest constantForce() {
    return {"constant_force",
            [] { return std::make_unique<example::ConstantForceProvider>(); },
            {{"robot", "peg"}, {"force", {0, 0, 0.02}}},
            scene};
}

}  // namespace

PROTOPLAN_SOFT_CONSTRAINT_CONFORMANCE(ConstantForce, constantForce())
