// Procedural shapes: a cylinder split into rings along its axis (the points of a deformable
// catheter) is the same closed solid as the plain one, with the side's vertices on every ring.

#include "shapes.h"

#include "protoplan/mesh.h"
#include "protoplan/util/mesh_query.h"

#include <gtest/gtest.h>

#include <cmath>

namespace {

namespace shapes = protoplan::plugins::importer_procedural;
using namespace protoplan;

TEST(ProceduralCylinder, RingsSplitTheSideIntoBandsOfOneClosedSolid) {
    const double r = 0.012, h = 0.3;
    const int n = 12, rings = 30;
    const sdk::Mesh plain = shapes::cylinder(r, h, n);
    const sdk::Mesh banded = shapes::cylinder(r, h, n, rings);
    EXPECT_TRUE(sdk::isClosed(banded));
    EXPECT_EQ(banded.vertices.size(), std::size_t(n * (rings + 1) + 2));  // rings + 1 circles, two cap centres
    EXPECT_EQ(banded.triangles.size(), std::size_t(2 * n * rings + 2 * n));
    // The same solid: volume of the n-gon prism, equal to the plain cylinder's.
    const double prism = 0.5 * n * r * r * std::sin(2 * M_PI / n) * h;
    const auto mp = sdk::massProperties(banded, 1.0);
    ASSERT_TRUE(mp);
    EXPECT_NEAR(mp->volume, prism, 1e-12);
    EXPECT_NEAR(mp->volume, sdk::massProperties(plain, 1.0)->volume, 1e-12);
    // Every vertex of the side lies on one of the ring planes z = -h/2 + k h / rings.
    for (const auto& v : banded.vertices) {
        const double k = (v.z() + h / 2) / (h / rings);
        EXPECT_NEAR(k, std::round(k), 1e-9);
    }
}

}  // namespace
