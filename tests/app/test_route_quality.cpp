// How a chain (a cable) lies at the end of a run (SPEC §2's path quality, outputs.route): the
// supported fraction, the mean gap to the nearest surface, the unsupported spans and the bends,
// measured on chains posed by hand over a floor (exact expectations: the floor's top face is
// flat, so every axis point's distance is its height), and written by a run into metrics.json.

#include "engine/route_quality.h"
#include "report/metrics.h"
#include "run_study.h"
#include "study/study_loader.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

namespace {

using namespace protoplan;
namespace fs = std::filesystem;

constexpr double kLength = 0.05, kRadius = 0.005;
constexpr int kLinks = 10;

class RouteQuality : public testing_support::StudyTest {
protected:
    RouteQuality() : StudyTest("route") {}

    // A 10-link chain along +x whose axis lies 2 mm + radius above a floor (top face z = 0),
    // bends limited to 30°.
    app::LoadedStudy load(const nlohmann::json& outputs = nlohmann::json::object(), std::int64_t steps = 10) {
        std::ofstream(dir_ / "floor.shape.json") << R"({"protoplan_shape": 1, "parts": [{"box": {"size": [2, 2, 0.1]}}]})";
        const nlohmann::json study = {
            {"protoplan", 1},
            {"name", "route"},
            {"scene",
             {{"robots",
               {{{"name", "cable"},
                 {"chain", {{"links", kLinks}, {"link_length", kLength}, {"radius", kRadius}, {"link_mass", 0.01},
                            {"bend_limit_deg", 30}}},
                 {"base", {{"position", {0, 0, kRadius + 0.002}}}},
                 {"goal", {{"position", {0, 0, 0.5 * kLinks * kLength}}}}}}},  // in reach, never reached
              {"obstacles",
               {{{"name", "floor"}, {"mesh", (dir_ / "floor.shape.json").string()}, {"pose", {{"position", {0, 0, -0.05}}}}}}}}},
            {"components", {{"dynamics", "articulated"}, {"collision", "fcl"}, {"solver", "gauss_seidel"}}},
            {"simulation", {{"time_step", 1e-3}, {"max_steps", steps}, {"stuck_steps", 1000000}}},
            {"outputs", outputs}};
        const fs::path file = dir_ / "study.json";
        std::ofstream(file) << study.dump(2);
        return app::loadStudy(file.string(), *registry_);
    }
    static std::vector<sdk::Pose> initialPoses(const sdk::SceneModel& m) {
        std::vector<sdk::Pose> p;
        for (const auto& b : m.bodies) p.push_back(b.initialPose);
        return p;
    }

};

TEST_F(RouteQuality, SupportedLengthGapAndSpansOfAChainWithALiftedTail) {
    auto s = load();
    ASSERT_TRUE(s.ok()) << s.diagnostics.format();
    const sdk::SceneModel& m = *s.model;
    std::vector<sdk::Pose> poses = initialPoses(m);
    const auto& links = m.robots[0].bodies;
    // The last four links lifted 5 cm (their surface 5.2 cm off the floor, the others 2 mm).
    for (int i = 6; i < kLinks; ++i) poses[std::size_t(links[std::size_t(i)])].position.z() += 0.05;
    app::RouteQualityOptions o;
    o.supportDistance = 0.01;
    o.spanThreshold = 0.15;
    const auto q = app::measureRoutes(m, poses, o);
    ASSERT_EQ(q.size(), 1u);
    EXPECT_EQ(q[0].robot, "cable");
    EXPECT_NEAR(q[0].length, kLinks * kLength, 1e-12);
    EXPECT_NEAR(q[0].supportedFraction, 0.6, 1e-12);
    // Length-weighted: 0.6 of it 2 mm off, 0.4 of it 52 mm off.
    EXPECT_NEAR(q[0].meanGap, 0.6 * 0.002 + 0.4 * 0.052, 1e-9);
    EXPECT_NEAR(q[0].longestSpan, 4 * kLength, 1e-12);
    EXPECT_EQ(q[0].longSpans, 1);  // 0.2 m > 0.15 m
    EXPECT_EQ(q[0].bendViolations, 0);
    EXPECT_NEAR(q[0].largestBend, 0, 1e-12);
    o.spanThreshold = 0.25;
    EXPECT_EQ(app::measureRoutes(m, poses, o)[0].longSpans, 0);
    // A support distance beyond the lifted links' gap supports the whole length.
    o.supportDistance = 0.06;
    EXPECT_NEAR(app::measureRoutes(m, poses, o)[0].supportedFraction, 1.0, 1e-12);
}

TEST_F(RouteQuality, BendsBeyondTheLimitAreCounted) {
    auto s = load();
    ASSERT_TRUE(s.ok()) << s.diagnostics.format();
    const sdk::SceneModel& m = *s.model;
    std::vector<sdk::Pose> poses = initialPoses(m);
    const auto& links = m.robots[0].bodies;
    // Links 4.. turned 40° about joint 4 (a z hinge, at x = 4 L): one bend, in the floor's plane.
    const double angle = 40 * M_PI / 180;
    const sdk::Vec3 pivot = poses[std::size_t(links[4])].position;
    const sdk::Quat turn(Eigen::AngleAxisd(angle, sdk::Vec3::UnitZ()));
    for (int i = 4; i < kLinks; ++i) {
        auto& p = poses[std::size_t(links[std::size_t(i)])];
        p.position = pivot + turn * (p.position - pivot);
        p.orientation = turn * p.orientation;
    }
    const auto q = app::measureRoutes(m, poses, {});
    ASSERT_EQ(q.size(), 1u);
    EXPECT_EQ(q[0].bendViolations, 1);
    EXPECT_NEAR(q[0].largestBend, angle, 1e-9);
    EXPECT_NEAR(q[0].supportedFraction, 1.0, 1e-12);  // still on the floor, 2 mm off
}

TEST_F(RouteQuality, ARunWritesItIntoMetricsAndBadOptionsAreLocated) {
    auto s = load({{"route", {{"support_distance", 0.005}}}});
    ASSERT_TRUE(s.ok()) << s.diagnostics.format();
    const auto r = testing_support::runStudy(s, *registry_);
    ASSERT_EQ(r.routes.size(), 1u);
    EXPECT_EQ(r.routes[0].options.supportDistance, 0.005);
    EXPECT_EQ(r.routes[0].options.spanThreshold, 0.25);  // the default
    const nlohmann::json j = app::metricsJson(*s.model, r, nlohmann::json::object(), nlohmann::json::object());
    const auto& route = j["robots"][0]["route"];
    ASSERT_TRUE(route.is_object()) << j["robots"].dump();
    EXPECT_NEAR(route["length_m"].get<double>(), kLinks * kLength, 1e-12);
    EXPECT_EQ(route["support_distance_m"].get<double>(), 0.005);
    // Ten steps of gravity from 2 mm above the floor: it has not fallen 3 mm yet, or rests on it.
    EXPECT_GT(route["supported_fraction"].get<double>(), 0.99);
    auto bad = load({{"route", {{"support_distance", -1}}}});
    EXPECT_FALSE(bad.ok());
    EXPECT_NE(bad.diagnostics.format().find("/outputs/route/support_distance"), std::string::npos) << bad.diagnostics.format();
}

}  // namespace
