// The SDK's sampler conformance suite on the "prm_contact" and "prm_random" samplers round a
// block, for a cable head of 2 cm.
#include "prm_contact_sampler.h"

#include "common/sampler_scenes.h"

namespace {

namespace pc = protoplan::plugins::sampler_prm_contact;

protoplan::testing::SamplerScene scene() {
    return protoplan::tests::aroundABlock(protoplan::sdk::makeIcosphere(0.02, 1), "deformable");
}

nlohmann::json common() {
    return {{"cable_radius", 0.02},
            {"radius", 0.5},
            {"resolution", 0.01},
            {"bounds_min", protoplan::tests::kAroundMin},
            {"bounds_max", protoplan::tests::kAroundMax}};
}

protoplan::testing::SamplerUnderTest contact() {
    nlohmann::json p = common();
    p["offset"] = 0.05;
    p["edge_spacing"] = 0.1;
    return {"prm_contact", [] { return std::make_unique<pc::PrmContactSamplerProvider>(); }, p,
            scene};
}

protoplan::testing::SamplerUnderTest uniform() {
    nlohmann::json p = common();
    p["samples"] = 300;
    return {"prm_random", [] { return std::make_unique<pc::PrmRandomSamplerProvider>(); }, p,
            scene};
}

}  // namespace

PROTOPLAN_SAMPLER_CONFORMANCE(PrmContact, contact(), uniform())
