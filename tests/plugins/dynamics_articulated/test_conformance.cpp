// The SDK's dynamics conformance suite on the "articulated" dynamics (semi-implicit Euler: first
// order), and the agreement of a free rigid body in the "rigid" dynamics with the same body as a
// free-base chain whose joint is locked (the articulated dynamics refuses a free base of one
// link, so the chain has two and adaptive "count" with no active joint holds them as one body).
#include "chain_dynamics.h"
#include "rigid_dynamics.h"

#include "common/free_robots.h"
#include "protoplan/testing/dynamics_conformance.h"

namespace {

protoplan::testing::DynamicsUnderTest lockedChain() {
    return {"articulated (free base, joint locked)",
            [] {
                return std::make_unique<
                    protoplan::plugins::dynamics_articulated::ChainDynamicsProvider>();
            },
            {{"adaptive", "count"}, {"active_joints", 0}},
            protoplan::tests::addFreeLockedChain,
            1,
            true};
}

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

PROTOPLAN_DYNAMICS_CONFORMANCE(Articulated, lockedChain())
PROTOPLAN_DYNAMICS_AGREEMENT(RigidBodyAndLockedChain, rigid(), lockedChain())
