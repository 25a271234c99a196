#include "mass_spring_dynamics.h"

#include <algorithm>
#include <chrono>
#include <stdexcept>

#ifndef PROTOPLAN_PLUGIN_VERSION
#define PROTOPLAN_PLUGIN_VERSION "0.0.0"
#endif

namespace protoplan::plugins::dynamics_mass_spring {

using sdk::param;
using sdk::ParamType;

std::vector<MassSpringDynamics::Robot> MassSpringDynamics::buildRobots(const sdk::SceneModel& model,
                                                                      const MassSpringSettings& settings,
                                                                      sdk::Diagnostics& diag) {
    std::vector<Robot> out;
    for (std::size_t r = 0; r < model.robots.size(); ++r) {
        const std::string owner = "dynamics \"mass_spring\": robot \"" + model.robots[r].name + "\"";
        // "#": a place in the study, not within the dynamics' parameters (the host keeps it).
        const std::string pointer = "#/scene/robots/" + std::to_string(r) + "/options";
        auto built = buildDeformableRobot(model, int(r), owner, "this dynamics simulates robots of type deformable", "",
                                          pointer, diag);
        if (!built) continue;
        SimulationOptions so;
        so.gravity = settings.gravity;
        so.linearDamping = settings.linearDamping;
        so.maxSpeed = settings.maxSpeed;
        so.materialLimits = false;  // (unused: the dynamics only integrates)
        out.push_back(Robot{built->robot, built->body, MassSpringSimulator(std::move(built->model), so)});
    }
    return out;
}

MassSpringDynamics::MassSpringDynamics(const sdk::SceneModel& model, std::vector<Robot> robots,
                                       const MassSpringSettings& settings)
    : sdk::Dynamics(model), model_(model), robots_(std::move(robots)), settings_(settings) {
    wrenches_.resize(model.bodies.size());
}

const MassSpringDynamics::Robot* MassSpringDynamics::find(int r) const {
    for (const auto& e : robots_)
        if (e.robot == r) return &e;
    return nullptr;
}

void MassSpringDynamics::load(const sdk::RunState& state, Robot& r) const {
    const auto& rs = state.robots.at(r.robot);
    auto& ps = r.sim.state();
    const std::size_t n = r.sim.model().size();
    if (rs.points.size() != n || rs.qd.size() != 3 * n)
        throw std::logic_error("dynamics \"mass_spring\": robot \"" + model_.robots[r.robot].name +
                               "\" has " + std::to_string(rs.points.size()) + " points and " +
                               std::to_string(rs.qd.size()) + " velocity coordinates in the run state, expected " +
                               std::to_string(n) + " and " + std::to_string(3 * n) + " (initialize() first)");
    ps.x = rs.points;
    readVelocities(rs, ps.v);
}

void MassSpringDynamics::store(sdk::RunState& state, const Robot& r) const {
    const auto& ps = r.sim.state();
    storeRobotState(r.sim.model(), ps.x, ps.v, state.robots.at(r.robot), state.bodies.at(r.body));
}

void MassSpringDynamics::doInitialize(sdk::RunState& state) {
    for (auto& r : robots_) {
        r.sim.place(model_.bodies[r.body].initialPose);
        store(state, r);
    }
}

void MassSpringDynamics::doStep(sdk::RunState& state, const sdk::ForceField& forces, double h) {
    using Clock = std::chrono::steady_clock;
    const auto t0 = Clock::now();
    // The points are the state: the bodies' poses are made consistent with them before the soft
    // forces are evaluated.
    for (auto& r : robots_) {
        load(state, r);
        store(state, r);
    }
    std::fill(wrenches_.begin(), wrenches_.end(), sdk::Wrench{});
    const auto f0 = Clock::now();
    forces.evaluate(state, wrenches_);
    const auto f1 = Clock::now();
    for (auto& r : robots_) {
        const auto& ps = r.sim.state();
        external_.assign(ps.x.size(), Vec3::Zero());
        addWrench(r.sim.model(), ps.x, wrenches_[r.body], external_);
        r.sim.integrate(external_, h);
        store(state, r);
    }
    const auto t1 = Clock::now();
    integration_ += std::chrono::duration<double>((t1 - t0) - (f1 - f0)).count();
}

sdk::ProviderInfo MassSpringDynamicsProvider::info() const {
    sdk::ProviderInfo i;
    i.name = "mass_spring";
    i.version = PROTOPLAN_PLUGIN_VERSION;
    i.summary = "deformable robots as mass-spring systems (surface or lattice), semi-implicit Euler / Verlet; "
                "their constraints are the hard constraints volume_preservation, surface_tension, material_limits "
                "and deformable_non_penetration";
    i.parameters = {
        param("gravity", ParamType::Vec3, "gravitational acceleration on every point").withDefault({0, 0, 0}).inUnit("m/s^2"),
        param("linear_damping", ParamType::Double, "viscous damping of every point's velocity")
            .withDefault(0.0).range(0, 1e4).inUnit("1/s"),
        param("max_speed", ParamType::Double, "cap on a point's speed, 0 = none").withDefault(0.0).range(0, 1e6).inUnit("m/s")};
    i.capabilities = {"deformable", "points"};
    return i;
}

std::unique_ptr<sdk::Dynamics> MassSpringDynamicsProvider::create(const sdk::SceneModel& model,
                                                                  const sdk::ParamValues& params,
                                                                  sdk::Diagnostics& diag) const {
    MassSpringSettings s;
    s.gravity = params.getVec3("gravity");
    s.linearDamping = params.getDouble("linear_damping");
    s.maxSpeed = params.getDouble("max_speed");
    const int before = diag.errorCount();
    auto robots = MassSpringDynamics::buildRobots(model, s, diag);
    if (diag.errorCount() != before) return nullptr;
    return std::make_unique<MassSpringDynamics>(model, std::move(robots), s);
}

std::vector<sdk::StepValue> MassSpringDynamics::stepValues(const sdk::RunState& state) const {
    std::vector<sdk::StepValue> out;
    for (const auto& r : robots_) {
        const auto& m = r.sim.model();
        const auto& rs = state.robots[std::size_t(r.robot)];
        const std::string& name = model_.robots[std::size_t(r.robot)].name;
        if (rs.points.size() != m.size()) continue;
        std::vector<Vec3> v(m.size(), Vec3::Zero());
        for (std::size_t i = 0; i < m.size() && 3 * i + 2 < rs.qd.size(); ++i) v[i] = Vec3(rs.qd[3 * i], rs.qd[3 * i + 1], rs.qd[3 * i + 2]);
        double strain = 0;
        for (const auto& s : m.springs) strain = std::max(strain, springStress(s, rs.points));
        const double v0 = m.restVolume;
        out.push_back({"elastic_energy." + name, "Elastic energy of " + name, "J", elasticEnergy(m, rs.points)});
        out.push_back({"kinetic_energy." + name, "Kinetic energy of " + name, "J", kineticEnergy(m, v)});
        out.push_back({"volume_change." + name, "Volume change of " + name + " (V - V0) / V0", "",
                       v0 > 0 ? (enclosedVolume(m, rs.points) - v0) / v0 : 0.0});
        out.push_back({"max_strain." + name, "Largest spring strain of " + name, "", strain});
    }
    return out;
}

}  // namespace protoplan::plugins::dynamics_mass_spring
