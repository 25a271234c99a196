#pragma once

// The planning loop (SPEC, "one idea"): per step, soft forces -> dynamics step -> obstacle
// scripts sampled at the new time -> hard-constraint relaxation -> metrics, milestone, goal and
// stuck checks -> record. step() is one turn of it (tests drive it); run() is the loop with
// progress reports. Goal tracking, guiding paths and the run's metrics live in their own
// classes (goal_tracker.h, guide_planner.h, run_metrics.h); the engine owns the state and the
// order of the phases, timing each. The loop stops at the end of a step when the stop flag is
// raised (Ctrl-C).

#include "engine/components.h"
#include "engine/force_field.h"
#include "engine/goal_tracker.h"
#include "engine/guide_planner.h"
#include "engine/path_check.h"
#include "engine/recording_world.h"
#include "engine/run_metrics.h"
#include "engine/run_result.h"

#include "protoplan/constraint.h"
#include "protoplan/point_system.h"
#include "protoplan/run_state.h"
#include "protoplan/solver.h"

#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace protoplan::app {

class Engine {
public:
    Engine(const sdk::SceneModel& model, RunComponents& components, const RunOptions& options);

    /// Initial state, the checks before the first step (start collisions, goals out of reach or
    /// in collision, sampler budgets) and guiding paths. Bad input (a robot starting in
    /// collision) goes to `diag`; a sampler that finds no path makes the run fail at once. With
    /// RunOptions::checksOnly it stops after the checks (`protoplan validate`).
    bool prepare(sdk::Diagnostics& diag, std::vector<std::string>& log);

    /// Starts the run after prepare(): records the initial state and sets up the metrics.
    /// run() calls it; a test that drives step() itself calls it once first.
    void begin();
    enum class StepOutcome {
        Stepped,  ///< a step was taken (it may have ended the run: a failure, or every goal reached)
        Stopped   ///< the run is over (or the stop flag is raised): nothing was done
    };
    /// One step of the loop, from the state at `state().step` to the next.
    StepOutcome step();
    /// Ends the run: its status and reason, the last state recorded, outcomes and routes.
    RunResult finish();
    /// begin(), step() until the run is over (progress every half second), finish().
    RunResult run(const std::function<void(const Progress&)>& progress);

    const sdk::RunState& state() const { return state_; }
    /// The result as far as the run has got (complete after finish()).
    const RunResult& result() const { return result_; }

private:
    void sampleObstacles(double time);
    /// Every robot's query put to the sampler's check (budgets); errors at /components/sampler.
    bool checkSamplers(sdk::Diagnostics& diag);
    void record(double residual = 0);
    void releaseInitialContacts();
    /// A robot body or point that is not finite after the dynamics step: the failure, else "".
    std::string divergence() const;
    /// The reason of a run ended by 200 capped relaxations: each hard constraint that does not
    /// hold, in its own unit, and what can help.
    std::string nonConvergence(const sdk::SolverResult& sr);
    /// Deformable robots: their bodies' mesh-frame vertices from the simulated points, into
    /// the collision world.
    void syncDeformed();
    /// SPEC §4's answer to a failure: a new guiding path from the last valid milestone. False
    /// when no backtrack is left or the sampler finds no path (`why` then says so).
    bool backtrack(std::string& why);
    /// The check's verdict into the result: a goal reached along a path that does not verify
    /// becomes invalid_path.
    void finishCheck();

    const sdk::SceneModel& model_;
    RunComponents& c_;
    RunOptions options_;
    sdk::RunState state_, previous_;
    std::int64_t maxSteps_;
    std::string prepareFailure_;
    std::vector<RunResult::Plan> plans_;
    GoalTracker goals_;
    /// The backend's world as the run's components see it (every query of the run goes through
    /// it, so that it knows what was shown at the current poses).
    RecordingWorld loopWorld_;
    GuidePlanner planner_;
    RunMetrics metrics_;
    int backtracks_ = 0;
    std::vector<sdk::Pose> poses_;  ///< scratch
    std::unique_ptr<sdk::PointSystem> points_;
    std::vector<int> movableJoints_;  ///< revolute, continuous and prismatic: recorded per state
    std::vector<std::pair<int, int>> jointCoordinate_;  ///< per movable joint: (robot, Robot::joints entry) recorded from q, or (-1, -1)
    struct Deformed {
        int robot = -1, body = -1;
        std::size_t vertices = 0;  ///< of the body's mesh: the first points
    };
    std::vector<Deformed> deformed_;
    std::vector<sdk::Vec3> vertexScratch_;

    // The run in progress (begin() to finish()).
    RunResult result_;
    std::unique_ptr<SoftForceField> forces_;
    std::unique_ptr<PathCheck> check_;  ///< the run's own check of what it records
    std::optional<sdk::ConstraintContext> constraintContext_;
    std::optional<sdk::SolverContext> solverContext_;
    std::string failure_;
    std::int64_t capRun_ = 0;
    bool diverged_ = false;
    sdk::Vec3 sceneCentre_ = sdk::Vec3::Zero();  ///< of the bodies' boxes at the start
    double farAway_ = 1e6;                         ///< m from it: a million times the scene's size
    std::chrono::steady_clock::time_point runStart_;
    double runStartCpu_ = 0;  ///< the loop thread's CPU seconds at runStart_
};

}  // namespace protoplan::app
