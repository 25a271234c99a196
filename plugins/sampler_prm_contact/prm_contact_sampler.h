#pragma once

// The "prm_contact" and "prm_random" samplers (SPEC §2): a roadmap for the cable head as a
// point robot, sampled near the contact space (corners and edges of planes extracted from the
// obstacle meshes, ray shooting) or uniformly in a box (the seed's baseline); radius local
// planner for a sphere of the cable radius; Dijkstra. See contact_roadmap.h and README.md.

#include "contact_roadmap.h"

#include "protoplan/plan_figures.h"
#include "protoplan/sampler.h"

namespace protoplan::plugins::sampler_prm_contact {

/// Parameters as given; zeros are resolved per robot at plan time (see README.md).
struct SamplerSettings {
    bool contact = true;
    double cableRadius = 0, clearance = 0, offset = 0, radius = 0, resolution = 0, edgeSpacing = 0;
    double angleToleranceDeg = 1, distanceTolerance = 1e-4, patchTolerance = 0, minPlaneArea = 0;
    int rayRounds = 3, rayCount = 8, samples = 500;
    sdk::Aabb bounds;  ///< empty = the scene's box
};

class PrmContactSampler final : public sdk::Sampler, public sdk::PlanFigures {
public:
    PrmContactSampler(const sdk::SceneModel& model, const SamplerSettings& s) : model_(model), s_(s) {}
protected:
    sdk::SamplerResult doPlan(sdk::SamplerQuery& query) override;

public:
    /// The last plan's roadmap: milestones (all and by kind), edges, planes, path milestones, seconds.
    std::vector<sdk::StepValue> planFigures() const override { return figures_; }

private:
    const sdk::SceneModel& model_;
    SamplerSettings s_;
    std::vector<sdk::StepValue> figures_;
};

class PrmContactSamplerProvider final : public sdk::SamplerProvider {
public:
    sdk::ProviderInfo info() const override;
    std::unique_ptr<sdk::Sampler> create(const sdk::SceneModel& model, const sdk::ParamValues& params,
                                         sdk::Diagnostics& diag) const override;
};

class PrmRandomSamplerProvider final : public sdk::SamplerProvider {
public:
    sdk::ProviderInfo info() const override;
    std::unique_ptr<sdk::Sampler> create(const sdk::SceneModel& model, const sdk::ParamValues& params,
                                         sdk::Diagnostics& diag) const override;
};

}  // namespace protoplan::plugins::sampler_prm_contact
