// The "waypoints" sampler: the path is the robot's waypoints then its goal, each segment split
// into equal pieces no longer than max_segment (from the query's start: a backtrack plans from
// the last valid milestone), the given points kept exactly.
#include "waypoint_sampler.h"

#include "protoplan/testing/conformance_support.h"
#include "protoplan/testing/null_world.h"
#include "protoplan/testing/scene_builders.h"

#include <gtest/gtest.h>

#include <cmath>

namespace {

using namespace protoplan;
using plugins::sampler_waypoints::WaypointSamplerProvider;
using sdk::Vec3;

struct Scene {
    sdk::SceneModel model;

    Scene(std::vector<Vec3> waypoints, const Vec3& goal) {
        model.bodies.push_back(
            protoplan::testing::makeTestBody("box", sdk::makeBox({0.05, 0.05, 0.05}), {}, true));
        model.bodies[0].robot = 0;
        sdk::Robot r;
        r.name = "box";
        r.type = "rigid";
        r.bodies = {0};
        r.referenceBody = 0;
        r.goal.position = goal;
        r.waypoints = std::move(waypoints);
        model.robots.push_back(r);
    }

    // The path from `start` with max_segment `maxSegment`.
    std::vector<Vec3> plan(double maxSegment, const Vec3& start = Vec3::Zero()) const {
        const WaypointSamplerProvider provider;
        sdk::Diagnostics d;
        const auto params =
            protoplan::testing::resolvedParams(provider, {{"max_segment", maxSegment}}, nullptr, d);
        EXPECT_FALSE(d.hasErrors()) << d.format();
        auto sampler = provider.create(model, params, d);
        EXPECT_TRUE(sampler);
        if (!sampler) return {};
        protoplan::testing::NullCollisionWorld world(model);
        sdk::Rng rng(1);
        const sdk::NeverTerminate never;
        sdk::SamplerQuery q{model, 0,   protoplan::testing::at(start.x(), start.y(), start.z()),
                            world, rng, never};
        const auto r = sampler->plan(q);
        EXPECT_EQ(r.status, sdk::SamplerStatus::Found) << r.message;
        return r.path.milestones;
    }
};

TEST(WaypointSampler, PathIsTheWaypointsThenTheGoal) {
    const std::vector<Vec3> waypoints = {{0.5, 0, 0}, {0.5, 0.5, 0.1}, {-0.2, 0.3, 0}};
    const Vec3 goal(1, 2, 3);
    Scene s(waypoints, goal);
    std::vector<Vec3> expected = waypoints;
    expected.push_back(goal);
    EXPECT_EQ(s.plan(0), expected);  // unsplit: the points themselves, bit for bit
}

TEST(WaypointSampler, ZeroWaypointsGiveTheGoalAlone) {
    const Vec3 goal(0.3, -0.1, 0.2);
    Scene s({}, goal);
    EXPECT_EQ(s.plan(0), std::vector<Vec3>{goal});
    // Split, a start already at the goal is one piece: the goal alone again.
    EXPECT_EQ(s.plan(0.1, goal), std::vector<Vec3>{goal});
}

TEST(WaypointSampler, MaxSegmentSplitsLongSegmentsIntoEqualPieces) {
    // Segments from the start (0, 0, 0): 1 m (4 pieces of 0.25 m at 0.3), 0.25 m (kept whole),
    // 1.75 m (ceil(1.75 / 0.3) = 6 pieces of 0.291666... m).
    const std::vector<Vec3> waypoints = {{1, 0, 0}, {1, 0.25, 0}};
    const Vec3 goal(1, 0.25, 1.75);
    Scene s(waypoints, goal);
    const double max = 0.3;
    const auto path = s.plan(max);
    ASSERT_EQ(path.size(), 4u + 1u + 6u);
    // The given points are milestones, exactly, at the end of their segments.
    EXPECT_EQ(path[3], waypoints[0]);
    EXPECT_EQ(path[4], waypoints[1]);
    EXPECT_EQ(path[10], goal);
    const std::vector<std::pair<std::size_t, std::size_t>> segments = {
        {0, 3}, {4, 4}, {5, 10}};  // first, last milestone
    const std::vector<Vec3> from = {Vec3::Zero(), waypoints[0], waypoints[1]};
    for (std::size_t k = 0; k < segments.size(); ++k) {
        const auto [first, last] = segments[k];
        const Vec3 a = from[k], b = path[last];
        const double piece = (b - a).norm() / double(last - first + 1);
        EXPECT_LE(piece, max);
        Vec3 prev = a;
        for (std::size_t i = first; i <= last; ++i) {
            // Equal pieces along the segment (within 1e-12), each on the line from a to b.
            EXPECT_NEAR((path[i] - prev).norm(), piece, 1e-12)
                << "segment " << k << ", milestone " << i;
            EXPECT_NEAR((path[i] - a).cross(b - a).norm(), 0, 1e-12)
                << "milestone " << i << " off its segment";
            prev = path[i];
        }
    }
}

TEST(WaypointSampler, SplitsFromTheQueryStart) {
    // A backtrack plans from the last valid milestone, not from the robot's start.
    Scene s({}, Vec3(1, 0, 0));
    const auto path = s.plan(0.25, Vec3(0.5, 0, 0));
    ASSERT_EQ(path.size(), 2u);
    EXPECT_NEAR((path[0] - Vec3(0.75, 0, 0)).norm(), 0, 1e-12);
    EXPECT_EQ(path[1], Vec3(1, 0, 0));
}

TEST(WaypointSampler, MaxSegmentIsALengthOfAtLeastZero) {
    const WaypointSamplerProvider provider;
    sdk::Diagnostics d;
    protoplan::testing::resolvedParams(provider, {{"max_segment", -0.1}}, nullptr, d);
    ASSERT_TRUE(d.hasErrors());
    EXPECT_NE(d.format().find("max_segment"), std::string::npos) << d.format();
    const auto declared = provider.info().parameters;
    ASSERT_EQ(declared.size(), 2u);
    EXPECT_EQ(declared[0].name, "max_segment");
    EXPECT_EQ(declared[0].unit, "m");
    EXPECT_EQ(declared[0].defaultValue, 0.0);
    // Waypoints with turns: the largest turn between milestones, in degrees, positive.
    EXPECT_EQ(declared[1].name, "max_turn_deg");
    EXPECT_EQ(declared[1].unit, "deg");
    EXPECT_EQ(declared[1].defaultValue, 15.0);
    sdk::Diagnostics z;
    protoplan::testing::resolvedParams(provider, {{"max_turn_deg", 0}}, nullptr, z);
    EXPECT_TRUE(z.hasErrors());
    EXPECT_NE(z.format().find("max_turn_deg"), std::string::npos) << z.format();
}

}  // namespace
