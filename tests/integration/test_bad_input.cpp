// Bad input through the CLI: exit code 2, the file and place on stderr, and no output files
// other than a truthful run.log. Every row of docs/bad_inputs.md's study and command-line
// tables is a case here (the saved-run, report, output and plugin rows are in
// test_bad_saved_run.cpp and test_confinement.cpp).
#include "cli_runner.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <unistd.h>
#include <algorithm>

namespace {

using namespace protoplan::tests;
namespace fs = std::filesystem;

struct BadCase {
    std::string file;
    std::string place;    ///< "LINE:COL" expected after the file name
    std::string message;  ///< expected part of the message
    std::string where;    ///< the file the error is in, relative to tests/data ("" = the study)
};

void PrintTo(const BadCase& c, std::ostream* os) { *os << c.file; }

BadCase bad(std::string file, std::string place, std::string message, std::string where = "") {
    return {std::move(file), std::move(place), std::move(message), std::move(where)};
}

class BadStudy : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadStudy, ExitsWithTwoAndWritesOnlyTheLog) {
    const BadCase& c = GetParam();
    const std::string study = kSource + "/tests/data/bad_studies/" + c.file;
    const std::string where = c.where.empty() ? study : fs::path(kSource + "/tests/data/" + c.where).lexically_normal().string();
    const std::string out = freshDir("bad_" + c.file);
    const CliResult r = runCli({"run", QString::fromStdString(study), "--out", QString::fromStdString(out), "--quiet"});
    EXPECT_EQ(r.exitCode, 2) << r.err;
    EXPECT_NE(r.err.find(where + ":" + c.place + ": error: "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << r.err;
    EXPECT_EQ(listDir(out), std::vector<std::string>{"run.log"});
    const std::string log = readFile(out + "/run.log");
    EXPECT_NE(log.find("nothing was run"), std::string::npos) << log;
    EXPECT_NE(log.find(c.message), std::string::npos) << log;
    // validate agrees
    const CliResult v = runCli({"validate", QString::fromStdString(study)});
    EXPECT_EQ(v.exitCode, 2);
    EXPECT_NE(v.err.find(where + ":" + c.place + ": error: "), std::string::npos) << v.err;
}

// The rows of docs/bad_inputs.md, "Study files".
INSTANTIATE_TEST_SUITE_P(
    Cli, BadStudy,
    ::testing::Values(
        bad("syntax_error.json", "13:52", "not valid JSON: syntax error while parsing object"),
        bad("unknown_key.json", "16:3", "unknown key \"simulaton\" in study; valid keys: protoplan, name"),
        bad("wrong_type.json", "15:114", "\"max_iterations\" must be an integer, got string \"thirty\""),
        bad("out_of_range.json", "16:32", "\"time_step\" must be in [1e-07, 0.1] s, got 0.5"),
        bad("missing_mesh.json", "7:32", "mesh file \"meshes/no_such_peg.obj\" does not exist"),
        bad("unknown_component.json", "15:53", "unknown collision backend \"fcll\"; available: fcl, overlap25d"),
        bad("rejected_mesh_stl.json", "7:32", "could not be read by assimp: STL: Invalid number of vertices"),
        bad("rejected_mesh_glb.json", "7:32", "car-compact_meshopt.glb\" could not be read by assimp"),
        bad("empty.json", "1:1", "the study file is empty"),
        bad("not_json.json", "1:1", "not valid JSON"),
        bad("library_path.json", "15:53", "looks like a library path"),
        bad("bad_material.json", "6:47", "material: \"opacity\" must be in [0, 1], got 1.5"),
        bad("chain_goal_orientation.json", "9:58", "a chain's goal is a tip position; it has no orientation"),
        bad("provider_refuses.json", "161:17", "sampler \"raster_strokes\": body \"car\" has no region named \"hood\"; its regions: driver_side"),
        // finite but absurd, and beyond the scene
        bad("absurd_start.json", "7:125", "\"position\" must be at most 1e+30 in magnitude, got 1e+155"),
        bad("far_start.json", "7:104", "robot \"peg\": the start; positions must lie within 52.79 m of the origin"),
        bad("absurd_obstacle_pose.json", "5:133", "\"position\" must be at most 1e+30 in magnitude, got 1e+200"),
        bad("far_obstacle_pose.json", "5:20", "body \"hole_block\" starts at 900 m; positions must lie within 52.79 m"),
        bad("huge_mesh_scale.json", "5:129", "\"scale\" must be in [1e-06, 1e+06], got 1e+09"),
        bad("mesh_beyond_extent.json", "5:52", "vertex 0 lies 1e+06 m from the origin; meshes must lie within 1e5 m"),
        bad("moveit_far_box.json", "5:52", "\"far_box.yaml\" (body \"far\"): vertex 0 lies 1e+155 m from the origin"),
        bad("far_goal.json", "8:47", "robot \"peg\": the goal; positions must lie within 52.79 m"),
        bad("far_waypoint.json", "8:38", "robot \"peg\": waypoint 1; positions must lie within 52.79 m"),
        bad("fast_obstacle.json", "5:196", "obstacle \"hole_block\" moves at 1e+09 m/s; at most 52.79 m/s"),
        bad("spinning_obstacle.json", "5:197", "obstacle \"hole_block\" turns at 1e+05 rad/s; at most 1000 rad/s"),
        bad("far_keyframe.json", "5:208", "obstacle \"hole_block\": keyframe at 1e+06 m; positions must lie within"),
        bad("number_overflow.json", "7:125", "number 1e999 is beyond the range of a double"),
        bad("duplicate_key.json", "7:24", "duplicate key \"name\" (first at line 7, column 9); a key may appear only once"),
        bad("frame_too_large.json", "14:40", "a frame of 8192 x 8192 pixels at 16x anti-aliasing is 1073741824 samples; at most 33177600"),
        bad("view_dotdot.json", "14:53", "a view name (its folder frames/<name>/) is 1 to 64 letters, digits, '_', '-' or '.', not starting with '.', got \"..\""),
        bad("view_slash.json", "14:53", "got \"a/b\""),
        bad("video_speed.json", "14:36", "\"speed\" must be in (0, 1e+06], got 1e+09"),
        bad("shape_too_many_triangles.json", "5:19", "cylinder: the shape would have about 819208192 triangles with this part; a shape file makes at most 1000000",
                "bad_inputs/too_many.shape.json"),
        bad("nan_vertex_stl.json", "7:32", "has vertices that are not finite numbers"),
        bad("urdf_zero_scale.json", "6", "<mesh scale> must be three factors in [1e-6, 1e6] (no zero, no mirroring), got \"0 0 0\"",
                "bad_inputs/urdf_zero_scale.urdf"),
        bad("urdf_mirrored_scale.json", "6", "got \"-1 1 1\"", "bad_inputs/urdf_mirrored_scale.urdf"),
        bad("urdf_negative_inertia.json", "12", "<inertia> must be positive semi-definite (principal moments >= 0), got ixx -0.001",
                "bad_inputs/urdf_negative_inertia.urdf"),
        bad("urdf_zero_mass.json", "11", "link \"upper\" has zero mass and moves on joint \"shoulder\"; a moving link needs a mass > 0",
                "bad_inputs/urdf_zero_mass.urdf")),
    [](const auto& info) {
        std::string n = info.param.file.substr(0, info.param.file.find('.'));
        return n;
    });

// A study written by the test (too large to keep in the repository); validate and run agree.
CliResult validateText(const std::string& name, const std::string& text, std::string* path = nullptr) {
    const std::string dir = freshDir("generated_" + name);
    fs::create_directories(dir);
    const std::string file = dir + "/" + name + ".json";
    std::ofstream(file, std::ios::binary) << text;
    if (path) *path = file;
    return runCli({"validate", QString::fromStdString(file)});
}

// The peg study's scene with `extra` keys at the top level.
std::string pegStudy(const std::string& extra) {
    const std::string mesh = kSource + "/scenes/peg_removal/meshes/";
    return "{\"protoplan\": 1, \"name\": \"generated\", \"scene\": {\"obstacles\": [{\"name\": \"hole_block\", \"mesh\": \"" + mesh +
           "round_hole_12mm.obj\"}], \"robots\": [{\"name\": \"peg\", \"mesh\": \"" + mesh +
           "round_peg_12mm_loose.obj\", \"goal\": {\"position\": [0, 0, 0.06]}}]},\n\"components\": {\"dynamics\": \"rigid\", "
           "\"collision\": \"fcl\", \"solver\": \"gauss_seidel\"}" +
           extra + "}\n";
}

TEST(BadStudyGenerated, NestingDeeperThanTheLimitIsRefusedAtItsPlace) {
    // 50,000 nested arrays (100 KB): the source-position scan once grew to 3.6 GB and crashed.
    std::string path;
    const CliResult r = validateText("deep", pegStudy(",\n\"x\": " + std::string(50000, '[') + std::string(50000, ']')), &path);
    EXPECT_EQ(r.exitCode, 2) << r.err;
    EXPECT_NE(r.err.find(path + ":3:37: error: "), std::string::npos) << r.err.substr(0, 2000);
    EXPECT_NE(r.err.find("arrays and objects nested deeper than 32 levels, the limit for a study"), std::string::npos) << r.err.substr(0, 2000);
}

TEST(BadStudyGenerated, AStudyOverTheSizeLimitIsRefusedUnread) {
    std::string path;
    const CliResult r = validateText("large", pegStudy(",\n\"description\": \"" + std::string(17 << 20, 'x') + "\""), &path);
    EXPECT_EQ(r.exitCode, 2) << r.err;
    // Its size depends on the source folder's path, which the study names: read it back.
    std::string size = std::to_string(std::filesystem::file_size(path));
    for (int at = int(size.size()) - 3; at > 0; at -= 3) size.insert(std::size_t(at), ",");
    EXPECT_NE(r.err.find(path + ": error: study file is " + size + " bytes, more than the limit"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("bytes, more than the limit of 16,777,216 bytes (a study is at most 16 MiB)"), std::string::npos) << r.err;
}

TEST(BadStudyGenerated, EightyThousandUnknownKeysAreReportedInLinearTime) {
    // 80,000 unknown keys (1.8 MB) took 78 s with a quadratic locator; the report is capped.
    std::string keys;
    for (int i = 0; i < 80000; ++i) keys += ",\n\"k" + std::to_string(i) + "\": 0";
    std::string path;
    const CliResult r = validateText("keys", pegStudy(keys), &path);
    EXPECT_EQ(r.exitCode, 2) << r.err.substr(0, 2000);
    EXPECT_NE(r.err.find(path + ":3:1: error: /k0: unknown key \"k0\" in study; valid keys: protoplan"), std::string::npos) << r.err.substr(0, 2000);
    EXPECT_NE(r.err.find("protoplan: 79900 more problem(s) not shown (80000 error(s) in all; the first 100 are above)"), std::string::npos)
        << r.err.substr(r.err.size() > 2000 ? r.err.size() - 2000 : 0);
    EXPECT_LT(std::count(r.err.begin(), r.err.end(), '\n'), 110);
}

TEST(BadStudyGenerated, AMeshOfMoreThanAMillionTrianglesIsRefused) {
    const std::string dir = freshDir("big_stl");
    fs::create_directories(dir);
    const std::string stl = dir + "/big.stl";
    {
        std::ofstream f(stl, std::ios::binary);
        std::string header(80, ' ');
        f.write(header.data(), 80);
        const std::uint32_t n = 1'000'001;
        f.write(reinterpret_cast<const char*>(&n), 4);
        for (std::uint32_t i = 0; i < n; ++i) {
            const float x = float(i % 1000) * 1e-3f, y = float(i / 1000) * 1e-3f;
            const float t[12] = {0, 0, 1, x, y, 0, x + 1e-3f, y, 0, x, y + 1e-3f, 0};
            f.write(reinterpret_cast<const char*>(t), sizeof t);
            const std::uint16_t attr = 0;
            f.write(reinterpret_cast<const char*>(&attr), 2);
        }
    }
    std::string study = pegStudy("");
    study.replace(study.find(kSource + "/scenes/peg_removal/meshes/round_hole_12mm.obj"),
                  (kSource + "/scenes/peg_removal/meshes/round_hole_12mm.obj").size(), stl);
    const CliResult r = validateText("big_stl", study);
    EXPECT_EQ(r.exitCode, 2) << r.err;
    EXPECT_NE(r.err.find("\"big.stl\" (body \"big\") has 1000001 triangles; a mesh has at most 1000000 (simplify it, or use a collision proxy)"),
              std::string::npos)
        << r.err;
}

TEST(BadStudyGenerated, AStudyOfMoreThanFourMillionTrianglesIsRefused) {
    const std::string dir = freshDir("many_triangles");
    fs::create_directories(dir);
    std::ofstream(dir + "/c.shape.json") << R"({"protoplan_shape": 1, "parts": [{"cylinder": {"radius": 0.01, "height": 0.01, "segments": 4096, "rings": 100}}]})";
    std::string obstacles;
    for (int i = 0; i < 5; ++i)
        obstacles += std::string(i ? ", " : "") + "{\"name\": \"c" + std::to_string(i) + "\", \"mesh\": \"" + dir +
                     "/c.shape.json\", \"pose\": {\"position\": [" + std::to_string(0.1 * (i + 1)) + ", 0, 0]}}";
    std::string study = pegStudy("");
    const std::string from = "\"obstacles\": [";
    study.insert(study.find(from) + from.size(), obstacles + ", ");
    const CliResult r = validateText("many_triangles", study);
    EXPECT_EQ(r.exitCode, 2) << r.err;
    EXPECT_NE(r.err.find("error: /scene: the scene has 4139012 triangles; a study has at most 4000000"), std::string::npos) << r.err;
}

TEST(BadStudyGenerated, SdfIncludesThatFanOutStopAtTheirBudget) {
    // model_i includes model_{i+1} twice, 24 deep: under the depth limit, 33 million reads.
    const std::string dir = freshDir("sdf_fanout");
    for (int i = 0; i <= 24; ++i) {
        const std::string m = dir + "/models/m" + std::to_string(i);
        fs::create_directories(m);
        std::ofstream f(m + "/model.sdf");
        f << "<?xml version=\"1.0\"?>\n<sdf version=\"1.6\">\n  <model name=\"m" << i << "\">\n";
        if (i < 24)
            for (int k = 0; k < 2; ++k)
                f << "    <include><uri>model://m" << i + 1 << "</uri><name>c" << k << "</name></include>\n";
        else
            f << "    <link name=\"l\"><collision name=\"c\"><geometry><box><size>0.1 0.1 0.1</size></box></geometry></collision></link>\n";
        f << "  </model>\n</sdf>\n";
    }
    std::ofstream(dir + "/fan.world") << "<?xml version=\"1.0\"?>\n<sdf version=\"1.6\">\n  <world name=\"w\">\n"
                                         "    <include><uri>model://m0</uri></include>\n  </world>\n</sdf>\n";
    std::string study = pegStudy("");
    const std::string from = "\"obstacles\": [";
    study.insert(study.find(from) + from.size(), "{\"name\": \"world\", \"mesh\": \"" + dir + "/fan.world\"}, ");
    const CliResult r = validateText("sdf_fanout", study);
    EXPECT_EQ(r.exitCode, 2) << r.err;
    EXPECT_NE(r.err.find("more than 2000 model includes in one world (includes that fan out?); a world includes at most 2000"), std::string::npos)
        << r.err.substr(0, 3000);
}

TEST(BadCommandLine, UsageErrorsExitWithTwo) {
    const auto expect = [](const CliResult& r, const std::string& message) {
        EXPECT_EQ(r.exitCode, 2) << r.err;
        EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
    };
    expect(runCli({"run", QString::fromStdString(kPegStudy)}), "protoplan run: --out DIR is required");
    expect(runCli({"frobnicate"}), "protoplan: unknown command \"frobnicate\"; commands: run, validate, verify, render, report, sweep, collect, margin, inspect, plugins");
    expect(runCli({"run", QString::fromStdString(kPegStudy), "--out", "/tmp/x", "--seed", "-4"}),
           "protoplan run: --seed must be a non-negative integer, got \"-4\"");
    expect(runCli({"validate", "a.json", "b.json"}), "protoplan: expected 1 argument(s) after the subcommand, got 2");
    const auto missing = runCli({"validate", "/nonexistent/study.json"});
    EXPECT_EQ(missing.exitCode, 2);
    EXPECT_NE(missing.err.find("/nonexistent/study.json: error: study file does not exist"), std::string::npos) << missing.err;
}

TEST(BadCommandLine, MaxStepsBeyondASignedSixtyFourBitIntegerIsBadInput) {
    const std::string out = freshDir("max_steps");
    for (const char* n : {"9223372036854775808", "18446744073709551616", "-1", "1e3"}) {
        const CliResult r = runCli({"run", QString::fromStdString(kPegStudy), "--out", QString::fromStdString(out), "--max-steps", n});
        EXPECT_EQ(r.exitCode, 2) << n << r.err;
        EXPECT_NE(r.err.find("--max-steps must be an integer in [0, 9223372036854775807], got \"" + std::string(n) + "\""), std::string::npos)
            << r.err;
    }
}

TEST(BadCommandLine, ABadOutFolderIsRefusedBeforeAnythingRuns) {
    const std::string dir = freshDir("bad_out");
    fs::create_directories(dir);
    const std::string file = dir + "/a_file";
    std::ofstream(file) << "not a folder";
    const CliResult f = runCli({"run", QString::fromStdString(kPegStudy), "--out", QString::fromStdString(file)});
    EXPECT_EQ(f.exitCode, 2) << f.err;
    EXPECT_NE(f.err.find("protoplan run: --out \"" + file + "\" exists and is not a folder; the outputs need a folder; nothing was run"),
              std::string::npos)
        << f.err;
    EXPECT_EQ(readFile(file), "not a folder");
    const CliResult d = runCli({"run", QString::fromStdString(kPegStudy), "--out", "/dev/full"});
    EXPECT_EQ(d.exitCode, 2) << d.err;
    EXPECT_NE(d.err.find("--out \"/dev/full\" exists and is not a folder (a device)"), std::string::npos) << d.err;
    const CliResult n = runCli({"run", QString::fromStdString(kPegStudy), "--out", QString::fromStdString(file + "/sub")});
    EXPECT_EQ(n.exitCode, 2) << n.err;
    EXPECT_NE(n.err.find("--out \"" + file + "/sub\" cannot be created: Not a directory"), std::string::npos) << n.err;
    // A folder this user may not write to (as root, run as nobody through setpriv).
    const std::string locked = dir + "/locked";
    fs::create_directories(locked);
    fs::permissions(locked, fs::perms::owner_read | fs::perms::owner_exec | fs::perms::group_read | fs::perms::group_exec |
                                fs::perms::others_read | fs::perms::others_exec);
    fs::permissions(fs::path(dir).parent_path(), fs::perms::others_exec | fs::perms::others_read, fs::perm_options::add);
    fs::permissions(dir, fs::perms::others_exec | fs::perms::others_read, fs::perm_options::add);
    CliResult u;
    if (::geteuid() == 0) {
        // As root every folder is writable: run as nobody. setpriv is util-linux's (essential on
        // Debian), so its absence is a broken machine, not a reason to pass.
        ASSERT_TRUE(fs::exists("/usr/bin/setpriv")) << "running as root without /usr/bin/setpriv (util-linux): cannot make a folder unwritable";
        u = runCliWith("/usr/bin/setpriv", {"--reuid=65534", "--regid=65534", "--clear-groups", kProtoplan, "run",
                                            QString::fromStdString(kPegStudy), "--out", QString::fromStdString(locked)},
                       {{"PROTOPLAN_CACHE_DIR", std::nullopt}, {"HOME", QString("/nonexistent")}});
    } else {
        u = runCli({"run", QString::fromStdString(kPegStudy), "--out", QString::fromStdString(locked)});
    }
    EXPECT_EQ(u.exitCode, 2) << u.err;
    EXPECT_NE(u.err.find("--out \"" + locked + "\" is not writable: Permission denied; nothing was run"), std::string::npos) << u.err;
}

TEST(GoalAtTheStart, IsReachedOnlyAfterTheWaypointsBeforeIt) {
    // The goal is where the peg starts, a waypoint 2 cm above: once, the goal counted as
    // reached at step 1 and the waypoint was never visited.
    const std::string out = freshDir("goal_at_start");
    const CliResult r = runCli({"run", QString::fromStdString(kSource + "/tests/data/bad_inputs/goal_at_start.json"), "--out",
                                QString::fromStdString(out), "--quiet", "--max-steps", "4000"});
    ASSERT_TRUE(r.exitCode == 0 || r.exitCode == 3) << r.err;
    const auto m = readJson(out + "/metrics.json");
    EXPECT_GT(m["steps"].get<int>(), 10);
    EXPECT_GT(m["robots"][0]["path_length_m"].get<double>(), 0.03);  // up 2 cm and back
    const auto t = readJson(out + "/trajectory.json");
    double highest = 0;
    for (const auto& s : t["states"]) highest = std::max(highest, s["poses"][0][2].get<double>());
    EXPECT_GT(highest, 0.018);
}

}  // namespace
