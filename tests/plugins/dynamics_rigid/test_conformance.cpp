// The SDK's dynamics conformance suite on the "rigid" dynamics (explicit midpoint: second order).
#include "rigid_dynamics.h"

#include "common/free_robots.h"
#include "protoplan/testing/dynamics_conformance.h"

namespace {

protoplan::testing::DynamicsUnderTest rigid() {
    return {
        "rigid",
        [] {
            return std::make_unique<protoplan::plugins::dynamics_rigid::RigidDynamicsProvider>();
        },
        {},
        protoplan::tests::addFreeRigidBody,
        2,
        true};
}

}  // namespace

PROTOPLAN_DYNAMICS_CONFORMANCE(Rigid, rigid())
