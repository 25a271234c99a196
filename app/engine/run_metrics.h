#pragma once

// The figures a run measures as it goes, for metrics.json and the report: the clearance of the
// robots to their surroundings (AABB-culled distance queries every outputs.clearance_every
// steps), the deepest penetration after a step whose relaxation did not converge, the largest
// joint-limit excess, the distance from the guiding path, the figures components report after
// every step (sdk::StepValues), and the per-step series behind the charts.

#include "engine/run_result.h"

#include "protoplan/collision.h"
#include "protoplan/run_state.h"
#include "protoplan/scene_model.h"
#include "protoplan/solver.h"
#include "protoplan/step_values.h"

#include <cstdint>
#include <vector>

namespace protoplan::app {

class RunMetrics {
public:
    RunMetrics(const sdk::SceneModel& model, sdk::CollisionWorld& world, std::int64_t clearanceEvery)
        : model_(model), world_(world), clearanceEvery_(clearanceEvery) {}

    /// The pairs clearance is measured on: a robot's pairs with its surroundings, not with its
    /// own links. Called once the collision world is ready.
    void preparePairs();
    /// Before the first step: which series the run has (joint limits where joints are limited, the
    /// path error where a robot follows a path of more than one milestone) and who reports step
    /// values.
    void begin(RunResult& result, const sdk::RunState& state, std::vector<const sdk::StepValues*> sources);
    /// The clearance at the start (when it is measured at all).
    void initialClearance(RunResult& result, const sdk::RunState& state);
    /// After a step's relaxation: the penetration when it did not converge. The collision world
    /// is placed at the state's poses when it is queried.
    void afterRelaxation(RunResult& result, const sdk::RunState& state, const sdk::SolverResult& relaxation);
    /// The joint-limit excess of the step and the clearance (on its steps).
    void afterStep(RunResult& result, const sdk::RunState& state);
    /// The path error of the step, once the goal tracker has updated it.
    void pathError(RunResult& result, double worst);
    /// The step values components report (only for steps that did not fail).
    void recordValues(RunResult& result, const sdk::RunState& state);
    /// The common per-step series: time, step time, distance to goal, clearance, residual, contacts.
    void series(RunResult& result, const sdk::RunState& state, double distanceToGoal, double residual);

private:
    void measureClearance(RunResult& result, const sdk::RunState& state);

    const sdk::SceneModel& model_;
    sdk::CollisionWorld& world_;
    std::int64_t clearanceEvery_;
    std::vector<sdk::BodyPair> clearancePairs_;
    int jointSeries_ = -1, pathSeries_ = -1, valueSeries_ = -1;  ///< indices into RunResult::series.extra
    std::size_t valueCount_ = 0;
    std::vector<const sdk::StepValues*> valueSources_;
    std::vector<char> fromQ_;       ///< per joint: judged on its robot's joint coordinates this step
    std::vector<sdk::Pose> poses_;  ///< scratch
};

}  // namespace protoplan::app
