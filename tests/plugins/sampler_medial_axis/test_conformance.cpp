// The SDK's sampler conformance suite on the "medial_axis" sampler round a block (voxels of
// 5 cm).
#include "medial_axis_sampler.h"

#include "common/sampler_scenes.h"

namespace {

protoplan::testing::SamplerUnderTest medialAxis() {
    return {"medial_axis",
            [] {
                return std::make_unique<
                    protoplan::plugins::sampler_medial_axis::MedialAxisSamplerProvider>();
            },
            {{"voxel_size", 0.05},
             {"bounds_min", protoplan::tests::kAroundMin},
             {"bounds_max", protoplan::tests::kAroundMax}},
            [] {
                return protoplan::tests::aroundABlock(protoplan::sdk::makeIcosphere(0.01, 1),
                                                      "deformable");
            }};
}

}  // namespace

PROTOPLAN_SAMPLER_CONFORMANCE(MedialAxis, medialAxis())
