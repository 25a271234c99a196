// Spray coverage on the recorded trajectory against the area of the cone's footprint.

#include "report/coverage.h"
#include "protoplan/testing/scene_builders.h"

#include <gtest/gtest.h>

#include <cmath>

namespace {

using namespace protoplan;

// A 1 m x 1 m plate (top face the region) and a tool 0.2 m above its centre pointing down with
// a 20 degree half-angle cone: the footprint is a disk of radius 0.2 tan 20° = 72.8 mm.
struct Plate {
    sdk::SceneModel model;
    app::Trajectory trajectory;
    app::CoverageSpec spec;

    Plate() {
        model.bodies.push_back(protoplan::testing::makeTestBody("plate", sdk::makeBox({1, 1, 0.02}), protoplan::testing::at(0, 0, -0.01), false));
        sdk::SurfaceRegion top;
        top.name = "top";
        top.facing = sdk::Vec3::UnitZ();
        top.maxAngle = 0.1;
        model.bodies[0].regions.push_back(top);
        model.bodies.push_back(protoplan::testing::makeTestBody("tool", sdk::makeBox({0.02, 0.02, 0.02}), protoplan::testing::at(0, 0, 0.2), true));
        sdk::Robot r;
        r.name = "tool";
        r.bodies = {1};
        r.referenceBody = 1;
        model.robots.push_back(r);
        model.bodies[1].robot = 0;
        spec.robot = 0;
        spec.target = 0;
        spec.region = "top";
        spec.axis = sdk::Vec3::UnitZ();
        spec.coneHalfAngle = 20 * M_PI / 180;
        spec.maxDistance = 0.25;
        spec.resolution = 0.004;
    }
    void toolAt(const sdk::Vec3& p) {
        app::TrajectoryState s;
        s.poses = {model.bodies[0].initialPose, sdk::Pose{p, sdk::Quat(Eigen::AngleAxisd(M_PI, sdk::Vec3::UnitX()))}};
        trajectory.states.push_back(s);
    }
};

TEST(Coverage, OneSprayCoversTheConesFootprint) {
    Plate p;
    p.toolAt({0, 0, 0.2});
    const auto c = app::sprayCoverage(p.model, p.trajectory, p.spec);
    // The samples tile the face exactly; summing 1.3e5 of them rounds by about 1e-11.
    EXPECT_NEAR(c["area_m2"].get<double>(), 1.0, 1e-9);
    const double r = 0.2 * std::tan(20 * M_PI / 180);
    // Samples are sub-triangle centroids about 4 mm apart: the covered area is off from the disk
    // by at most the ring of samples the circle crosses, perimeter x 4 mm.
    EXPECT_NEAR(c["covered_area_m2"].get<double>(), M_PI * r * r, 2 * M_PI * r * 0.004);
}

TEST(Coverage, AStrokeCoversABandAndNothingOutOfReachCounts) {
    Plate p;
    for (int i = 0; i <= 100; ++i) p.toolAt({-0.3 + 0.006 * i, 0, 0.2});  // 0.6 m along x
    const double r = 0.2 * std::tan(20 * M_PI / 180);
    const double band = 0.6 * 2 * r + M_PI * r * r;  // a stadium
    const auto c = app::sprayCoverage(p.model, p.trajectory, p.spec);
    // Sampling as above along the band's outline, and the scallops between disks 6 mm apart:
    // r - sqrt(r^2 - (3 mm)^2) = 0.06 mm deep on either side.
    EXPECT_NEAR(c["covered_area_m2"].get<double>(), band, (2 * 0.6 + 2 * M_PI * r) * 0.004 + 2 * 0.6 * 1e-4);
    // Raised beyond the spray's reach (0.25 m along the axis) nothing is covered.
    Plate far;
    far.toolAt({0, 0, 0.3});
    EXPECT_EQ(app::sprayCoverage(far.model, far.trajectory, far.spec)["covered_area_m2"].get<double>(), 0.0);
}

}  // namespace
