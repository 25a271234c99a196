#pragma once

// Goal tracking for every robot of a run (SPEC's goal test and stuck test): which milestone of
// its guiding path each robot pursues, whether its reference frame (or its joints) meets its
// goal and has held it long enough, how far it strays from the path segment it follows and
// from the goal while holding, and whether it is stuck — its closest approach to its current
// target not improved by simulation.stuck_progress within simulation.stuck_steps steps.

#include "engine/run_result.h"

#include "protoplan/run_state.h"
#include "protoplan/scene_model.h"
#include "protoplan/util/robot_kinematics.h"

#include <cstdint>
#include <string>
#include <vector>

namespace protoplan::app {

class GoalTracker {
public:
    explicit GoalTracker(const sdk::SceneModel& model) : model_(model) {
        for (std::size_t r = 0; r < model.robots.size(); ++r) kinematics_.emplace_back(model, int(r));
    }

    /// Forgets everything: one fresh record per robot.
    void reset();
    /// The goal pose of robot `r` now: its world goal, or its pose on the body it rides on.
    sdk::Pose goalPose(const sdk::RunState& state, int r) const;
    /// A new guiding path for robot `r` (at the start, or after a backtrack at `step`): the
    /// stuck test starts over.
    void newPath(int r, std::int64_t step);
    /// After a step (state.step the step just done, `previous` the state before it, `poses` every
    /// body's pose in `state`): records contacts, advances milestones, updates the goal test,
    /// path and hold errors, and sets `failure` (if empty) when a robot is stuck.
    void update(sdk::RunState& state, const sdk::RunState& previous, const std::vector<sdk::Pose>& poses, std::string& failure);
    /// The robot the last stuck failure was about; -1: none or all.
    int failingRobot() const { return failingRobot_; }
    void clearFailingRobot() { failingRobot_ = -1; }
    /// The largest distance of a robot from the path segment it follows, after the last update, m.
    double worstPathError() const;
    /// The largest distance of a robot not yet at its goal from it, m.
    double goalDistance(const sdk::RunState& state) const;
    /// Each robot's outcome at the end of the run in `state`.
    std::vector<RobotOutcome> outcomes(const sdk::RunState& state) const;

private:
    /// Whether robot r's reference frame (or joints) meets its goal now.
    bool withinGoal(const sdk::RunState& state, const std::vector<sdk::Pose>& poses, int r, const sdk::Pose& reference) const;

    /// The largest error of robot r's joints at `q` from `target` (configurations, one per
    /// Robot::joints entry), rad or m: joint-space milestones and goals are judged by it.
    double jointDistance(int r, const std::vector<double>& q, const std::vector<double>& target) const;

    const sdk::SceneModel& model_;
    std::vector<sdk::RobotKinematics> kinematics_;  ///< per robot (reset())
    struct Record {
        double best = 0;
        std::int64_t bestStep = 0;
        int lastContactBody = -1;
        std::int64_t lastContactStep = -1;
        double firstWithin = -1;
        double holdErrorMax = 0, holdErrorSum = 0;
        std::int64_t holdSamples = 0;
        double pathError = 0;  ///< now, m
        double pathErrorMax = 0, pathErrorSum = 0;
        std::int64_t pathSamples = 0;
    };
    std::vector<Record> records_;
    int failingRobot_ = -1;
};

/// Distance between joint positions; the short way round for joints that turn without end.
double jointError(const sdk::Joint& joint, double q, double target);

}  // namespace protoplan::app
