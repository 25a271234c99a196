#include "report/metrics.h"

#include <algorithm>
#include <cmath>

namespace protoplan::app {

double quantile(std::vector<float> v, double q) {
    if (v.empty()) return 0;
    std::sort(v.begin(), v.end());
    const double pos = q * double(v.size() - 1);
    const std::size_t lo = std::size_t(pos);
    const std::size_t hi = std::min(lo + 1, v.size() - 1);
    return v[lo] + (pos - double(lo)) * (v[hi] - v[lo]);
}

nlohmann::json verificationJson(const VerifyReport& v, bool complete, double waitSeconds) {
    auto kind = [](Violation::Kind k) {
        switch (k) {
            case Violation::Kind::Collision: return "collision";
            case Violation::Kind::Exemption: return "initial_contact_deepened";
            case Violation::Kind::JointLimit: return "joint_limit";
            case Violation::Kind::Strain: return "material_limit";
            case Violation::Kind::Unsampled: return "motion_too_long";
        }
        return "?";
    };
    nlohmann::json j = {{"valid", v.valid() && complete},
                        {"complete", complete},
                        {"states", v.states},
                        {"motions", v.motions},
                        {"collision_checks", v.samples},
                        {"distance_queries", v.distances},
                        {"box_tests", v.boxQueries},
                        {"reused_distances", v.reused},
                        {"resolution_m", v.resolution},
                        {"resolution_rule", v.resolutionRule},
                        {"max_penetration_m", v.maxPenetration},
                        {"violations", v.violations.size()},
                        {"check_s", v.seconds},
                        {"check_cpu_s", v.cpuSeconds},
                        {"wait_s", waitSeconds}};
    if (!v.details.empty()) {
        const Violation& f = v.details.front();
        nlohmann::json first = {{"kind", kind(f.kind)}, {"step", f.step}, {"time_s", f.time}, {"fraction", f.fraction},
                                {"text", f.text}};
        if (f.kind == Violation::Kind::Collision || f.kind == Violation::Kind::Exemption) {
            first["pair"] = {f.bodyA, f.bodyB};
            first["depth_m"] = f.depth;
            first["point"] = {f.point.x(), f.point.y(), f.point.z()};
        } else {
            first["what"] = f.bodyA;
            first["excess"] = f.depth;
        }
        j["first_violation"] = std::move(first);
    }
    if (!v.errors.empty()) j["errors"] = v.errors;
    nlohmann::json ex = nlohmann::json::array();
    for (const auto& e : v.exemptions)
        ex.push_back({{"bodies", {e.bodyA, e.bodyB}},
                      {"initial_depth_m", e.initialDepth},
                      {"released_at_step", e.releasedAt >= 0 ? nlohmann::json(e.releasedAt) : nlohmann::json(nullptr)},
                      {"largest_growth_m", std::max(0.0, e.largestGrowth)}});
    j["exemptions"] = std::move(ex);
    return j;
}

nlohmann::json metricsJson(const sdk::SceneModel& model, const RunResult& r,
                           const nlohmann::json& provenance, const nlohmann::json& startup) {
    nlohmann::json phases = nlohmann::json::object();
    const double n = r.steps > 0 ? double(r.steps) : 1.0;
    for (const auto& [k, v] : r.phaseSeconds) phases[k] = v * 1e3 / n;
    nlohmann::json robots = nlohmann::json::array();
    for (std::size_t i = 0; i < r.robots.size(); ++i) {
        const auto& o = r.robots[i];
        const auto& goal = model.robots[i].goal;
        nlohmann::json j = {{"name", o.name},
                            {"reached", o.reached},
                            {"final_distance_to_goal_m", o.finalDistance},
                            {"path_length_m", o.pathLength},
                            {"time_to_reach_s", o.timeToReach >= 0 ? nlohmann::json(o.timeToReach) : nlohmann::json(nullptr)}};
        if (goal.holdTime > 0)
            j["tracking_error_m"] = o.holdErrorMax >= 0 ? nlohmann::json{{"max", o.holdErrorMax}, {"mean", o.holdErrorMean}}
                                                       : nlohmann::json(nullptr);
        if (!goal.configuration.empty()) j["final_joint_error"] = o.finalJointError;
        if (o.pathErrorMax >= 0) j["path_error_m"] = {{"max", o.pathErrorMax}, {"mean", o.pathErrorMean}};
        for (const auto& q : r.routes)
            if (q.robot == o.name)
                j["route"] = {{"length_m", q.length},
                              {"support_distance_m", q.options.supportDistance},
                              {"supported_fraction", q.supportedFraction},
                              {"mean_gap_m", std::isfinite(q.meanGap) ? nlohmann::json(q.meanGap) : nlohmann::json(nullptr)},
                              {"span_threshold_m", q.options.spanThreshold},
                              {"long_unsupported_spans", q.longSpans},
                              {"longest_unsupported_span_m", q.longestSpan},
                              {"largest_bend_rad", q.largestBend},
                              {"bend_limit_violations", q.bendViolations}};
        robots.push_back(std::move(j));
    }
    nlohmann::json initial = nlohmann::json::array();
    for (const auto& rel : r.initialContactReleases)
        initial.push_back({{"bodies", {model.bodies[rel.pair.first].name, model.bodies[rel.pair.second].name}},
                           {"released_at_step", rel.step >= 0 ? nlohmann::json(rel.step) : nlohmann::json(nullptr)}});
    nlohmann::json byBody = nlohmann::json::object();
    for (std::size_t b = 0; b < r.minClearanceByBody.size(); ++b)
        if (r.minClearanceByBody[b] >= 0) byBody[model.bodies[b].name] = r.minClearanceByBody[b];
    const float maxMs = r.stepMs.empty() ? 0.0f : *std::max_element(r.stepMs.begin(), r.stepMs.end());
    nlohmann::json out = {{"status", r.status},
            {"reason", r.reason},
            {"study", model.name},
            {"steps", r.steps},
            {"sim_time_s", r.simTime},
            {"wall_time_s", r.wallSeconds},
            {"loop_cpu_s", r.cpuSeconds},
            {"step_ms", {{"median", quantile(r.stepMs, 0.5)}, {"p95", quantile(r.stepMs, 0.95)}, {"max", maxMs}}},
            {"phase_ms", phases},
            {"startup_ms", startup},
            {"min_clearance_m", r.minClearance >= 0 ? nlohmann::json(r.minClearance) : nlohmann::json(nullptr)},
            {"min_clearance_by_body_m", byBody},
            {"max_penetration_m", r.maxPenetration},
            {"max_hard_residual", r.maxHardResidual},
            {"iteration_capped_steps", r.cappedSteps},
            {"contact_steps", r.contactSteps},
            {"polygons", model.triangleCount()},
            {"bodies", model.bodies.size()},
            {"constraints", model.constraints.size()},
            {"robots", robots},
            {"initial_contacts", initial},
            {"provenance", provenance}};
    if (r.maxJointLimitExcess >= 0) out["max_joint_limit_violation_rad"] = r.maxJointLimitExcess;
    if (r.verification) out["verification"] = verificationJson(*r.verification, r.verificationComplete, r.verificationWait);
    nlohmann::json plans = nlohmann::json::array();
    for (const auto& p : r.plans) {
        nlohmann::json f = nlohmann::json::object();
        for (const auto& v : p.figures) f[v.name] = v.value;
        nlohmann::json plan = {{"robot", p.robot}, {"sampler", model.sampler.name}, {"found", p.found}, {"seconds", p.seconds},
                               {"path_milestones", p.milestones}, {"figures", f}};
        // The guide as numbers: its milestones (world, m) and, for a jointed robot, the
        // configurations at its ends.
        for (std::size_t k = 0; k < model.robots.size(); ++k) {
            const auto& robot = model.robots[k];
            if (robot.name != p.robot) continue;
            nlohmann::json ms = nlohmann::json::array();
            if (k < r.trajectory.guides.size())
                for (const auto& m : r.trajectory.guides[k]) ms.push_back({m.x(), m.y(), m.z()});
            plan["milestones"] = ms;
            plan["start_position"] = {robot.start.position.x(), robot.start.position.y(), robot.start.position.z()};
            if (!robot.joints.empty()) {
                nlohmann::json start = nlohmann::json::object(), goal = nlohmann::json::object();
                for (int j : robot.joints) {
                    const auto& joint = model.joints[j];
                    if (joint.type == sdk::JointType::Fixed) continue;
                    start[joint.name] = joint.initialPosition;
                }
                for (const auto& [j, value] : robot.goal.configuration) goal[model.joints[j].name] = value;
                plan["start_configuration"] = start;
                if (!goal.empty()) plan["goal_configuration"] = goal;
            }
        }
        plans.push_back(std::move(plan));
    }
    out["plans"] = plans;
    if (!r.subphaseSeconds.empty()) {
        nlohmann::json sub = nlohmann::json::object();
        for (const auto& [k, v] : r.subphaseSeconds) sub[k] = v * 1e3 / n;
        out["subphase_ms_per_step"] = std::move(sub);
    }
    if (!r.stepValueMax.empty()) out["step_value_max"] = r.stepValueMax;
    if (!r.backtracks.empty()) {
        nlohmann::json bt = nlohmann::json::array();
        for (const auto& b : r.backtracks) {
            nlohmann::json path = nlohmann::json::array();
            for (const auto& m : b.path) path.push_back({m.x(), m.y(), m.z()});
            bt.push_back({{"step", b.step}, {"robot", b.robot}, {"reason", b.reason}, {"new_path", std::move(path)}});
        }
        out["backtracks"] = std::move(bt);
    }
    return out;
}

nlohmann::json runningMetricsJson(const sdk::SceneModel& model, const nlohmann::json& provenance, const nlohmann::json& startup) {
    return {{"status", "running"},
            {"reason", "planning; this file is replaced when the run ends"},
            {"study", model.name},
            {"polygons", model.triangleCount()},
            {"bodies", model.bodies.size()},
            {"constraints", model.constraints.size()},
            {"startup_ms", startup},
            {"provenance", provenance}};
}

nlohmann::json interruptedMetricsJson(const sdk::SceneModel& model, const nlohmann::json& provenance, const nlohmann::json& startup,
                                      const std::string& reason) {
    nlohmann::json j = runningMetricsJson(model, provenance, startup);
    j["status"] = "interrupted";
    j["reason"] = reason;
    return j;
}

}  // namespace protoplan::app
