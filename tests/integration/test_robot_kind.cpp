// A fourth robot kind added by a plugin alone (tests/plugins_robot_kind: the "box" kind): the
// host lists it, builds a study's robot entry with it, plans, and verifies the trajectory, with
// no code of its own for the kind. Without the plugin the entry is an error that names the kinds.
#include "cli_runner.h"

#include <gtest/gtest.h>

namespace {

using namespace protoplan::tests;

const QString kStudy = QString::fromStdString(kSource + "/tests/data/robot_kind/box_robot_kind.json");

TEST(RobotKind, APluginAddsAKindTheHostBuildsRunsAndVerifies) {
    const CliResult plugins = runCli({"plugins", "--json", "--plugin-dir", PROTOPLAN_ROBOT_KIND_PLUGIN_DIR});
    ASSERT_EQ(plugins.exitCode, 0) << plugins.err;
    const auto list = nlohmann::json::parse(plugins.out);
    bool listed = false;
    for (const auto& p : list["providers"]) listed |= p["kind"] == "robot" && p["name"] == "box";
    EXPECT_TRUE(listed) << plugins.out;

    const std::string out = freshDir("robot_kind");
    const CliResult run = runCli({"run", kStudy, "--out", QString::fromStdString(out), "--quiet", "--plugin-dir",
                                  PROTOPLAN_ROBOT_KIND_PLUGIN_DIR});
    ASSERT_EQ(run.exitCode, 0) << run.err;
    const auto m = readJson(out + "/metrics.json");
    EXPECT_EQ(m["status"], "reached_goal");
    // 30 cm at most 2 m/s^2 of pull: not instantly, and well before the step limit.
    EXPECT_GT(m["steps"].get<int>(), 100);
    EXPECT_LT(m["steps"].get<int>(), 5000);
    const CliResult verify = runCli({"verify", kStudy, QString::fromStdString(out + "/trajectory.json"), "--plugin-dir",
                                     PROTOPLAN_ROBOT_KIND_PLUGIN_DIR});
    EXPECT_EQ(verify.exitCode, 0) << verify.out << verify.err;
}

TEST(RobotKind, WithoutThePluginTheEntryIsAnErrorNamingTheKinds) {
    const CliResult r = runCli({"validate", kStudy});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_NE(r.err.find("box_robot_kind.json:"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("/scene/robots/0"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("needs one of the keys that say what kind of robot it is: cable, chain, mesh, urdf"), std::string::npos)
        << r.err;
}

}  // namespace
