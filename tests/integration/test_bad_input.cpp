// Bad input through the CLI: exit code 2, the file and place on stderr, and no output files
// other than a truthful run.log.
#include "cli_runner.h"

#include <gtest/gtest.h>

#include <regex>

namespace {

using namespace protoplan::tests;

struct BadCase {
    std::string file;
    std::string place;    ///< "LINE:COL" expected after the file name
    std::string message;  ///< expected part of the message
};

void PrintTo(const BadCase& c, std::ostream* os) { *os << c.file; }

class BadStudy : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadStudy, ExitsWithTwoAndWritesOnlyTheLog) {
    const BadCase& c = GetParam();
    const std::string study = kSource + "/tests/data/bad_studies/" + c.file;
    const std::string out = freshDir("bad_" + c.file);
    const CliResult r = runCli({"run", QString::fromStdString(study), "--out", QString::fromStdString(out), "--quiet"});
    EXPECT_EQ(r.exitCode, 2) << r.err;
    EXPECT_NE(r.err.find(study + ":" + c.place + ": error: "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << r.err;
    EXPECT_EQ(listDir(out), std::vector<std::string>{"run.log"});
    const std::string log = readFile(out + "/run.log");
    EXPECT_NE(log.find("nothing was run"), std::string::npos) << log;
    EXPECT_NE(log.find(c.message), std::string::npos) << log;
    // validate agrees
    const CliResult v = runCli({"validate", QString::fromStdString(study)});
    EXPECT_EQ(v.exitCode, 2);
    EXPECT_NE(v.err.find(study + ":" + c.place + ": error: "), std::string::npos) << v.err;
}

INSTANTIATE_TEST_SUITE_P(
    Cli, BadStudy,
    ::testing::Values(
        BadCase{"syntax_error.json", "13:52", "not valid JSON: syntax error while parsing object"},
        BadCase{"unknown_key.json", "16:3", "unknown key \"simulaton\" in study; valid keys: protoplan, name"},
        BadCase{"wrong_type.json", "15:114", "\"max_iterations\" must be an integer, got string \"thirty\""},
        BadCase{"out_of_range.json", "16:32", "\"time_step\" must be in [1e-07, 0.1] s, got 0.5"},
        BadCase{"missing_mesh.json", "7:32", "mesh file \"meshes/no_such_peg.obj\" does not exist"},
        BadCase{"unknown_component.json", "15:53", "unknown collision backend \"fcll\"; available: fcl, overlap25d"},
        BadCase{"rejected_mesh_stl.json", "7:32", "could not be read by assimp: STL: Invalid number of vertices"},
        BadCase{"rejected_mesh_glb.json", "7:32", "car-compact_meshopt.glb\" could not be read by assimp"},
        BadCase{"empty.json", "1:1", "the study file is empty"},
        BadCase{"not_json.json", "1:1", "not valid JSON"},
        BadCase{"library_path.json", "15:53", "looks like a library path"},
        BadCase{"bad_material.json", "6:47", "material: \"opacity\" must be in [0, 1], got 1.5"},
        BadCase{"chain_goal_orientation.json", "9:58", "a chain's goal is a tip position; it has no orientation"},
        BadCase{"provider_refuses.json", "161:17", "sampler \"raster_strokes\": body \"car\" has no region named \"hood\"; its regions: driver_side"}),
    [](const auto& info) {
        std::string n = info.param.file.substr(0, info.param.file.find('.'));
        return n;
    });

TEST(BadCommandLine, UsageErrorsExitWithTwo) {
    EXPECT_EQ(runCli({"run", QString::fromStdString(kPegStudy)}).exitCode, 2);  // no --out
    EXPECT_EQ(runCli({"frobnicate"}).exitCode, 2);
    EXPECT_EQ(runCli({"run", QString::fromStdString(kPegStudy), "--out", "/tmp/x", "--seed", "-4"}).exitCode, 2);
    EXPECT_EQ(runCli({"validate", "a.json", "b.json"}).exitCode, 2);
    const auto missing = runCli({"validate", "/nonexistent/study.json"});
    EXPECT_EQ(missing.exitCode, 2);
    EXPECT_NE(missing.err.find("/nonexistent/study.json: error: study file does not exist"), std::string::npos) << missing.err;
}

}  // namespace
