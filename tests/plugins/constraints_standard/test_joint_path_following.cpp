// joint_path_following: its law (docs: a* = sat(k e + d (s v t - q'), a_max)) on a two-dof path,
// and the torques it gives a planar two-link arm in reduced coordinates against the arm's
// analytic joint-space mass matrix (M11 = I1 + I2 + m1 c1^2 + m2 (l1^2 + c2^2 + 2 l1 c2 cos q2),
// M12 = I2 + m2 (c2^2 + l1 c2 cos q2), M22 = I2 + m2 c2^2 for links of mass m, centre of mass c
// from their joint and inertia I about it): tau = M a*, as moment pairs about the hinges.
#include "joint_path_following.h"

#include "protoplan/testing/null_world.h"
#include "protoplan/testing/scene_builders.h"

#include <gtest/gtest.h>

#include <cmath>

namespace {

using namespace protoplan;
using plugins::constraints_standard::JointPathFollowing;
using plugins::constraints_standard::JointPathFollowingOptions;

constexpr double kL1 = 0.4, kL2 = 0.3, kW = 0.04;

// Two boxes on hinges about z (the upper arm from the base's origin, the forearm from its end),
// at unit density; reduced coordinates, q = (q1, q2) in RobotState::q entries 1 and 2.
sdk::SceneModel twoLinks(double q1, double q2, double speedLimit = 0) {
    using protoplan::testing::at;
    sdk::SceneModel m;
    m.bodies.push_back(protoplan::testing::makeTestBody("base", sdk::makeBox({0.1, 0.1, 0.1}), at(0), true));
    m.bodies.push_back(protoplan::testing::makeTestBody("upper", sdk::transformed(sdk::makeBox({kL1, kW, kW}), at(kL1 / 2)), at(0, 0, 0, q1), true));
    const sdk::Pose elbow = at(0, 0, 0, q1) * at(kL1);
    m.bodies.push_back(protoplan::testing::makeTestBody("fore", sdk::transformed(sdk::makeBox({kL2, kW, kW}), at(kL2 / 2)), elbow * at(0, 0, 0, q2), true));
    for (auto& b : m.bodies) b.robot = 0;
    sdk::Joint base, j1, j2;
    base.type = sdk::JointType::Fixed;
    base.child = 0;
    j1.name = "shoulder", j2.name = "elbow";
    j1.type = j2.type = sdk::JointType::Revolute;
    j1.parent = 0, j1.child = 1, j1.initialPosition = q1;
    j2.parent = 1, j2.child = 2, j2.initialPosition = q2, j2.origin.position = {kL1, 0, 0};
    j1.limited = j2.limited = true;
    j1.lower = j2.lower = -3;
    j1.upper = j2.upper = 3;
    j1.maxVelocity = speedLimit;
    m.joints = {base, j1, j2};
    sdk::Robot r;
    r.name = "arm";
    r.type = "arm";
    r.properties.reducedCoordinates = true;
    r.bodies = {0, 1, 2};
    r.joints = {0, 1, 2};
    r.referenceBody = 2;
    m.robots.push_back(r);
    return m;
}

JointPathFollowingOptions options() {
    JointPathFollowingOptions o;
    o.robot = 0;
    o.speed = 0.8;
    o.stiffness = 400;
    o.damping = 40;
    o.maxAcceleration = 1e6;  // no saturation unless a test asks for it
    o.threshold = 0.05;
    return o;
}

Eigen::VectorXd v2(double a, double b) { return Eigen::Vector2d(a, b); }

TEST(JointPathFollowing, OnThePathAtRestItPushesAlongAtTheSpeedOfTheFastestJoint) {
    const auto m = twoLinks(0, 0);
    JointPathFollowing f(m, 1.0, options());
    // Path (0, 0) -> (1, 0.5): tangent (2, 1)/sqrt 5, the shoulder the fastest: v t = (0.8, 0.4).
    const std::vector<Eigen::VectorXd> path = {v2(0, 0), v2(1, 0.5)};
    const Eigen::VectorXd a = f.accelerations(path, 1, v2(0.2, 0.1), v2(0, 0));
    EXPECT_NEAR(a[0], 40 * 0.8, 1e-9);
    EXPECT_NEAR(a[1], 40 * 0.4, 1e-9);
    // Moving at that rate: nothing more to do.
    const Eigen::VectorXd b = f.accelerations(path, 1, v2(0.2, 0.1), v2(0.8, 0.4));
    EXPECT_NEAR(b.norm(), 0.0, 1e-9);
}

TEST(JointPathFollowing, BeyondTheThresholdItPullsBackAndNoLongerPushesOn) {
    const auto m = twoLinks(0, 0);
    JointPathFollowing f(m, 1.0, options());
    const std::vector<Eigen::VectorXd> path = {v2(0, 0), v2(1, 0)};
    // 0.1 rad off the path (twice the threshold) at rest: pulled straight back, k e.
    const Eigen::VectorXd a = f.accelerations(path, 1, v2(0.5, 0.1), v2(0, 0));
    EXPECT_NEAR(a[0], 0.0, 1e-9);
    EXPECT_NEAR(a[1], -400 * 0.1, 1e-9);
    // Half the threshold off: pushed on at half the speed.
    const Eigen::VectorXd b = f.accelerations(path, 1, v2(0.5, 0.025), v2(0, 0));
    EXPECT_NEAR(b[0], 40 * 0.8 * 0.5, 1e-9);
    EXPECT_NEAR(b[1], -400 * 0.025, 1e-9);
}

TEST(JointPathFollowing, AtTheEndItServosOntoTheLastConfigurationAndSlowsBeforeIt) {
    const auto m = twoLinks(0, 0);
    auto o = options();
    o.maxAcceleration = 2;
    JointPathFollowing f(m, 1.0, o);
    const std::vector<Eigen::VectorXd> path = {v2(0, 0), v2(1, 0)};
    // Past the end: a critically damped servo onto it, saturated at a_max with its direction kept.
    const Eigen::VectorXd a = f.accelerations(path, 1, v2(1.001, 0), v2(0.01, 0));
    EXPECT_NEAR(a[0], std::max(-2.0, 400 * -0.001 - 40 * 0.01), 1e-9);
    // 0.01 rad before the end the path speed is at most sqrt(a_max * 0.01) = 0.141 rad/s.
    const Eigen::VectorXd b = f.accelerations(path, 1, v2(0.99, 0), v2(0.141421356237, 0));
    EXPECT_NEAR(b[0], 0.0, 1e-6);
}

TEST(JointPathFollowing, AJointsVelocityLimitCapsThePathSpeed) {
    const auto m = twoLinks(0, 0, 0.25);  // the shoulder at most 0.25 rad/s
    JointPathFollowing f(m, 1.0, options());
    const std::vector<Eigen::VectorXd> path = {v2(0, 0), v2(1, 0.5)};
    const Eigen::VectorXd a = f.accelerations(path, 1, v2(0.2, 0.1), v2(0, 0));
    EXPECT_NEAR(a[0], 40 * 0.25, 1e-9);
    EXPECT_NEAR(a[1], 40 * 0.125, 1e-9);
}

TEST(JointPathFollowing, TorquesAreTheArmsMassMatrixTimesTheAccelerations) {
    const double q1 = 0.3, q2 = 1.1;
    const auto m = twoLinks(q1, q2);
    JointPathFollowing f(m, 1.0, options());
    sdk::RunState s;
    s.bodies.resize(m.bodies.size());
    for (std::size_t i = 0; i < m.bodies.size(); ++i) s.bodies[i].pose = m.bodies[i].initialPose;
    s.robots.resize(1);
    s.robots[0].q = {0, 0, 0};  // at the initial positions
    s.robots[0].qd = {0, 0.1, -0.2};
    s.robots[0].guide.milestones = {sdk::Vec3::Zero(), sdk::Vec3::Zero()};
    s.robots[0].guide.configurations = {{0, q1, q2}, {0, q1 + 1, q2 - 0.6}};
    s.robots[0].milestone = 1;
    protoplan::testing::NullCollisionWorld world(m);
    std::vector<sdk::Wrench> w(m.bodies.size());
    f.addForces({m, s, world}, w);
    const Eigen::VectorXd a = f.accelerations({v2(q1, q2), v2(q1 + 1, q2 - 0.6)}, 1, v2(q1, q2), v2(0.1, -0.2));
    const double m1 = kL1 * kW * kW, m2 = kL2 * kW * kW, c1 = kL1 / 2, c2 = kL2 / 2;
    const double I1 = m1 * (kL1 * kL1 + kW * kW) / 12, I2 = m2 * (kL2 * kL2 + kW * kW) / 12;
    const double M11 = I1 + I2 + m1 * c1 * c1 + m2 * (kL1 * kL1 + c2 * c2 + 2 * kL1 * c2 * std::cos(q2));
    const double M12 = I2 + m2 * (c2 * c2 + kL1 * c2 * std::cos(q2)), M22 = I2 + m2 * c2 * c2;
    const double tau1 = M11 * a[0] + M12 * a[1], tau2 = M12 * a[0] + M22 * a[1];
    const double scale = std::abs(tau1) + std::abs(tau2);
    // The forearm takes +tau2 about z; the upper arm +tau1 from the shoulder, -tau2 from the
    // elbow; the base -tau1; no forces (pure moment pairs).
    EXPECT_NEAR(w[2].torque.z(), tau2, 1e-12 * scale);
    EXPECT_NEAR(w[1].torque.z(), tau1 - tau2, 1e-12 * scale);
    EXPECT_NEAR(w[0].torque.z(), -tau1, 1e-12 * scale);
    for (const auto& x : w) {
        EXPECT_EQ(x.force.norm(), 0.0);
        EXPECT_NEAR(x.torque.head<2>().norm(), 0.0, 1e-15);
    }
}

}  // namespace
