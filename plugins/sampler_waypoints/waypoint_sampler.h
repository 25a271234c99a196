#pragma once

// The "waypoints" sampler: the guiding path is the robot's user waypoints followed by its
// goal, optionally split so that no segment is longer than `max_segment`. No search: this is
// the study author's path, checked by the simulation, not by the sampler.

#include "protoplan/sampler.h"

namespace protoplan::plugins::sampler_waypoints {

class WaypointSampler final : public sdk::Sampler {
public:
    explicit WaypointSampler(double maxSegment) : maxSegment_(maxSegment) {}
protected:
    sdk::SamplerResult doPlan(sdk::SamplerQuery& query) override;

private:
    double maxSegment_;
};

class WaypointSamplerProvider final : public sdk::SamplerProvider {
public:
    sdk::ProviderInfo info() const override;
    std::unique_ptr<sdk::Sampler> create(const sdk::SceneModel& model, const sdk::ParamValues& params,
                                         sdk::Diagnostics& diag) const override;
};

}  // namespace protoplan::plugins::sampler_waypoints
