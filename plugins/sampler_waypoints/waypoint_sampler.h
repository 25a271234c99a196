#pragma once

// Two samplers of the study author's own paths, checked by the simulation, not searched:
// - "waypoints": the robot's user waypoints followed by its goal, optionally split so that no
//   segment is longer than `max_segment`. Waypoints with turns (a robot's waypoint objects with
//   `turn`) make a path of poses, each turn split into milestones of at most `max_turn_deg`, so
//   that the orientation can wind past half a turn and beyond.
// - "screw": a helical path of poses — the reference frame turned about an axis while advancing
//   along it by the pitch per turn, as a nut comes off its bolt — then on to the goal.

#include "protoplan/sampler.h"

namespace protoplan::plugins::sampler_waypoints {

class WaypointSampler final : public sdk::Sampler {
public:
    WaypointSampler(double maxSegment, double maxTurn) : maxSegment_(maxSegment), maxTurn_(maxTurn) {}

protected:
    sdk::SamplerResult doPlan(sdk::SamplerQuery& query) override;

private:
    double maxSegment_;
    double maxTurn_;  ///< rad
};

class WaypointSamplerProvider final : public sdk::SamplerProvider {
public:
    sdk::ProviderInfo info() const override;
    std::unique_ptr<sdk::Sampler> create(const sdk::SceneModel& model, const sdk::ParamValues& params,
                                         sdk::Diagnostics& diag) const override;
};

struct ScrewOptions {
    sdk::Vec3 axis = sdk::Vec3::UnitZ();
    sdk::Vec3 point = sdk::Vec3::Zero();
    bool hasPoint = false;  ///< false: the axis runs through the robot's start
    double pitch = 0;       ///< m per turn; < 0 left-handed
    double turns = 1;
    double step = 0.2618;   ///< rad between milestones
    bool toGoal = true;
};

class ScrewSampler final : public sdk::Sampler {
public:
    explicit ScrewSampler(const ScrewOptions& o) : o_(o) {}

protected:
    sdk::SamplerResult doPlan(sdk::SamplerQuery& query) override;

private:
    ScrewOptions o_;
};

class ScrewSamplerProvider final : public sdk::SamplerProvider {
public:
    sdk::ProviderInfo info() const override;
    std::unique_ptr<sdk::Sampler> create(const sdk::SceneModel& model, const sdk::ParamValues& params,
                                         sdk::Diagnostics& diag) const override;
};

}  // namespace protoplan::plugins::sampler_waypoints
