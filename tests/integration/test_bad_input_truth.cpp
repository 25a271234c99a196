// Bad input of issue 17's features through the CLI, each as `run` and `validate` see it: exit 2,
// the file and place (line:column) on stderr with the message, and nothing but a truthful run.log
// written. Among them the checks `run` makes before its first step (start and goal in collision,
// a part inside a closed obstacle, a sampler's budget), which `validate` must make too.
#include "cli_runner.h"

#include <gtest/gtest.h>

namespace {

using namespace protoplan::tests;

struct TruthCase {
    std::string file;
    std::string place;     ///< "LINE:COL" expected after the file name
    std::string message;   ///< expected part of the message
    std::string also = {};  ///< another expected part (a suggestion), if any
    std::string in = {};   ///< the file the place is in, when not the study (a mesh's shape file)
};

void PrintTo(const TruthCase& c, std::ostream* os) { *os << c.file; }

class TruthBadInput : public ::testing::TestWithParam<TruthCase> {};

TEST_P(TruthBadInput, RunAndValidateRefuseItAtItsPlace) {
    const TruthCase& c = GetParam();
    const std::string dir = kSource + "/tests/data/bad_studies/truth/";
    const std::string study = dir + c.file;
    const std::string located = (c.in.empty() ? study : dir + c.in) + ":" + c.place + ": error: ";
    const std::string out = freshDir("truth_" + c.file);
    const CliResult r = runCli({"run", QString::fromStdString(study), "--out", QString::fromStdString(out), "--quiet"});
    EXPECT_EQ(r.exitCode, 2) << r.err;
    EXPECT_NE(r.err.find(located), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << r.err;
    if (!c.also.empty()) EXPECT_NE(r.err.find(c.also), std::string::npos) << r.err;
    EXPECT_EQ(listDir(out), std::vector<std::string>{"run.log"});
    const std::string log = readFile(out + "/run.log");
    EXPECT_NE(log.find(c.message), std::string::npos) << log;
    // validate finds the same problem at the same place: nothing run refuses passes it
    const CliResult v = runCli({"validate", QString::fromStdString(study)});
    EXPECT_EQ(v.exitCode, 2) << v.err;
    EXPECT_NE(v.err.find(located), std::string::npos) << v.err;
    EXPECT_NE(v.err.find(c.message), std::string::npos) << v.err;
}

INSTANTIATE_TEST_SUITE_P(
    Cli, TruthBadInput,
    ::testing::Values(
        TruthCase{"start_in_collision.json", "22:18", "robot \"peg\" starts in collision with \"hole_block\": ",
                  "\"allow_initial_contact\": [[\"peg\", \"hole_block\"]] (they may then separate, never deepen"},
        TruthCase{"inside_closed_obstacle.json", "12:7", "\"cube\" lies wholly inside the closed surface of \"room\"",
                  "give the obstacle \"hollow\": true"},
        TruthCase{"arm_self_collision.json", "6:7", "robot \"arm\" starts in self-collision: its link \"arm/forearm_link\" with its own (body "
                  "\"arm/shoulder_link\"): ",
                  "disable the pair in the SRDF (<disable_collisions link1=\"shoulder_link\" link2=\"forearm_link\" reason=\"...\"/>)"},
        TruthCase{"goal_in_collision.json", "15:17", "the goal pose of robot \"peg\" is in collision with \"hole_block\""},
        TruthCase{"medial_axis_budget.json", "40:21", "gives 1.875e+08 voxels, more than max_voxels 4000000; raise voxel_size or max_voxels"},
        TruthCase{"stuck_both.json", "41:20", "give stuck_time (simulated seconds) or stuck_steps, not both"},
        TruthCase{"milestone_angle_tolerance.json", "40:38", "\"milestone_angle_tolerance_deg\" must be in (0, 180] deg, got 0"},
        TruthCase{"initial_contact_tolerance.json", "24:34", "\"initial_contact_tolerance\" must be in [0, 1] m, got -1e-05"},
        TruthCase{"hollow_not_boolean.json", "9:19", "\"hollow\" must be a boolean, got string \"yes\""},
        TruthCase{"pose_following_robot.json", "31:16", "constraint \"pose_following\": \"robot\": no robot named \"pag\""},
        TruthCase{"screw_zero_pitch.json", "45:16", "sampler \"screw\": \"pitch\" must not be 0"},
        TruthCase{"screw_zero_axis.json", "40:15", "sampler \"screw\": \"axis\" must be a non-zero direction"},
        TruthCase{"screw_turns_and_length.json", "38:16", "sampler \"screw\": give exactly one of \"turns\""},
        TruthCase{"waypoint_turn_axis.json", "30:23", "a turn's axis is a non-zero direction"},
        TruthCase{"waypoint_turn_angle.json", "29:21", "waypoint turn is missing required key \"angle_deg\""},
        TruthCase{"open_mesh_density.json", "12:7", "its mesh is not a closed surface — 4 boundary edges",
                  "give \"mass\" and \"inertia\" (and \"center_of_mass\", else the surface's centroid is used)"},
        TruthCase{"threaded_nut_radius.json", "9:25", "threaded_nut: outer_radius must exceed the thread's major radius", {},
                  "nut_small.shape.json"}),
    [](const auto& info) { return info.param.file.substr(0, info.param.file.find('.')); });

}  // namespace
