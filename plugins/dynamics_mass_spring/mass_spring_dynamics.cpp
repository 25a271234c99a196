#include "mass_spring_dynamics.h"

#include <stdexcept>

#ifndef PROTOPLAN_PLUGIN_VERSION
#define PROTOPLAN_PLUGIN_VERSION "0.0.0"
#endif

namespace protoplan::plugins::dynamics_mass_spring {

using sdk::param;
using sdk::ParamType;

std::vector<sdk::ParamSpec> robotOptionSpecs() {
    return {
        param("model", ParamType::Enum, "surface: masses on the mesh vertices; lattice: plus interior lattice masses")
            .withDefault("surface").oneOf({"surface", "lattice"}),
        param("spacing", ParamType::Double, "lattice spacing (required for the lattice model)").optional().above(0).inUnit("m"),
        param("neighbourhood", ParamType::Int, "lattice springs to the 6 (faces), 18 (+ edges) or 26 (+ corners) neighbours")
            .withDefault(18).range(6, 26),
        param("attach_count", ParamType::Int, "lattice points each surface vertex is tied to").withDefault(4).range(1, 8),
        param("stiffness", ParamType::Double, "stiffness of edge, lattice and attachment springs").withDefault(100.0).above(0).inUnit("N/m"),
        param("bending_stiffness", ParamType::Double, "stiffness of the bending springs across edges (default: stiffness / 10; 0: none)")
            .optional().atLeast(0).inUnit("N/m"),
        param("damping", ParamType::Double, "damping of every spring, along it").withDefault(0.05).atLeast(0).inUnit("N s/m"),
        param("stress_limit", ParamType::Double, "largest strain |l - L| / L of any spring (0: no limit)").withDefault(0.5).atLeast(0),
        param("material_limits", ParamType::Bool, "project springs back within their stress limit").withDefault(true),
        param("total_mass", ParamType::Double, "mass of the robot (default: the body's mass)").optional().above(0).inUnit("kg"),
        param("masses", ParamType::Enum, "voronoi: points weigh by the area (volume) they represent; equal: all alike")
            .withDefault("voronoi").oneOf({"voronoi", "equal"}),
        param("volume_preservation", ParamType::Bool, "keep |V - V0| <= volume_tolerance V0").withDefault(true),
        param("volume_tolerance", ParamType::Double, "eps of the volume constraint").withDefault(0.02).range(0, 1),
        param("surface_tension", ParamType::Double, "stiffness in [0, 1] of the hinge-angle constraint (0: off)")
            .withDefault(0.0).range(0, 1),
    };
}

std::optional<RobotSettings> parseRobotOptions(const nlohmann::json& options, double bodyMass,
                                               const std::string& pointer, const std::string& owner,
                                               sdk::Diagnostics& diag) {
    const int before = diag.errorCount();
    const sdk::ParamValues p = sdk::resolveParams(robotOptionSpecs(), options.is_null() ? nlohmann::json::object() : options,
                                                  pointer, {}, nullptr, owner, diag);
    if (diag.errorCount() != before) return std::nullopt;
    RobotSettings s;
    s.model.layout = p.getString("model") == "lattice" ? ModelLayout::Lattice : ModelLayout::Surface;
    if (s.model.layout == ModelLayout::Lattice) {
        if (!p.has("spacing")) {
            diag.error(pointer, owner + ": the lattice model needs \"spacing\" (m, the distance between lattice points)");
            return std::nullopt;
        }
        s.model.spacing = p.getDouble("spacing");
    } else if (p.has("spacing")) {
        diag.warning(sdk::childPointer(pointer, "spacing"), owner + ": \"spacing\" is used by the lattice model only");
    }
    const auto nb = p.getInt("neighbourhood");
    if (nb != 6 && nb != 18 && nb != 26) {
        diag.error(sdk::childPointer(pointer, "neighbourhood"),
                   owner + ": \"neighbourhood\" must be 6, 18 or 26, got " + std::to_string(nb));
        return std::nullopt;
    }
    s.model.neighbourhood = int(nb);
    s.model.attachCount = int(p.getInt("attach_count"));
    s.model.stiffness = p.getDouble("stiffness");
    s.model.bendingStiffness = p.has("bending_stiffness") ? p.getDouble("bending_stiffness") : 0.1 * s.model.stiffness;
    s.model.damping = p.getDouble("damping");
    s.model.stressLimit = p.getDouble("stress_limit");
    s.materialLimits = p.getBool("material_limits");
    s.model.totalMass = p.has("total_mass") ? p.getDouble("total_mass") : bodyMass;
    if (!(s.model.totalMass > 0)) {
        diag.error(pointer, owner + ": the body's mass is not positive; give \"total_mass\" (kg)");
        return std::nullopt;
    }
    s.model.masses = p.getString("masses") == "equal" ? MassDistribution::Equal : MassDistribution::Voronoi;
    s.volumeTolerance = p.getBool("volume_preservation") ? p.getDouble("volume_tolerance") : -1.0;
    s.surfaceTension = p.getDouble("surface_tension");
    return s;
}

std::vector<MassSpringDynamics::Robot> MassSpringDynamics::buildRobots(const sdk::SceneModel& model,
                                                                      const MassSpringSettings& settings,
                                                                      sdk::Diagnostics& diag) {
    std::vector<Robot> out;
    for (std::size_t r = 0; r < model.robots.size(); ++r) {
        const auto& robot = model.robots[r];
        const std::string owner = "dynamics \"mass_spring\": robot \"" + robot.name + "\"";
        const std::string pointer = "/scene/robots/" + std::to_string(r) + "/options";
        if (robot.type != "deformable") {
            diag.error("", owner + " is of type " + robot.type + "; this dynamics simulates robots of type deformable");
            continue;
        }
        if (robot.bodies.size() != 1) {
            diag.error("", owner + ": a deformable robot is one body (its rest shape), it has " +
                               std::to_string(robot.bodies.size()));
            continue;
        }
        const int b = robot.bodies[0];
        const sdk::Body& body = model.bodies[b];
        if (!body.mesh || body.mesh->empty()) {
            diag.error("", owner + ": its body \"" + body.name + "\" has no mesh");
            continue;
        }
        auto rs = parseRobotOptions(robot.options, body.mass, pointer, owner + " options", diag);
        if (!rs) continue;
        MassSpringModel msm;
        try {
            msm = buildModel(*body.mesh, rs->model);
        } catch (const std::invalid_argument& e) {
            diag.error(pointer, owner + ": cannot build a mass-spring model from the mesh of body \"" + body.name +
                                    "\": " + e.what());
            continue;
        }
        SimulationOptions so;
        so.gravity = settings.gravity;
        so.linearDamping = settings.linearDamping;
        so.iterations = settings.iterations;
        so.friction = settings.friction;
        so.maxSpeed = settings.maxSpeed;
        so.volumeTolerance = rs->volumeTolerance;
        so.surfaceTension = rs->surfaceTension;
        so.materialLimits = rs->materialLimits && rs->model.stressLimit > 0;
        Robot entry{int(r), b, MassSpringSimulator(std::move(msm), so), {}, {}};
        entry.sim.obstacles().setMargin(settings.contactMargin);
        entry.sim.obstacles().setSheetHalfThickness(settings.sheetHalfThickness);
        if (settings.contacts) {
            for (const auto& [p, q] : model.pairsOf(b)) {
                const int o = p == b ? q : p;
                const sdk::Body& ob = model.bodies[o];
                if (ob.role != sdk::BodyRole::Obstacle || !ob.solid || !ob.mesh || ob.mesh->empty()) continue;
                try {
                    entry.sim.obstacles().add(*ob.mesh, ob.initialPose, ob.closed);
                } catch (const std::invalid_argument& e) {
                    diag.error("", owner + ": obstacle \"" + ob.name + "\": " + e.what());
                    continue;
                }
                entry.obstacleBodies.push_back(o);
            }
        }
        out.push_back(std::move(entry));
    }
    return out;
}

MassSpringDynamics::MassSpringDynamics(const sdk::SceneModel& model, std::vector<Robot> robots,
                                       const MassSpringSettings& settings)
    : model_(model), robots_(std::move(robots)), settings_(settings) {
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
    ps.v.resize(n);
    for (std::size_t i = 0; i < n; ++i) ps.v[i] = Vec3(rs.qd[3 * i], rs.qd[3 * i + 1], rs.qd[3 * i + 2]);
}

void MassSpringDynamics::store(sdk::RunState& state, const Robot& r) const {
    auto& rs = state.robots.at(r.robot);
    const auto& ps = r.sim.state();
    const std::size_t n = ps.x.size();
    rs.points = ps.x;
    rs.q.clear();
    rs.qd.resize(3 * n);
    for (std::size_t i = 0; i < n; ++i)
        for (int k = 0; k < 3; ++k) rs.qd[3 * i + k] = ps.v[i][k];
    const RigidSummary s = summarize(r.sim.model(), ps.x, ps.v);
    auto& b = state.bodies.at(r.body);
    b.pose.position = s.centroid;
    b.pose.orientation = sdk::Quat::Identity();
    b.linearVelocity = s.velocity;
    b.angularVelocity = s.angularVelocity;
}

void MassSpringDynamics::initialize(sdk::RunState& state) {
    for (auto& r : robots_) {
        r.sim.place(model_.bodies[r.body].initialPose);
        r.last = {};
        store(state, r);
    }
}

void MassSpringDynamics::step(sdk::RunState& state, const sdk::ForceField& forces, double h) {
    // The points are the state: the bodies' poses are made consistent with them before the soft
    // forces are evaluated.
    for (auto& r : robots_) {
        load(state, r);
        store(state, r);
    }
    std::fill(wrenches_.begin(), wrenches_.end(), sdk::Wrench{});
    forces.evaluate(state, wrenches_);
    for (auto& r : robots_) {
        const auto& ps = r.sim.state();
        external_.assign(ps.x.size(), Vec3::Zero());
        addWrench(r.sim.model(), ps.x, wrenches_[r.body], external_);
        for (std::size_t k = 0; k < r.obstacleBodies.size(); ++k) {
            const int o = r.obstacleBodies[k];
            const auto& bs = state.bodies.at(o);
            r.sim.obstacles().setPose(int(k), bs.pose, bs.linearVelocity, bs.angularVelocity,
                                      model_.bodies[o].centerOfMass);
        }
        r.last = r.sim.step(external_, h);
        store(state, r);
    }
}

sdk::ProviderInfo MassSpringDynamicsProvider::info() const {
    sdk::ProviderInfo i;
    i.name = "mass_spring";
    i.version = PROTOPLAN_PLUGIN_VERSION;
    i.summary = "deformable robots as mass-spring systems (surface or lattice), semi-implicit Euler / Verlet, "
                "volume, surface-tension, material-limit and non-penetration constraints";
    i.parameters = {
        param("gravity", ParamType::Vec3, "gravitational acceleration on every point").withDefault({0, 0, 0}).inUnit("m/s^2"),
        param("linear_damping", ParamType::Double, "viscous damping of every point's velocity")
            .withDefault(0.0).range(0, 1e4).inUnit("1/s"),
        param("iterations", ParamType::Int, "constraint projection rounds per step").withDefault(4).range(1, 100),
        param("friction", ParamType::Double, "Coulomb friction coefficient at contacts").withDefault(0.0).range(0, 10),
        param("contact_margin", ParamType::Double, "points are kept this far outside obstacles")
            .withDefault(0.0).range(0, 1).inUnit("m"),
        param("sheet_half_thickness", ParamType::Double, "half-thickness of open (non-closed) obstacle meshes")
            .withDefault(1e-3).above(0).inUnit("m"),
        param("max_speed", ParamType::Double, "cap on a point's speed, 0 = none").withDefault(0.0).range(0, 1e6).inUnit("m/s"),
        param("contacts", ParamType::Bool, "keep points out of the robot's collision-pair obstacles").withDefault(true)};
    i.capabilities = {"deformable", "points"};
    return i;
}

std::unique_ptr<sdk::Dynamics> MassSpringDynamicsProvider::create(const sdk::SceneModel& model,
                                                                  const sdk::ParamValues& params,
                                                                  sdk::Diagnostics& diag) const {
    MassSpringSettings s;
    s.gravity = params.getVec3("gravity");
    s.linearDamping = params.getDouble("linear_damping");
    s.iterations = int(params.getInt("iterations"));
    s.friction = params.getDouble("friction");
    s.contactMargin = params.getDouble("contact_margin");
    s.sheetHalfThickness = params.getDouble("sheet_half_thickness");
    s.maxSpeed = params.getDouble("max_speed");
    s.contacts = params.getBool("contacts");
    const int before = diag.errorCount();
    auto robots = MassSpringDynamics::buildRobots(model, s, diag);
    if (diag.errorCount() != before) return nullptr;
    return std::make_unique<MassSpringDynamics>(model, std::move(robots), s);
}

}  // namespace protoplan::plugins::dynamics_mass_spring
