#include "engine/guide_planner.h"

#include "protoplan/plan_figures.h"
#include "protoplan/termination.h"
#include "protoplan/util/robot_kinematics.h"

#include <chrono>

namespace protoplan::app {

sdk::SamplerResult GuidePlanner::plan(sdk::RunState& state, int r, const sdk::Pose& from, std::vector<double> joints) const {
    const sdk::FlagOrDeadline termination(stop_);
    if (joints.empty() && !model_.robots[std::size_t(r)].joints.empty()) joints = sdk::RobotKinematics(model_, r).configuration(state);
    sdk::SamplerQuery q{model_, r, from, world_, state.rng, termination, std::move(joints)};
    return sampler_.plan(q);
}

std::string GuidePlanner::planStart(sdk::RunState& state, GoalTracker& goals, std::vector<RunResult::Plan>& plans,
                                    std::vector<std::string>& log) const {
    for (std::size_t r = 0; r < model_.robots.size(); ++r) {
        auto& rs = state.robots[r];
        const auto& robot = model_.robots[r];
        rs.goal = goals.goalPose(state, int(r));
        const auto planStart = std::chrono::steady_clock::now();
        const sdk::SamplerResult sr = plan(state, int(r), robot.reference(state.bodies[robot.referenceBody].pose));
        RunResult::Plan p;
        p.robot = robot.name;
        p.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - planStart).count();
        p.found = sr.status == sdk::SamplerStatus::Found && !sr.path.milestones.empty();
        p.milestones = sr.path.milestones.size();
        if (const auto* f = dynamic_cast<const sdk::PlanFigures*>(&sampler_)) p.figures = f->planFigures();
        plans.push_back(std::move(p));
        if (sr.status != sdk::SamplerStatus::Found || sr.path.milestones.empty())
            return "sampler \"" + model_.sampler.name + "\" found no guiding path for robot \"" + robot.name +
                   "\": " + (sr.message.empty() ? "no reason given" : sr.message);
        rs.guide = sr.path;
        if (robot.goal.endOfPath) rs.goal.position = rs.guide.milestones.back();
        rs.milestone = 0;
        rs.target = rs.guide.milestones.front();
        log.push_back("engine: robot \"" + robot.name + "\": guiding path of " + std::to_string(rs.guide.milestones.size()) +
                      " milestones from sampler \"" + model_.sampler.name + "\"" + (sr.message.empty() ? "" : " (" + sr.message + ")"));
        goals.newPath(int(r), state.step);
    }
    return {};
}

bool GuidePlanner::backtrack(sdk::RunState& state, GoalTracker& goals, int failingRobot, std::string& why,
                             RunResult& result) const {
    std::vector<std::pair<int, sdk::GuidingPath>> paths;
    for (std::size_t r = 0; r < model_.robots.size(); ++r) {
        const auto& robot = model_.robots[r];
        const auto& rs = state.robots[r];
        if (rs.reached || (failingRobot >= 0 && failingRobot != int(r))) continue;
        // The last valid milestone: the one passed last, or where the robot started.
        const sdk::Pose now = robot.reference(state.bodies[robot.referenceBody].pose);
        const sdk::Vec3 back = rs.milestone > 0 ? rs.guide.milestones[rs.milestone - 1] : robot.reference(robot.start).position;
        // On a joint-space path, the last milestone passed is a configuration: plan from there.
        const bool joints = rs.guide.jointSpace();
        std::vector<double> from;
        if (joints) from = rs.milestone > 0 ? rs.guide.configurations[std::size_t(rs.milestone - 1)] : sdk::RobotKinematics(model_, int(r)).initial();
        const sdk::SamplerResult sr = plan(state, int(r), sdk::Pose{back, now.orientation}, from);
        if (sr.status != sdk::SamplerStatus::Found || sr.path.milestones.empty()) {
            why += "; backtracking found no new path from (" + std::to_string(back.x()) + ", " + std::to_string(back.y()) +
                   ", " + std::to_string(back.z()) + "): " + (sr.message.empty() ? "no reason given" : sr.message);
            return false;
        }
        sdk::GuidingPath path;
        path.milestones.push_back(back);
        if (joints && sr.path.jointSpace()) {
            // A joint-space path keeps every configuration, from the one backed up to.
            path.configurations.push_back(from);
            path.milestones.insert(path.milestones.end(), sr.path.milestones.begin(), sr.path.milestones.end());
            path.configurations.insert(path.configurations.end(), sr.path.configurations.begin(), sr.path.configurations.end());
        } else if (sr.path.oriented()) {
            // A path of poses keeps every milestone: its orientations matter as much as its positions.
            path.orientations.push_back(now.orientation);
            path.milestones.insert(path.milestones.end(), sr.path.milestones.begin(), sr.path.milestones.end());
            path.orientations.insert(path.orientations.end(), sr.path.orientations.begin(), sr.path.orientations.end());
        } else {
            for (const auto& m : sr.path.milestones)
                if ((m - path.milestones.back()).norm() > model_.simulation.milestoneTolerance) path.milestones.push_back(m);
            if (path.milestones.size() < 2) path.milestones.push_back(rs.goal.position);
        }
        paths.emplace_back(int(r), std::move(path));
    }
    if (paths.empty()) return false;
    for (auto& [r, path] : paths) {
        auto& rs = state.robots[r];
        if (model_.robots[r].goal.endOfPath) rs.goal.position = path.milestones.back();
        result.backtracks.push_back({state.step, model_.robots[r].name, why, path.milestones});
        rs.guide = std::move(path);
        rs.milestone = 0;
        rs.target = rs.guide.milestones.front();
        rs.withinSince = -1;
        goals.newPath(r, state.step);
    }
    return true;
}

}  // namespace protoplan::app
