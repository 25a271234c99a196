// The SDK's collision conformance suite on the "fcl" backend.
#include "fcl_provider.h"

#include "protoplan/testing/collision_conformance.h"

using protoplan::testing::CollisionBackendUnderTest;

PROTOPLAN_COLLISION_CONFORMANCE(
    Fcl,
    (CollisionBackendUnderTest{
        "fcl",
        [] {
            return std::make_unique<::protoplan::plugins::collision_fcl::FclCollisionProvider>();
        },
        {}}))
