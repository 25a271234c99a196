#include "joint_limits.h"
#include "point_constraints.h"
#include "sim_harness.h"

#include <gtest/gtest.h>

#include <cmath>

namespace {

using namespace protoplan;
using plugins::constraints_standard::JointLimits;
using plugins::constraints_standard::Joints;
using plugins::constraints_standard::PointDistance;
using plugins::constraints_standard::PointSpec;
using protoplan::testing::at;
using tests::Harness;
using tests::makeJoint;

TEST(PointSystem, ReadBackOfRigidPointsIsExact) {
    Harness h;
    sdk::Pose p = at(0.3, -0.2, 0.1, 0.7);
    p.orientation = sdk::Quat(Eigen::AngleAxisd(0.9, sdk::Vec3(1, 2, 3).normalized()));
    const int b = h.addRobot("b", sdk::makeBox({0.2, 0.1, 0.05}), p);
    h.finish(false);
    h.points->addPoint({b, sdk::Vec3(0.05, 0.02, 0.01)});
    EXPECT_EQ(h.points->size(), 5u);
    EXPECT_EQ(h.points->structureConstraintCount(), 6u + 4u);
    h.points->placeFromBodies(h.state);
    EXPECT_LT(h.points->structureResidual(), 1e-14);
    const sdk::Pose before = h.state.bodies[b].pose;
    h.previous = h.state;
    h.points->updateBodies(h.state, h.previous, 0.01);
    EXPECT_LT((h.state.bodies[b].pose.position - before.position).norm(), 1e-14);
    EXPECT_LT(sdk::angleBetween(h.state.bodies[b].pose.orientation, before.orientation), 1e-7);
    EXPECT_LT(h.state.bodies[b].linearVelocity.norm(), 1e-10);
    // Moving every point rigidly moves the body the same way, and the move becomes velocity.
    const sdk::Vec3 shift(0.001, 0, 0);
    for (std::size_t i = 0; i < h.points->size(); ++i) h.points->position(int(i)) += shift;
    h.points->updateBodies(h.state, h.previous, 0.01);
    EXPECT_LT((h.state.bodies[b].pose.position - before.position - shift).norm(), 1e-14);
    EXPECT_NEAR(h.state.bodies[b].linearVelocity.x(), 0.1, 1e-9);
}

// A link hinged to the world about z, pushed along and across its axis and twisted about
// axes other than the hinge: after 10,000 steps the hinge axis and centre have not moved.
TEST(Joints, RevoluteKeepsItsAxisUnderForcing) {
    Harness h;
    const int link = h.addRobot("link", sdk::makeBox({0.2, 0.04, 0.04}), at(0.1));
    h.model.joints.push_back(makeJoint(sdk::JointType::Revolute, -1, link, {0, 0, 0}, {0, 0, 1}, h.model));
    h.hard.push_back(std::make_unique<Joints>(h.model, 0.0));
    h.hard.push_back(std::make_unique<JointLimits>(h.model));
    h.dynamicsOptions.angularDamping = 1.0;
    h.extraForces = [&](const sdk::RunState&, std::span<sdk::Wrench> w) {
        // The link weighs 0.32 g (unit density): forces of a few times its weight, off-axis
        // torques ten times the one about the hinge.
        w[link].force += sdk::Vec3(3e-3, 2e-3, 5e-3);
        w[link].torque += sdk::Vec3(2e-5, 1e-5, 1e-5);
    };
    h.finish(false);
    double worstAxis = 0, worstCentre = 0, turned = 0;
    for (int i = 0; i < 10000; ++i) {
        const auto r = h.step();
        ASSERT_EQ(r.status, sdk::SolverStatus::Converged) << "step " << i << " residual " << r.residual;
        const sdk::Pose& p = h.state.bodies[link].pose;
        // The body's z axis is the hinge axis; the mesh origin is 0.1 m from the hinge.
        worstAxis = std::max(worstAxis, sdk::angleBetween(sdk::Quat::FromTwoVectors(sdk::Vec3::UnitZ(), p.orientation * sdk::Vec3::UnitZ()),
                                                          sdk::Quat::Identity()));
        worstCentre = std::max(worstCentre, p.transformPoint(sdk::Vec3(-0.1, 0, 0)).norm());
        const sdk::Vec3 x = p.orientation * sdk::Vec3::UnitX();
        turned = std::max(turned, std::abs(std::atan2(x.y(), x.x())));
    }
    // Converged to 1e-10 m of summed point error over 10 mm between the axis points.
    EXPECT_LT(worstAxis, 1e-6);
    EXPECT_LT(worstCentre, 1e-6);
    EXPECT_GT(turned, 0.5);  // it did turn about the hinge
}

TEST(Joints, AngleLimitsHoldUnderTorque) {
    Harness h;
    const int link = h.addRobot("link", sdk::makeBox({0.2, 0.04, 0.04}), at(0.1));
    sdk::Joint j = makeJoint(sdk::JointType::Revolute, -1, link, {0, 0, 0}, {0, 0, 1}, h.model);
    j.limited = true;
    j.lower = -0.3;
    j.upper = 0.4;
    h.model.joints.push_back(j);
    h.hard.push_back(std::make_unique<Joints>(h.model, 0.0));
    h.hard.push_back(std::make_unique<JointLimits>(h.model));
    double sign = 1;
    h.extraForces = [&](const sdk::RunState&, std::span<sdk::Wrench> w) { w[link].torque += sdk::Vec3(0, 0, 0.05 * sign); };
    h.finish(false);
    auto yaw = [&] {
        const sdk::Vec3 x = h.state.bodies[link].pose.orientation * sdk::Vec3::UnitX();
        return std::atan2(x.y(), x.x());
    };
    double lo = 0, hi = 0;
    for (int i = 0; i < 3000; ++i) {
        if (i == 1500) sign = -1;
        ASSERT_EQ(h.step().status, sdk::SolverStatus::Converged);
        lo = std::min(lo, yaw());
        hi = std::max(hi, yaw());
    }
    EXPECT_NEAR(hi, 0.4, 1e-6);  // reached the upper limit and held it
    EXPECT_NEAR(lo, -0.3, 1e-6);
    EXPECT_LE(hi, 0.4 + 1e-7);
    EXPECT_GE(lo, -0.3 - 1e-7);
}

// A slider on a prismatic joint along (1, 1, 0)/sqrt2 pushed along, across and about its axis:
// it stays on the axis without turning and stops at its limits.
TEST(Joints, PrismaticSlidesOnItsAxisWithinItsLimits) {
    Harness h;
    const sdk::Vec3 axis = sdk::Vec3(1, 1, 0).normalized();
    const int link = h.addRobot("slider", sdk::makeBox({0.1, 0.04, 0.04}), at(0.2, 0.1, 0.3));
    sdk::Joint j = makeJoint(sdk::JointType::Prismatic, -1, link, {0.2, 0.1, 0.3}, axis, h.model);
    j.limited = true;
    j.initialPosition = 0.05;  // the study's coordinates: it starts 5 cm along
    j.lower = -0.05;
    j.upper = 0.15;
    h.model.joints.push_back(j);
    h.hard.push_back(std::make_unique<Joints>(h.model, 0.0));
    h.hard.push_back(std::make_unique<JointLimits>(h.model));
    h.dynamicsOptions.linearDamping = 2.0;
    h.dynamicsOptions.angularDamping = 2.0;
    double sign = 1;
    h.extraForces = [&](const sdk::RunState&, std::span<sdk::Wrench> w) {
        // Along the axis, across it (z and in-plane), and a torque about it and across it.
        w[link].force += 0.3 * sign * axis + sdk::Vec3(0.2, -0.2, 0.3);
        w[link].torque += sdk::Vec3(1e-3, -1e-3, 2e-3);
    };
    h.finish(false);
    const sdk::Quat q0 = h.state.bodies[link].pose.orientation;
    double lo = 1, hi = -1, worstOff = 0, worstTurn = 0;
    for (int i = 0; i < 4000; ++i) {
        if (i == 2000) sign = -1;
        ASSERT_EQ(h.step().status, sdk::SolverStatus::Converged) << "step " << i;
        const sdk::Pose& p = h.state.bodies[link].pose;
        const sdk::Vec3 d = p.position - sdk::Vec3(0.2, 0.1, 0.3);
        worstOff = std::max(worstOff, (d - axis * axis.dot(d)).norm());
        worstTurn = std::max(worstTurn, sdk::angleBetween(p.orientation, q0));
        const double q = h.model.jointPosition(h.model.joints[0], h.state.poses());
        EXPECT_NEAR(q, 0.05 + axis.dot(d), 1e-9);  // the read-back is the slide along the axis
        lo = std::min(lo, q);
        hi = std::max(hi, q);
    }
    EXPECT_LT(worstOff, 1e-6);
    EXPECT_LT(worstTurn, 1e-6);
    EXPECT_NEAR(hi, 0.15, 1e-6);  // pushed to each limit and held there
    EXPECT_NEAR(lo, -0.05, 1e-6);
}

// A revolute joint that starts at 2.5 rad with limits [2.0, 3.0]: the limits are in the joint's
// own coordinates, and the near-pi limit is reached without wrapping through -pi.
TEST(Joints, LimitsAreInTheJointsCoordinatesFromItsInitialPosition) {
    Harness h;
    const int link = h.addRobot("link", sdk::makeBox({0.2, 0.02, 0.02}), at(0.1, 0, 0));
    sdk::Joint j = makeJoint(sdk::JointType::Revolute, -1, link, {0, 0, 0}, {0, 0, 1}, h.model);
    j.limited = true;
    j.initialPosition = 2.5;
    j.lower = 2.0;
    j.upper = 3.0;
    h.model.joints.push_back(j);
    h.hard.push_back(std::make_unique<Joints>(h.model, 0.0));
    h.hard.push_back(std::make_unique<JointLimits>(h.model));
    double sign = 1;
    h.extraForces = [&](const sdk::RunState&, std::span<sdk::Wrench> w) { w[link].torque += sdk::Vec3(0, 0, 2e-4 * sign); };
    h.finish(false);
    double lo = 10, hi = -10;
    for (int i = 0; i < 3000; ++i) {
        if (i == 1500) sign = -1;
        ASSERT_EQ(h.step().status, sdk::SolverStatus::Converged);
        const double q = h.model.jointPosition(h.model.joints[0], h.state.poses());
        lo = std::min(lo, q);
        hi = std::max(hi, q);
    }
    EXPECT_NEAR(hi, 3.0, 1e-6);
    EXPECT_NEAR(lo, 2.0, 1e-6);
}

// The equilibrium of n uniform links (mass m, length L) hanging between two pins a span D
// apart: the horizontal tension H is constant and the angle of link i obeys
// tan(phi_i) = m g (n/2 - i - 1/2) / H, with H set by sum L cos(phi_i) = D.
std::vector<sdk::Vec3> discreteCatenary(int n, double L, double D, double mg) {
    auto span = [&](double H) {
        double s = 0;
        for (int i = 0; i < n; ++i) s += L * std::cos(std::atan(mg * (n / 2.0 - i - 0.5) / H));
        return s;
    };
    double lo = 1e-9, hi = 1e9;
    for (int k = 0; k < 200; ++k) {
        const double mid = std::sqrt(lo * hi);
        (span(mid) < D ? lo : hi) = mid;
    }
    std::vector<sdk::Vec3> joints{sdk::Vec3::Zero()};
    for (int i = 0; i < n; ++i) {
        const double phi = std::atan(mg * (n / 2.0 - i - 0.5) / lo);
        joints.push_back(joints.back() + L * sdk::Vec3(std::cos(phi), 0, -std::sin(phi)));
    }
    return joints;
}

TEST(Joints, HangingChainSettlesToItsAnalyticShape) {
    const int n = 8;
    const double L = 0.1, D = 0.6, w = 0.01;
    Harness h;
    // Start as a V whose ends are D apart, every link of length L.
    const double c = (D / 2) / (n / 2 * L), s = std::sqrt(1 - c * c);
    std::vector<sdk::Vec3> ends{sdk::Vec3::Zero()};
    for (int i = 0; i < n; ++i) ends.push_back(ends.back() + L * sdk::Vec3(c, 0, i < n / 2 ? -s : s));
    for (int i = 0; i < n; ++i) {
        const sdk::Vec3 d = (ends[i + 1] - ends[i]).normalized();
        sdk::Pose p;
        p.position = 0.5 * (ends[i] + ends[i + 1]);
        p.orientation = sdk::Quat::FromTwoVectors(sdk::Vec3::UnitX(), d);
        h.addRobot("l" + std::to_string(i), sdk::makeBox({L, w, w}), p);
    }
    h.model.joints.push_back(makeJoint(sdk::JointType::Ball, -1, 0, ends[0], sdk::Vec3::UnitZ(), h.model));
    for (int i = 1; i < n; ++i)
        h.model.joints.push_back(makeJoint(sdk::JointType::Ball, i - 1, i, ends[i], sdk::Vec3::UnitZ(), h.model));
    h.model.joints.push_back(makeJoint(sdk::JointType::Ball, -1, n - 1, ends[n], sdk::Vec3::UnitZ(), h.model));
    h.hard.push_back(std::make_unique<Joints>(h.model, 0.0));
    h.hard.push_back(std::make_unique<JointLimits>(h.model));
    h.dynamicsOptions.gravity = {0, 0, -9.81};
    h.dynamicsOptions.linearDamping = 4.0;
    h.dynamicsOptions.angularDamping = 4.0;
    h.solverOptions = {50, 400, 1e-8};
    h.finish(false);
    for (int i = 0; i < 4000; ++i) ASSERT_EQ(h.step().status, sdk::SolverStatus::Converged) << "step " << i;
    const double mg = h.model.bodies[0].mass * 9.81;
    const auto expected = discreteCatenary(n, L, D, mg);
    double worst = 0, speed = 0;
    for (int i = 0; i < n; ++i) {
        const sdk::Vec3 left = h.state.bodies[i].pose.transformPoint(sdk::Vec3(-L / 2, 0, 0));
        worst = std::max(worst, (left - expected[i]).norm());
        speed = std::max(speed, h.state.bodies[i].linearVelocity.norm());
    }
    EXPECT_LT(speed, 5e-4);  // settled: under a micrometre per step
    // Joint positions within 0.5 mm: what is left of the settling and the box links' width
    // (the analytic chain has no thickness).
    EXPECT_LT(worst, 5e-4);
    EXPECT_LT(expected[n / 2].z(), -0.2);  // it really sags: the middle joint is about 0.26 m down
}

TEST(PointConstraints, ConsistentOverconstrainedConvergesInconsistentHitsTheCap) {
    Harness h;
    const int b = h.addRobot("b", sdk::makeBox({0.1, 0.1, 0.1}), at(0));
    // Three redundant but consistent distances from the world to one body point.
    for (const sdk::Vec3& w : {sdk::Vec3(1, 0, 0), sdk::Vec3(0, 1, 0), sdk::Vec3(0, 0, 1)})
        h.hard.push_back(std::make_unique<PointDistance>(PointSpec{-1, w}, PointSpec{b, sdk::Vec3::Zero()}, 1.0));
    h.finish(false);
    h.state.bodies[b].pose.position = {0.01, -0.02, 0.005};  // off the consistent solution
    auto r = h.step();
    EXPECT_EQ(r.status, sdk::SolverStatus::Converged);
    EXPECT_LE(r.residual, 1e-10);
    EXPECT_LT(h.state.bodies[b].pose.position.norm(), 1e-8);

    Harness bad;
    const int c = bad.addRobot("c", sdk::makeBox({0.1, 0.1, 0.1}), at(0));
    bad.solverOptions.maxIterations = 20;
    // Two world points 3 m apart, a body point 1 m from each: impossible.
    bad.hard.push_back(std::make_unique<PointDistance>(PointSpec{-1, sdk::Vec3(-1.5, 0, 0)}, PointSpec{c, sdk::Vec3::Zero()}, 1.0));
    bad.hard.push_back(std::make_unique<PointDistance>(PointSpec{-1, sdk::Vec3(1.5, 0, 0)}, PointSpec{c, sdk::Vec3::Zero()}, 1.0));
    bad.finish(false);
    r = bad.step();
    EXPECT_EQ(r.status, sdk::SolverStatus::IterationCap);
    EXPECT_EQ(r.iterations, 20);
    EXPECT_GT(r.residual, 0.9);  // at least 1 m of error is left between the two
}

TEST(PointConstraints, PlanarAngle) {
    using plugins::constraints_standard::planarAngle;
    EXPECT_NEAR(planarAngle({1, 0, 0}, {0, 1, 0}, {0, 0, 1}), M_PI / 2, 1e-15);
    EXPECT_NEAR(planarAngle({1, 0, 5}, {0, -1, -3}, {0, 0, 1}), -M_PI / 2, 1e-15);  // projections only
    EXPECT_EQ(planarAngle({0, 0, 1}, {1, 0, 0}, {0, 0, 1}), 0.0);
}

}  // namespace
