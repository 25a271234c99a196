#include "engine/run_metrics.h"

#include <algorithm>

namespace protoplan::app {

void RunMetrics::preparePairs() {
    clearancePairs_.clear();
    if (!world_.capabilities().distance) return;  // a backend without distance queries: no clearance metric
    // Clearance is to the surroundings: a robot's pairs with its own links are left out.
    for (const auto& p : model_.collisionPairs)
        if (model_.bodies[p.first].robot < 0 || model_.bodies[p.first].robot != model_.bodies[p.second].robot)
            clearancePairs_.push_back(p);
}

void RunMetrics::begin(RunResult& result, const sdk::RunState& state, std::vector<const sdk::StepValues*> sources) {
    fromQ_.assign(model_.joints.size(), 0);
    if (std::any_of(model_.joints.begin(), model_.joints.end(),
                    [](const sdk::Joint& j) { return (j.type == sdk::JointType::Revolute || j.type == sdk::JointType::Prismatic) && j.limited; })) {
        result.maxJointLimitExcess = 0;
        jointSeries_ = int(result.series.extra.size());
        result.series.extra.push_back({"joint_limit_excess", "Largest joint-limit violation", "rad", {}});
    }
    if (std::any_of(state.robots.begin(), state.robots.end(), [](const sdk::RobotState& r) { return r.guide.milestones.size() > 1; })) {
        pathSeries_ = int(result.series.extra.size());
        result.series.extra.push_back({"path_error", "Distance from the guiding path (largest over robots)", "m", {}});
    }
    valueSources_ = std::move(sources);
}

void RunMetrics::initialClearance(RunResult& result, const sdk::RunState& state) {
    if (clearanceEvery_ > 0) measureClearance(result, state);
}

void RunMetrics::afterRelaxation(RunResult& result, const sdk::RunState& state, const sdk::SolverResult& sr) {
    if (sr.status == sdk::SolverStatus::Converged) return;
    sdk::CollisionRequest req;
    sdk::CollisionResult res;
    state.copyPoses(poses_);
    world_.update(poses_);
    world_.collide(req, res);
    for (const auto& ct : res.contacts) result.maxPenetration = std::max(result.maxPenetration, ct.depth);
}

void RunMetrics::afterStep(RunResult& result, const sdk::RunState& state) {
    if (jointSeries_ >= 0) {
        state.copyPoses(poses_);
        double excess = 0;
        // A robot whose dynamics keeps its joint coordinates (a chain) is judged on them: the
        // same positions, without an atan2 per joint from the link poses.
        std::fill(fromQ_.begin(), fromQ_.end(), 0);
        for (std::size_t r = 0; r < model_.robots.size(); ++r) {
            const auto& robot = model_.robots[r];
            const auto& q = state.robots[r].q;
            if (q.size() != robot.joints.size()) continue;
            for (std::size_t k = 0; k < q.size(); ++k) {
                const sdk::Joint& j = model_.joints[robot.joints[k]];
                fromQ_[robot.joints[k]] = 1;
                if (!j.limited || j.type == sdk::JointType::Continuous) continue;
                const double p = j.initialPosition + q[k];
                excess = std::max({excess, p - j.upper, j.lower - p});
            }
        }
        for (std::size_t k = 0; k < model_.joints.size(); ++k)
            if (!fromQ_[k]) excess = std::max(excess, model_.jointLimitExcess(model_.joints[k], poses_));
        result.maxJointLimitExcess = std::max(result.maxJointLimitExcess, excess);
        result.series.extra[jointSeries_].values.push_back(excess);
    }
    if (clearanceEvery_ > 0 && state.step % clearanceEvery_ == 0) measureClearance(result, state);
}

void RunMetrics::pathError(RunResult& result, double worst) {
    if (pathSeries_ >= 0) result.series.extra[pathSeries_].values.push_back(worst);
}

void RunMetrics::recordValues(RunResult& result, const sdk::RunState& state) {
    std::size_t k = 0;
    for (const auto* src : valueSources_)
        for (const auto& v : src->stepValues(state)) {
            if (valueSeries_ < 0 && k == 0) valueSeries_ = int(result.series.extra.size());
            if (valueCount_ == k && result.series.extra.size() == std::size_t(valueSeries_) + k) {
                result.series.extra.push_back({v.name, v.label, v.unit, {}});
                ++valueCount_;
            }
            if (k < valueCount_) {
                result.series.extra[std::size_t(valueSeries_) + k].values.push_back(v.value);
                auto [it, inserted] = result.stepValueMax.emplace(v.name, v.value);
                if (!inserted) it->second = std::max(it->second, v.value);
            }
            ++k;
        }
}

void RunMetrics::series(RunResult& result, const sdk::RunState& state, double distanceToGoal, double residual) {
    auto& se = result.series;
    se.time.push_back(state.time);
    se.stepMs.push_back(result.stepMs.back());
    se.distanceToGoal.push_back(distanceToGoal);
    se.minClearance.push_back(result.minClearance);
    se.residual.push_back(residual);
    se.contacts.push_back(int(state.contacts.size()));
}

void RunMetrics::measureClearance(RunResult& result, const sdk::RunState& state) {
    if (clearancePairs_.empty()) return;
    if (result.minClearanceByBody.empty()) result.minClearanceByBody.assign(model_.bodies.size(), -1.0);
    sdk::DistanceRequest req;
    req.nearestPoints = false;
    // Each pair's non-robot body (the other one when both are robots): the clearance to it.
    auto other = [&](int a, int b) { return model_.bodies[a].robot >= 0 ? b : a; };
    for (const auto& [a, b] : clearancePairs_) {
        if (!state.suspendedPairs.empty() &&
            std::find(state.suspendedPairs.begin(), state.suspendedPairs.end(), std::pair{a, b}) != state.suspendedPairs.end())
            continue;
        const auto ba = model_.bodies[a].localBounds.transformed(state.bodies[a].pose);
        const auto bb = model_.bodies[b].localBounds.transformed(state.bodies[b].pose);
        // A box distance at or above the best clearance to that body so far cannot lower it.
        const double best = result.minClearanceByBody[other(a, b)];
        if (best >= 0 && ba.distance(bb) >= best) continue;
        req.pairs.push_back({a, b});
    }
    if (req.pairs.empty()) return;
    sdk::DistanceResult res;
    state.copyPoses(poses_);
    world_.update(poses_);
    world_.distance(req, res);
    for (std::size_t i = 0; i < res.pairs.size(); ++i) {
        const double d = res.pairs[i].distance;
        double& best = result.minClearanceByBody[other(req.pairs[i].first, req.pairs[i].second)];
        if (best < 0 || d < best) best = d;
        if (result.minClearance < 0 || d < result.minClearance) result.minClearance = d;
    }
}

}  // namespace protoplan::app
