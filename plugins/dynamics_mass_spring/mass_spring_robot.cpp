#include "mass_spring_robot.h"

#include "mass_spring_simulator.h"

#include <stdexcept>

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
        param("total_mass", ParamType::Double, "mass of the robot (default: the body's mass)").optional().above(0).inUnit("kg"),
        param("masses", ParamType::Enum, "voronoi: points weigh by the area (volume) they represent; equal: all alike")
            .withDefault("voronoi").oneOf({"voronoi", "equal"}),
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
    s.model.stressLimit = 0;  // the material_limits constraint's
    s.model.totalMass = p.has("total_mass") ? p.getDouble("total_mass") : bodyMass;
    if (!(s.model.totalMass > 0)) {
        diag.error(pointer, owner + ": the body's mass is not positive; give \"total_mass\" (kg)");
        return std::nullopt;
    }
    s.model.masses = p.getString("masses") == "equal" ? MassDistribution::Equal : MassDistribution::Voronoi;
    return s;
}

std::optional<DeformableRobot> buildDeformableRobot(const sdk::SceneModel& model, int r, const std::string& owner,
                                                    const std::string& consumer, const std::string& pointer,
                                                    const std::string& optionsPointer, sdk::Diagnostics& diag) {
    const auto& robot = model.robots.at(std::size_t(r));
    if (robot.type != "deformable") {
        diag.error(pointer, owner + " is of type " + robot.type + "; " + consumer);
        return std::nullopt;
    }
    if (robot.bodies.size() != 1) {
        diag.error(pointer, owner + ": a deformable robot is one body (its rest shape), it has " +
                                std::to_string(robot.bodies.size()));
        return std::nullopt;
    }
    const int b = robot.bodies[0];
    const sdk::Body& body = model.bodies.at(std::size_t(b));
    if (!body.mesh || body.mesh->empty()) {
        diag.error(pointer, owner + ": its body \"" + body.name + "\" has no mesh");
        return std::nullopt;
    }
    auto rs = parseRobotOptions(robot.options, body.mass, optionsPointer, owner + " options", diag);
    if (!rs) return std::nullopt;
    DeformableRobot out;
    out.robot = r;
    out.body = b;
    try {
        out.model = buildModel(*body.mesh, rs->model);
    } catch (const std::invalid_argument& e) {
        diag.error(optionsPointer, owner + ": cannot build a mass-spring model from the mesh of body \"" + body.name +
                                       "\": " + e.what());
        return std::nullopt;
    }
    return out;
}

void readVelocities(const sdk::RobotState& rs, std::vector<Vec3>& v) {
    const std::size_t n = rs.qd.size() / 3;
    v.resize(n);
    for (std::size_t i = 0; i < n; ++i) v[i] = Vec3(rs.qd[3 * i], rs.qd[3 * i + 1], rs.qd[3 * i + 2]);
}

void writeVelocities(std::span<const Vec3> v, sdk::RobotState& rs) {
    rs.qd.resize(3 * v.size());
    for (std::size_t i = 0; i < v.size(); ++i)
        for (int k = 0; k < 3; ++k) rs.qd[3 * i + k] = v[i][k];
}

void deriveBodyState(const MassSpringModel& m, std::span<const Vec3> x, std::span<const Vec3> v, sdk::BodyState& b) {
    const RigidSummary s = summarize(m, x, v);
    b.pose.position = s.centroid;
    b.pose.orientation = sdk::Quat::Identity();
    b.linearVelocity = s.velocity;
    b.angularVelocity = s.angularVelocity;
}

void storeRobotState(const MassSpringModel& m, std::span<const Vec3> x, std::span<const Vec3> v, sdk::RobotState& rs,
                     sdk::BodyState& b) {
    rs.points.assign(x.begin(), x.end());
    rs.q.clear();
    writeVelocities(v, rs);
    deriveBodyState(m, x, v, b);
}

}  // namespace protoplan::plugins::dynamics_mass_spring
