// The automatic view (framing.h): framed on the robots, it finds a robot shut in a box — from
// inside when there is room, through the walls drawn see-through when there is not — and it
// ignores states that are not finite.
#include "render/frames.h"
#include "render/framing.h"
#include "render/renderer.h"
#include "protoplan/testing/scene_builders.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace {

using namespace protoplan;
using namespace protoplan::app;

// A hollow box: the outer faces outward, the inner ones (cavity of `inner`) inward.
sdk::Mesh hollowBox(double outer, double inner) {
    sdk::Mesh m = sdk::makeBox({outer, outer, outer});
    sdk::Mesh cavity = sdk::makeBox({inner, inner, inner});
    for (auto& t : cavity.triangles) std::swap(t[1], t[2]);
    sdk::append(m, cavity);
    return m;
}

const Rgba kRobotRed{0.9f, 0.05f, 0.05f, 1};

sdk::SceneModel robotInBox(double outer, double inner) {
    sdk::SceneModel m;
    m.bodies.push_back(protoplan::testing::makeTestBody("robot", sdk::makeBox({0.1, 0.1, 0.1}), {}, true));
    m.bodies[0].color = kRobotRed;
    m.bodies[0].boundingRadius = 0.087;
    m.bodies.push_back(protoplan::testing::makeTestBody("box", hollowBox(outer, inner), {}, false));
    m.bodies[1].color = {0.6f, 0.62f, 0.65f, 1};
    sdk::Robot r;
    r.name = "robot";
    r.bodies = {0};
    r.referenceBody = 0;
    m.robots.push_back(r);
    return m;
}

Trajectory still(const sdk::SceneModel& m) {
    Trajectory t;
    for (const auto& b : m.bodies) t.bodies.push_back(b.name);
    t.guides = {{}};
    std::vector<sdk::Pose> poses;
    for (const auto& b : m.bodies) poses.push_back(b.initialPose);
    t.states.push_back({0, 0.0, poses, 0.0, {}});
    t.states.push_back({1, 0.01, poses, 0.0, {}});
    return t;
}

// Pixels of the robot's red in the automatic frame of the trajectory's last state.
int redPixels(const sdk::SceneModel& m, const Trajectory& t, std::string& viewpoint) {
    RenderSettings settings;
    settings.width = 160;
    settings.height = 90;
    settings.grid = false;
    const sdk::Aabb region = framingRegion(m, t);
    const std::vector<Camera> cams = cameras(m, settings, region, region, &viewpoint);
    std::string error;
    auto r = Renderer::create(settings.width, settings.height, 1, error);
    EXPECT_TRUE(r) << error;
    if (!r) return 0;
    const RenderScene scene = seenBy(snapshot(m, t, t.states.size() - 1, settings, region), cams.front());
    Image img;
    EXPECT_TRUE(r->render(scene, cams.front(), img, error)) << error;
    int red = 0;
    for (std::size_t i = 0; i < img.rgb.size(); i += 3) red += img.rgb[i] > 120 && img.rgb[i + 1] < 90 && img.rgb[i + 2] < 90;
    return red;
}

TEST(Framing, ARobotInARoomyClosedBoxIsSeenFromInside) {
    const sdk::SceneModel m = robotInBox(1.0, 0.9);
    std::string viewpoint;
    EXPECT_GT(redPixels(m, still(m), viewpoint), 200);
    EXPECT_EQ(viewpoint, "inside");
}

TEST(Framing, ARobotInATightClosedBoxIsSeenThroughItsWalls) {
    const sdk::SceneModel m = robotInBox(0.3, 0.12);
    std::string viewpoint;
    EXPECT_GT(redPixels(m, still(m), viewpoint), 200);
    EXPECT_EQ(viewpoint, "outside, see-through");
    // Drawn opaque, as before automatic views looked for the robot, the box hides it.
    RenderSettings settings;
    settings.width = 160;
    settings.height = 90;
    const Trajectory t = still(m);
    const sdk::Aabb region = framingRegion(m, t);
    std::vector<Camera> cams = cameras(m, settings, region, region);
    ASSERT_EQ(cams.front().seeThrough, std::vector<int>{1});
    cams.front().seeThrough.clear();
    std::string error;
    auto r = Renderer::create(160, 90, 1, error);
    ASSERT_TRUE(r) << error;
    Image img;
    ASSERT_TRUE(r->render(seenBy(snapshot(m, t, 1, settings, region), cams.front()), cams.front(), img, error)) << error;
    int red = 0;
    for (std::size_t i = 0; i < img.rgb.size(); i += 3) red += img.rgb[i] > 120 && img.rgb[i + 1] < 90 && img.rgb[i + 2] < 90;
    EXPECT_EQ(red, 0);
}

// The frame is on the robot, not on the world: a small robot beside a large obstacle fills a
// good part of the picture.
TEST(Framing, FramesTheRobotsRegionNotTheWorld) {
    sdk::SceneModel m = robotInBox(1.0, 0.9);
    m.bodies[1] = protoplan::testing::makeTestBody("floor", sdk::makeBox({50, 50, 0.1}), protoplan::testing::at(0, 0, -0.2), false);
    std::string viewpoint;
    EXPECT_GT(redPixels(m, still(m), viewpoint), 160 * 90 / 20);
    EXPECT_EQ(viewpoint, "outside");
}

// A diverging run's last states (not finite, or absurdly far) leave the framing alone.
TEST(Framing, IgnoresStatesThatAreNotFiniteOrFarAway) {
    sdk::SceneModel m = robotInBox(1.0, 0.9);
    m.bodies.pop_back();
    Trajectory t = still(m);
    const sdk::Aabb before = framingRegion(m, t);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    t.states.push_back({2, 0.02, {protoplan::testing::at(nan, 0, 0)}, 0.0, {}});
    t.states.push_back({3, 0.03, {protoplan::testing::at(1e9, 0, 0)}, 0.0, {}});
    const sdk::Aabb after = framingRegion(m, t);
    EXPECT_TRUE(after.min.allFinite() && after.max.allFinite());
    EXPECT_TRUE(after.contains(before));
    EXPECT_LT(after.extents().norm(), 1.0);
    t.states.pop_back();
    t.states.pop_back();
    std::string viewpoint;
    EXPECT_GT(redPixels(m, t, viewpoint), 200);
}

}  // namespace
