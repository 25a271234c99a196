#include "rigid_dynamics.h"
#include "protoplan/testing/scene_builders.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

namespace {

using namespace protoplan;
using plugins::dynamics_rigid::RigidDynamics;
using plugins::dynamics_rigid::RigidOptions;

class LambdaField final : public sdk::ForceField {
public:
    explicit LambdaField(std::function<sdk::Wrench(const sdk::BodyState&)> f) : f_(std::move(f)) {}
    void evaluate(const sdk::RunState& s, std::span<sdk::Wrench> w) const override { w[0] += f_(s.bodies[0]); }

private:
    std::function<sdk::Wrench(const sdk::BodyState&)> f_;
};

struct OneBody {
    sdk::SceneModel model;
    sdk::RunState state;
    explicit OneBody(const sdk::Mesh& mesh, const sdk::Pose& start = {}) {
        model.bodies.push_back(protoplan::testing::makeTestBody("b", mesh, start, true));
        model.bodies[0].robot = 0;
        sdk::Robot r;
        r.name = "b";
        r.type = "rigid";
        r.bodies = {0};
        r.referenceBody = 0;
        r.start = start;
        model.robots.push_back(r);
        state.bodies.resize(1);
        state.robots.resize(1);
    }
    const sdk::Body& body() const { return model.bodies[0]; }
};

void integrate(RigidDynamics& d, sdk::RunState& s, const sdk::ForceField& f, double h, int n) {
    for (int i = 0; i < n; ++i) d.step(s, f, h);
}

TEST(RigidDynamics, ConstantForceIsIntegratedExactly) {
    OneBody w(sdk::makeBox({0.1, 0.2, 0.3}));
    RigidDynamics d(w.model, {});
    d.initialize(w.state);
    const sdk::Vec3 f(2.0, -1.0, 0.5);
    LambdaField field([&](const sdk::BodyState&) { return sdk::Wrench{f, sdk::Vec3::Zero()}; });
    integrate(d, w.state, field, 0.01, 100);
    const sdk::Vec3 a = f / w.body().mass;
    // The midpoint method is exact for constant acceleration: x = a t^2 / 2, v = a t.
    EXPECT_TRUE(w.state.bodies[0].pose.position.isApprox(0.5 * a, 1e-12));
    EXPECT_TRUE(w.state.bodies[0].linearVelocity.isApprox(a, 1e-12));
    EXPECT_NEAR(w.state.bodies[0].angularVelocity.norm(), 0.0, 1e-15);
}

TEST(RigidDynamics, GravityFreeFallFromAnOffsetCentreOfMass) {
    sdk::Pose shift;
    shift.position = {0.4, 0, 0};
    OneBody w(sdk::transformed(sdk::makeBox({0.1, 0.1, 0.1}), shift));  // COM away from the mesh origin
    RigidOptions o;
    o.gravity = {0, 0, -9.81};
    RigidDynamics d(w.model, o);
    d.initialize(w.state);
    LambdaField none([](const sdk::BodyState&) { return sdk::Wrench{}; });
    integrate(d, w.state, none, 0.001, 500);
    EXPECT_NEAR(w.state.bodies[0].pose.position.z(), -0.5 * 9.81 * 0.25, 1e-12);
    EXPECT_NEAR(w.state.bodies[0].pose.position.x(), 0.0, 1e-15);
    EXPECT_NEAR(sdk::angleBetween(w.state.bodies[0].pose.orientation, sdk::Quat::Identity()), 0.0, 1e-12);
}

TEST(RigidDynamics, SpinAboutAPrincipalAxisIsUniform) {
    OneBody w(sdk::makeBox({0.1, 0.2, 0.3}));
    RigidDynamics d(w.model, {});
    d.initialize(w.state);
    w.state.bodies[0].angularVelocity = {0, 0, 3.0};
    LambdaField none([](const sdk::BodyState&) { return sdk::Wrench{}; });
    integrate(d, w.state, none, 0.001, 1000);
    EXPECT_NEAR(w.state.bodies[0].angularVelocity.z(), 3.0, 1e-12);
    const Eigen::AngleAxisd aa(w.state.bodies[0].pose.orientation);
    EXPECT_NEAR(aa.angle(), 3.0, 1e-9);
}

double oscillatorError(double h) {
    OneBody w(sdk::makeBox({0.1, 0.1, 0.1}));
    RigidDynamics d(w.model, {});
    d.initialize(w.state);
    w.state.bodies[0].pose.position = {0.1, 0, 0};
    const double k = 4.0 * w.body().mass;  // omega = 2 rad/s
    LambdaField spring([&](const sdk::BodyState& s) { return sdk::Wrench{-k * s.pose.position, sdk::Vec3::Zero()}; });
    integrate(d, w.state, spring, h, int(std::lround(1.0 / h)));
    return std::abs(w.state.bodies[0].pose.position.x() - 0.1 * std::cos(2.0));
}

TEST(RigidDynamics, MidpointIsSecondOrderOnAnOscillator) {
    const double e1 = oscillatorError(0.01), e2 = oscillatorError(0.005);
    EXPECT_LT(e1, 1e-4);
    EXPECT_NEAR(e1 / e2, 4.0, 0.5);  // halving h quarters the error
}

double tumblingEnergyDrift(double h) {
    OneBody w(sdk::makeBox({0.1, 0.3, 0.6}));
    RigidDynamics d(w.model, {});
    d.initialize(w.state);
    w.state.bodies[0].angularVelocity = {0.3, 2.0, 0.2};  // near the unstable middle axis
    auto energy = [&] {
        const sdk::Mat3 r = w.state.bodies[0].pose.orientation.toRotationMatrix();
        const sdk::Vec3& om = w.state.bodies[0].angularVelocity;
        return 0.5 * om.dot(r * w.body().inertia * r.transpose() * om);
    };
    const double e0 = energy();
    LambdaField none([](const sdk::BodyState&) { return sdk::Wrench{}; });
    integrate(d, w.state, none, h, int(std::lround(2.0 / h)));
    return std::abs(energy() - e0) / e0;
}

TEST(RigidDynamics, TorqueFreeTumblingEnergyErrorIsSecondOrder) {
    const double e1 = tumblingEnergyDrift(0.002), e2 = tumblingEnergyDrift(0.001);
    EXPECT_LT(e1, 1e-3);
    EXPECT_GT(e1 / e2, 3.0);
    EXPECT_LT(e1 / e2, 5.0);
}

TEST(RigidDynamics, SpeedCapAndDamping) {
    OneBody w(sdk::makeBox({0.1, 0.1, 0.1}));
    RigidOptions o;
    o.maxSpeed = 0.2;
    RigidDynamics capped(w.model, o);
    capped.initialize(w.state);
    LambdaField push([&](const sdk::BodyState&) { return sdk::Wrench{sdk::Vec3(100, 0, 0), sdk::Vec3::Zero()}; });
    integrate(capped, w.state, push, 0.01, 50);
    EXPECT_LE(w.state.bodies[0].linearVelocity.norm(), 0.2 + 1e-12);

    OneBody v(sdk::makeBox({0.1, 0.1, 0.1}));
    RigidOptions od;
    od.linearDamping = 2.0;
    RigidDynamics damped(v.model, od);
    damped.initialize(v.state);
    v.state.bodies[0].linearVelocity = {1, 0, 0};
    LambdaField none([](const sdk::BodyState&) { return sdk::Wrench{}; });
    integrate(damped, v.state, none, 0.001, 1000);
    // v = e^{-2 t}; the midpoint method's local error is O(h^3): 1e-6 over 1000 steps is ample.
    EXPECT_NEAR(v.state.bodies[0].linearVelocity.x(), std::exp(-2.0), 1e-6);
}

}  // namespace
