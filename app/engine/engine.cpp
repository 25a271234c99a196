#include "engine/engine.h"

#include "engine/start_check.h"
#include "engine/thread_cpu_clock.h"
#include "protoplan/phase_timing.h"
#include "protoplan/residual_explanation.h"
#include "protoplan/step_values.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace protoplan::app {
namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

bool allReached(const sdk::RunState& s) {
    return std::all_of(s.robots.begin(), s.robots.end(), [](const auto& r) { return r.reached; });
}

}  // namespace

RunOptions runOptionsOf(const EngineSettings& settings) {
    RunOptions o;
    o.maxBacktracks = settings.maxBacktracks;
    o.clearanceEvery = settings.clearanceEvery;
    o.route = settings.route;
    return o;
}

Engine::Engine(const sdk::SceneModel& model, RunComponents& components, const RunOptions& options)
    : model_(model), c_(components), options_(options), maxSteps_(options.maxSteps.value_or(model.simulation.maxSteps)),
      goals_(model), loopWorld_(*components.collision), planner_(model, *components.sampler, loopWorld_, options.stop),
      metrics_(model, loopWorld_, options.clearanceEvery) {}

void Engine::sampleObstacles(double time) {
    for (std::size_t i = 0; i < model_.bodies.size(); ++i) {
        const auto& b = model_.bodies[i];
        if (b.role != sdk::BodyRole::Obstacle || b.motion.isStatic()) continue;
        // Only the current time is ever sampled; velocity is the backward difference.
        auto& s = state_.bodies[i];
        const sdk::Pose before = s.pose;
        s.pose = b.motion.sample(b.initialPose, time);
        const double h = model_.simulation.timeStep;
        const sdk::Vec3 c0 = before.transformPoint(b.centerOfMass), c1 = s.pose.transformPoint(b.centerOfMass);
        s.linearVelocity = (c1 - c0) / h;
        Eigen::AngleAxisd d(s.pose.orientation * before.orientation.conjugate());
        s.angularVelocity = d.axis() * (d.angle() / h);
        if (d.angle() > M_PI) s.angularVelocity = d.axis() * ((d.angle() - 2 * M_PI) / h);
    }
}

bool Engine::prepare(sdk::Diagnostics& diag, std::vector<std::string>& log) {
    const std::uint64_t seed = options_.seed.value_or(model_.seed);
    state_ = sdk::RunState{};
    state_.rng = sdk::Rng(seed);

    state_.bodies.resize(model_.bodies.size());
    for (std::size_t i = 0; i < model_.bodies.size(); ++i) state_.bodies[i].pose = model_.bodies[i].initialPose;
    state_.robots.resize(model_.robots.size());
    c_.dynamics->initialize(state_);
    deformed_.clear();
    for (std::size_t r = 0; r < model_.robots.size(); ++r) {
        if (!model_.robots[r].properties.deformable || model_.robots[r].bodies.size() != 1) continue;
        const int body = model_.robots[r].bodies.front();
        const std::size_t n = model_.bodies[body].mesh ? model_.bodies[body].mesh->vertices.size() : 0;
        if (state_.robots[r].points.size() < n) {
            diag.error("/dynamics", "dynamics \"" + model_.dynamics.name + "\" gave deformable robot \"" + model_.robots[r].name +
                                        "\" " + std::to_string(state_.robots[r].points.size()) + " points; its mesh has " +
                                        std::to_string(n) + " vertices, and each must be a simulated point");
            continue;
        }
        deformed_.push_back({int(r), body, n});
    }
    if (!deformed_.empty() && !c_.collision->capabilities().deformable)
        diag.error("/collision", "collision backend \"" + model_.collision.name + "\" cannot follow deforming meshes, and robot \"" +
                                     model_.robots[deformed_.front().robot].name + "\" is deformable; use one whose capabilities "
                                     "include \"deformable\" (fcl, overlap25d)");
    if (diag.hasErrors()) return false;
    syncDeformed();
    sampleObstacles(0.0);
    for (std::size_t i = 0; i < model_.bodies.size(); ++i)
        if (model_.bodies[i].role == sdk::BodyRole::Obstacle) {
            state_.bodies[i].linearVelocity.setZero();
            state_.bodies[i].angularVelocity.setZero();
        }
    state_.suspendedPairs = model_.initialContactPairs;
    if (!checkStart(model_, loopWorld_, state_, diag, log)) return false;
    if (!checkGoals(model_, loopWorld_, state_, diag)) return false;
    if (!checkSamplers(diag)) return false;
    if (options_.checksOnly) return true;
    // Where the scene is: a body a million times its size away has diverged.
    sdk::Aabb scene;
    for (std::size_t i = 0; i < model_.bodies.size(); ++i)
        if (model_.bodies[i].mesh && !model_.bodies[i].mesh->empty())
            scene.extend(model_.bodies[i].localBounds.transformed(state_.bodies[i].pose));
    sceneCentre_ = scene.empty() ? sdk::Vec3::Zero() : scene.center();
    farAway_ = 1e6 * std::max(scene.empty() ? 1.0 : scene.extents().maxCoeff(), 1e-3);

    points_ = std::make_unique<sdk::PointSystem>(model_);
    for (auto* c : c_.hard) c->registerPoints(*points_);
    if (!points_->empty())
        log.push_back("engine: point system of " + std::to_string(points_->size()) + " points, " +
                      std::to_string(points_->structuredBodies().size()) + " rigid structures, " +
                      std::to_string(points_->structureConstraintCount()) + " structure constraints");
    goals_.reset();
    prepareFailure_ = planner_.planStart(state_, goals_, plans_, log);
    if (!prepareFailure_.empty()) return true;
    loopWorld_.update(state_.poses());
    metrics_.preparePairs();
    return true;
}

bool Engine::checkSamplers(sdk::Diagnostics& diag) {
    const int before = diag.errorCount();
    const sdk::NeverTerminate never;
    for (std::size_t r = 0; r < model_.robots.size(); ++r) {
        const auto& robot = model_.robots[r];
        sdk::SamplerQuery q{model_, int(r), robot.reference(state_.bodies[robot.referenceBody].pose), loopWorld_, state_.rng, never};
        if (std::string why = c_.sampler->check(q); !why.empty()) diag.error(model_.sampler.pointer, why);
    }
    return diag.errorCount() == before;
}

void Engine::syncDeformed() {
    for (const auto& d : deformed_) {
        const auto& points = state_.robots[d.robot].points;
        const sdk::Pose& pose = state_.bodies[d.body].pose;
        vertexScratch_.resize(d.vertices);
        for (std::size_t i = 0; i < d.vertices; ++i) vertexScratch_[i] = pose.inverseTransformPoint(points[i]);
        loopWorld_.updateVertices(d.body, vertexScratch_);
    }
}

void Engine::releaseInitialContacts() {
    if (state_.suspendedPairs.empty()) return;
    sdk::CollisionRequest req;
    req.pairs = state_.suspendedPairs;
    req.computeContacts = false;
    sdk::CollisionResult res;
    state_.copyPoses(poses_);
    loopWorld_.update(poses_);
    loopWorld_.collide(req, res);
    for (auto it = state_.suspendedPairs.begin(); it != state_.suspendedPairs.end();) {
        if (std::find(res.collidingPairs.begin(), res.collidingPairs.end(), *it) == res.collidingPairs.end()) {
            result_.initialContactReleases.push_back({*it, state_.step});
            it = state_.suspendedPairs.erase(it);
        } else {
            ++it;
        }
    }
}

void Engine::record(double residual) {
    TrajectoryState s;
    s.step = state_.step;
    s.time = state_.time;
    s.residual = residual;
    for (const auto& c : state_.contacts) s.contacts.push_back(c.point);
    s.poses = state_.poses();
    for (std::size_t i = 0; i < movableJoints_.size(); ++i) {
        const auto [r, entry] = jointCoordinate_[i];
        const sdk::Joint& j = model_.joints[std::size_t(movableJoints_[i])];
        s.joints.push_back(r >= 0 && state_.robots[std::size_t(r)].q.size() == model_.robots[std::size_t(r)].joints.size()
                               ? j.initialPosition + state_.robots[std::size_t(r)].q[std::size_t(entry)]
                               : model_.jointPosition(j, s.poses));
    }
    for (const auto& d : deformed_) {
        const auto& points = state_.robots[d.robot].points;
        s.vertices.emplace_back(points.begin(), points.begin() + std::ptrdiff_t(d.vertices));
    }
    if (check_) check_->push(s, loopWorld_.knownAt(s.poses));
    if (options_.onRecord) options_.onRecord(result_.trajectory, s);
    result_.trajectory.states.push_back(std::move(s));
}

bool Engine::backtrack(std::string& why) {
    if (backtracks_ >= options_.maxBacktracks) return false;
    if (!planner_.backtrack(state_, goals_, goals_.failingRobot(), why, result_)) return false;
    ++backtracks_;
    return true;
}

std::string Engine::nonConvergence(const sdk::SolverResult& sr) {
    // The solver's residual is a sum over the hard constraints, each in its own unit (a count of
    // colliding pairs, metres, radians): each is reported on its own, named, in its unit.
    std::ostringstream os;
    os << "non-convergent constraints: the solver hit its iteration cap on " << capRun_ << " consecutive steps; at step " << state_.step
       << " ";
    std::vector<std::string> parts;
    for (auto* c : c_.hard) {
        const double r = c->residual(*constraintContext_);
        if (!(r > 0)) continue;
        std::string what;
        if (auto* e = dynamic_cast<sdk::ResidualExplanation*>(c)) what = e->explainResidual(*constraintContext_);
        if (what.empty()) {
            char b[64];
            std::snprintf(b, sizeof b, "residual %.3g", r);
            what = b;
        }
        parts.push_back(c->describe() + ": " + what);
    }
    if (parts.empty()) {
        os << "the summed residual was " << sr.residual;
    } else {
        os << (parts.size() == 1 ? "this constraint did not hold: " : "these constraints did not hold: ");
        for (std::size_t i = 0; i < parts.size(); ++i) os << (i ? "; " : "") << parts[i];
        os << " (the solver's summed residual " << sr.residual << " adds these up, whatever their units)";
    }
    os << ". What can help: a smaller simulation.time_step (now " << model_.simulation.timeStep
       << " s), more solver iterations (components.solver max_iterations), a weaker pull (the attraction's max_acceleration"
          " or stiffness), or a guiding path around what blocks the robot (a sampler)";
    return os.str();
}

std::string Engine::divergence() const {
    const std::string step = std::to_string(previous_.step + 1);
    const std::string who = "dynamics \"" + model_.dynamics.name + "\" diverged at step " + step + ": ";
    auto far = [&](const sdk::Vec3& p) { return (p - sceneCentre_).cwiseAbs().maxCoeff() > farAway_; };
    auto distance = [&](const sdk::Vec3& p) {
        char b[64];
        std::snprintf(b, sizeof b, "%.3g m", (p - sceneCentre_).norm());
        return std::string(b);
    };
    for (std::size_t b = 0; b < model_.bodies.size(); ++b) {
        const auto& s = state_.bodies[b];
        if (model_.bodies[b].role != sdk::BodyRole::Robot) continue;
        if (!(s.pose.position.allFinite() && s.pose.orientation.coeffs().allFinite() && s.linearVelocity.allFinite() &&
              s.angularVelocity.allFinite()))
            return who + "body \"" + model_.bodies[b].name + "\" has a non-finite pose or velocity (try a smaller time step)";
        if (far(s.pose.position))
            return who + "body \"" + model_.bodies[b].name + "\" is " + distance(s.pose.position) +
                   " from the scene's centre, more than a million times the scene's size (try a smaller time step)";
    }
    for (const auto& d : deformed_)
        for (const auto& p : state_.robots[d.robot].points) {
            if (!p.allFinite())
                return who + "a point of deformable robot \"" + model_.robots[d.robot].name +
                       "\" is not finite (try a smaller time step or softer springs)";
            if (far(p))
                return who + "a point of deformable robot \"" + model_.robots[d.robot].name + "\" is " + distance(p) +
                       " from the scene's centre, more than a million times the scene's size (try a smaller time step or softer springs)";
        }
    return {};
}

void Engine::begin() {
    result_ = RunResult{};
    result_.seed = options_.seed.value_or(model_.seed);
    result_.plans = plans_;
    result_.trajectory.study = model_.name;
    result_.trajectory.studySha256 = model_.studySha256;
    result_.trajectory.seed = result_.seed;
    result_.trajectory.timeStep = model_.simulation.timeStep;
    for (const auto& b : model_.bodies) result_.trajectory.bodies.push_back(b.name);
    for (const auto& d : deformed_) result_.trajectory.deformable.push_back(model_.bodies[d.body].name);
    movableJoints_.clear();
    jointCoordinate_.clear();
    for (std::size_t k = 0; k < model_.joints.size(); ++k)
        if (model_.joints[k].type == sdk::JointType::Revolute || model_.joints[k].type == sdk::JointType::Continuous ||
            model_.joints[k].type == sdk::JointType::Prismatic) {
            movableJoints_.push_back(int(k));
            // A joint whose limits reach past +-pi is recorded from its robot's joint coordinates
            // when its dynamics keeps them (unwrapped): the poses tell its angle only modulo a turn.
            jointCoordinate_.emplace_back(-1, -1);
            const auto& j = model_.joints[k];
            const int r = j.child >= 0 ? model_.bodies[std::size_t(j.child)].robot : -1;
            if (r >= 0 && model_.robots[std::size_t(r)].properties.reducedCoordinates && j.type == sdk::JointType::Revolute && j.limited &&
                (j.lower < -M_PI || j.upper > M_PI)) {
                const auto& rj = model_.robots[std::size_t(r)].joints;
                jointCoordinate_.back() = {r, int(std::find(rj.begin(), rj.end(), int(k)) - rj.begin())};
            }
            result_.trajectory.joints.push_back(model_.joints[k].name);
        }
    for (const char* p : {"forces", "dynamics", "constraints", "collision", "metrics", "record"}) result_.phaseSeconds[p] = 0;
    runStart_ = Clock::now();
    runStartCpu_ = threadCpuSeconds();
    for (const auto& rs : state_.robots) result_.trajectory.guides.push_back(rs.guide.milestones);
    check_.reset();
    if (options_.verify && c_.verification) check_ = std::make_unique<PathCheck>(model_, result_.trajectory, *c_.verification, VerifyOptions{});
    record();
    forces_ = std::make_unique<SoftForceField>(model_, loopWorld_, c_.soft);
    std::vector<const sdk::StepValues*> sources;
    if (auto* v = dynamic_cast<const sdk::StepValues*>(c_.dynamics.get())) sources.push_back(v);
    for (const auto& c : c_.constraints)
        if (auto* v = dynamic_cast<const sdk::StepValues*>(c.get())) sources.push_back(v);
    metrics_.begin(result_, state_, std::move(sources));
    constraintContext_.emplace(sdk::ConstraintContext{model_, previous_, state_, loopWorld_, model_.simulation.timeStep, points_.get()});
    solverContext_.emplace(sdk::SolverContext{*constraintContext_, c_.hard});
    failure_ = prepareFailure_;
    capRun_ = 0;
    result_.stepMs.reserve(std::size_t(std::min<std::int64_t>(maxSteps_, 10'000'000)));
    if (failure_.empty()) metrics_.initialClearance(result_, state_);
}

Engine::StepOutcome Engine::step() {
    if (!failure_.empty()) return StepOutcome::Stopped;
    if (allReached(state_) && state_.step > 0) return StepOutcome::Stopped;
    if (options_.stop && options_.stop->load()) return StepOutcome::Stopped;
    if (state_.step >= maxSteps_) return StepOutcome::Stopped;
    const double h = model_.simulation.timeStep;
    const auto stepStart = Clock::now();
    const double coll0 = c_.collision->stats().seconds;
    const double force0 = forces_->seconds();
    previous_ = state_;
    // 1-2. soft forces and dynamics (which may resolve contacts of its own). The forces see
    // the last step's contacts (RunState::contacts); the dynamics appends this step's, and
    // the last step's are dropped after it.
    const std::size_t stale = state_.contacts.size();
    auto t = Clock::now();
    c_.dynamics->step(state_, *forces_, h);
    state_.contacts.erase(state_.contacts.begin(), state_.contacts.begin() + std::ptrdiff_t(std::min(stale, state_.contacts.size())));
    const double dynTotal = since(t);
    failure_ = divergence();
    if (!failure_.empty()) {
        diverged_ = true;
        state_ = previous_;  // keep the last valid state as the run's end
        return StepOutcome::Stopped;
    }
    const double forceTime = forces_->seconds() - force0;
    const double collInForces = c_.collision->stats().seconds - coll0;
    // 3. obstacles at the new time
    state_.time = double(previous_.step + 1) * h;
    sampleObstacles(state_.time);
    // 4. hard constraints
    const double coll1 = c_.collision->stats().seconds;
    t = Clock::now();
    const sdk::SolverResult sr = c_.solver->relax(*solverContext_);
    const double solveTotal = since(t);
    syncDeformed();
    const double collInSolve = c_.collision->stats().seconds - coll1;
    state_.step = previous_.step + 1;
    result_.maxHardResidual = std::max(result_.maxHardResidual, sr.residual);
    if (!state_.contacts.empty()) ++result_.contactSteps;
    if (sr.status == sdk::SolverStatus::IterationCap) {
        ++result_.cappedSteps;
        ++capRun_;
    } else {
        capRun_ = 0;
    }
    // 5. metrics, milestones, goal and stuck tests; backtracking
    t = Clock::now();
    metrics_.afterRelaxation(result_, state_, sr);
    releaseInitialContacts();
    metrics_.afterStep(result_, state_);
    state_.copyPoses(poses_);
    goals_.update(state_, previous_, poses_, failure_);
    metrics_.pathError(result_, goals_.worstPathError());
    if (sr.status == sdk::SolverStatus::Infeasible && failure_.empty())
        failure_ = "infeasible constraints at step " + std::to_string(state_.step) + ": " + sr.detail;
    if (capRun_ >= 200 && failure_.empty()) {
        if (backtracks_ < options_.maxBacktracks) {
            // Backed up from at once: the short reason (the constraints are not asked again).
            std::ostringstream os;
            os << "non-convergent constraints: the solver hit its iteration cap on " << capRun_ << " consecutive steps (summed residual "
               << sr.residual << " at step " << state_.step << ")";
            failure_ = os.str();
        } else {
            failure_ = nonConvergence(sr);  // the run ends here: each constraint in its unit
        }
    }
    if (!failure_.empty() && backtracks_ < options_.maxBacktracks) {
        // One step back (the state before the failing step), then a new path from the last valid milestone.
        const sdk::RunState failed = state_;
        state_ = previous_;
        syncDeformed();
        if (backtrack(failure_)) {
            failure_.clear();
            capRun_ = 0;
        } else {
            state_ = failed;
            syncDeformed();
        }
    }
    goals_.clearFailingRobot();
    if (failure_.empty()) metrics_.recordValues(result_, state_);
    const double metricsTime = since(t);
    // 6. record
    t = Clock::now();
    if (state_.step % model_.simulation.recordEvery == 0 || allReached(state_) || !failure_.empty()) record(sr.residual);
    const double recordTime = since(t);
    result_.phaseSeconds["forces"] += forceTime - collInForces;
    result_.phaseSeconds["dynamics"] += dynTotal - forceTime;
    result_.phaseSeconds["constraints"] += solveTotal - collInSolve;
    result_.phaseSeconds["collision"] += collInForces + collInSolve;
    result_.phaseSeconds["metrics"] += metricsTime;
    result_.phaseSeconds["record"] += recordTime;
    result_.stepMs.push_back(float(since(stepStart) * 1e3));
    metrics_.series(result_, state_, goals_.goalDistance(state_), sr.residual);
    return StepOutcome::Stepped;
}

RunResult Engine::finish() {
    for (const auto& p : state_.suspendedPairs) result_.initialContactReleases.push_back({p, -1});
    if (!failure_.empty()) {
        result_.status = diverged_ ? "diverged" : "failed";
        result_.reason = failure_;
    } else if (allReached(state_)) {
        result_.status = "reached_goal";
        result_.reason = "every robot reached its goal";
    } else if (options_.stop && options_.stop->load()) {
        result_.status = "interrupted";
        result_.reason = "interrupted by a signal at step " + std::to_string(state_.step);
    } else {
        std::ostringstream os;
        os << "step limit: " << maxSteps_ << " steps done; the farthest robot is " << goals_.goalDistance(state_) << " m from its goal";
        result_.status = "failed";
        result_.reason = os.str();
    }
    if (result_.trajectory.states.back().step != state_.step) record();
    finishCheck();
    auto phases = [&](const void* object, const sdk::PhaseTiming* timing, const std::string& label) {
        if (!object || !timing) return;
        for (const auto& [phase, seconds] : timing->phaseSeconds()) result_.subphaseSeconds[label + "." + phase] += seconds;
    };
    phases(c_.collision.get(), dynamic_cast<const sdk::PhaseTiming*>(c_.collision.get()), "collision " + model_.collision.name);
    phases(c_.dynamics.get(), dynamic_cast<const sdk::PhaseTiming*>(c_.dynamics.get()), "dynamics " + model_.dynamics.name);
    for (const auto& c : c_.constraints) phases(c.get(), dynamic_cast<const sdk::PhaseTiming*>(c.get()), c->describe());
    result_.steps = state_.step;
    result_.simTime = state_.time;
    result_.wallSeconds = since(runStart_);
    result_.cpuSeconds = threadCpuSeconds() - runStartCpu_;
    result_.robots = goals_.outcomes(state_);
    if (std::any_of(model_.robots.begin(), model_.robots.end(), [](const sdk::Robot& r) { return r.properties.routeMetrics; }))
        result_.routes = measureRoutes(model_, state_.poses(), options_.route);
    return std::move(result_);
}

void Engine::finishCheck() {
    if (!check_) return;
    bool complete = false;
    result_.verification = check_->finish(result_.status == "interrupted", complete);
    result_.verificationComplete = complete;
    result_.verificationWait = check_->waitSeconds();
    check_.reset();
    const VerifyReport& v = *result_.verification;
    result_.maxPenetration = std::max(result_.maxPenetration, v.maxPenetration);
    if (result_.status != "reached_goal") return;
    if (!complete || !v.valid()) {
        // One truth: a goal reached along a path that does not verify is no success.
        result_.status = "invalid_path";
        result_.reason = !v.errors.empty() ? "the trajectory cannot be checked: " + v.errors.front()
                         : !complete      ? "the path was not checked to its end"
                                          : "every robot reached its goal, but the path does not verify (" +
                                                std::to_string(v.violations.size()) + " violation" + (v.violations.size() == 1 ? "" : "s") +
                                                "); the first: " + v.violations.front();
    }
}

RunResult Engine::run(const std::function<void(const Progress&)>& progress) {
    begin();
    auto lastReport = Clock::now();
    double lastDistance = -1;
    std::int64_t lastStep = 0;
    while (step() == StepOutcome::Stepped) {
        if (!progress || std::chrono::duration<double>(Clock::now() - lastReport).count() < 0.5) continue;
        const double dt = std::chrono::duration<double>(Clock::now() - lastReport).count();
        Progress p;
        p.step = state_.step;
        p.simTime = state_.time;
        p.distanceToGoal = goals_.goalDistance(state_);
        p.stepsPerSecond = double(state_.step - lastStep) / dt;
        const double rate = lastDistance >= 0 ? (lastDistance - p.distanceToGoal) / dt : 0;
        // No sooner than the distance at this rate, no later than the step limit at this pace.
        const double toLimit = p.stepsPerSecond > 0 ? double(maxSteps_ - state_.step) / p.stepsPerSecond : -1;
        if (rate > 0) p.etaSeconds = toLimit >= 0 ? std::min(p.distanceToGoal / rate, toLimit) : p.distanceToGoal / rate;
        progress(p);
        lastReport = Clock::now();
        lastDistance = p.distanceToGoal;
        lastStep = state_.step;
    }
    return finish();
}

}  // namespace protoplan::app
