// `protoplan inspect` on meshes nobody here wrote (tests/data/stl_robustness: the STL loader
// robustness set from shared/data, and the rocky tunnel of scenes/) and on a study.
#include "cli_runner.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace {

using namespace protoplan::tests;

const std::string kStl = std::string(PROTOPLAN_TEST_DATA_DIR) + "/stl_robustness/";

nlohmann::json inspectJson(const std::string& path, CliResult& r) {
    r = runCli({"inspect", QString::fromStdString(path), "--json"});
    if (r.exitCode != 0) return nullptr;
    return nlohmann::json::parse(r.out);
}

// Every file of the set: those assimp reads are inspected, the others are refused with a
// message that names the file; none crashes or hangs.
TEST(Inspect, EveryFileOfTheRobustnessSetIsInspectedOrRefusedByName) {
    std::ifstream expected(kStl + "EXPECTED_assimp-5.2.5.txt");
    ASSERT_TRUE(expected) << kStl;
    std::string line;
    int files = 0;
    while (std::getline(expected, line)) {
        std::istringstream s(line);
        std::string verdict, file;
        s >> verdict >> file;
        if (file.empty()) continue;
        if (file.back() == ':') file.pop_back();
        ++files;
        CliResult r;
        const auto j = inspectJson(kStl + file, r);
        if (verdict == "ACCEPT") {
            ASSERT_EQ(r.exitCode, 0) << file << ": " << r.err;
            EXPECT_GE(j["triangles"].get<int>(), 1) << file;
            EXPECT_TRUE(j.contains("closed")) << file;
        } else {
            EXPECT_EQ(r.exitCode, 2) << file << ": " << r.out;
            EXPECT_NE(r.err.find(file), std::string::npos) << r.err;
        }
    }
    EXPECT_EQ(files, 31);
}

TEST(Inspect, AUnitCubeHasItsVolumeCentreAndWalls) {
    CliResult r;
    const auto j = inspectJson(kStl + "polytopes/unitCube.ascii.stl", r);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_EQ(j["triangles"], 12);
    EXPECT_EQ(j["closed"], true);
    EXPECT_EQ(j["boundary_edges"], 0);
    EXPECT_EQ(j["non_manifold_edges"], 0);
    EXPECT_NEAR(j["volume_m3"].get<double>(), 1.0, 1e-12);
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(j["center_of_mass"][a].get<double>(), 0.5, 1e-12);
    EXPECT_NEAR(j["thinnest_wall"]["thickness"].get<double>(), 1.0, 1e-9);
    EXPECT_EQ(j["bounds"]["extents"], (nlohmann::json{1.0, 1.0, 1.0}));
    EXPECT_NE(j["units_guess"].get<std::string>().find("metres"), std::string::npos);
    // The largest ball inside a unit cube has radius 1/2 (within a voxel of 1/64).
    EXPECT_NEAR(j["free_space"]["largest_sphere_radius"].get<double>(), 0.5, 1.0 / 64);
}

TEST(Inspect, OpenAndDegenerateMeshesSaySo) {
    CliResult r;
    auto j = inspectJson(kStl + "broken/singleFace.ascii.stl", r);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_EQ(j["closed"], false);
    EXPECT_EQ(j["boundary_edges"], 3);
    EXPECT_TRUE(j["volume_m3"].is_null());
    EXPECT_TRUE(j.contains("surface_centroid"));
    j = inspectJson(kStl + "polytopes/cubeLarge.ascii.stl", r);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const double largest = j["bounds"]["extents"][0].get<double>();
    if (largest >= 200) {
        EXPECT_NE(j["units_guess"].get<std::string>().find("millimetres"), std::string::npos) << j["units_guess"];
    }
}

// The rocky tunnel (open at both ends, holes, non-manifold flakes): two large openings at its
// ends, and a passage between them narrower than its widest place.
TEST(Inspect, ATunnelHasItsOpeningsAndNarrowestPassage) {
    CliResult r;
    const auto j = inspectJson(kSource + "/scenes/cable_tunnel_rock/meshes/rock_tunnel.obj", r);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_EQ(j["closed"], false);
    EXPECT_GT(j["non_manifold_edges"].get<int>(), 0);
    ASSERT_GE(j["openings"].size(), 2u);
    // The ends: x = 0 and x = 4, radius about 0.6 m.
    const double x0 = j["openings"][0]["center"][0].get<double>(), x1 = j["openings"][1]["center"][0].get<double>();
    EXPECT_NEAR(std::min(x0, x1), 0.0, 0.05);
    EXPECT_NEAR(std::max(x0, x1), 4.0, 0.05);
    EXPECT_GT(j["openings"][0]["radius"].get<double>(), 0.4);
    const auto& f = j["free_space"];
    ASSERT_TRUE(f.contains("narrowest_passage")) << f;
    const double narrow = f["narrowest_passage"]["radius"].get<double>();
    EXPECT_GT(narrow, 0.1);
    EXPECT_LE(narrow, f["largest_sphere_radius"].get<double>());
    EXPECT_GT(f["narrowest_passage"]["path_length"].get<double>(), 3.5);
}

TEST(Inspect, AStudyListsItsBodiesAndStartClearances) {
    CliResult r;
    const auto j = inspectJson(kPegStudy, r);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    ASSERT_EQ(j["bodies"].size(), 2u);
    EXPECT_EQ(j["bodies"][0]["name"], "peg");
    EXPECT_EQ(j["bodies"][0]["role"], "robot");
    EXPECT_EQ(j["bodies"][1]["closed"], true);
    ASSERT_EQ(j["start_clearances"].size(), 1u);
    // The peg's radial play in its hole: about 0.108 mm.
    EXPECT_NEAR(j["start_clearances"][0]["distance_m"].get<double>(), 1.08e-4, 0.1e-4);
    const CliResult text = runCli({"inspect", QString::fromStdString(kPegStudy)});
    EXPECT_NE(text.out.find("peg - hole_block: 0.0001"), std::string::npos) << text.out;
}

TEST(Inspect, BadInputIsRefusedWithTheFileNamed) {
    CliResult r = runCli({"inspect", "/nonexistent/part.stl"});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_NE(r.err.find("/nonexistent/part.stl: no such file"), std::string::npos) << r.err;
    r = runCli({"inspect", QString::fromStdString(kStl)});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_NE(r.err.find("is a directory"), std::string::npos) << r.err;
    r = runCli({"inspect", QString::fromStdString(kStl + "broken/empty.stl")});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_NE(r.err.find("empty.stl"), std::string::npos) << r.err;
    r = runCli({"inspect", QString::fromStdString(kStl + "polytopes/cube.bin.stl"), "--scale", "-1"});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_NE(r.err.find("--scale must be a positive number"), std::string::npos) << r.err;
}

}  // namespace
