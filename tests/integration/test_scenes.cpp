// Every shipped study reaches its goal and `protoplan verify` passes on its trajectory.
#include "cli_runner.h"

#include <gtest/gtest.h>

#include <filesystem>

namespace {

using namespace protoplan::tests;

std::vector<std::string> shippedStudies() {
    std::vector<std::string> out;
    for (const auto& e : std::filesystem::directory_iterator(kSource + "/scenes"))
        if (std::filesystem::exists(e.path() / "study.json")) out.push_back(e.path().filename().string());
    std::sort(out.begin(), out.end());
    return out;
}

class ShippedStudy : public ::testing::TestWithParam<std::string> {};

TEST_P(ShippedStudy, ReachesItsGoalAndVerifies) {
    const std::string study = kSource + "/scenes/" + GetParam() + "/study.json";
    const std::string out = freshDir("scene_" + GetParam());
    // 15 minutes: a study's pictures are drawn on threads below the planner's priority, which
    // wait while ctest -j2 runs another study beside it (maintainability: 8 s alone, 241 s so).
    const CliResult r = runCli({"run", QString::fromStdString(study), "--out", QString::fromStdString(out), "--quiet"}, {}, 900000);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const auto m = readJson(out + "/metrics.json");
    EXPECT_EQ(m["status"], "reached_goal");
    EXPECT_EQ(m["max_penetration_m"].get<double>(), 0.0);
    for (const auto& robot : m["robots"]) EXPECT_TRUE(robot["reached"].get<bool>()) << robot["name"];
    const CliResult v = runCli({"verify", QString::fromStdString(study), QString::fromStdString(out + "/trajectory.json")});
    EXPECT_EQ(v.exitCode, 0) << v.out << v.err;
    EXPECT_TRUE(std::filesystem::exists(kSource + "/scenes/" + GetParam() + "/README.md")) << "every study has a README";
}

INSTANTIATE_TEST_SUITE_P(Scenes, ShippedStudy, ::testing::ValuesIn(shippedStudies()),
                         [](const auto& info) { return info.param; });

// The planner sees obstacles only where they are now: two studies identical but for where an
// obstacle jumps at t = 0.6 s give bit-identical trajectories before that time, and differ after.
TEST(Engine, NeverLooksAhead) {
    const std::string a = freshDir("lookahead_a"), b = freshDir("lookahead_b");
    const std::string dir = kSource + "/tests/data/studies/";
    ASSERT_EQ(runCli({"run", QString::fromStdString(dir + "lookahead_jump.json"), "--out", QString::fromStdString(a), "--quiet"}).exitCode, 3);
    ASSERT_EQ(runCli({"run", QString::fromStdString(dir + "lookahead_stay.json"), "--out", QString::fromStdString(b), "--quiet"}).exitCode, 3);
    const auto ta = readJson(a + "/trajectory.json")["states"], tb = readJson(b + "/trajectory.json")["states"];
    ASSERT_EQ(ta.size(), tb.size());
    std::size_t firstDifferentRobotPose = ta.size();
    for (std::size_t i = 0; i < ta.size(); ++i) {
        if (ta[i]["time"].get<double>() < 0.6 - 1e-9) {
            EXPECT_EQ(ta[i]["poses"].dump(), tb[i]["poses"].dump()) << "step " << i;
        } else if (ta[i]["poses"][0] != tb[i]["poses"][0] && firstDifferentRobotPose == ta.size()) {
            firstDifferentRobotPose = i;
        }
    }
    EXPECT_LT(firstDifferentRobotPose, ta.size());  // the robot did react, once the obstacle was there
}

}  // namespace
