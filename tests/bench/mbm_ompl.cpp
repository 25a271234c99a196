// The MotionBenchMaker benchmark's side of OMPL alone (tests/bench/mbm.py): a study's arm
// planned by OMPL RRTConnect with no simulation after it, on the very validity checker the
// `ompl` sampler gives its planners in a run (sampler_ompl's Validity: the run's collision
// world, the same pairs, the same check resolution) — and the figures both sides are compared
// by, measured the same way for a planned path and for a recorded trajectory: path length in
// joint space (rad, summed over the path's segments) and the smallest clearance of the arm to
// everything it may touch (m, by distance queries at states no more than `--step` rad apart).
//
//     mbm_ompl STUDY [--plugin-dir DIR] [--seed N] [--trajectory trajectory.json] [--step 0.02]
//
// prints one JSON object: {"ompl": {found, seconds, plan_seconds, states, path_length,
// clearance}, "trajectory": {states, path_length, clearance}} (the second with --trajectory).
// Not a test: run by hand through mbm.py.

#include "engine/components.h"
#include "ompl_sampler.h"
#include "plugins/plugin_registry.h"
#include "report/trajectory.h"
#include "study/study_loader.h"
#include "validity.h"

#include "protoplan/termination.h"
#include "protoplan/util/robot_kinematics.h"

#include <QCoreApplication>

#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <iostream>
#include <limits>

using namespace protoplan;

namespace {

// The smallest clearance and the joint-space length of a sequence of configurations, the
// segments between them checked every `step` rad (largest joint change).
std::pair<double, double> measure(plugins::sampler_ompl::Validity& v, const std::vector<std::vector<double>>& path, double step) {
    const auto& kin = v.kinematics();
    double clearance = std::numeric_limits<double>::infinity(), length = 0;
    for (std::size_t i = 0; i < path.size(); ++i) {
        const std::vector<double> b = kin.reduce(path[i]);
        if (i == 0) {
            clearance = std::min(clearance, v.clearance(b));
            continue;
        }
        const std::vector<double> a = kin.reduce(path[i - 1]);
        double worst = 0, d2 = 0;
        for (std::size_t k = 0; k < a.size(); ++k) worst = std::max(worst, std::abs(b[k] - a[k])), d2 += (b[k] - a[k]) * (b[k] - a[k]);
        length += std::sqrt(d2);
        const int n = std::max(1, int(std::ceil(worst / step)));
        for (int s = 1; s <= n; ++s) {
            std::vector<double> q(a.size());
            for (std::size_t k = 0; k < a.size(); ++k) q[k] = a[k] + (b[k] - a[k]) * double(s) / n;
            const double c = v.clearance(q);
            if (c >= 0) clearance = std::min(clearance, c);
        }
    }
    return {clearance, length};
}

}  // namespace

int main(int argc, char** argv) {
    QCoreApplication app(argc, argv);
    std::string study, trajectory, pluginDir = PROTOPLAN_PLUGIN_DIR;
    std::uint64_t seed = 1;
    double step = 0.02;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--plugin-dir" && i + 1 < argc) pluginDir = argv[++i];
        else if (a == "--seed" && i + 1 < argc) seed = std::stoull(argv[++i]);
        else if (a == "--trajectory" && i + 1 < argc) trajectory = argv[++i];
        else if (a == "--step" && i + 1 < argc) step = std::stod(argv[++i]);
        else if (study.empty()) study = a;
        else {
            std::cerr << "mbm_ompl: unexpected argument " << a << "\n";
            return 2;
        }
    }
    if (study.empty()) {
        std::cerr << "usage: mbm_ompl STUDY [--plugin-dir DIR] [--seed N] [--trajectory trajectory.json] [--step rad]\n";
        return 2;
    }
    app::PluginRegistry registry;
    registry.loadDirectories({pluginDir});
    app::LoadedStudy loaded = app::loadStudy(study, registry);
    if (!loaded.ok()) {
        std::cerr << loaded.diagnostics.format();
        return 2;
    }
    const sdk::SceneModel& model = *loaded.model;
    sdk::Diagnostics diag;
    auto components = app::createComponents(model, registry, diag);
    if (!components) {
        std::cerr << diag.format();
        return 2;
    }
    const int r = 0;
    const auto& robot = model.robots[r];
    // OMPL alone: RRTConnect, no simplification (the planner's own path), the study's budget and
    // check resolution.
    plugins::sampler_ompl::OmplOptions o;
    o.planner = "RRTConnect";
    o.simplify = false;
    o.clearance = false;
    if (model.sampler.name == "ompl") {
        o.timeLimit = model.sampler.params.getDouble("time_limit");
        o.resolution = model.sampler.params.getDouble("resolution");
    }
    plugins::sampler_ompl::OmplSampler sampler(model, o);
    sdk::Rng rng(seed);
    const sdk::NeverTerminate never;
    sdk::SamplerQuery q{model, r, robot.reference(model.bodies[std::size_t(robot.referenceBody)].initialPose), *components->collision, rng, never,
                        sdk::RobotKinematics(model, r).initial()};
    const auto t0 = std::chrono::steady_clock::now();
    const sdk::SamplerResult res = sampler.plan(q);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    nlohmann::json out;
    out["ompl"] = {{"found", res.status == sdk::SamplerStatus::Found}, {"seconds", seconds}, {"message", res.message}};
    for (const auto& f : sampler.planFigures()) out["ompl"][f.name] = f.value;
    plugins::sampler_ompl::Validity valid(model, r, *components->collision, model.initialPoses());
    if (res.status == sdk::SamplerStatus::Found) {
        const auto [clearance, length] = measure(valid, res.path.configurations, step);
        out["ompl"]["path_length"] = length;
        out["ompl"]["clearance"] = clearance;
    }
    if (!trajectory.empty()) {
        auto t = app::readTrajectory(trajectory, diag);
        if (!t) {
            std::cerr << diag.format();
            return 2;
        }
        // The arm's configurations as recorded (its joints' columns), mimics and fixed joints as
        // the kinematics make them.
        const sdk::RobotKinematics& kin = valid.kinematics();
        std::vector<int> column(robot.joints.size(), -1);
        for (std::size_t k = 0; k < robot.joints.size(); ++k)
            for (std::size_t c = 0; c < t->joints.size(); ++c)
                if (t->joints[c] == model.joints[std::size_t(robot.joints[k])].name) column[k] = int(c);
        std::vector<std::vector<double>> path;
        for (const auto& s : t->states) {
            std::vector<double> c = kin.initial();
            for (std::size_t k = 0; k < c.size(); ++k)
                if (column[k] >= 0) c[k] = s.joints[std::size_t(column[k])];
            kin.applyMimics(c);
            path.push_back(std::move(c));
        }
        // The length over every recorded state; the clearance at states kept `step` apart (the
        // largest joint change since the last kept one) with the segments between them checked
        // as for a plan: thousands of recorded states a few millirad apart would cost thousands
        // of distance queries on the arm's meshes for no more information.
        double length = 0;
        std::vector<std::vector<double>> kept;
        for (std::size_t i = 0; i < path.size(); ++i) {
            const std::vector<double> b = kin.reduce(path[i]);
            if (i > 0) {
                const std::vector<double> a = kin.reduce(path[i - 1]);
                double d2 = 0;
                for (std::size_t k = 0; k < a.size(); ++k) d2 += (b[k] - a[k]) * (b[k] - a[k]);
                length += std::sqrt(d2);
            }
            double worst = kept.empty() ? step : 0;
            if (!kept.empty()) {
                const std::vector<double> a = kin.reduce(kept.back());
                for (std::size_t k = 0; k < a.size(); ++k) worst = std::max(worst, std::abs(b[k] - a[k]));
            }
            if (worst >= step || i + 1 == path.size()) kept.push_back(path[i]);
        }
        const double clearance = measure(valid, kept, step).first;
        out["trajectory"] = {{"states", path.size()}, {"path_length", length}, {"clearance", clearance}};
    }
    std::cout << out.dump() << "\n";
    return 0;
}
