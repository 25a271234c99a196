#include "assimp_importer.h"

#include <gtest/gtest.h>

#include <fstream>
#include <regex>

namespace {

using namespace protoplan;
using plugins::importer_assimp::AssimpImporter;

const std::string kData = PROTOPLAN_TEST_DATA_DIR;

sdk::ImportResult importFile(const std::string& path, double scale = 1, sdk::UpAxis up = sdk::UpAxis::Z) {
    sdk::ImportRequest req;
    req.file = path;
    req.scale = scale;
    req.upAxis = up;
    return AssimpImporter().import(req);
}

struct Verdict {
    std::string file;
    bool accept;
};

std::vector<Verdict> expectedVerdicts() {
    std::ifstream in(kData + "/stl_robustness/EXPECTED_assimp-5.2.5.txt");
    std::vector<Verdict> out;
    std::string line;
    const std::regex re(R"(^(ACCEPT|REJECT) ([^ :]+))");
    std::smatch m;
    while (std::getline(in, line))
        if (std::regex_search(line, m, re)) out.push_back({m[2], m[1] == "ACCEPT"});
    return out;
}

// The robustness set: every file either loads or fails with a clear error naming it; assimp's
// verdict from EXPECTED_assimp-5.2.5.txt holds, except that files whose triangles are all
// degenerate are errors here too (a mesh must have a surface).
TEST(ImporterAssimp, RobustnessSetMatchesTheExpectedVerdicts) {
    const auto verdicts = expectedVerdicts();
    ASSERT_GE(verdicts.size(), 25u);
    for (const auto& v : verdicts) {
        const std::string path = kData + "/stl_robustness/" + v.file;
        const auto r = importFile(path);
        if (v.accept) {
            EXPECT_EQ(r.status, sdk::ImportStatus::Loaded) << v.file << ": " << r.diagnostics.format();
            if (r.status == sdk::ImportStatus::Loaded) {
                EXPECT_FALSE(r.scene.bodies.at(0).mesh.empty()) << v.file;
            }
        } else {
            EXPECT_EQ(r.status, sdk::ImportStatus::Error) << v.file;
            ASSERT_EQ(r.diagnostics.items().size(), 1u) << v.file;
            const std::string& msg = r.diagnostics.items()[0].message;
            EXPECT_NE(msg.find(path), std::string::npos) << msg;
            EXPECT_TRUE(msg.find("could not be read by assimp") != std::string::npos ||
                        msg.find("contains no triangles") != std::string::npos) << msg;
        }
    }
}

TEST(ImporterAssimp, CubeIsClosedAfterWelding) {
    const auto r = importFile(kData + "/stl_robustness/polytopes/unitCube.ascii.stl");
    ASSERT_EQ(r.status, sdk::ImportStatus::Loaded);
    const auto& m = r.scene.bodies[0].mesh;
    EXPECT_EQ(m.vertices.size(), 8u);
    EXPECT_TRUE(sdk::isClosed(m));
    const auto mp = sdk::massProperties(m, 1.0);
    ASSERT_TRUE(mp);
    EXPECT_NEAR(mp->volume, sdk::bounds(m).extents().prod(), 1e-9);
}

TEST(ImporterAssimp, ScaleAndUpAxisAreApplied) {
    const std::string car = kData + "/car_glb/car-compact_plain.glb";
    const auto asIs = importFile(car);
    ASSERT_EQ(asIs.status, sdk::ImportStatus::Loaded) << asIs.diagnostics.format();
    const auto zUp = importFile(car, 0.5, sdk::UpAxis::Y);
    ASSERT_EQ(zUp.status, sdk::ImportStatus::Loaded);
    const sdk::Vec3 e0 = sdk::bounds(asIs.scene.bodies[0].mesh).extents();
    const sdk::Vec3 e1 = sdk::bounds(zUp.scene.bodies[0].mesh).extents();
    // y-up file: its +y becomes +z, its +z becomes -y; every length halves.
    EXPECT_NEAR(e1.x(), 0.5 * e0.x(), 1e-6);
    EXPECT_NEAR(e1.z(), 0.5 * e0.y(), 1e-6);
    EXPECT_NEAR(e1.y(), 0.5 * e0.z(), 1e-6);
    EXPECT_GT(e0.z(), e0.y());  // the car is longer (file z) than high (file y)
}

TEST(ImporterAssimp, CompressedGlbIsAClearError) {
    const std::string path = kData + "/car_glb/car-compact_meshopt.glb";
    const auto r = importFile(path);
    EXPECT_EQ(r.status, sdk::ImportStatus::Error);
    ASSERT_FALSE(r.diagnostics.items().empty());
    EXPECT_NE(r.diagnostics.items()[0].message.find(path), std::string::npos);
}

TEST(ImporterAssimp, MissingFileAndUnknownFormat) {
    EXPECT_EQ(importFile(kData + "/does_not_exist.obj").status, sdk::ImportStatus::NotFound);
    sdk::ImportRequest req;
    req.file = kData + "/README.md";
    EXPECT_FALSE(AssimpImporter().canImport(req));
    EXPECT_EQ(AssimpImporter().import(req).status, sdk::ImportStatus::NotHandled);
}

}  // namespace
