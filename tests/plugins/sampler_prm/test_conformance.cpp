// The SDK's sampler conformance suite on the "prm" sampler round a block (its bounding-sphere
// check, which needs no collision world). The cache is off: the suite plans several times and
// must see the planner, not the cache.
#include "prm_sampler.h"

#include "common/sampler_scenes.h"

namespace {

protoplan::testing::SamplerUnderTest prm() {
    return {"prm",
            [] { return std::make_unique<protoplan::plugins::sampler_prm::PrmSamplerProvider>(); },
            {{"samples", 200},
             {"cache", false},
             {"bounds_min", protoplan::tests::kAroundMin},
             {"bounds_max", protoplan::tests::kAroundMax}},
            [] { return protoplan::tests::aroundABlock(protoplan::sdk::makeIcosphere(0.02, 1)); }};
}

}  // namespace

PROTOPLAN_SAMPLER_CONFORMANCE(Prm, prm())
