#pragma once

// The "ompl" sampler: OMPL's planners (RRTConnect by default, PRM, BIT*, KPIECE1 and the others
// of planners.h, with their own parameters) as guiding-path providers — in an arm's joint space
// to its joint goal (the path's milestones are configurations, which joint_path_following
// tracks; so the result is still a simulated, verified trajectory), or in SE(3) for a rigid
// robot to its goal pose. Validity through the run's collision world (validity.h: self-collision
// with the SRDF's pairs left out), a time budget from the study, randomness from the run's Rng
// (spaces.h, planners.h: the same study and seed give the same path). Figures of each plan
// (time, planner states, validity checks, path length and clearance) through PlanFigures.

#include "protoplan/plan_figures.h"
#include "protoplan/sampler.h"

#include <string>

namespace protoplan::plugins::sampler_ompl {

struct OmplOptions {
    std::string planner = "RRTConnect";
    nlohmann::json plannerParams = nlohmann::json::object();  ///< {name: value}, checked by create()
    double timeLimit = 10;      ///< s
    double resolution = 0.01;   ///< longest motion between checked states: rad (joint space), m (SE(3))
    bool simplify = true;       ///< shortcut and reduce the path (seeded)
    bool optimize = false;      ///< optimizing planners use the whole time limit (not reproducible)
    bool clearance = true;      ///< measure the path's clearance at its states (PlanFigures)
    sdk::Aabb bounds;           ///< SE(3): the box positions are sampled in (empty: the scene's, grown)
};

class OmplSampler final : public sdk::Sampler, public sdk::PlanFigures {
public:
    OmplSampler(const sdk::SceneModel& model, const OmplOptions& o) : model_(model), o_(o) {}
    std::vector<sdk::StepValue> planFigures() const override { return figures_; }

protected:
    sdk::SamplerResult doPlan(sdk::SamplerQuery& query) override;
    std::string doCheck(sdk::SamplerQuery& query) override;

private:
    sdk::SamplerResult planJoints(sdk::SamplerQuery& query);
    sdk::SamplerResult planPose(sdk::SamplerQuery& query);

    const sdk::SceneModel& model_;
    OmplOptions o_;
    std::vector<sdk::StepValue> figures_;
};

class OmplSamplerProvider final : public sdk::SamplerProvider {
public:
    sdk::ProviderInfo info() const override;
    std::unique_ptr<sdk::Sampler> create(const sdk::SceneModel& model, const sdk::ParamValues& params,
                                         sdk::Diagnostics& diag) const override;
};

}  // namespace protoplan::plugins::sampler_ompl
