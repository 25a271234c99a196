#pragma once

// What a run is asked (RunOptions), what it reports while it runs (Progress) and what it
// returns (RunResult): the outcome, per-phase times, the metrics and series for the report,
// and the recorded trajectory.

#include "engine/route_quality.h"
#include "report/trajectory.h"
#include "verify/verifier.h"
#include "study/study_loader.h"

#include "protoplan/collision.h"
#include "protoplan/run_state.h"
#include "protoplan/step_values.h"

#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace protoplan::app {

struct RunOptions {
    std::optional<std::uint64_t> seed;     ///< overrides the study's seed
    std::optional<std::int64_t> maxSteps;  ///< overrides simulation.max_steps
    const std::atomic<bool>* stop = nullptr;
    /// Failures (stuck, infeasible or non-convergent constraints) answered by backtracking
    /// (SPEC §4) before the run fails; the study's simulation.max_backtracks.
    int maxBacktracks = 0;
    /// Steps between clearance measurements (outputs.clearance_every); 0: never.
    std::int64_t clearanceEvery = 1;
    /// How chain robots' routes are judged at the end (outputs.route).
    RouteQualityOptions route;
    /// Check the recorded trajectory as `protoplan verify` does (beside the loop) and report a
    /// goal reached only when it passes; off only for auxiliary runs (the sampler comparison).
    bool verify = true;
    /// prepare() makes the checks before the first step and stops there: no guiding path is
    /// planned and nothing may run (`protoplan validate`).
    bool checksOnly = false;
    /// Called with each state as it is recorded, in order, and the trajectory's header (bodies,
    /// guiding paths): the pictures drawn while the run goes on. It only reads.
    std::function<void(const Trajectory&, const TrajectoryState&)> onRecord = nullptr;
};

/// The run options a loaded study asks for (its backtracks, clearance interval and route
/// settings), before command-line overrides.
RunOptions runOptionsOf(const EngineSettings& settings);

struct Progress {
    std::int64_t step = 0;
    double simTime = 0;
    double distanceToGoal = 0;  ///< largest over robots not yet at their goal, m
    double stepsPerSecond = 0;
    double etaSeconds = -1;  ///< -1 when unknown
};

struct RobotOutcome {
    std::string name;
    bool reached = false;
    double finalDistance = 0;
    double pathLength = 0;
    double timeToReach = -1;   ///< s: first time within the goal's tolerance; -1: never
    double holdErrorMax = -1;  ///< m: distance from the goal while holding (hold_time > 0); -1: none
    double holdErrorMean = -1;
    double finalJointError = 0;  ///< joint-space goals: the largest joint's distance from its target
    /// m: distance of the reference point from the guiding-path segment it follows, from the
    /// first milestone on; -1: never measured (a path of one milestone).
    double pathErrorMax = -1, pathErrorMean = -1;
};

struct RunResult {
    /// reached_goal (every robot at its goal along a path that verifies) | invalid_path (the goal
    /// was reached along a path that does not) | failed | diverged | interrupted
    std::string status;
    std::string reason;
    std::int64_t steps = 0;
    double simTime = 0;
    double wallSeconds = 0;
    double cpuSeconds = 0;  ///< CPU time of the planning loop's thread (not pictures, not the check)
    std::vector<float> stepMs;
    std::map<std::string, double> phaseSeconds;  ///< totals over the run
    /// Phases components time themselves (sdk::PhaseTiming), "<component>.<phase>" -> s.
    std::map<std::string, double> subphaseSeconds;
    /// Per-step figures components report (sdk::StepValues): name -> largest value.
    std::map<std::string, double> stepValueMax;
    double minClearance = -1;  ///< -1: never measured
    /// Per body (index into SceneModel::bodies): the least clearance of a robot to it; -1 for
    /// bodies never measured (robots themselves, bodies in no pair).
    std::vector<double> minClearanceByBody;
    double maxPenetration = 0;
    double maxHardResidual = 0;
    double maxJointLimitExcess = -1;  ///< rad beyond a revolute joint's limits; -1: no limited joints
    std::int64_t cappedSteps = 0;
    std::int64_t contactSteps = 0;
    std::vector<RobotOutcome> robots;
    /// How each chain robot lies at the end of the run (outputs.route).
    std::vector<RouteQuality> routes;
    /// Allowed initial contacts and the step at which each separated (-1: never).
    struct Release {
        sdk::BodyPair pair;
        std::int64_t step;
    };
    std::vector<Release> initialContactReleases;
    /// Backtracks: at which step, for which robot, why, and the new guiding path.
    struct Backtrack {
        std::int64_t step;
        std::string robot, reason;
        std::vector<sdk::Vec3> path;
    };
    std::vector<Backtrack> backtracks;
    /// Each guiding-path plan of the run's start: which robot, the sampler's time and the
    /// figures it reports (sdk::PlanFigures; empty when it reports none).
    struct Plan {
        std::string robot;
        double seconds = 0;
        bool found = false;
        std::size_t milestones = 0;
        std::vector<sdk::StepValue> figures;
    };
    std::vector<Plan> plans;
    Trajectory trajectory;
    /// The run's own check of `trajectory` (every state recorded, as far as the run got); absent
    /// when not asked for (RunOptions::verify).
    std::optional<VerifyReport> verification;
    /// Whether the check saw every recorded state (false: interrupted before it finished).
    bool verificationComplete = false;
    double verificationWait = 0;  ///< s the run waited, after its last step, for the check to finish
    std::uint64_t seed = 0;
    /// Per-step series for plots (one entry per step, from step 1).
    struct Series {
        std::vector<double> time, stepMs, distanceToGoal, minClearance, residual;
        std::vector<int> contacts;
        /// Series a study has beyond the common ones (joint-limit excess where joints are
        /// limited, ...): each plotted by the report under its title.
        struct Extra {
            std::string name, title, unit;
            std::vector<double> values;
        };
        std::vector<Extra> extra;
    } series;
};

}  // namespace protoplan::app
