#pragma once

// The "raster_strokes" sampler: paint-spray raster strokes over a named region of a static
// body's surface (raster_layout.h), at a stand-off along the surface normal, spaced from the
// spray width, as the robot's guiding path. Checks the target and region names at creation;
// lays the strokes on the body at its initial pose when asked to plan.

#include "raster_layout.h"

#include "protoplan/sampler.h"

#include <string>
#include <utility>

namespace protoplan::plugins::sampler_raster {

class RasterSampler final : public sdk::Sampler {
public:
    RasterSampler(const sdk::SceneModel& model, int target, sdk::SurfaceRegion region, const RasterOptions& options)
        : model_(model), target_(target), region_(std::move(region)), options_(options) {}
protected:
    sdk::SamplerResult doPlan(sdk::SamplerQuery& query) override;

public:
    /// The strokes over the target as planned (plan() returns their milestones).
    RasterLayout layout(const sdk::Termination& stop) const;

private:
    std::string where() const;

    const sdk::SceneModel& model_;
    int target_;
    sdk::SurfaceRegion region_;
    RasterOptions options_;
};

class RasterSamplerProvider final : public sdk::SamplerProvider {
public:
    sdk::ProviderInfo info() const override;
    std::unique_ptr<sdk::Sampler> create(const sdk::SceneModel& model, const sdk::ParamValues& params,
                                         sdk::Diagnostics& diag) const override;
};

}  // namespace protoplan::plugins::sampler_raster
