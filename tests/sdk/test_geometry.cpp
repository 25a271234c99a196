#include "protoplan/geometry.h"
#include "protoplan/mesh.h"
#include "protoplan/rng.h"
#include "protoplan/scene_model.h"

#include <gtest/gtest.h>

#include <cmath>

namespace {

using namespace protoplan::sdk;

Pose poseAt(double x, double yaw = 0) {
    Pose p;
    p.position = {x, 0, 0};
    p.orientation = Quat(Eigen::AngleAxisd(yaw, Vec3::UnitZ()));
    return p;
}

TEST(Geometry, InterpolateIsLerpAndSlerp) {
    const Pose m = interpolate(poseAt(0, 0), poseAt(2, M_PI / 2), 0.5);
    EXPECT_NEAR(m.position.x(), 1.0, 1e-15);
    EXPECT_NEAR(angleBetween(m.orientation, Quat(Eigen::AngleAxisd(M_PI / 4, Vec3::UnitZ()))), 0.0, 1e-7);
}

TEST(Geometry, PoseCompositionAndInverse) {
    Pose a = poseAt(1, 0.3), b = poseAt(-2, 1.1);
    b.position.y() = 0.5;
    const Vec3 p(0.3, -0.7, 2.0);
    EXPECT_TRUE((a * b).transformPoint(p).isApprox(a.transformPoint(b.transformPoint(p)), 1e-12));
    EXPECT_TRUE((a.inverse() * a).position.isZero(1e-12));
    EXPECT_TRUE(a.inverseTransformPoint(a.transformPoint(p)).isApprox(p, 1e-12));
}

TEST(Geometry, TransformedBoxOfABoxIsExact) {
    const Vec3 e(1, 2, 3);
    Pose p;
    p.position = {0.5, -1, 2};
    p.orientation = Quat(Eigen::AngleAxisd(0.9, Vec3(1, 1, 0).normalized()));
    const Aabb a = bounds(makeBox(e)).transformed(p);
    const Aabb b = worldBounds(makeBox(e), p);
    EXPECT_TRUE(a.min.isApprox(b.min, 1e-12));
    EXPECT_TRUE(a.max.isApprox(b.max, 1e-12));
}

TEST(Geometry, AabbDistance) {
    const Aabb a{Vec3(0, 0, 0), Vec3(1, 1, 1)};
    EXPECT_EQ(a.distance({Vec3(0.5, 0.5, 0.5), Vec3(2, 2, 2)}), 0.0);
    EXPECT_NEAR(a.distance({Vec3(4, 5, 1), Vec3(6, 6, 2)}), 5.0, 1e-15);  // gap (3, 4, 0)
}

TEST(MotionScript, KeyframesHoldInterpolateAndLoop) {
    MotionScript m;
    m.type = MotionScript::Type::Keyframes;
    m.keyframes = {{1.0, poseAt(0)}, {3.0, poseAt(4, M_PI / 2)}};
    const Pose init = poseAt(-9);
    EXPECT_EQ(m.sample(init, 0.0).position.x(), 0.0);   // before the first: first holds
    EXPECT_NEAR(m.sample(init, 2.0).position.x(), 2.0, 1e-15);
    EXPECT_NEAR(m.sample(init, 5.0).position.x(), 4.0, 1e-15);  // after the last: last holds
    m.interpolation = MotionScript::Interpolation::Step;
    EXPECT_EQ(m.sample(init, 2.9).position.x(), 0.0);
    m.interpolation = MotionScript::Interpolation::Smooth;
    EXPECT_NEAR(m.sample(init, 1.5).position.x(), 4 * 0.15625, 1e-12);  // smoothstep(1/4)
    m.interpolation = MotionScript::Interpolation::Linear;
    m.loop = true;
    EXPECT_NEAR(m.sample(init, 5.0).position.x(), m.sample(init, 2.0).position.x(), 1e-12);  // period 3 s
}

TEST(MotionScript, ConstantVelocityAndPeriod) {
    MotionScript m;
    m.type = MotionScript::Type::Velocity;
    m.linearVelocity = {0.5, 0, 0};
    m.angularVelocity = {0, 0, 0.2};
    const Pose init = poseAt(1);
    const Pose p = m.sample(init, 2.0);
    EXPECT_NEAR(p.position.x(), 2.0, 1e-15);
    EXPECT_NEAR(angleBetween(p.orientation, init.orientation), 0.4, 1e-12);
    m.loop = true;
    m.period = 1.5;
    EXPECT_NEAR(m.sample(init, 2.0).position.x(), 1.25, 1e-12);
    MotionScript s;
    EXPECT_TRUE(s.isStatic());
    EXPECT_EQ(s.sample(init, 7).position, init.position);
}

TEST(Rng, ReproducibleAndUniform) {
    Rng a(123), b(123), c(124);
    for (int i = 0; i < 10; ++i) {
        const auto x = a.next();
        EXPECT_EQ(x, b.next());
        EXPECT_NE(x, c.next());
    }
    Rng r(5);
    const int n = 100000;
    double sum = 0;
    for (int i = 0; i < n; ++i) {
        const double u = r.uniform();
        ASSERT_GE(u, 0.0);
        ASSERT_LT(u, 1.0);
        sum += u;
    }
    // The mean of n uniforms has standard deviation 1/sqrt(12 n); allow five of them.
    EXPECT_NEAR(sum / n, 0.5, 5.0 / std::sqrt(12.0 * n));
    for (int i = 0; i < 1000; ++i) EXPECT_LT(r.below(7), 7u);
    EXPECT_NEAR(r.uniformRotation().norm(), 1.0, 1e-12);
}

}  // namespace
