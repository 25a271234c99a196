#include "waypoint_sampler.h"

#include <cmath>

namespace protoplan::plugins::sampler_waypoints {
namespace {

using sdk::ParamType;

// Pieces a turn of `angle` rad is split into so that none exceeds `step` rad.
int pieces(double angle, double step) { return std::max(1, int(std::ceil(std::abs(angle) / step - 1e-9))); }

}  // namespace

sdk::SamplerResult WaypointSampler::doPlan(sdk::SamplerQuery& query) {
    const auto& robot = query.model.robots[query.robot];
    std::vector<sdk::Vec3> points = robot.waypoints;
    points.push_back(robot.goal.position);
    sdk::SamplerResult result;
    const bool oriented = !robot.waypointTurns.empty();
    sdk::Vec3 last = query.start.position;
    sdk::Quat q = query.start.orientation;
    for (std::size_t w = 0; w < points.size(); ++w) {
        const sdk::Vec3& p = points[w];
        if (oriented) {
            // A waypoint with a turn: milestones every max_turn at most, the position along with
            // it, so that each is within half a turn of the one before (the short way is the way).
            const bool isGoal = w == robot.waypoints.size();
            const sdk::Robot::Turn turn = isGoal ? sdk::Robot::Turn{} : robot.waypointTurns[w];
            const sdk::Quat q0 = q;
            const sdk::Quat end = isGoal && robot.goal.hasOrientation ? robot.goal.orientation
                                  : turn.axis.norm() > 0 ? sdk::Quat(Eigen::AngleAxisd(turn.angle, turn.axis.normalized())) * q0
                                                         : q0;
            const int n = turn.axis.norm() > 0 ? pieces(turn.angle, maxTurn_)
                                               : std::max(1, maxSegment_ > 0 ? int(std::ceil((p - last).norm() / maxSegment_)) : 1);
            for (int k = 1; k <= n; ++k) {
                const double u = double(k) / n;
                result.path.milestones.push_back(last + (p - last) * u);
                result.path.orientations.push_back(turn.axis.norm() > 0 ? sdk::Quat(Eigen::AngleAxisd(u * turn.angle, turn.axis.normalized())) * q0
                                                                        : q0.slerp(u, end));
            }
            q = end;
        } else {
            if (maxSegment_ > 0) {
                const int pieces = std::max(1, int(std::ceil((p - last).norm() / maxSegment_)));
                for (int k = 1; k < pieces; ++k) result.path.milestones.push_back(last + (p - last) * (double(k) / pieces));
            }
            result.path.milestones.push_back(p);
        }
        last = p;
    }
    result.status = sdk::SamplerStatus::Found;
    return result;
}

sdk::ProviderInfo WaypointSamplerProvider::info() const {
    sdk::ProviderInfo i;
    i.name = "waypoints";
    i.version = PROTOPLAN_PLUGIN_VERSION;
    i.summary = "guiding path through the robot's user waypoints to its goal (with their turns: a path of poses)";
    i.parameters = {sdk::param("max_segment", ParamType::Double, "split longer segments into equal pieces; 0 = keep them")
                        .withDefault(0.0).range(0, 1e6).inUnit("m"),
                    sdk::param("max_turn_deg", ParamType::Double, "waypoints with turns: the largest turn between two milestones")
                        .withDefault(15.0).range(0.1, 90).inUnit("deg")};
    return i;
}

std::unique_ptr<sdk::Sampler> WaypointSamplerProvider::create(const sdk::SceneModel&, const sdk::ParamValues& params,
                                                              sdk::Diagnostics&) const {
    return std::make_unique<WaypointSampler>(params.getDouble("max_segment"), params.getDouble("max_turn_deg") * M_PI / 180);
}

// ---- screw ----------------------------------------------------------------------------------

sdk::SamplerResult ScrewSampler::doPlan(sdk::SamplerQuery& query) {
    const auto& robot = query.model.robots[query.robot];
    sdk::SamplerResult result;
    const sdk::Vec3 a = o_.axis.normalized();
    const sdk::Vec3 c = o_.hasPoint ? o_.point : query.start.position;
    const double total = 2 * M_PI * o_.turns * (o_.pitch < 0 ? -1.0 : 1.0);  // a left-handed screw turns the other way
    const int n = std::max(1, int(std::ceil(std::abs(total) / o_.step - 1e-9)));
    for (int k = 1; k <= n; ++k) {
        const double theta = total * k / n;
        const sdk::Quat r(Eigen::AngleAxisd(theta, a));
        result.path.milestones.push_back(c + r * (query.start.position - c) + a * (std::abs(o_.pitch) * std::abs(theta) / (2 * M_PI)));
        result.path.orientations.push_back((r * query.start.orientation).normalized());
    }
    if (o_.toGoal) {
        result.path.milestones.push_back(robot.goal.position);
        result.path.orientations.push_back(robot.goal.hasOrientation ? robot.goal.orientation : result.path.orientations.back());
    }
    result.status = sdk::SamplerStatus::Found;
    return result;
}

sdk::ProviderInfo ScrewSamplerProvider::info() const {
    sdk::ProviderInfo i;
    i.name = "screw";
    i.version = PROTOPLAN_PLUGIN_VERSION;
    i.summary = "a helical guiding path of poses: the reference frame turned about an axis while advancing along it by the "
                "pitch per turn (a nut unscrewed), then to the goal";
    i.parameters = {
        sdk::param("axis", ParamType::Vec3, "the screw's axis, world frame; it advances along +axis"),
        sdk::param("point", ParamType::Vec3, "a point of the axis, world, m; default the robot's start position").optional(),
        sdk::param("pitch", ParamType::Double, "advance per turn along +axis; > 0 a right-handed thread (counter-clockwise about "
                                               "+axis), < 0 left-handed").inUnit("m"),
        sdk::param("turns", ParamType::Double, "how many turns (give turns or length)").optional().above(0),
        sdk::param("length", ParamType::Double, "how far along the axis (turns = length / |pitch|)").optional().above(0).inUnit("m"),
        sdk::param("step_deg", ParamType::Double, "the turn between two milestones").withDefault(15.0).range(0.1, 90).inUnit("deg"),
        sdk::param("to_goal", ParamType::Bool, "end the path at the robot's goal (a last milestone after the helix)").withDefault(true)};
    return i;
}

std::unique_ptr<sdk::Sampler> ScrewSamplerProvider::create(const sdk::SceneModel&, const sdk::ParamValues& params,
                                                           sdk::Diagnostics& diag) const {
    ScrewOptions o;
    o.axis = params.getVec3("axis");
    if (o.axis.norm() < 1e-12) {
        diag.error("/axis", "sampler \"screw\": \"axis\" must be a non-zero direction, got a zero-length vector");
        return nullptr;
    }
    if (params.has("point")) {
        o.point = params.getVec3("point");
        o.hasPoint = true;
    }
    o.pitch = params.getDouble("pitch");
    if (o.pitch == 0) {
        diag.error("/pitch", "sampler \"screw\": \"pitch\" must not be 0 (> 0 a right-handed thread, < 0 a left-handed one; a turn in place is a waypoint with a turn)");
        return nullptr;
    }
    if (params.has("turns") == params.has("length")) {
        diag.error("", "sampler \"screw\": give exactly one of \"turns\" (how many turns) and \"length\" (m along the axis)");
        return nullptr;
    }
    o.turns = params.has("turns") ? params.getDouble("turns") : params.getDouble("length") / std::abs(o.pitch);
    o.step = params.getDouble("step_deg") * M_PI / 180;
    o.toGoal = params.getBool("to_goal");
    return std::make_unique<ScrewSampler>(o);
}

}  // namespace protoplan::plugins::sampler_waypoints
