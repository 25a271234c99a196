#include "engine/sampler_comparison.h"

#include "protoplan/util/mesh_query.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>

namespace protoplan::app {

GuideQuality measureGuide(const sdk::SceneModel& model, int robot, const sdk::Vec3& start,
                          const std::vector<sdk::Vec3>& milestones, double supportDistance) {
    GuideQuality g;
    const int ref = model.robots[std::size_t(robot)].referenceBody;
    std::vector<std::pair<const sdk::Body*, std::unique_ptr<sdk::MeshDistance>>> obstacles;
    for (const auto& [a, b] : model.pairsOf(ref)) {
        const sdk::Body& o = model.bodies[std::size_t(a == ref ? b : a)];
        if (o.role == sdk::BodyRole::Obstacle && o.solid && o.mesh && !o.mesh->empty())
            obstacles.emplace_back(&o, std::make_unique<sdk::MeshDistance>(*o.mesh));
    }
    if (obstacles.empty() || milestones.empty()) return g;
    double along = 0, sum = 0;
    sdk::Vec3 a = start;
    for (const auto& b : milestones) {
        const double len = (b - a).norm();
        const int k = std::max(1, int(std::ceil(len / (0.25 * supportDistance))));
        for (int i = 0; i < k; ++i) {
            const sdk::Vec3 p = a + ((i + 0.5) / k) * (b - a);
            double d = std::numeric_limits<double>::infinity();
            for (const auto& [body, q] : obstacles) {
                const auto c = q->closest(body->initialPose.inverseTransformPoint(p), d);
                if (c.triangle >= 0) d = std::min(d, c.distance);
            }
            const double piece = len / k;
            if (d <= supportDistance) along += piece;
            if (std::isfinite(d)) sum += d * piece;
        }
        g.length += len;
        a = b;
    }
    if (g.length > 0) g.alongFraction = along / g.length, g.meanDistance = sum / g.length;
    return g;
}

namespace {

nlohmann::json figuresJson(const std::vector<sdk::StepValue>& figures) {
    nlohmann::json f = nlohmann::json::object();
    for (const auto& v : figures) f[v.name] = v.value;
    return f;
}

nlohmann::json row(const sdk::SceneModel& model, const sdk::ComponentSpec& sampler, const RunResult& r, bool ran,
                   double supportDistance) {
    nlohmann::json robots = nlohmann::json::array();
    for (const auto& p : r.plans) {
        const int i = model.findRobot(p.robot);
        nlohmann::json j = {{"robot", p.robot}, {"found", p.found}, {"plan_seconds", p.seconds},
                            {"path_milestones", p.milestones}, {"figures", figuresJson(p.figures)}};
        if (p.found && i >= 0 && std::size_t(i) < r.trajectory.guides.size()) {
            const auto& robot = model.robots[std::size_t(i)];
            const GuideQuality g = measureGuide(model, i, robot.reference(robot.start).position, r.trajectory.guides[std::size_t(i)],
                                                supportDistance);
            j["guide"] = {{"length_m", g.length}, {"along_fraction", g.alongFraction}, {"mean_distance_m", g.meanDistance},
                          {"support_distance_m", supportDistance}};
        }
        robots.push_back(std::move(j));
    }
    nlohmann::json out = {{"sampler", sampler.name}, {"parameters", sampler.params.json()}, {"robots", robots}};
    if (ran) {
        out["run"] = {{"status", r.status}, {"reason", r.reason}, {"steps", r.steps}, {"sim_time_s", r.simTime},
                      {"wall_time_s", r.wallSeconds}};
        nlohmann::json routes = nlohmann::json::array();
        for (const auto& q : r.routes)
            routes.push_back({{"robot", q.robot}, {"length_m", q.length}, {"supported_fraction", q.supportedFraction},
                              {"mean_gap_m", std::isfinite(q.meanGap) ? nlohmann::json(q.meanGap) : nlohmann::json(nullptr)},
                              {"long_unsupported_spans", q.longSpans}, {"longest_unsupported_span_m", q.longestSpan},
                              {"bend_limit_violations", q.bendViolations}});
        out["routes"] = routes;
    }
    return out;
}

}  // namespace

nlohmann::json compareSamplers(const sdk::SceneModel& model, const EngineSettings& settings, const PluginRegistry& registry,
                               const RunOptions& options, const RunResult& own, std::vector<std::string>& log) {
    nlohmann::json rows = nlohmann::json::array();
    rows.push_back(row(model, model.sampler, own, true, settings.guideSupportDistance));
    for (const auto& spec : settings.compareSamplers) {
        sdk::SceneModel variant = model;
        variant.sampler = spec;
        sdk::Diagnostics diag;
        auto components = createComponents(variant, registry, diag);
        nlohmann::json failed = {{"sampler", spec.name}, {"parameters", spec.params.json()}};
        if (!components) {
            failed["error"] = diag.format();
            rows.push_back(failed);
            log.push_back("compare: sampler \"" + spec.name + "\" could not be created: " + diag.format());
            continue;
        }
        RunOptions o = options;
        if (!settings.compareSimulate) o.maxSteps = 0;
        o.verify = false;  // auxiliary runs: their routes are compared, the study's own run is the verified one
        o.onRecord = nullptr;  // and only the study's own run is pictured
        Engine engine(variant, *components, o);
        std::vector<std::string> prep;
        if (!engine.prepare(diag, prep)) {
            failed["error"] = diag.format();
            rows.push_back(failed);
            log.push_back("compare: sampler \"" + spec.name + "\": " + diag.format());
            continue;
        }
        for (auto& l : prep) log.push_back("compare: " + l);
        const RunResult r = engine.run([](const Progress&) {});
        log.push_back("compare: sampler \"" + spec.name + "\": " + r.status + ": " + r.reason);
        rows.push_back(row(variant, spec, r, settings.compareSimulate, settings.guideSupportDistance));
    }
    return rows;
}

}  // namespace protoplan::app
