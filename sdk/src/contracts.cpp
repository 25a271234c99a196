// The checking halves of the check-then-hook interfaces (Dynamics, Solver, Sampler,
// RobotBuilderProvider): each public call checks its inputs against the model, calls the
// provider's hook and checks what came back. A failed check is a bug in a provider (or in
// the host), so it throws std::logic_error rather than reporting a diagnostic.

#include "protoplan/dynamics.h"
#include "protoplan/robot_builder.h"
#include "protoplan/sampler.h"
#include "protoplan/solver.h"

#include <cmath>
#include <set>
#include <stdexcept>
#include <string>

namespace protoplan::sdk {
namespace {

bool finite(const Pose& p) { return p.position.allFinite() && p.orientation.coeffs().allFinite(); }

bool same(const BodyState& a, const BodyState& b) {
    return a.pose.position == b.pose.position && a.pose.orientation.coeffs() == b.pose.orientation.coeffs() &&
           a.linearVelocity == b.linearVelocity && a.angularVelocity == b.angularVelocity;
}

}  // namespace

void Dynamics::checkSizes(const RunState& state, const char* call) const {
    if (state.bodies.size() != model_->bodies.size() || state.robots.size() != model_->robots.size())
        throw std::logic_error(std::string("Dynamics::") + call + ": the state has " + std::to_string(state.bodies.size()) +
                               " bodies and " + std::to_string(state.robots.size()) + " robots, the model " +
                               std::to_string(model_->bodies.size()) + " and " + std::to_string(model_->robots.size()));
}

void Dynamics::initialize(RunState& state) {
    checkSizes(state, "initialize");
    doInitialize(state);
    checkSizes(state, "initialize");
}

void Dynamics::step(RunState& state, const ForceField& forces, double h) {
    checkSizes(state, "step");
    if (!(h > 0) || !std::isfinite(h))
        throw std::logic_error("Dynamics::step: the time step must be positive and finite, got " + std::to_string(h));
    obstacles_.clear();
    for (std::size_t i = 0; i < model_->bodies.size(); ++i)
        if (model_->bodies[i].role == BodyRole::Obstacle) obstacles_.push_back(state.bodies[i]);
    const double time = state.time;
    const std::int64_t step = state.step;
    doStep(state, forces, h);
    checkSizes(state, "step");
    if (state.time != time || state.step != step)
        throw std::logic_error("Dynamics::step: the dynamics changed the run's time or step count (the host's)");
    std::size_t k = 0;
    for (std::size_t i = 0; i < model_->bodies.size(); ++i)
        if (model_->bodies[i].role == BodyRole::Obstacle && !same(obstacles_[k++], state.bodies[i]))
            throw std::logic_error("Dynamics::step: the dynamics moved obstacle \"" + model_->bodies[i].name +
                                   "\" (obstacles follow their scripts, set by the host)");
}

SolverResult Solver::relax(SolverContext& ctx) {
    const auto& c = ctx.constraints;
    if (c.state.bodies.size() != c.model.bodies.size() || c.previous.bodies.size() != c.model.bodies.size())
        throw std::logic_error("Solver::relax: the states are not sized to the model's " + std::to_string(c.model.bodies.size()) +
                               " bodies");
    if (!(c.timeStep > 0) || !std::isfinite(c.timeStep))
        throw std::logic_error("Solver::relax: the time step must be positive and finite");
    if (!c.points) throw std::logic_error("Solver::relax: no point system (the host passes an empty one when none is used)");
    const SolverResult r = doRelax(ctx);
    if (!(r.residual >= 0) || !std::isfinite(r.residual))
        throw std::logic_error("Solver::relax: the residual must be finite and non-negative, got " + std::to_string(r.residual));
    if (r.iterations < 0 || r.innerSweeps < 0) throw std::logic_error("Solver::relax: negative iteration counts");
    if (r.status == SolverStatus::Infeasible && r.detail.empty())
        throw std::logic_error("Solver::relax: an infeasible result must say which constraint and why (detail)");
    return r;
}

std::string Sampler::check(SamplerQuery& query) {
    if (query.robot < 0 || query.robot >= int(query.model.robots.size()))
        throw std::logic_error("Sampler::check: no robot " + std::to_string(query.robot) + " in a model of " +
                               std::to_string(query.model.robots.size()));
    if (!finite(query.start)) throw std::logic_error("Sampler::check: the start pose is not finite");
    if (!query.startJoints.empty() && query.startJoints.size() != query.model.robots[std::size_t(query.robot)].joints.size())
        throw std::logic_error("Sampler::check: startJoints has " + std::to_string(query.startJoints.size()) +
                               " positions; the robot has " + std::to_string(query.model.robots[std::size_t(query.robot)].joints.size()) +
                               " joints");
    return doCheck(query);
}

SamplerResult Sampler::plan(SamplerQuery& query) {
    if (query.robot < 0 || query.robot >= int(query.model.robots.size()))
        throw std::logic_error("Sampler::plan: no robot " + std::to_string(query.robot) + " in a model of " +
                               std::to_string(query.model.robots.size()));
    if (!finite(query.start)) throw std::logic_error("Sampler::plan: the start pose is not finite");
    if (!query.startJoints.empty() && query.startJoints.size() != query.model.robots[std::size_t(query.robot)].joints.size())
        throw std::logic_error("Sampler::plan: startJoints has " + std::to_string(query.startJoints.size()) +
                               " positions; the robot has " + std::to_string(query.model.robots[std::size_t(query.robot)].joints.size()) +
                               " joints");
    SamplerResult r = doPlan(query);
    if (r.status == SamplerStatus::Found) {
        if (r.path.milestones.empty()) throw std::logic_error("Sampler::plan: a path was found but it has no milestones");
        for (std::size_t i = 0; i < r.path.milestones.size(); ++i)
            if (!r.path.milestones[i].allFinite())
                throw std::logic_error("Sampler::plan: milestone " + std::to_string(i) + " of the path is not finite");
        if (!r.path.orientations.empty() && r.path.orientations.size() != r.path.milestones.size())
            throw std::logic_error("Sampler::plan: a path of poses needs one orientation per milestone");
        for (auto& q : r.path.orientations)
            if (!q.coeffs().allFinite() || std::abs(q.norm() - 1) > 1e-6)
                throw std::logic_error("Sampler::plan: an orientation of the path is not a unit quaternion");
        if (!r.path.configurations.empty()) {
            const std::size_t joints = query.model.robots[std::size_t(query.robot)].joints.size();
            if (r.path.configurations.size() != r.path.milestones.size())
                throw std::logic_error("Sampler::plan: a joint-space path needs one configuration per milestone");
            for (const auto& c : r.path.configurations) {
                if (c.size() != joints)
                    throw std::logic_error("Sampler::plan: a configuration of the path has " + std::to_string(c.size()) +
                                           " joint positions; the robot has " + std::to_string(joints) + " joints");
                for (double x : c)
                    if (!std::isfinite(x)) throw std::logic_error("Sampler::plan: a configuration of the path is not finite");
            }
        }
    }
    return r;
}

RobotBuildServices::~RobotBuildServices() = default;

std::optional<RobotBuild> RobotBuilderProvider::build(const RobotBuildRequest& request) const {
    if (!request.entry.is_object()) throw std::logic_error("RobotBuilderProvider::build: the entry is not a JSON object");
    const int errors = request.diag.errorCount();
    std::optional<RobotBuild> out = doBuild(request);
    const std::string who = "robot builder \"" + info().name + "\": ";
    if (!out) {
        if (request.diag.errorCount() == errors) throw std::logic_error(who + "built nothing and reported no error");
        return out;
    }
    const RobotBuild& b = *out;
    const int n = int(b.bodies.size());
    if (n == 0) throw std::logic_error(who + "a robot needs at least one body");
    if (int(b.robot.bodies.size()) != n) throw std::logic_error(who + "Robot::bodies must list every body built, in order");
    for (int i = 0; i < n; ++i) {
        if (b.robot.bodies[std::size_t(i)] != request.firstBody + i)
            throw std::logic_error(who + "Robot::bodies must run from firstBody on, in the order of the bodies built");
        const Body& body = b.bodies[std::size_t(i)];
        if (body.role != BodyRole::Robot || body.robot != request.robotIndex || !body.mesh)
            throw std::logic_error(who + "body \"" + body.name + "\" must be a robot body of robot " +
                                   std::to_string(request.robotIndex) + " with a mesh");
        if (!finite(body.initialPose)) throw std::logic_error(who + "body \"" + body.name + "\" has a non-finite initial pose");
    }
    if (b.robot.referenceBody < request.firstBody || b.robot.referenceBody >= request.firstBody + n)
        throw std::logic_error(who + "the reference body must be one of the robot's own");
    if (b.robot.joints.size() != b.joints.size()) throw std::logic_error(who + "Robot::joints must list every joint built");
    for (std::size_t k = 0; k < b.joints.size(); ++k) {
        if (b.robot.joints[k] != request.firstJoint + int(k))
            throw std::logic_error(who + "Robot::joints must run from firstJoint on, in the order of the joints built");
        const Joint& j = b.joints[k];
        if (j.child < request.firstBody || j.child >= request.firstBody + n || j.parent >= request.firstBody + n ||
            j.parent < -1 || j.parent == j.child)
            throw std::logic_error(who + "joint \"" + j.name + "\" must join one of the robot's bodies (child) to another of its "
                                         "bodies, a body built before it, or the world (parent -1)");
    }
    if (b.robot.properties.freeBase && b.robot.joints.size() + 1 != b.robot.bodies.size() && b.robot.properties.reducedCoordinates)
        throw std::logic_error(who + "a free-base robot in reduced coordinates has one joint fewer than bodies");
    return out;
}

}  // namespace protoplan::sdk
