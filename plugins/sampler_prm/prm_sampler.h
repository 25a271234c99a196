#pragma once

// The "prm" sampler: a probabilistic roadmap of the free workspace for a robot's reference
// point (SPEC §1's guiding path), checked against the robot's bounding sphere (fast, for robots
// that are small against their surroundings) or its actual geometry at its start orientation
// (through the run's collision world). Samples come from the run's RNG; Dijkstra answers the
// query; the path is shortcut; roadmap and path are cached on disk by a content hash of
// everything they depend on (meshes, poses, parameters, seed, start and goal).

#include "protoplan/sampler.h"

namespace protoplan::plugins::sampler_prm {

struct PrmOptions {
    int samples = 500;
    int neighbours = 10;
    double radius = 0;
    double resolution = 0;   ///< 0 = a quarter of the robot's bounding radius
    bool sphere = true;      ///< bounding sphere, else the actual geometry
    bool shortcut = true;
    bool cache = true;
    sdk::Aabb bounds;        ///< empty = the scene's box
};

class PrmSampler final : public sdk::Sampler {
public:
    PrmSampler(const sdk::SceneModel& model, const PrmOptions& o) : model_(model), o_(o) {}
protected:
    sdk::SamplerResult doPlan(sdk::SamplerQuery& query) override;

private:
    const sdk::SceneModel& model_;
    PrmOptions o_;
};

class PrmSamplerProvider final : public sdk::SamplerProvider {
public:
    sdk::ProviderInfo info() const override;
    std::unique_ptr<sdk::Sampler> create(const sdk::SceneModel& model, const sdk::ParamValues& params,
                                         sdk::Diagnostics& diag) const override;
};

}  // namespace protoplan::plugins::sampler_prm
