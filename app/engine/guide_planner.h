#pragma once

// Guiding paths (SPEC's coarse path that keeps the local method out of local minima): one
// sampler query per robot at the start of a run, and the same query from the last valid
// milestone when the run backtracks after a failure (SPEC §4: the last valid milestone becomes
// the destination and a new path is planned from it to the goal).

#include "engine/goal_tracker.h"
#include "engine/run_result.h"

#include "protoplan/collision.h"
#include "protoplan/sampler.h"
#include "protoplan/scene_model.h"

#include <atomic>
#include <string>
#include <vector>

namespace protoplan::app {

class GuidePlanner {
public:
    GuidePlanner(const sdk::SceneModel& model, sdk::Sampler& sampler, sdk::CollisionWorld& world, const std::atomic<bool>* stop)
        : model_(model), sampler_(sampler), world_(world), stop_(stop) {}

    /// One query: a path for robot `r`'s reference frame from `from` (its joints at `joints`:
    /// empty, their positions in `state`) to its goal, with the run's RNG; stops early when the
    /// stop flag is raised.
    sdk::SamplerResult plan(sdk::RunState& state, int r, const sdk::Pose& from, std::vector<double> joints = {}) const;
    /// Every robot's first path, into state.robots[r] (its goal pose, guide, milestone 0, target;
    /// an end-of-path goal moves to the path's end), each plan's time and figures into `plans`.
    /// Returns why the run must fail at once (a robot without a path), or "" when all have one.
    std::string planStart(sdk::RunState& state, GoalTracker& goals, std::vector<RunResult::Plan>& plans,
                          std::vector<std::string>& log) const;
    /// After a failure at state.step: a new path for every robot not yet at its goal (only
    /// `failingRobot` when >= 0) from its last valid milestone (the one passed last, or its
    /// start). False, with `why` saying so, when the sampler finds none; the state is then
    /// unchanged. On success the backtracks are recorded in `result`.
    bool backtrack(sdk::RunState& state, GoalTracker& goals, int failingRobot, std::string& why, RunResult& result) const;

private:
    const sdk::SceneModel& model_;
    sdk::Sampler& sampler_;
    sdk::CollisionWorld& world_;
    const std::atomic<bool>* stop_;
};

}  // namespace protoplan::app
