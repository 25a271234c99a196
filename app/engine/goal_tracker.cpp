#include "engine/goal_tracker.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace protoplan::app {
namespace {

double segmentDistance(const sdk::Vec3& p, const sdk::Vec3& a, const sdk::Vec3& b) {
    return (p - (a + sdk::closestOnSegment(p, a, b) * (b - a))).norm();
}

std::string vec(const sdk::Vec3& v) {
    std::ostringstream os;
    os.precision(4);
    os << "(" << v.x() << ", " << v.y() << ", " << v.z() << ")";
    return os.str();
}

}  // namespace

double jointError(const sdk::Joint& j, double q, double target) {
    const double d = q - target;
    return std::abs(j.type == sdk::JointType::Continuous ? std::remainder(d, 2 * M_PI) : d);
}

void GoalTracker::reset() {
    records_.assign(model_.robots.size(), Record{});
    failingRobot_ = -1;
}

double GoalTracker::jointDistance(int r, const std::vector<double>& q, const std::vector<double>& target) const {
    double worst = 0;
    const auto& robot = model_.robots[std::size_t(r)];
    for (std::size_t k = 0; k < robot.joints.size() && k < target.size(); ++k)
        worst = std::max(worst, jointError(model_.joints[std::size_t(robot.joints[k])], q[k], target[k]));
    return worst;
}

void GoalTracker::newPath(int r, std::int64_t step) {
    records_[std::size_t(r)].best = std::numeric_limits<double>::infinity();
    records_[std::size_t(r)].bestStep = step;
}

double GoalTracker::worstPathError() const {
    double worst = 0;
    for (const auto& t : records_) worst = std::max(worst, t.pathError);
    return worst;
}

double GoalTracker::goalDistance(const sdk::RunState& state) const {
    double d = 0;
    for (std::size_t r = 0; r < model_.robots.size(); ++r)
        if (!state.robots[r].reached)
            d = std::max(d, (model_.robots[r].reference(state.bodies[model_.robots[r].referenceBody].pose).position -
                             state.robots[r].goal.position).norm());
    return d;
}

std::vector<RobotOutcome> GoalTracker::outcomes(const sdk::RunState& state) const {
    std::vector<RobotOutcome> out;
    for (std::size_t r = 0; r < model_.robots.size(); ++r) {
        const auto& robot = model_.robots[r];
        RobotOutcome o;
        o.name = robot.name;
        o.reached = state.robots[r].reached;
        o.finalDistance = (robot.reference(state.bodies[robot.referenceBody].pose).position - state.robots[r].goal.position).norm();
        o.pathLength = state.robots[r].pathLength;
        const auto& t = records_[r];
        o.timeToReach = t.firstWithin;
        if (t.pathSamples > 0) {
            o.pathErrorMax = t.pathErrorMax;
            o.pathErrorMean = t.pathErrorSum / double(t.pathSamples);
        }
        if (robot.goal.holdTime > 0 && t.holdSamples > 0) {
            o.holdErrorMax = t.holdErrorMax;
            o.holdErrorMean = t.holdErrorSum / double(t.holdSamples);
        }
        if (!robot.goal.configuration.empty()) {
            const std::vector<double> now = kinematics_[r].configuration(state);
            for (const auto& [k, q] : robot.goal.configuration) {
                const auto at = std::find(robot.joints.begin(), robot.joints.end(), k);
                o.finalJointError = std::max(o.finalJointError, jointError(model_.joints[k], now[std::size_t(at - robot.joints.begin())], q));
            }
        }
        out.push_back(o);
    }
    return out;
}

sdk::Pose GoalTracker::goalPose(const sdk::RunState& state, int r) const {
    const auto& g = model_.robots[r].goal;
    if (g.attachedTo >= 0) return state.bodies[g.attachedTo].pose * g.local;
    return sdk::Pose{g.position, g.orientation};
}

bool GoalTracker::withinGoal(const sdk::RunState& state, const std::vector<sdk::Pose>& poses, int r,
                             const sdk::Pose& reference) const {
    const auto& robot = model_.robots[r];
    const auto& g = robot.goal;
    if (!g.configuration.empty()) {
        // The joints' own coordinates: a robot in reduced coordinates keeps them unwrapped (limits
        // wider than a turn); others are read from the poses.
        const std::vector<double> now = kinematics_[std::size_t(r)].configuration(state);
        (void)poses;
        for (const auto& [k, q] : g.configuration) {
            const auto at = std::find(robot.joints.begin(), robot.joints.end(), k);
            if (jointError(model_.joints[k], now[std::size_t(at - robot.joints.begin())], q) > g.jointTolerance) return false;
        }
        return true;
    }
    const sdk::Pose& goal = state.robots[r].goal;
    if ((reference.position - goal.position).norm() > g.positionTolerance) return false;
    return !g.hasOrientation || sdk::angleBetween(reference.orientation, goal.orientation) <= g.orientationTolerance;
}

void GoalTracker::update(sdk::RunState& state, const sdk::RunState& previous, const std::vector<sdk::Pose>& poses, std::string& failure) {
    const auto& sim = model_.simulation;
    for (const auto& c : state.contacts)
        for (int body : {c.bodyA, c.bodyB}) {
            const int r = model_.bodies[body].robot;
            if (r < 0) continue;
            records_[r].lastContactBody = body == c.bodyA ? c.bodyB : c.bodyA;
            records_[r].lastContactStep = state.step;
        }
    for (std::size_t r = 0; r < model_.robots.size(); ++r) {
        const auto& robot = model_.robots[r];
        auto& rs = state.robots[r];
        const sdk::Pose pose = robot.reference(state.bodies[robot.referenceBody].pose);
        rs.pathLength += (pose.position - robot.reference(previous.bodies[robot.referenceBody].pose).position).norm();
        if (robot.goal.attachedTo >= 0) {  // the goal rides on its body: the last milestone with it
            rs.goal = goalPose(state, int(r));
            rs.guide.milestones.back() = rs.goal.position;
        }
        const int last = int(rs.guide.milestones.size()) - 1;
        const bool oriented = rs.guide.orientations.size() == rs.guide.milestones.size() && !rs.guide.orientations.empty();
        // A path in joint space: its milestones are configurations, passed within
        // milestone_joint_tolerance of every joint.
        const bool joints = rs.guide.configurations.size() == rs.guide.milestones.size() && !rs.guide.configurations.empty();
        const std::vector<double> q = joints ? kinematics_[r].configuration(state) : std::vector<double>{};
        auto at = [&](int k) {
            if (joints) return jointDistance(int(r), q, rs.guide.configurations[std::size_t(k)]) < sim.milestoneJointTolerance;
            return (pose.position - rs.guide.milestones[std::size_t(k)]).norm() < sim.milestoneTolerance &&
                   (!oriented || sdk::angleBetween(pose.orientation, rs.guide.orientations[std::size_t(k)]) < sim.milestoneAngleTolerance);
        };
        // A milestone is passed within the tolerance; a robot that reaches a later one (a
        // deformable body or a chain's tip cutting a bend of the path) has passed those before it.
        // Not on a path of poses: one turn on, a screw's pose repeats.
        // Never to a milestone where the robot started (a round trip's goal, a path that comes
        // back): that one counts only in its turn, so the waypoints before it are still ahead.
        const sdk::Vec3 startPoint = robot.reference(robot.start).position;
        int reachedLater = -1;
        for (int k = last; k > rs.milestone && !oriented; --k)
            if (at(k) && (rs.guide.milestones[std::size_t(k)] - startPoint).norm() >= sim.milestoneTolerance) {
                reachedLater = k;
                break;
            }
        if (reachedLater > rs.milestone) {
            rs.milestone = reachedLater;
            records_[r].best = std::numeric_limits<double>::infinity();
            records_[r].bestStep = state.step;
        }
        while (rs.milestone < last && at(rs.milestone)) {
            ++rs.milestone;
            records_[r].best = std::numeric_limits<double>::infinity();
            records_[r].bestStep = state.step;
        }
        rs.target = rs.guide.milestones[rs.milestone];
        // Path following: the distance from the segment being followed (from the first milestone on).
        records_[r].pathError = 0;
        if (rs.milestone > 0) {
            const double e = segmentDistance(pose.position, rs.guide.milestones[rs.milestone - 1], rs.target);
            auto& t = records_[r];
            t.pathError = e;
            t.pathErrorMax = std::max(t.pathErrorMax, e);
            t.pathErrorSum += e;
            ++t.pathSamples;
        }
        const bool within = rs.milestone == last && withinGoal(state, poses, int(r), pose);
        auto& t0 = records_[r];
        if (within) {
            if (rs.withinSince < 0) rs.withinSince = state.time;
            if (t0.firstWithin < 0) t0.firstWithin = state.time;
        } else {
            rs.withinSince = -1;
        }
        // Holding: how far the reference frame is from the (moving) goal while it should hold.
        if (t0.firstWithin >= 0 && robot.goal.holdTime > 0) {
            const double e = (pose.position - rs.goal.position).norm();
            t0.holdErrorMax = std::max(t0.holdErrorMax, e);
            t0.holdErrorSum += e;
            ++t0.holdSamples;
        }
        rs.reached = within && state.time - rs.withinSince >= robot.goal.holdTime - 1e-12;
        auto& t = records_[r];
        // Progress towards the target; on a path of poses its angle counts as the arc it turns
        // the reference body's farthest point through.
        // On a joint-space path the progress is the largest joint error to the milestone (rad or m).
        double d = joints ? jointDistance(int(r), q, rs.guide.configurations[std::size_t(rs.milestone)]) : (pose.position - rs.target).norm();
        if (oriented)
            d += model_.bodies[std::size_t(robot.referenceBody)].boundingRadius *
                 sdk::angleBetween(pose.orientation, rs.guide.orientations[std::size_t(rs.milestone)]);
        if (d < t.best - sim.stuckProgress) {
            t.best = d;
            t.bestStep = state.step;
        }
        if (!rs.reached && failure.empty() && state.step - t.bestStep >= sim.stuckSteps) {
            std::ostringstream os;
            const char* unit = joints ? " rad (largest joint error)" : " m";
            os << "stuck: robot \"" << robot.name << "\" made no progress (> " << sim.stuckProgress
               << (joints ? " rad" : " m") << ") towards milestone " << rs.milestone + 1 << " of " << last + 1 << (joints ? " (a configuration)" : "")
               << " for " << sim.stuckSteps << " steps (" << double(sim.stuckSteps) * sim.timeStep << " s simulated), at "
               << vec(pose.position) << ", " << d << unit << " from it; ";
            if (t.lastContactBody >= 0)
                os << "last in contact with \"" << model_.bodies[t.lastContactBody].name << "\" at step "
                   << t.lastContactStep;
            else
                os << "no contact (held by the balance of soft forces)";
            failure = os.str();
            failingRobot_ = int(r);
        }
    }
}

}  // namespace protoplan::app
