#include "protoplan/mesh.h"
#include "protoplan/rng.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace {

using namespace protoplan::sdk;

TEST(Mesh, BoxMassPropertiesAreExact) {
    const Vec3 e(0.2, 0.5, 1.3);
    const double rho = 7850;
    const auto mp = massProperties(makeBox(e), rho);
    ASSERT_TRUE(mp);
    const double m = rho * e.prod();
    EXPECT_NEAR(mp->volume, e.prod(), 1e-15);
    EXPECT_NEAR(mp->mass, m, 1e-9 * m);
    EXPECT_NEAR(mp->centerOfMass.norm(), 0.0, 1e-15);
    EXPECT_NEAR(mp->inertia(0, 0), m * (e.y() * e.y() + e.z() * e.z()) / 12, 1e-12 * m);
    EXPECT_NEAR(mp->inertia(1, 1), m * (e.x() * e.x() + e.z() * e.z()) / 12, 1e-12 * m);
    EXPECT_NEAR(mp->inertia(2, 2), m * (e.x() * e.x() + e.y() * e.y()) / 12, 1e-12 * m);
    EXPECT_NEAR(mp->inertia(0, 1), 0.0, 1e-12 * m);
}

TEST(Mesh, OffsetAndRotatedBoxKeepsItsInertiaAboutTheCentre) {
    Pose p;
    p.position = {10, -4, 3};  // far from the origin: tests the reference-point shift
    const auto mp = massProperties(transformed(makeBox({1, 2, 3}), p), 1.0);
    ASSERT_TRUE(mp);
    EXPECT_NEAR((mp->centerOfMass - p.position).norm(), 0.0, 1e-12);
    EXPECT_NEAR(mp->inertia(2, 2), 6.0 * (1 + 4) / 12, 1e-10);
}

TEST(Mesh, PrismVolumeMatchesThePolygon) {
    const int n = 20;
    const double r = 0.3, h = 0.7;
    const auto mp = massProperties(makeCylinder(r, h, n), 1.0);
    ASSERT_TRUE(mp);
    const double area = 0.5 * n * r * r * std::sin(2 * M_PI / n);
    EXPECT_NEAR(mp->volume, area * h, 1e-12);
    EXPECT_NEAR(mp->centerOfMass.z(), h / 2, 1e-12);
}

TEST(Mesh, IcosphereVolumeIsBracketedBySpheres) {
    const double r = 1.0;
    const auto mp = massProperties(makeIcosphere(r, 3), 1.0);
    ASSERT_TRUE(mp);
    const double v = 4.0 / 3.0 * M_PI;
    EXPECT_LT(mp->volume, v);
    EXPECT_GT(mp->volume, v * std::pow(1 - 0.004, 3));  // facets lie within 0.4 % of r
}

TEST(Mesh, ClosedOnlyWhenEveryEdgeHasATwin) {
    Mesh box = makeBox({1, 1, 1});
    EXPECT_TRUE(isClosed(box));
    EXPECT_TRUE(isClosed(makeIcosphere(1, 2)));
    EXPECT_TRUE(isClosed(makeCylinder(1, 1, 12)));
    Mesh open = box;
    open.triangles.pop_back();
    EXPECT_FALSE(isClosed(open));
    EXPECT_FALSE(massProperties(open, 1.0));
    // A T-junction: split the edge 0-1 of the box with a midpoint on one side only.
    Mesh t = box;
    t.vertices.push_back(0.5 * (box.vertices[0] + box.vertices[1]));
    const std::int32_t m = 8;
    auto it = std::find(t.triangles.begin(), t.triangles.end(), std::array<std::int32_t, 3>{0, 1, 4});
    ASSERT_NE(it, t.triangles.end());
    *it = {0, m, 4};
    t.triangles.push_back({m, 1, 4});
    EXPECT_TRUE(isClosed(t));
    EXPECT_NEAR(massProperties(t, 1.0)->volume, 1.0, 1e-12);
    Mesh flipped = box;
    std::swap(flipped.triangles[0][1], flipped.triangles[0][2]);
    EXPECT_FALSE(isClosed(flipped));
}

TEST(Mesh, ContainsPointAgreesWithTheAnalyticBox) {
    Pose p;
    p.orientation = Quat(Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()));
    p.position = {0.1, 0.2, 0.3};
    const Vec3 e(1.0, 0.6, 0.4);
    const Mesh m = transformed(makeBox(e), p);
    Rng rng(7);
    int inside = 0;
    for (int i = 0; i < 2000; ++i) {
        const Vec3 q = rng.uniformIn({Vec3(-1, -1, -1), Vec3(1.2, 1.2, 1.2)});
        const Vec3 local = p.inverseTransformPoint(q);
        const bool expected = (local.cwiseAbs().array() < 0.5 * e.array()).all();
        inside += expected;
        EXPECT_EQ(containsPoint(m, q), expected) << q.transpose();
    }
    EXPECT_GT(inside, 50);
}

TEST(Mesh, ClosestPointOnTriangleRegions) {
    const Vec3 a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
    EXPECT_TRUE(closestPointOnTriangle(Vec3(0.2, 0.2, 5), a, b, c).isApprox(Vec3(0.2, 0.2, 0)));
    EXPECT_TRUE(closestPointOnTriangle(Vec3(-1, -1, 0), a, b, c).isApprox(a));
    EXPECT_TRUE(closestPointOnTriangle(Vec3(2, -1, 0), a, b, c).isApprox(b));
    EXPECT_TRUE(closestPointOnTriangle(Vec3(0.5, -3, 1), a, b, c).isApprox(Vec3(0.5, 0, 0)));
    EXPECT_TRUE(closestPointOnTriangle(Vec3(1, 1, 0), a, b, c).isApprox(Vec3(0.5, 0.5, 0)));
}

TEST(Mesh, WeldingRestoresTopology) {
    const Mesh box = makeBox({1, 1, 1});
    Mesh split;  // every triangle with its own vertices, as STL stores them
    for (const auto& t : box.triangles) {
        const auto base = std::int32_t(split.vertices.size());
        for (int k = 0; k < 3; ++k) split.vertices.push_back(box.vertices[t[k]]);
        split.triangles.push_back({base, base + 1, base + 2});
    }
    EXPECT_TRUE(isClosed(split));  // geometrically watertight, though no vertex is shared
    split.triangles.pop_back();
    EXPECT_FALSE(isClosed(split));
    split.triangles.push_back({33, 34, 35});
    const Mesh welded = weldVertices(split);
    EXPECT_EQ(welded.vertices.size(), 8u);
    EXPECT_EQ(welded.triangles.size(), 12u);
    EXPECT_TRUE(isClosed(welded));
}

TEST(Mesh, ContentHashFollowsTheData) {
    const Mesh a = makeBox({1, 1, 1});
    Mesh b = a;
    EXPECT_EQ(contentHash(a), contentHash(b));
    b.vertices[3].x() += 1e-12;
    EXPECT_NE(contentHash(a), contentHash(b));
}

TEST(Mesh, MirroringKeepsOutwardOrientation) {
    const auto mp = massProperties(transformed(makeBox({1, 2, 3}), Pose{}, -2.0), 1.0);
    ASSERT_TRUE(mp);
    EXPECT_NEAR(mp->volume, 48.0, 1e-12);
}

TEST(Mesh, BoundsAndExtents) {
    const Mesh m = makeCylinder(0.5, 2.0, 16);
    EXPECT_NEAR(smallestExtent(m), 1.0, 1e-12);
    EXPECT_NEAR(radiusAbout(m, Vec3(0, 0, 1)), std::sqrt(0.25 + 1.0), 1e-12);
    Pose p;
    p.orientation = Quat(Eigen::AngleAxisd(M_PI / 2, Vec3::UnitX()));
    const Aabb wb = worldBounds(m, p);
    EXPECT_NEAR(wb.extents().y(), 2.0, 1e-12);
}

}  // namespace
