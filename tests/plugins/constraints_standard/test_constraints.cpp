#include "fcl_provider.h"
#include "gauss_seidel.h"
#include "goal_attraction.h"
#include "non_penetration.h"
#include "rigid_dynamics.h"
#include "protoplan/testing/scene_builders.h"

#include <gtest/gtest.h>

namespace {

using namespace protoplan;
using plugins::constraints_standard::GoalAttraction;
using plugins::constraints_standard::GoalAttractionOptions;
using plugins::constraints_standard::NonPenetration;
using plugins::constraints_standard::NonPenetrationOptions;
using protoplan::testing::at;
using protoplan::testing::makeTestBody;

// A robot box and a floor (top face at z = 0), with collision world, dynamics and solver.
struct Scene {
    sdk::SceneModel model;
    sdk::RunState state, previous;
    std::unique_ptr<sdk::CollisionWorld> world;

    explicit Scene(const sdk::Pose& start) {
        model.bodies.push_back(makeTestBody("box", sdk::makeBox({0.1, 0.1, 0.1}), start, true));
        model.bodies[0].robot = 0;
        model.bodies.push_back(makeTestBody("floor", sdk::makeBox({4, 4, 0.1}), at(0, 0, -0.05), false));
        model.bodies.push_back(makeTestBody("wall", sdk::makeBox({0.1, 4, 4}), at(2.05, 0, 0), false));
        sdk::Robot r;
        r.name = "box";
        r.type = "rigid";
        r.bodies = {0};
        r.referenceBody = 0;
        r.start = start;
        model.robots.push_back(r);
        protoplan::testing::addAllPairs(model);
        sdk::Diagnostics d;
        world = plugins::collision_fcl::FclCollisionProvider().createWorld(
            model, sdk::ParamValues(nlohmann::json{{"containment", true}}), d);
        state.bodies.resize(3);
        for (int i = 0; i < 3; ++i) state.bodies[i].pose = model.bodies[i].initialPose;
        state.robots.resize(1);
    }

    bool collidingAt(const std::vector<sdk::Pose>& poses) {
        world->update(poses);
        sdk::CollisionResult res;
        world->collide({{}, false}, res);
        return res.colliding();
    }

    // The motion of the step, sampled every 0.1 mm of travel, is collision-free.
    bool motionFree() {
        const double travel = (state.bodies[0].pose.position - previous.bodies[0].pose.position).norm();
        const int n = std::max(1, int(std::ceil(travel / 1e-4)));
        std::vector<sdk::Pose> p = state.poses();
        for (int k = 1; k <= n; ++k) {
            p[0] = sdk::interpolate(previous.bodies[0].pose, state.bodies[0].pose, double(k) / n);
            if (collidingAt(p)) return false;
        }
        return true;
    }
};

class NoForces final : public sdk::ForceField {
public:
    void evaluate(const sdk::RunState&, std::span<sdk::Wrench>) const override {}
};

struct Sim {
    Scene& s;
    plugins::dynamics_rigid::RigidDynamics dynamics;
    NonPenetration np;
    plugins::solver_gauss_seidel::GaussSeidel solver{{}};
    NoForces forces;
    sdk::PointSystem points{s.model};
    double h = 0.002;
    Sim(Scene& scene, sdk::Vec3 gravity, NonPenetrationOptions o)
        : s(scene), dynamics(scene.model, [&] {
              plugins::dynamics_rigid::RigidOptions r;
              r.gravity = gravity;
              return r;
          }()),
          np(scene.model, o) {}
    sdk::SolverResult step() {
        s.previous = s.state;
        dynamics.step(s.state, forces, h);
        s.state.time += h;
        s.state.contacts.clear();
        sdk::ConstraintContext cc{s.model, s.previous, s.state, *s.world, h, &points};
        std::vector<sdk::HardConstraint*> hard{&np};
        sdk::SolverContext sc{cc, hard};
        auto r = solver.relax(sc);
        s.state.step = s.previous.step + 1;
        return r;
    }
};

TEST(NonPenetration, FallingBoxNeverPenetratesAndReboundsWithRestitution) {
    Scene scene(at(0, 0, 0.3));
    const double e = 0.5, g = 9.81;
    Sim sim(scene, {0, 0, -g}, {e, 0, 0, 0.1, 20, 8});
    double before = 0, after = 0;
    for (int i = 0; i < 600; ++i) {
        const double vz = scene.state.bodies[0].linearVelocity.z();
        const auto r = sim.step();
        ASSERT_EQ(r.status, sdk::SolverStatus::Converged) << "step " << i;
        ASSERT_FALSE(scene.collidingAt(scene.state.poses())) << "step " << i;
        ASSERT_TRUE(scene.motionFree()) << "step " << i;
        if (!scene.state.contacts.empty() && before == 0) {
            before = vz - g * sim.h;  // velocity at impact, within one step of gravity
            after = scene.state.bodies[0].linearVelocity.z();
        }
    }
    ASSERT_LT(before, -2.0);  // fell 0.25 m: about -2.2 m/s at impact
    // Restitution: v+ = -e v-, up to the gravity acting during the contact step.
    EXPECT_NEAR(after, -e * before, 2 * g * sim.h);
}

TEST(NonPenetration, BoxComesToRestOnTheFloor) {
    Scene scene(at(0, 0, 0.2));
    Sim sim(scene, {0, 0, -9.81}, {0, 0, 0, 0.1, 20, 8});
    for (int i = 0; i < 800; ++i) ASSERT_NE(sim.step().status, sdk::SolverStatus::Infeasible);
    const double bottom = scene.state.bodies[0].pose.position.z() - 0.05;
    EXPECT_GE(bottom, 0.0);
    EXPECT_LT(bottom, 1e-3);
    EXPECT_LT(std::abs(scene.state.bodies[0].linearVelocity.z()), 0.05);
}

TEST(NonPenetration, FrictionlessContactKeepsTheTangentialVelocity) {
    Scene scene(at(0, 0, 0.06));
    Sim sim(scene, sdk::Vec3::Zero(), {0, 0, 0, 0.1, 20, 8});
    scene.state.bodies[0].linearVelocity = {1.0, 0, -0.5};
    bool touched = false;
    for (int i = 0; i < 60; ++i) {
        sim.step();
        touched |= !scene.state.contacts.empty();
        ASSERT_FALSE(scene.collidingAt(scene.state.poses()));
    }
    ASSERT_TRUE(touched);
    EXPECT_NEAR(scene.state.bodies[0].linearVelocity.x(), 1.0, 1e-9);
    EXPECT_NEAR(scene.state.bodies[0].linearVelocity.z(), 0.0, 1e-9);
    EXPECT_GT(scene.state.bodies[0].pose.position.x(), 0.1);  // it slid on
}

TEST(NonPenetration, CoulombFrictionRemovesMuTimesTheNormalImpulse) {
    Scene scene(at(0, 0, 0.051));
    const double mu = 0.5;
    Sim sim(scene, sdk::Vec3::Zero(), {0, mu, 0, 0.1, 20, 8});
    scene.state.bodies[0].linearVelocity = {1.0, 0, -0.5};
    scene.state.bodies[0].angularVelocity.setZero();
    for (int i = 0; i < 5 && scene.state.contacts.empty(); ++i) sim.step();
    ASSERT_FALSE(scene.state.contacts.empty());
    // Normal impulse m * 0.5 at the box's face; friction up to mu times that acts at the
    // contact point below the centre, so the centre loses at most mu * 0.5 and the box spins.
    const double vx = scene.state.bodies[0].linearVelocity.x();
    EXPECT_LT(vx, 1.0 - 1e-3);
    EXPECT_GE(vx, 1.0 - mu * 0.5 - 1e-9);
}

TEST(NonPenetration, ResidualCountsCollidingPairsAlongTheMotion) {
    Scene scene(at(0, 0, 0.2));
    NonPenetration np(scene.model, {});
    scene.previous = scene.state;
    scene.state.bodies[0].pose.position.z() = -0.3;  // tunnelled through the 0.1 m floor
    sdk::PointSystem points(scene.model);
    sdk::ConstraintContext cc{scene.model, scene.previous, scene.state, *scene.world, 0.002, &points};
    EXPECT_FALSE(scene.collidingAt(scene.state.poses()));  // the end state alone looks fine
    EXPECT_EQ(np.residual(cc), 1.0);
    np.project(cc);
    EXPECT_EQ(np.residual(cc), 0.0);
    EXPECT_GT(scene.state.bodies[0].pose.position.z(), 0.05);
}

struct GoalScene {
    sdk::SceneModel model;
    sdk::RunState state;
    std::unique_ptr<sdk::CollisionWorld> world;
    GoalScene() {
        model.bodies.push_back(makeTestBody("r", sdk::makeBox({0.2, 0.2, 0.2}), {}, true));
        sdk::Robot r;
        r.name = "r";
        r.bodies = {0};
        r.referenceBody = 0;
        r.goal.hasOrientation = true;
        r.goal.orientation = sdk::Quat(Eigen::AngleAxisd(0.1, sdk::Vec3::UnitZ()));
        model.robots.push_back(r);
        sdk::Diagnostics d;
        world = plugins::collision_fcl::FclCollisionProvider().createWorld(
            model, sdk::ParamValues(nlohmann::json{{"containment", true}}), d);
        state.bodies.resize(1);
        state.robots.resize(1);
    }
    sdk::Wrench forces(GoalAttraction& g) {
        std::vector<sdk::Wrench> w(1);
        g.addForces({model, state, *world}, w);
        return w[0];
    }
};

TEST(GoalAttraction, SpringSaturationDampingAndPriority) {
    GoalScene s;
    const double m = s.model.bodies[0].mass;
    GoalAttractionOptions o;
    o.robot = 0;
    o.stiffness = 25;
    o.damping = 10;
    o.maxAcceleration = 1;
    GoalAttraction full(s.model, 1.0, o), half(s.model, 0.5, o);
    s.state.robots[0].target = {0.01, 0, 0};  // k e = 0.25 < a_max
    EXPECT_TRUE(s.forces(full).force.isApprox(sdk::Vec3(0.25 * m, 0, 0), 1e-12));
    s.state.robots[0].target = {0, 0.3, 0};  // k e = 7.5: saturated at a_max
    EXPECT_TRUE(s.forces(full).force.isApprox(sdk::Vec3(0, m, 0), 1e-12));
    EXPECT_TRUE(s.forces(half).force.isApprox(sdk::Vec3(0, 0.5 * m, 0), 1e-12));
    s.state.robots[0].target = {0, 0, 0};
    s.state.bodies[0].linearVelocity = {0, 0, 0.1};
    EXPECT_TRUE(s.forces(full).force.isApprox(sdk::Vec3(0, 0, -m), 1e-12));  // -m d v
    EXPECT_EQ(s.forces(full).torque.norm(), 0.0);  // pulled at the centre of mass
}

TEST(GoalAttraction, PointAndOrientationMakeTorques) {
    GoalScene s;
    GoalAttractionOptions o;
    o.robot = 0;
    o.point = sdk::Vec3(0.1, 0, 0);
    GoalAttraction g(s.model, 1.0, o);
    s.state.robots[0].target = {0.1, 0.01, 0};  // pull the +x corner towards +y
    const sdk::Wrench w = s.forces(g);
    EXPECT_GT(w.force.y(), 0);
    EXPECT_GT(w.torque.z(), 0);
    EXPECT_TRUE(w.torque.isApprox(sdk::Vec3(0.1, 0, 0).cross(w.force), 1e-12));
    GoalAttractionOptions oo;
    oo.robot = 0;
    oo.orientation = true;
    GoalAttraction turn(s.model, 1.0, oo);
    s.state.robots[0].target = {0, 0, 0};
    EXPECT_GT(s.forces(turn).torque.z(), 0);  // the goal is turned +0.1 rad about z
    EXPECT_NEAR(s.forces(turn).torque.x(), 0, 1e-15);
}

}  // namespace
