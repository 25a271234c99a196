// The SDK's collision conformance suite on the "overlap25d" backend, twice: with the GPU culling
// on every pair (so that the culling decides every case) and with its defaults.
#include "overlap25d_provider.h"

#include "protoplan/testing/collision_conformance.h"

namespace o25 = protoplan::plugins::collision_overlap25d;

using protoplan::testing::CollisionBackendUnderTest;

PROTOPLAN_COLLISION_CONFORMANCE(
    Overlap25d,
    (CollisionBackendUnderTest{
        "overlap25d (GPU culling on every pair)",
        [] { return std::make_unique<::o25::Overlap25dCollisionProvider>(); },
        {{"cull_min_pairs", 0}, {"leaf_pairs", 1}, {"resolution", 32}}}),
    (CollisionBackendUnderTest{
        "overlap25d (defaults)",
        [] { return std::make_unique<::o25::Overlap25dCollisionProvider>(); },
        {}}))
