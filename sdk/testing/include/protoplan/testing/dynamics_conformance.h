#pragma once

/// @file
/// Conformance suites for dynamics providers (GoogleTest). Every dynamics provider, first- or
/// third-party, instantiates DynamicsConformance with a robot of a type it simulates, free in
/// space and moving as one rigid body:
///
///     #include "protoplan/testing/dynamics_conformance.h"
///     PROTOPLAN_DYNAMICS_CONFORMANCE(MyDynamics, (protoplan::testing::DynamicsUnderTest{
///         "mine", [] { return std::make_unique<MyDynamicsProvider>(); }, {},
///         [](protoplan::sdk::SceneModel& m) { return addMyFreeRobot(m); }, 1}));
///
/// and two providers that can simulate the same free rigid body (a rigid body, and a chain
/// whose joints are locked) instantiate DynamicsAgreement with both:
///
///     PROTOPLAN_DYNAMICS_AGREEMENT(RigidVsChain, rigidUnderTest(), chainUnderTest());
///
/// What DynamicsConformance checks:
///  - a step leaves what is the host's alone: obstacle poses and velocities (their scripts set
///    them), the run's time and step count (Dynamics::step checks this too, and throws);
///  - a free body under a constant force moves as the closed form says: its centre of mass by
///    a t^2 / 2. A one-step method of order >= 2 integrates that quadratic exactly (its local
///    error is a multiple of the third derivative, 0 here), so only rounding is allowed; a
///    first-order method of the Euler family changes the velocity by h a per step and the
///    position by h times the new (semi-implicit) or old (explicit) velocity, so after n steps
///    x_n = a h^2 n (n +- 1) / 2: off by a t h / 2 exactly, which is allowed, plus rounding;
///  - under a constant torque about a principal axis of its inertia (so that w x I w = 0 and
///    the axis stays fixed) it turns by alpha t^2 / 2, alpha = tau / I, with the same bound
///    (alpha t h / 2 for a first-order method), for providers whose bodies' poses carry the
///    robot's orientation (a deformable robot's pose is its centroid, identity orientation);
///  - Dynamics::step refuses a non-positive step and a state not sized to the model with
///    std::logic_error saying so.
///
/// What DynamicsAgreement checks: the two robots are the same rigid body (mass, centre of mass
/// and inertia of their bodies taken together, and the reference body's start pose), and under
/// the same wrench — a force at the centre of mass and a torque off every principal axis, so the
/// body tumbles and no closed form is at hand — their reference poses converge to each other at
/// the lower of the two orders: halving the step shrinks the difference at the same time to at
/// most 0.6 of what it was (a first-order error halves, a second-order one quarters; 0.6 leaves
/// room for the next term of the error expansion). A frame convention that differs between the
/// two (a pose of the centre of mass read as the mesh frame's, a torque about the wrong point)
/// leaves a difference that does not shrink.
///
/// The robot must be free: no gravity, no damping, no drag in `params` (the closed forms assume
/// none), and no obstacle within reach (the suite adds one far away).

#include "protoplan/dynamics.h"
#include "protoplan/mesh.h"
#include "protoplan/testing/conformance_support.h"
#include "protoplan/testing/null_world.h"
#include "protoplan/testing/scene_builders.h"

#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace protoplan::testing {

/// One dynamics provider to test.
struct DynamicsUnderTest {
    std::string name;
    std::function<std::unique_ptr<sdk::DynamicsProvider>()> make;
    /// Its parameters as a study gives them: no gravity, damping or drag.
    nlohmann::json params = nlohmann::json::object();
    /// Appends one robot of a type the provider simulates to the model — its bodies (robot role,
    /// mass properties, initial poses) and joints — free in space and moving as one rigid body
    /// (a rigid body; a chain whose joints the parameters lock; a deformable body pulled
    /// without deforming), and returns its index in model.robots.
    std::function<int(sdk::SceneModel&)> addFreeRobot;
    int order = 1;  ///< the integrator's order of accuracy (midpoint: 2, semi-implicit Euler: 1)
    /// The robot's bodies' poses carry its turn (false: a deformable robot's pose is its
    /// centroid, with the identity orientation).
    bool orientation = true;
};

inline void PrintTo(const DynamicsUnderTest& d, std::ostream* os) {
    *os << d.name;
}

/// Mass, centre of mass and inertia about it (world frame) of a robot's bodies taken together,
/// at the poses of `bodies` (one state per SceneModel body).
struct RigidComposite {
    double mass = 0;
    sdk::Vec3 com = sdk::Vec3::Zero();
    sdk::Mat3 inertia = sdk::Mat3::Zero();
};

/// The composite of robot `robot`'s bodies at the poses of `bodies`.
inline RigidComposite compositeOf(const sdk::SceneModel& model, int robot,
                                  const std::vector<sdk::BodyState>& bodies) {
    RigidComposite c;
    for (int b : model.robots[std::size_t(robot)].bodies) {
        c.mass += model.bodies[std::size_t(b)].mass;
        c.com += model.bodies[std::size_t(b)].mass * bodies[std::size_t(b)].pose.transformPoint(
                                                         model.bodies[std::size_t(b)].centerOfMass);
    }
    c.com /= c.mass;
    for (int b : model.robots[std::size_t(robot)].bodies) {
        const sdk::Body& body = model.bodies[std::size_t(b)];
        const sdk::Mat3 r = bodies[std::size_t(b)].pose.orientation.toRotationMatrix();
        const sdk::Vec3 d = bodies[std::size_t(b)].pose.transformPoint(body.centerOfMass) - c.com;
        c.inertia += r * body.inertia * r.transpose() +
                     body.mass * (d.squaredNorm() * sdk::Mat3::Identity() - d * d.transpose());
    }
    return c;
}

/// A force field of fixed wrenches, one per body; counts its evaluations.
class FixedWrenches final : public sdk::ForceField {
public:
    explicit FixedWrenches(std::vector<sdk::Wrench> w) : w_(std::move(w)) {}
    void evaluate(const sdk::RunState&, std::span<sdk::Wrench> out) const override {
        ++calls;
        for (std::size_t i = 0; i < out.size() && i < w_.size(); ++i) out[i] += w_[i];
    }
    mutable int calls = 0;

private:
    std::vector<sdk::Wrench> w_;
};

/// One free robot, a far obstacle, and the dynamics over them: what both suites run.
class FreeRobotRun {
public:
    /// Builds the scene and the dynamics (ASSERT through ASSERT_NO_FATAL_FAILURE).
    void build(const DynamicsUnderTest& under) {
        provider_ = under.make();
        ASSERT_TRUE(provider_);
        robot = under.addFreeRobot(model);
        ASSERT_GE(robot, 0);
        ASSERT_LT(robot, int(model.robots.size()));
        const auto& types = provider_->robotTypes();
        ASSERT_NE(std::find(types.begin(), types.end(), model.robots[std::size_t(robot)].type),
                  types.end())
            << "the free robot's type \"" << model.robots[std::size_t(robot)].type
            << "\" is not one the provider simulates";
        // An obstacle far out of reach, moving (as if scripted): the dynamics must leave it alone.
        obstacle = int(model.bodies.size());
        model.bodies.push_back(
            makeTestBody("far_obstacle", sdk::makeBox({0.2, 0.2, 0.2}), at(20, 20, 20), false));
        addAllPairs(model);
        world_ = std::make_unique<NullCollisionWorld>(model);
        const sdk::NameContext names = namesOf(model);
        sdk::Diagnostics d;
        const sdk::ParamValues params = resolvedParams(*provider_, under.params, &names, d);
        ASSERT_FALSE(d.hasErrors()) << d.format();
        dynamics = provider_->create(model, params, d);
        ASSERT_TRUE(dynamics) << "dynamics \"" << under.name
                              << "\" refused the free robot: " << d.format();
        dynamics->setCollisionWorld(world_.get());
        state.bodies.resize(model.bodies.size());
        for (std::size_t i = 0; i < model.bodies.size(); ++i)
            state.bodies[i].pose = model.bodies[i].initialPose;
        state.bodies[std::size_t(obstacle)].linearVelocity = sdk::Vec3(0.1, -0.2, 0.3);
        state.bodies[std::size_t(obstacle)].angularVelocity = sdk::Vec3(0.01, 0.02, -0.03);
        state.robots.resize(model.robots.size());
        state.time = 1.5;
        state.step = 750;
        dynamics->initialize(state);
        start = compositeOf(model, robot, state.bodies);
    }

    /// Wrenches that give the robot's bodies together a linear acceleration `a` (each body
    /// m_i a at its centre of mass: no torque about the composite's) and a torque `tau` about
    /// its centre of mass (on the reference body).
    std::vector<sdk::Wrench> wrenches(const sdk::Vec3& a, const sdk::Vec3& tau) const {
        std::vector<sdk::Wrench> w(model.bodies.size());
        for (int b : model.robots[std::size_t(robot)].bodies)
            w[std::size_t(b)].force = model.bodies[std::size_t(b)].mass * a;
        w[std::size_t(model.robots[std::size_t(robot)].referenceBody)].torque = tau;
        return w;
    }

    /// `n` steps of `h` under `field`; the host's time and step are left as they were (it
    /// advances them, not the dynamics).
    void run(const sdk::ForceField& field, double h, int n) {
        for (int k = 0; k < n; ++k) dynamics->step(state, field, h);
    }

    const sdk::BodyState& reference() const {
        return state.bodies[std::size_t(model.robots[std::size_t(robot)].referenceBody)];
    }

    sdk::SceneModel model;
    sdk::RunState state;
    std::unique_ptr<sdk::Dynamics> dynamics;
    int robot = -1, obstacle = -1;
    RigidComposite start;

private:
    std::unique_ptr<sdk::DynamicsProvider> provider_;
    std::unique_ptr<sdk::CollisionWorld> world_;
};

/// Allowed error, after time t with steps of h, of a motion from rest under a constant
/// `acceleration` (m/s^2 or rad/s^2): a t h / 2 for a first-order integrator, nothing for order
/// >= 2 (see above), plus rounding relative to `scale` (the size of the values compared).
inline double closedFormTolerance(int order, double acceleration, double t, double h,
                                  double scale) {
    const double rounding = 1e-10 * (1 + scale);
    return (order >= 2 ? 0.0 : 0.5 * acceleration * t * h * (1 + 1e-9)) + rounding;
}

class DynamicsConformance : public ::testing::TestWithParam<DynamicsUnderTest> {
protected:
    void SetUp() override { ASSERT_NO_FATAL_FAILURE(run_.build(GetParam())); }
    static constexpr double kStep = 1e-3;
    static constexpr int kSteps = 200;
    FreeRobotRun run_;
};

TEST_P(DynamicsConformance, AStepLeavesObstaclesTimeAndStepCountAlone) {
    const sdk::BodyState obstacle = run_.state.bodies[std::size_t(run_.obstacle)];
    FixedWrenches field(run_.wrenches({0.3, -0.2, 0.1}, sdk::Vec3::Zero()));
    ASSERT_NO_THROW(run_.run(field, kStep, 10));
    EXPECT_GE(field.calls, 10) << "the dynamics evaluates the force field every step";
    const sdk::BodyState& after = run_.state.bodies[std::size_t(run_.obstacle)];
    EXPECT_EQ(after.pose.position, obstacle.pose.position);
    EXPECT_EQ(after.pose.orientation.coeffs(), obstacle.pose.orientation.coeffs());
    EXPECT_EQ(after.linearVelocity, obstacle.linearVelocity);
    EXPECT_EQ(after.angularVelocity, obstacle.angularVelocity);
    EXPECT_EQ(run_.state.time, 1.5);
    EXPECT_EQ(run_.state.step, 750);
    for (int b : run_.model.robots[std::size_t(run_.robot)].bodies) {
        const auto& s = run_.state.bodies[std::size_t(b)];
        EXPECT_TRUE(s.pose.position.allFinite() && s.pose.orientation.coeffs().allFinite() &&
                    s.linearVelocity.allFinite() && s.angularVelocity.allFinite())
            << run_.model.bodies[std::size_t(b)].name;
    }
}

TEST_P(DynamicsConformance, AFreeBodyUnderAConstantForceMovesAsTheClosedFormSays) {
    const sdk::Vec3 a(0.3, -0.2, 0.1);
    FixedWrenches field(run_.wrenches(a, sdk::Vec3::Zero()));
    run_.run(field, kStep, kSteps);
    const double t = kStep * kSteps;
    const sdk::Vec3 expected = 0.5 * a * t * t;
    const sdk::Vec3 moved =
        compositeOf(run_.model, run_.robot, run_.state.bodies).com - run_.start.com;
    const double tol = closedFormTolerance(GetParam().order, a.norm(), t, kStep,
                                           run_.start.com.norm() + expected.norm());
    EXPECT_LE((moved - expected).norm(), tol)
        << "moved (" << moved.transpose() << "), closed form (" << expected.transpose()
        << "), order " << GetParam().order;
    if (GetParam().orientation) {
        const auto& start =
            run_.model.bodies[std::size_t(run_.model.robots[std::size_t(run_.robot)].referenceBody)]
                .initialPose;
        EXPECT_LE(sdk::angleBetween(run_.reference().pose.orientation, start.orientation), 1e-10)
            << "a force at the centre of mass does not turn the body";
    }
}

TEST_P(DynamicsConformance, AFreeBodyUnderAConstantTorqueTurnsAsTheClosedFormSays) {
    if (!GetParam().orientation)
        GTEST_SKIP() << "the robot's pose carries no orientation (its centroid only)";
    // The principal axis of least inertia: the largest angular acceleration for the torque.
    const Eigen::SelfAdjointEigenSolver<sdk::Mat3> eig(run_.start.inertia);
    const sdk::Vec3 axis = eig.eigenvectors().col(0).normalized();
    const double alpha = 0.5;  // rad/s^2
    FixedWrenches field(run_.wrenches(sdk::Vec3::Zero(), eig.eigenvalues()(0) * alpha * axis));
    const sdk::Quat q0 = run_.reference().pose.orientation;
    run_.run(field, kStep, kSteps);
    const double t = kStep * kSteps, theta = 0.5 * alpha * t * t;
    const sdk::Quat expected = (sdk::Quat(Eigen::AngleAxisd(theta, axis)) * q0).normalized();
    const double err = sdk::angleBetween(run_.reference().pose.orientation, expected);
    EXPECT_LE(err, closedFormTolerance(GetParam().order, alpha, t, kStep, theta))
        << "turned " << sdk::angleBetween(run_.reference().pose.orientation, q0)
        << " rad, closed form " << theta << " rad";
}

TEST_P(DynamicsConformance, StepRefusesABadStepAndAStateNotSizedToTheModel) {
    FixedWrenches field(run_.wrenches(sdk::Vec3::Zero(), sdk::Vec3::Zero()));
    PROTOPLAN_EXPECT_THROW_MESSAGE(run_.dynamics->step(run_.state, field, 0.0), std::logic_error,
                                   "the time step must be positive and finite");
    PROTOPLAN_EXPECT_THROW_MESSAGE(run_.dynamics->step(run_.state, field, -kStep), std::logic_error,
                                   "the time step must be positive and finite");
    sdk::RunState wrong = run_.state;
    wrong.bodies.pop_back();
    PROTOPLAN_EXPECT_THROW_MESSAGE(
        run_.dynamics->step(wrong, field, kStep), std::logic_error,
        "the state has " + std::to_string(wrong.bodies.size()) + " bodies");
}

/// Two providers that simulate the same free rigid body.
struct DynamicsPair {
    DynamicsUnderTest reference, other;
};

inline void PrintTo(const DynamicsPair& p, std::ostream* os) {
    *os << p.reference.name << " vs " << p.other.name;
}

class DynamicsAgreement : public ::testing::TestWithParam<DynamicsPair> {};
// A test file may instantiate one of the two suites only.
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(DynamicsConformance);
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(DynamicsAgreement);

TEST_P(DynamicsAgreement, TheSameRigidBodyTumblesAlikeConvergingAtTheLowerOrder) {
    const sdk::Vec3 a(0.2, 0.1, -0.3);
    // Pose difference at T with steps of h: centre of mass (m) plus the turn (rad) times the
    // body's radius of gyration, so both count alike.
    auto difference = [&](double h, int n) -> double {
        FreeRobotRun x, y;
        [&] { ASSERT_NO_FATAL_FAILURE(x.build(GetParam().reference)); }();
        [&] { ASSERT_NO_FATAL_FAILURE(y.build(GetParam().other)); }();
        if (::testing::Test::HasFatalFailure()) return -1;
        EXPECT_NEAR(x.start.mass, y.start.mass, 1e-12 * x.start.mass) << "not the same body";
        EXPECT_LE((x.start.com - y.start.com).norm(), 1e-12 * (1 + x.start.com.norm()))
            << "not the same body";
        EXPECT_LE((x.start.inertia - y.start.inertia).norm(), 1e-10 * x.start.inertia.norm())
            << "not the same body";
        EXPECT_LE((x.reference().pose.position - y.reference().pose.position).norm(), 1e-12)
            << "not the same start";
        EXPECT_LE(sdk::angleBetween(x.reference().pose.orientation, y.reference().pose.orientation),
                  1e-12)
            << "not the same start";
        // A torque off every principal axis: the body tumbles (w x I w != 0).
        const Eigen::SelfAdjointEigenSolver<sdk::Mat3> eig(x.start.inertia);
        const sdk::Vec3 dir = (eig.eigenvectors().col(0) + 0.7 * eig.eigenvectors().col(1) +
                               0.4 * eig.eigenvectors().col(2))
                                  .normalized();
        const sdk::Vec3 tau = 2.0 * eig.eigenvalues()(0) * dir;
        FixedWrenches fx(x.wrenches(a, tau)), fy(y.wrenches(a, tau));
        x.run(fx, h, n);
        y.run(fy, h, n);
        const double gyration = std::sqrt(x.start.inertia.trace() / (2 * x.start.mass));
        const sdk::Vec3 cx = compositeOf(x.model, x.robot, x.state.bodies).com,
                        cy = compositeOf(y.model, y.robot, y.state.bodies).com;
        return (cx - cy).norm() + gyration * sdk::angleBetween(x.reference().pose.orientation,
                                                               y.reference().pose.orientation);
    };
    const double coarse = difference(2e-3, 200), fine = difference(1e-3, 400);
    ASSERT_GE(coarse, 0);
    ASSERT_GE(fine, 0);
    RecordProperty("difference_h_2ms", std::to_string(coarse));
    RecordProperty("difference_h_1ms", std::to_string(fine));
    if (coarse < 1e-11) return;  // both integrate this motion exactly: nothing left to converge
    EXPECT_LE(fine, 0.6 * coarse)
        << "the difference at 0.4 s: " << coarse << " with h = 2 ms, " << fine
        << " with h = 1 ms; it must shrink with the step at the lower order ("
        << std::min(GetParam().reference.order, GetParam().other.order) << ")";
}

}  // namespace protoplan::testing

/// Instantiates DynamicsConformance for one provider (or several: more DynamicsUnderTest values).
#define PROTOPLAN_DYNAMICS_CONFORMANCE(Name, ...)                                       \
    namespace protoplan::testing {                                                      \
    INSTANTIATE_TEST_SUITE_P(Name, DynamicsConformance, ::testing::Values(__VA_ARGS__), \
                             PROTOPLAN_CONFORMANCE_TEST_NAME);                          \
    }

/// Instantiates DynamicsAgreement for two providers simulating the same free rigid body.
#define PROTOPLAN_DYNAMICS_AGREEMENT(Name, first_under_test, second_under_test)                    \
    namespace protoplan::testing {                                                                 \
    INSTANTIATE_TEST_SUITE_P(Name, DynamicsAgreement,                                              \
                             ::testing::Values(DynamicsPair{first_under_test, second_under_test}), \
                             [](const auto& info) {                                                \
                                 return ::protoplan::testing::testNameFor(                         \
                                     info.param.reference.name + " vs " + info.param.other.name);  \
                             });                                                                   \
    }
