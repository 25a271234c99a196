// The SDK's conformance suites on the mass_spring plugin: its dynamics (semi-implicit Euler:
// first order; a deformable robot's pose is its centroid, so the torque case does not apply)
// and its four hard constraints, each on a soft ball a little beyond what it allows.
#include "deformable_constraints.h"
#include "fcl_provider.h"
#include "mass_spring_dynamics.h"

#include "protoplan/testing/constraint_conformance.h"
#include "protoplan/testing/dynamics_conformance.h"

#include <functional>

namespace {

using namespace protoplan;
namespace ms = protoplan::plugins::dynamics_mass_spring;

// A soft ball of radius 5 cm and 0.1 kg, where it is free. Its springs (20 N/m on points of
// about 0.6 g) leave the explicit integrator stable at 1 ms steps (h omega < 1).
int addFreeBall(sdk::SceneModel& m) {
    const int robot = int(m.robots.size());
    const int b = int(m.bodies.size());
    m.bodies.push_back(protoplan::testing::makeTestBody(
        "ball", sdk::makeIcosphere(0.05, 2), protoplan::testing::at(0.1, 0.2, 0.3), true));
    auto& body = m.bodies[std::size_t(b)];
    body.robot = robot;
    body.inertia *= 0.1 / body.mass;
    body.mass = 0.1;
    sdk::Robot r;
    r.name = "ball";
    r.type = "deformable";
    r.bodies = {b};
    r.referenceBody = b;
    r.start = m.bodies[std::size_t(b)].initialPose;
    r.goal.position = r.start.position;
    r.properties.deformable = true;
    r.options = {{"model", "surface"}, {"stiffness", 20}};
    m.robots.push_back(r);
    return robot;
}

protoplan::testing::DynamicsUnderTest massSpring() {
    return {"mass_spring",
            [] { return std::make_unique<ms::MassSpringDynamicsProvider>(); },
            {},
            addFreeBall,
            1,
            false};
}

// A soft ball of radius 5 cm resting 5 cm above a plate (previous), and the same ball as
// `deform` leaves its points (state), each state's points from the mass_spring dynamics.
protoplan::testing::ConstraintScene ballScene(
    const std::function<void(std::vector<sdk::Vec3>&)>& deform) {
    protoplan::testing::ConstraintScene s;
    auto& m = s.model;
    m.bodies.push_back(protoplan::testing::makeTestBody("ball", sdk::makeIcosphere(0.05, 2),
                                                        protoplan::testing::at(0, 0, 0.1), true));
    m.bodies[0].robot = 0;
    m.bodies.push_back(protoplan::testing::makeTestBody(
        "plate", sdk::makeBox({1, 1, 0.02}), protoplan::testing::at(0, 0, -0.01), false));
    sdk::Robot r;
    r.name = "ball";
    r.type = "deformable";
    r.bodies = {0};
    r.referenceBody = 0;
    r.start = m.bodies[0].initialPose;
    r.properties.deformable = true;
    r.options = {{"total_mass", 0.1}};
    m.robots.push_back(r);
    protoplan::testing::addAllPairs(m);
    s.previous.bodies.resize(m.bodies.size());
    for (std::size_t i = 0; i < m.bodies.size(); ++i)
        s.previous.bodies[i].pose = m.bodies[i].initialPose;
    s.previous.robots.resize(1);
    const ms::MassSpringDynamicsProvider provider;
    sdk::Diagnostics d;
    auto dynamics =
        provider.create(m, protoplan::testing::resolvedParams(provider, {}, nullptr, d), d);
    EXPECT_TRUE(dynamics) << d.format();
    if (dynamics) dynamics->initialize(s.previous);
    s.state = s.previous;
    deform(s.state.robots[0].points);
    s.timeStep = 5e-4;
    s.makeWorld = [](const sdk::SceneModel& model) {
        sdk::Diagnostics wd;
        return plugins::collision_fcl::FclCollisionProvider().createWorld(
            model, sdk::ParamValues(nlohmann::json{{"containment", true}}), wd);
    };
    return s;
}

// Every point scaled by `f` about the ball's centre.
std::function<void(std::vector<sdk::Vec3>&)> scaled(double f) {
    return [f](std::vector<sdk::Vec3>& x) {
        const sdk::Vec3 c(0, 0, 0.1);
        for (auto& p : x) p = c + f * (p - c);
    };
}

template <class P>
protoplan::testing::ConstraintUnderTest hard(const std::string& name, nlohmann::json params,
                                             std::function<void(std::vector<sdk::Vec3>&)> deform) {
    params["robot"] = "ball";
    return {name, [] { return std::make_unique<P>(); }, params,
            [deform] { return ballScene(deform); }};
}

}  // namespace

PROTOPLAN_DYNAMICS_CONFORMANCE(MassSpring, massSpring())

// Blown up by 5 % in radius (16 % in volume, the tolerance 2 %); stretched by 20 % (the limit
// 10 %); one point pushed 1 cm out (its hinges bend by far more than 0.1 rad); sunk 5 mm into
// the plate.
PROTOPLAN_HARD_CONSTRAINT_CONFORMANCE(
    MassSpring,
    hard<ms::VolumePreservationProvider>("volume_preservation", nlohmann::json::object(),
                                         scaled(1.05)),
    hard<ms::MaterialLimitsProvider>("material_limits", {{"stress_limit", 0.1}}, scaled(1.2)),
    hard<ms::SurfaceTensionProvider>("surface_tension", nlohmann::json::object(),
                                     [](std::vector<sdk::Vec3>& x) {
                                         x[0] += 0.01 * (x[0] - sdk::Vec3(0, 0, 0.1)).normalized();
                                     }),
    hard<ms::DeformableNonPenetrationProvider>("deformable_non_penetration",
                                               nlohmann::json::object(),
                                               [](std::vector<sdk::Vec3>& x) {
                                                   for (auto& p : x) p.z() -= 0.055;
                                               }))
