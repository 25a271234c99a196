#include "study/study_loader.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>

namespace {

using namespace protoplan;
using app::loadStudy;
using app::PluginRegistry;

const std::string kBad = std::string(PROTOPLAN_TEST_DATA_DIR) + "/bad_studies/";

class StudyLoader : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        registry_ = new PluginRegistry;
        registry_->loadDirectories({PROTOPLAN_PLUGIN_DIR});
    }
    static void TearDownTestSuite() { delete registry_; }

    // All errors, formatted, one per line.
    std::string errors(const std::string& path) {
        auto s = loadStudy(path, *registry_);
        EXPECT_FALSE(s.ok());
        EXPECT_FALSE(s.model);
        return s.diagnostics.format();
    }
    static PluginRegistry* registry_;
};

PluginRegistry* StudyLoader::registry_ = nullptr;

void expectContains(const std::string& text, const std::string& part) {
    EXPECT_NE(text.find(part), std::string::npos) << "expected\n  " << part << "\nin\n" << text;
}

TEST_F(StudyLoader, ShippedPegStudyCompiles) {
    auto s = loadStudy(std::string(PROTOPLAN_SOURCE_DIR) + "/scenes/peg_removal/study.json", *registry_);
    ASSERT_TRUE(s.ok()) << s.diagnostics.format();
    const auto& m = *s.model;
    ASSERT_EQ(m.bodies.size(), 2u);
    EXPECT_EQ(m.robots.at(0).name, "peg");
    EXPECT_EQ(m.collisionPairs.size(), 1u);
    EXPECT_EQ(m.constraints.size(), 2u);
    EXPECT_EQ(m.robots[0].waypoints.size(), 2u);
    EXPECT_NEAR(m.robots[0].goal.position.z(), 0.06, 1e-15);
    const auto& peg = m.bodies[m.robots[0].referenceBody];
    EXPECT_TRUE(peg.closed);
    // At most a 288-gon prism of circumradius 5.9915 mm and 50 mm length at 8000 kg/m^3; the
    // tip is chamfered (a 5.49 mm ring), which takes off less than 1 %.
    const double area = 0.5 * 288 * std::pow(5.9915e-3, 2) * std::sin(2 * M_PI / 288);
    EXPECT_LT(peg.mass, 8000 * area * 0.05);
    EXPECT_GT(peg.mass, 0.99 * 8000 * area * 0.05);
    EXPECT_NEAR(peg.centerOfMass.z(), 0.025, 0.5e-3);  // shifted up a little by the chamfer
    EXPECT_EQ(m.sampler.name, "waypoints");
    EXPECT_EQ(m.solver.params.getInt("max_iterations"), 30);
}

TEST_F(StudyLoader, SyntaxErrorAtItsLineAndColumn) {
    expectContains(errors(kBad + "syntax_error.json"),
                   kBad + "syntax_error.json:13:52: error: not valid JSON: syntax error while parsing object - "
                          "unexpected ']'; expected '}'");
}

TEST_F(StudyLoader, UnknownKeyListsTheValidKeys) {
    expectContains(errors(kBad + "unknown_key.json"),
                   kBad + "unknown_key.json:16:3: error: /simulaton: unknown key \"simulaton\" in study; valid keys: "
                          "protoplan, name, description, seed, scene, constraints, components, simulation, outputs");
}

TEST_F(StudyLoader, WrongTypeNamesTheType) {
    expectContains(errors(kBad + "wrong_type.json"),
                   "wrong_type.json:15:114: error: /components/solver/max_iterations: solver \"gauss_seidel\": "
                   "\"max_iterations\" must be an integer, got string \"thirty\"");
}

TEST_F(StudyLoader, OutOfRangeGivesTheRange) {
    expectContains(errors(kBad + "out_of_range.json"),
                   "out_of_range.json:16:32: error: /simulation/time_step: simulation: \"time_step\" must be in "
                   "[1e-07, 0.1] s, got 0.5");
}

TEST_F(StudyLoader, MissingMeshFile) {
    const std::string e = errors(kBad + "missing_mesh.json");
    expectContains(e, "missing_mesh.json:7:32: error: /scene/robots/0/mesh: robot \"peg\": mesh file "
                      "\"meshes/no_such_peg.obj\" does not exist (looked for " + kBad + "meshes/no_such_peg.obj)");
}

TEST_F(StudyLoader, UnknownComponentListsTheAvailableOnes) {
    expectContains(errors(kBad + "unknown_component.json"),
                   "unknown_component.json:15:53: error: /components/collision: unknown collision backend \"fcll\"; "
                   "available: fcl");
}

TEST_F(StudyLoader, MeshesAssimpRejects) {
    const std::string stl = errors(kBad + "rejected_mesh_stl.json");
    expectContains(stl, "rejected_mesh_stl.json:7:32: error: /scene/robots/0/mesh: robot \"peg\": mesh file");
    expectContains(stl, "twoVertices.ascii.stl\" could not be read by assimp: STL: Invalid number of vertices");
    const std::string glb = errors(kBad + "rejected_mesh_glb.json");
    expectContains(glb, "rejected_mesh_glb.json:7:32: error: /scene/robots/0/mesh: robot \"peg\": mesh file");
    expectContains(glb, "car-compact_meshopt.glb\" could not be read by assimp");
}

TEST_F(StudyLoader, EmptyAndNotJson) {
    expectContains(errors(kBad + "empty.json"), "empty.json:1:1: error: the study file is empty");
    expectContains(errors(kBad + "not_json.json"), "not_json.json:1:1: error: not valid JSON: syntax error while "
                                                   "parsing value - invalid literal");
}

TEST_F(StudyLoader, LibraryPathsAreRefused) {
    expectContains(errors(kBad + "library_path.json"),
                   "library_path.json:15:53: error: /components/collision: \"../../lib/protoplan/plugins/"
                   "collision_fcl.so\" looks like a library path; a study names components by kind and name only");
}

TEST_F(StudyLoader, EveryProblemIsReportedAtOnce) {
    const std::string dir = std::filesystem::temp_directory_path() / ("protoplan_study_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    const std::string path = dir + "/many.json";
    std::ofstream(path) << R"({"protoplan": 2, "name": 5,
      "scene": {"robots": [{"name": "a", "mesh": "x.obj", "goal": {"position": [0, 0]}}]},
      "constraints": [{"type": "goal_atraction", "robot": "a"}, {"type": "goal_attraction", "robot": "b"}],
      "components": {"dynamics": "rigid", "collision": {"name": "fcl", "library": "/x.so"}, "solver": "gs"}})";
    const std::string e = errors(path);
    expectContains(e, "/protoplan: unsupported study format version 2; this program reads version 1");
    expectContains(e, "/name: study: \"name\" must be a string, got number 5");
    expectContains(e, "/scene/robots/0/goal/position: robot \"a\" goal: \"position\" must be [x, y, z], got array [0,0]");
    expectContains(e, "/constraints/0/type: unknown constraint type \"goal_atraction\"; available: aim, "
                      "cable_guidance, deformable_non_penetration, goal_attraction, joint_attraction, joint_limits, joint_path_following, joints, material_limits, "
                      "non_penetration, path_following, point_distance, point_planar_angle, pose_following, surface_repulsion, surface_tension, "
                      "torsion_springs, volume_preservation");
    expectContains(e, "/constraints/1/robot: constraint \"goal_attraction\": \"robot\": no robot named \"b\"; robots in "
                      "this study: a");
    expectContains(e, "/components/collision/library: a study names components by kind and name, never by a library path");
    expectContains(e, "/components/solver: unknown solver \"gs\"; available: gauss_seidel");
    expectContains(e, "/scene/robots/0/mesh: robot \"a\": mesh file \"x.obj\" does not exist (looked for " + dir +
                          "/x.obj)");
    std::filesystem::remove_all(dir);
}

// components.importers reaches the importer before anything is imported: the MoveIt scene's
// cylinders have as many sides as the study asks for.
TEST_F(StudyLoader, ImporterParametersComeFromTheStudy) {
    const std::string dir = std::filesystem::temp_directory_path() / ("protoplan_importers_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    auto study = [&](const nlohmann::json& importers) {
        nlohmann::json j = {
            {"protoplan", 1},
            {"name", "importers"},
            {"scene",
             {{"robots", {{{"name", "a"},
                           {"mesh", std::string(PROTOPLAN_SOURCE_DIR) + "/scenes/peg_removal/meshes/round_peg_12mm_loose.obj"},
                           {"start", {{"position", {0, 0, 2}}}},
                           {"goal", {{"position", {0, 0, 2.1}}}}}}},
              {"obstacles", {{{"name", "scene"}, {"mesh", std::string(PROTOPLAN_TEST_DATA_DIR) + "/moveit/shapes.yaml"}}}}}},
            {"components", {{"dynamics", "rigid"}, {"collision", "fcl"}, {"solver", "gauss_seidel"}}}};
        if (!importers.is_null()) j["components"]["importers"] = importers;
        const std::string path = dir + "/study.json";
        std::ofstream(path) << j.dump(2);
        return loadStudy(path, *registry_);
    };
    const auto plain = study(nullptr), fine = study({{"moveit_scene", {{"segments", 96}}}});
    ASSERT_TRUE(plain.ok()) << plain.diagnostics.format();
    ASSERT_TRUE(fine.ok()) << fine.diagnostics.format();
    const auto triangles = [](const app::LoadedStudy& s) { return s.model->bodies[std::size_t(s.model->findBody("scene"))].mesh->triangleCount(); };
    EXPECT_GT(triangles(fine), triangles(plain));  // 96 sides instead of the default 32
    const auto bad = study({{"moveit_scene", {{"segments", 2}}}, {"no_such_importer", nlohmann::json::object()}});
    ASSERT_FALSE(bad.ok());
    const std::string e = bad.diagnostics.format();
    expectContains(e, "/components/importers/moveit_scene/segments");
    expectContains(e, "/components/importers/no_such_importer: unknown importer \"no_such_importer\"; available: ");
    std::filesystem::remove_all(dir);
}

// A robot entry is built by the robot kind whose key it holds; none, or two, is an error at the
// entry that names the kinds.
TEST_F(StudyLoader, ARobotEntryNeedsTheKeyOfOneKind) {
    const std::string dir = std::filesystem::temp_directory_path() / ("protoplan_kinds_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    const std::string path = dir + "/study.json";
    std::ofstream(path) << R"({"protoplan": 1, "name": "kinds",
      "scene": {"robots": [{"name": "a", "goal": {"position": [0, 0, 1]}},
                           {"name": "b", "mesh": "x.obj", "chain": {"links": 3}, "goal": {"position": [0, 0, 1]}}]},
      "components": {"dynamics": "rigid", "collision": "fcl", "solver": "gauss_seidel"}})";
    const std::string e = errors(path);
    expectContains(e, "/scene/robots/0: robot \"a\" needs one of the keys that say what kind of robot it is: cable, chain, mesh, urdf");
    expectContains(e, "/scene/robots/1: robot \"b\": the entry holds the keys of 2 robot kinds (chain, mesh); a robot is of one kind: "
                      "cable, chain, mesh, urdf");
    std::filesystem::remove_all(dir);
}

}  // namespace
