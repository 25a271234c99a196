#include "ompl_sampler.h"

#include "planners.h"
#include "spaces.h"
#include "validity.h"

#include "protoplan/util/robot_kinematics.h"

#include <ompl/base/PlannerData.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>
#include <sstream>

namespace protoplan::plugins::sampler_ompl {
namespace ob = ompl::base;
namespace og = ompl::geometric;
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// OMPL's process-wide settings, once: its console quiet (problems come back as our messages),
// and the seed of the generators we do not seed ourselves fixed, so a fresh process repeats.
void initOmpl() {
    static std::once_flag once;
    std::call_once(once, [] {
        ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
        ompl::RNG::setSeed(1);
    });
}

// PathSimplifier with its generator seeded (rng_ is protected).
class SeededSimplifier final : public og::PathSimplifier {
public:
    SeededSimplifier(const ob::SpaceInformationPtr& si, std::uint32_t seed) : og::PathSimplifier(si) { rng_.setLocalSeed(seed); }
};

std::string secs(double s) {
    std::ostringstream os;
    os.precision(3);
    os << s << " s";
    return os.str();
}

bool hasDofs(const sdk::SceneModel& m, int r) { return !sdk::RobotKinematics(m, r).dofs().empty(); }
bool rigidPart(const sdk::SceneModel& m, int r) {
    const auto& robot = m.robots[std::size_t(r)];
    return robot.joints.empty() && robot.bodies.size() == 1 && !robot.properties.deformable;
}

// The termination the planner polls: the time budget or the host's condition.
ob::PlannerTerminationCondition budget(double seconds, const sdk::Termination& host) {
    return ob::plannerOrTerminationCondition(ob::timedPlannerTerminationCondition(seconds),
                                             ob::PlannerTerminationCondition([&host] { return host.shouldStop(); }));
}

}  // namespace

std::string OmplSampler::doCheck(sdk::SamplerQuery& q) {
    const auto& robot = model_.robots[std::size_t(q.robot)];
    if (hasDofs(model_, q.robot)) {
        if (robot.goal.configuration.empty())
            return "sampler \"ompl\" plans an arm in its joint space to a joint goal; robot \"" + robot.name +
                   "\" has none (give its goal a \"configuration\", or a \"moveit_request\" with goal joint constraints)";
        return {};
    }
    if (!rigidPart(model_, q.robot))
        return "sampler \"ompl\" plans arms (in joint space) and rigid parts (in SE(3)); robot \"" + robot.name + "\" is neither";
    if (robot.goal.endOfPath) return "sampler \"ompl\" plans to a goal pose; robot \"" + robot.name + "\" has an end_of_path goal";
    return {};
}

sdk::SamplerResult OmplSampler::doPlan(sdk::SamplerQuery& q) {
    initOmpl();
    figures_.clear();
    sdk::SamplerResult out;
    if (std::string why = doCheck(q); !why.empty()) {
        out.message = why;
        return out;
    }
    return hasDofs(model_, q.robot) ? planJoints(q) : planPose(q);
}

// One plan in a space: the states, the planner, the path. Shared by both kinds of robot.
namespace {

struct Plan {
    bool found = false, interrupted = false;
    og::PathGeometric* path = nullptr;
    ob::ProblemDefinitionPtr pdef;
    ob::PlannerPtr planner;
    double seconds = 0, simplifySeconds = 0;
    unsigned states = 0;
};

Plan solve(const OmplOptions& o, const ob::SpaceInformationPtr& si, const ob::State* start, const ob::State* goal,
           std::uint32_t seed, const sdk::Termination& host) {
    Plan p;
    p.pdef = std::make_shared<ob::ProblemDefinition>(si);
    p.pdef->setStartAndGoalStates(start, goal, 1e-9);
    auto objective = std::make_shared<ob::PathLengthOptimizationObjective>(si);
    // Optimizing planners stop at their first path (reproducible) unless asked to use the budget.
    objective->setCostThreshold(ob::Cost(o.optimize ? 0.0 : std::numeric_limits<double>::infinity()));
    p.pdef->setOptimizationObjective(objective);
    // Generators OMPL does not let us seed (KPIECE's discretization, BIT*'s implicit graph) draw
    // their seeds from its process-wide sequence: restarted from this plan's seed, so they too
    // repeat whatever ran before in the process.
    ompl::RNG::setSeed(seed);
    p.planner = makePlanner(o.planner, si, seed);
    std::map<std::string, std::string> params;
    for (const auto& [k, v] : o.plannerParams.items()) params[k] = v.is_string() ? v.get<std::string>() : v.dump();
    p.planner->params().setParams(params);
    p.planner->setProblemDefinition(p.pdef);
    p.planner->setup();
    const auto t0 = Clock::now();
    const ob::PlannerStatus status = p.planner->solve(budget(o.timeLimit, host));
    p.seconds = since(t0);
    ob::PlannerData data(si);
    p.planner->getPlannerData(data);
    p.states = data.numVertices();
    p.interrupted = host.shouldStop();
    if (status != ob::PlannerStatus::EXACT_SOLUTION || !p.pdef->hasExactSolution()) return p;
    p.path = p.pdef->getSolutionPath()->as<og::PathGeometric>();
    p.found = true;
    if (o.simplify && !host.shouldStop()) {
        const auto t1 = Clock::now();
        SeededSimplifier s(si, seed + 7919);
        s.shortcutPath(*p.path);
        s.reduceVertices(*p.path);
        p.simplifySeconds = since(t1);
    }
    return p;
}

}  // namespace

sdk::SamplerResult OmplSampler::planJoints(sdk::SamplerQuery& q) {
    sdk::SamplerResult out;
    const auto& robot = model_.robots[std::size_t(q.robot)];
    JointSpace js(model_, q.robot);
    Validity valid(model_, q.robot, q.collision, model_.initialPoses());
    const auto& kin = valid.kinematics();
    // Start: the query's joints (the robot's initial configuration when it gives none); goal:
    // the start with the goal's joints set.
    std::vector<double> from = q.startJoints.empty() ? kin.initial() : q.startJoints;
    std::vector<double> to = from;
    for (const auto& [joint, x] : robot.goal.configuration)
        for (int k = 0; k < kin.joints(); ++k)
            if (robot.joints[std::size_t(k)] == joint) to[std::size_t(k)] = x;
    kin.applyMimics(to);
    for (const auto* c : {&from, &to})
        if (std::string why = kin.checkConfiguration(*c, 1e-9); !why.empty()) {
            out.message = std::string(c == &from ? "the start" : "the goal") + " configuration is not one the planner can use: " + why;
            return out;
        }
    const std::vector<double> a = kin.reduce(from), b = kin.reduce(to);
    // The run's randomness: one draw seeds every generator of this plan.
    const std::uint32_t seed = std::uint32_t(q.rng.next() >> 32) | 1u;
    js.seed(seed);
    auto si = std::make_shared<ob::SpaceInformation>(js.space());
    si->setStateValidityChecker([&](const ob::State* s) { return valid.joints(js.fromState(s)); });
    si->setStateValidityCheckingResolution(std::min(1.0, o_.resolution / js.space()->getMaximumExtent()));
    si->setup();
    js.registerProjection();  // after setup, which registers OMPL's own
    if (!valid.joints(a)) {
        out.message = "the start configuration of robot \"" + robot.name + "\" is in collision (" + valid.lastCollision() + ")";
        return out;
    }
    if (!valid.joints(b)) {
        out.message = "the goal configuration of robot \"" + robot.name + "\" is in collision (" + valid.lastCollision() +
                      "): no path can end there";
        return out;
    }
    ob::ScopedState<> start(js.space()), goal(js.space());
    js.toState(a, start.get());
    js.toState(b, goal.get());
    if (q.termination.shouldStop()) {
        out.status = sdk::SamplerStatus::Interrupted;
        out.message = "interrupted before planning";
        return out;
    }
    const Plan p = solve(o_, si, start.get(), goal.get(), seed, q.termination);
    figures_ = {{"plan_seconds", "OMPL planning time", "s", p.seconds},
                {"planner_states", "States in the planner's graph", "", double(p.states)},
                {"validity_checks", "State validity checks", "", double(valid.checks())}};
    if (!p.found) {
        out.status = p.interrupted ? sdk::SamplerStatus::Interrupted : sdk::SamplerStatus::NotFound;
        out.message = p.interrupted ? "interrupted after " + secs(p.seconds)
                                    : "no guiding path in " + secs(o_.timeLimit) + " (planner " + o_.planner + ", " +
                                          std::to_string(p.states) + " states, " + std::to_string(valid.checks()) +
                                          " validity checks); raise the sampler's time_limit or try another planner";
        return out;
    }
    // The path: configurations (continuous joints unwrapped along it, so the follower takes the
    // short way), and the end effector's positions at them.
    std::vector<sdk::Pose> poses = model_.initialPoses();
    double length = 0, clearance = std::numeric_limits<double>::infinity();
    std::vector<double> prev;
    for (std::size_t i = 0; i < p.path->getStateCount(); ++i) {
        std::vector<double> c = kin.expand(js.fromState(p.path->getState(unsigned(i))));
        if (i == 0) c = from;  // exactly where the robot is
        if (!prev.empty())
            for (int k = 0; k < kin.joints(); ++k)
                if (kin.joint(k).type == sdk::JointType::Continuous) c[std::size_t(k)] = prev[std::size_t(k)] + std::remainder(c[std::size_t(k)] - prev[std::size_t(k)], 2 * M_PI);
        kin.applyMimics(c);
        if (!prev.empty()) {
            double d = 0;
            for (int k : kin.dofs()) d += (c[std::size_t(k)] - prev[std::size_t(k)]) * (c[std::size_t(k)] - prev[std::size_t(k)]);
            length += std::sqrt(d);
        }
        out.path.milestones.push_back(kin.referencePose(c, poses).position);
        out.path.configurations.push_back(c);
        if (o_.clearance) {
            const double d = valid.clearance(kin.reduce(c));
            if (d >= 0) clearance = std::min(clearance, d);
        }
        prev = std::move(c);
    }
    out.path.milestones.back() = robot.goal.position;  // the goal, exactly (its pose at the goal configuration)
    out.status = sdk::SamplerStatus::Found;
    std::ostringstream note;
    note << o_.planner << " in " << secs(p.seconds) << ", " << p.states << " states, path " << length << " rad";
    if (plannerThreaded(o_.planner)) note << "; OMPL's " << o_.planner << " searches on two threads: not reproducible bit for bit";
    out.message = note.str();
    figures_.push_back({"simplify_seconds", "Path simplification time", "s", p.simplifySeconds});
    figures_.push_back({"path_length", "Path length in joint space", "rad", length});
    figures_.push_back({"path_states", "States of the path", "", double(out.path.milestones.size())});
    if (o_.clearance && std::isfinite(clearance)) figures_.push_back({"path_clearance", "Smallest clearance at the path's states", "m", clearance});
    return out;
}

sdk::SamplerResult OmplSampler::planPose(sdk::SamplerQuery& q) {
    sdk::SamplerResult out;
    const auto& robot = model_.robots[std::size_t(q.robot)];
    sdk::Aabb box = o_.bounds;
    if (box.empty()) {  // the scene's box, grown by the robot's size
        for (std::size_t i = 0; i < model_.bodies.size(); ++i)
            if (model_.bodies[i].mesh && !model_.bodies[i].mesh->empty()) box.extend(model_.bodies[i].localBounds.transformed(model_.bodies[i].initialPose));
        box = box.grown(model_.bodies[std::size_t(robot.referenceBody)].boundingRadius);
    }
    PoseSpace ps(box);
    Validity valid(model_, q.robot, q.collision, model_.initialPoses());
    const sdk::Pose startBody = q.start * robot.referenceFrame.inverse();
    const sdk::Pose goalRef{robot.goal.position, robot.goal.hasOrientation ? robot.goal.orientation : q.start.orientation};
    const sdk::Pose goalBody = goalRef * robot.referenceFrame.inverse();
    auto values = [](const sdk::Pose& p) {
        return std::vector<double>{p.position.x(), p.position.y(), p.position.z(), p.orientation.w(), p.orientation.x(), p.orientation.y(), p.orientation.z()};
    };
    auto pose = [](const std::vector<double>& v) {
        return sdk::Pose{sdk::Vec3(v[0], v[1], v[2]), sdk::Quat(v[3], v[4], v[5], v[6]).normalized()};
    };
    const std::uint32_t seed = std::uint32_t(q.rng.next() >> 32) | 1u;
    ps.seed(seed);
    auto si = std::make_shared<ob::SpaceInformation>(ps.space());
    si->setStateValidityChecker([&](const ob::State* s) { return si->satisfiesBounds(s) && valid.pose(pose(ps.fromState(s))); });
    si->setStateValidityCheckingResolution(std::min(1.0, o_.resolution / ps.space()->getMaximumExtent()));
    si->setup();
    if (!valid.pose(startBody)) {
        out.message = "the start pose of robot \"" + robot.name + "\" is in collision (" + valid.lastCollision() + ")";
        return out;
    }
    if (!valid.pose(goalBody)) {
        out.message = "the goal pose of robot \"" + robot.name + "\" is in collision (" + valid.lastCollision() + "): no path can end there";
        return out;
    }
    ob::ScopedState<> start(ps.space()), goal(ps.space());
    ps.toState(values(startBody), start.get());
    ps.toState(values(goalBody), goal.get());
    const Plan p = solve(o_, si, start.get(), goal.get(), seed, q.termination);
    figures_ = {{"plan_seconds", "OMPL planning time", "s", p.seconds},
                {"planner_states", "States in the planner's graph", "", double(p.states)},
                {"validity_checks", "State validity checks", "", double(valid.checks())}};
    if (!p.found) {
        out.status = p.interrupted ? sdk::SamplerStatus::Interrupted : sdk::SamplerStatus::NotFound;
        out.message = p.interrupted ? "interrupted after " + secs(p.seconds)
                                    : "no guiding path in " + secs(o_.timeLimit) + " (planner " + o_.planner + ", " +
                                          std::to_string(p.states) + " states); raise the sampler's time_limit or try another planner";
        return out;
    }
    double length = 0;
    for (std::size_t i = 0; i < p.path->getStateCount(); ++i) {
        const sdk::Pose body = i == 0 ? startBody : pose(ps.fromState(p.path->getState(unsigned(i))));
        const sdk::Pose ref = body * robot.referenceFrame;
        if (!out.path.milestones.empty()) length += (ref.position - out.path.milestones.back()).norm();
        out.path.milestones.push_back(ref.position);
        out.path.orientations.push_back(ref.orientation.normalized());
    }
    out.path.milestones.back() = robot.goal.position;
    if (!robot.goal.hasOrientation) out.path.orientations.clear();  // a path of positions: the orientation is free
    out.status = sdk::SamplerStatus::Found;
    out.message = o_.planner + " in " + secs(p.seconds) + ", " + std::to_string(p.states) + " states";
    figures_.push_back({"simplify_seconds", "Path simplification time", "s", p.simplifySeconds});
    figures_.push_back({"path_length", "Path length of the reference point", "m", length});
    figures_.push_back({"path_states", "States of the path", "", double(out.path.milestones.size())});
    return out;
}

sdk::ProviderInfo OmplSamplerProvider::info() const {
    sdk::ProviderInfo i;
    i.name = "ompl";
    i.version = PROTOPLAN_PLUGIN_VERSION;
    i.summary = "OMPL's planners (RRTConnect, PRM, BIT*, KPIECE1, ...) as guiding paths: an arm in joint space to its joint goal, "
                "a rigid part in SE(3); validity through the run's collision world; seeded";
    using sdk::ParamType;
    i.parameters = {
        sdk::param("planner", ParamType::Enum, "the OMPL planner").withDefault("RRTConnect").oneOf(plannerNames()),
        sdk::param("planner_params", ParamType::Object, "the planner's own parameters by OMPL's names, {\"range\": 0.5}; "
                                                        "an unknown one is an error that lists the planner's")
            .withDefault(nlohmann::json::object()),
        sdk::param("time_limit", ParamType::Double, "planning budget; past it the run fails with \"no guiding path in T s\"")
            .withDefault(10.0).above(0).inUnit("s"),
        sdk::param("resolution", ParamType::Double, "longest motion between the states a path's segments are checked at "
                                                    "(rad in joint space; m plus rad in SE(3))").withDefault(0.01).above(0),
        sdk::param("simplify", ParamType::Bool, "shortcut and reduce the path (seeded)").withDefault(true),
        sdk::param("optimize", ParamType::Bool, "optimizing planners (RRTstar, BITstar, ...) use the whole time limit instead of "
                                                "stopping at their first path; the path then depends on the machine's speed")
            .withDefault(false),
        sdk::param("clearance", ParamType::Bool, "measure the path's clearance at its states (distance queries)").withDefault(true),
        sdk::param("bounds_min", ParamType::Vec3, "SE(3): lower corner of the box positions are sampled in").optional().inUnit("m"),
        sdk::param("bounds_max", ParamType::Vec3, "SE(3): upper corner (default: the scene's box grown by the robot's radius)")
            .optional().inUnit("m")};
    return i;
}

std::unique_ptr<sdk::Sampler> OmplSamplerProvider::create(const sdk::SceneModel& model, const sdk::ParamValues& params,
                                                          sdk::Diagnostics& diag) const {
    initOmpl();
    OmplOptions o;
    o.planner = params.getString("planner");
    o.plannerParams = params.get("planner_params");
    o.timeLimit = params.getDouble("time_limit");
    o.resolution = params.getDouble("resolution");
    o.simplify = params.getBool("simplify");
    o.optimize = params.getBool("optimize");
    o.clearance = params.getBool("clearance");
    if (params.has("bounds_min") != params.has("bounds_max")) {
        diag.error(params.has("bounds_min") ? "/bounds_max" : "/bounds_min", "give both bounds_min and bounds_max, or neither");
        return nullptr;
    }
    if (params.has("bounds_min")) {
        o.bounds.extend(params.getVec3("bounds_min"));
        o.bounds.extend(params.getVec3("bounds_max"));
    }
    // The planner's parameters, against the planner's own list (a planner over a 1-D space: its
    // ParamSet does not depend on the space).
    auto space = std::make_shared<ob::RealVectorStateSpace>(1);
    space->setBounds(0, 1);
    auto si = std::make_shared<ob::SpaceInformation>(space);
    const ob::PlannerPtr probe = makePlanner(o.planner, si, 1);
    std::vector<std::string> names;
    probe->params().getParamNames(names);
    for (const auto& [k, v] : o.plannerParams.items()) {
        if (!probe->params().hasParam(k)) {
            diag.error("/planner_params/" + k, "planner " + o.planner + " has no parameter \"" + k + "\"; its parameters: " + sdk::joinNames(names));
            continue;
        }
        if (!(v.is_number() || v.is_boolean() || v.is_string())) {
            diag.error("/planner_params/" + k, "a planner parameter is a number, a boolean or a string, got " + v.dump());
            continue;
        }
        const std::string value = v.is_string() ? v.get<std::string>() : v.is_boolean() ? (v.get<bool>() ? "1" : "0") : v.dump();
        if (!probe->params().setParam(k, value))
            diag.error("/planner_params/" + k, "planner " + o.planner + " refused \"" + k + "\" = " + value);
    }
    if (diag.hasErrors()) return nullptr;
    for (auto& [k, v] : o.plannerParams.items())
        if (v.is_boolean()) v = v.get<bool>() ? "1" : "0";
    return std::make_unique<OmplSampler>(model, o);
}

}  // namespace protoplan::plugins::sampler_ompl
