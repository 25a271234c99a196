// importer_moveit_scene on MotionBenchMaker UR5 planning scenes (tests/data/moveit, copied from
// shared/data/mbm_ur5) and on hand-written ones: bodies, names and poses; box vertices exactly
// where the primitive pose puts them; MoveIt's x, y, z, w quaternion order; tessellated
// volumes against the inscribed-polygon formulas; closed meshes; frames; located errors.
#include "moveit_scene_importer.h"

#include <gtest/gtest.h>

#include <cmath>

namespace {

using namespace protoplan;
using plugins::importer_moveit_scene::MoveitSceneImporter;
using plugins::importer_moveit_scene::MoveitSceneImporterProvider;
namespace fs = std::filesystem;

const fs::path kData = fs::path(PROTOPLAN_TEST_DATA_DIR) / "moveit";

sdk::ImportResult importScene(const fs::path& file, const nlohmann::json& options = nlohmann::json::object()) {
    sdk::ImportRequest req;
    req.file = file;
    req.options = sdk::ParamValues(options);
    return MoveitSceneImporter().import(req);
}

const sdk::ImportedBody& body(const sdk::SceneDescription& s, const std::string& name) {
    for (const auto& b : s.bodies)
        if (b.name == name) return b;
    ADD_FAILURE() << "no body " << name;
    static const sdk::ImportedBody none;
    return none;
}

double volume(const sdk::Mesh& m) {
    const auto mp = sdk::massProperties(m, 1.0);
    EXPECT_TRUE(mp) << "mesh is not closed or not outward";
    return mp ? mp->volume : 0;
}

// Area of the regular N-gon inscribed in the unit circle over the circle's: N/(2 pi) sin(2 pi/N).
double polygonRatio(int n) { return n / (2 * M_PI) * std::sin(2 * M_PI / n); }

// Corner i of a box of full extents e, in the order of sdk::makeBox.
sdk::Vec3 corner(int i, const sdk::Vec3& e) {
    return {(i & 1) ? 0.5 * e.x() : -0.5 * e.x(), (i & 2) ? 0.5 * e.y() : -0.5 * e.y(), (i & 4) ? 0.5 * e.z() : -0.5 * e.z()};
}

TEST(MoveitSceneImporter, BoxUr5SceneHasItsSevenObjectsInThePlanningFrame) {
    const auto r = importScene(kData / "box_ur5_scene0001.yaml");
    ASSERT_EQ(r.status, sdk::ImportStatus::Loaded) << r.diagnostics.format();
    EXPECT_FALSE(r.diagnostics.hasErrors());
    std::vector<std::string> names;
    for (const auto& b : r.scene.bodies) names.push_back(b.name);
    EXPECT_EQ(names, (std::vector<std::string>{"Can1", "base", "side_back", "side_cap", "side_front", "side_left", "side_right"}));
    EXPECT_EQ(r.scene.name, "box_ur5_scene0001");  // the file's name: "" is blank
    for (const auto& b : r.scene.bodies) {
        EXPECT_TRUE(sdk::isClosed(b.mesh)) << b.name;
        // No object poses in this file (older MoveIt): bodies sit at the planning frame.
        EXPECT_EQ(b.pose.position, sdk::Vec3::Zero()) << b.name;
    }
    // base: box [0.7, 0.7, 0.04] at its primitive pose; q = [x, y, z, w] from the file.
    const auto& base = body(r.scene, "base");
    ASSERT_EQ(base.mesh.vertices.size(), 8u);
    EXPECT_EQ(base.mesh.triangles.size(), 12u);
    const sdk::Vec3 e(0.7, 0.7, 0.04), p(0.4253973615572611, 0.5634741851920112, 0.3446793402225407);
    const sdk::Quat q = sdk::Quat(0.908948471912445, 0, 0, 0.4169084736582254).normalized();  // (w, x, y, z)
    for (int i = 0; i < 8; ++i) EXPECT_LT((base.mesh.vertices[i] - (q * corner(i, e) + p)).norm(), 1e-12) << i;
    EXPECT_NEAR(volume(base.mesh), 0.7 * 0.7 * 0.04, 1e-15);
    // Turned about z only: its top and bottom are horizontal, 0.02 above and below the centre.
    const sdk::Aabb wb = sdk::worldBounds(base.mesh, base.pose);
    EXPECT_NEAR(wb.max.z(), p.z() + 0.02, 1e-12);
    EXPECT_NEAR(wb.min.z(), p.z() - 0.02, 1e-12);
    // Can1: cylinder [height 0.14, radius 0.03], 32 sides by default.
    EXPECT_NEAR(volume(body(r.scene, "Can1").mesh), 0.14 * M_PI * 0.03 * 0.03 * polygonRatio(32), 1e-15);
}

TEST(MoveitSceneImporter, TablePickObjectPosesCarryTheirPrimitives) {
    // Newer MoveIt: the object pose places the object; primitive poses are relative to it.
    const auto r = importScene(kData / "table_pick_ur5_scene0001.yaml");
    ASSERT_EQ(r.status, sdk::ImportStatus::Loaded) << r.diagnostics.format();
    EXPECT_EQ(r.scene.bodies.size(), 12u);
    const double floor = 0.08705641176758652;
    const auto& top = body(r.scene, "table_top");
    EXPECT_LT((top.pose.position - sdk::Vec3(-0.08882545052091238, -0.0838528117056479, floor)).norm(), 1e-15);
    EXPECT_NEAR(top.pose.orientation.z(), 0.9972514405491772, 1e-15);
    EXPECT_NEAR(top.pose.orientation.w(), 0.07409159414259424, 1e-15);
    // The top's centre is the primitive position (1.05, 0, 0.7) in the object frame.
    const sdk::Aabb local = sdk::bounds(top.mesh);
    EXPECT_LT((0.5 * (local.min + local.max) - sdk::Vec3(1.05, 0, 0.7)).norm(), 1e-12);
    EXPECT_LT((local.max - local.min - sdk::Vec3(1.2, 2, 0.04)).norm(), 1e-12);
    // All poses turn about z, so heights add: legs stand on the floor of the object poses, the
    // top is 0.72 above it and the cube (0.25, centred 0.85 up) rests 5 mm above the top.
    const double topZ = sdk::worldBounds(top.mesh, top.pose).max.z();
    EXPECT_NEAR(topZ, floor + 0.72, 1e-12);
    const auto& leg = body(r.scene, "table_leg_left_back");
    EXPECT_NEAR(sdk::worldBounds(leg.mesh, leg.pose).min.z(), floor, 1e-12);
    const auto& cube = body(r.scene, "Cube");
    EXPECT_NEAR(sdk::worldBounds(cube.mesh, cube.pose).min.z() - topZ, 0.005, 1e-12);
    for (const auto& b : r.scene.bodies) EXPECT_TRUE(sdk::isClosed(b.mesh)) << b.name;
}

TEST(MoveitSceneImporter, XyzwQuaternionTurnsTheLongAxisFromXToY) {
    // long_box: [0.4, 0.2, 0.1] turned 90 degrees about z by {x: 0, y: 0, z: s, w: s}. Read as
    // w, x, y, z it would be a half turn about (0, 1, 1) and the long axis would stay on x.
    const auto r = importScene(kData / "shapes.yaml");
    ASSERT_EQ(r.status, sdk::ImportStatus::Loaded) << r.diagnostics.format();
    const auto& b = body(r.scene, "long_box");
    const sdk::Aabb bb = sdk::bounds(b.mesh);
    EXPECT_NEAR(bb.max.x() - bb.min.x(), 0.2, 1e-12);
    EXPECT_NEAR(bb.max.y() - bb.min.y(), 0.4, 1e-12);
    EXPECT_NEAR(bb.max.z() - bb.min.z(), 0.1, 1e-12);
    // Rz(90): (x, y, z) -> (-y, x, z), then the position [1, 2, 3].
    ASSERT_EQ(b.mesh.vertices.size(), 8u);
    for (int i = 0; i < 8; ++i) {
        const sdk::Vec3 c = corner(i, {0.4, 0.2, 0.1});
        EXPECT_LT((b.mesh.vertices[i] - sdk::Vec3(1 - c.y(), 2 + c.x(), 3 + c.z())).norm(), 1e-12) << i;
    }
}

TEST(MoveitSceneImporter, CylindersAndConesHaveTheInscribedPolygonsVolume) {
    for (const int n : {32, 12, 5}) {
        const auto r = n == 32 ? importScene(kData / "shapes.yaml") : importScene(kData / "shapes.yaml", {{"segments", n}});
        ASSERT_EQ(r.status, sdk::ImportStatus::Loaded) << r.diagnostics.format();
        // A prism (pyramid) over the inscribed n-gon: exactly ratio * the round solid.
        const auto& can = body(r.scene, "can").mesh;
        const double h = 0.3, rad = 0.05;
        EXPECT_TRUE(sdk::isClosed(can));
        EXPECT_EQ(can.triangles.size(), std::size_t(4 * n));
        EXPECT_NEAR(volume(can) / (M_PI * rad * rad * h), polygonRatio(n), 1e-12) << n;
        const sdk::Aabb cb = sdk::bounds(can);
        EXPECT_NEAR(cb.min.z(), -h / 2, 1e-15);  // centred, as shape_msgs defines it
        EXPECT_NEAR(cb.max.z(), h / 2, 1e-15);
        EXPECT_NEAR(cb.max.x(), rad, 1e-15);  // a vertex at angle 0, all on the circle
        for (const auto& v : can.vertices) {
            if (v.head<2>().norm() > 0) {
                EXPECT_NEAR(v.head<2>().norm(), rad, 1e-15);
            }
        }
        const auto& cone = body(r.scene, "funnel").mesh;
        EXPECT_TRUE(sdk::isClosed(cone));
        EXPECT_EQ(cone.triangles.size(), std::size_t(2 * n));
        EXPECT_NEAR(volume(cone) / (M_PI * 0.1 * 0.1 * 0.2 / 3), polygonRatio(n), 1e-12) << n;
        // Tip up at +h/2, base at -h/2: the centroid a quarter of the way up from the base.
        const auto mp = sdk::massProperties(cone, 1.0);
        ASSERT_TRUE(mp);
        EXPECT_NEAR(mp->centerOfMass.z(), -0.1 + 0.2 / 4, 1e-12);
    }
    // 32 sides fall short of the round cylinder by 1 - 0.99359 = 0.64 %.
    EXPECT_NEAR(1 - polygonRatio(32), 0.0064, 0.0001);
}

TEST(MoveitSceneImporter, SpheresAreInscribedConvexIcospheres) {
    for (const int s : {3, 1}) {
        const auto r = s == 3 ? importScene(kData / "shapes.yaml") : importScene(kData / "shapes.yaml", {{"sphere_subdivisions", s}});
        ASSERT_EQ(r.status, sdk::ImportStatus::Loaded) << r.diagnostics.format();
        const auto& ball = body(r.scene, "ball");
        // [0, 0, 0, 1.0005] is within 1e-3 of unit: normalised to the identity.
        EXPECT_NEAR(ball.pose.orientation.w(), 1.0, 1e-15);
        EXPECT_LT((ball.pose.position - sdk::Vec3(0, 0, 1)).norm(), 1e-15);
        const auto& m = ball.mesh;
        const double rad = 0.1;
        EXPECT_TRUE(sdk::isClosed(m));
        EXPECT_EQ(m.triangles.size(), std::size_t(20) << (2 * s));
        for (const auto& v : m.vertices) EXPECT_NEAR(v.norm(), rad, 1e-15);
        // Vertices on the sphere: the polyhedron lies inside it. It is convex (checked), so it
        // holds the ball of radius rIn = the least distance of a face plane from the centre.
        double rIn = rad;
        for (const auto& t : m.triangles) {
            const sdk::Vec3 a = m.vertices[t[0]], nrm = (m.vertices[t[1]] - a).cross(m.vertices[t[2]] - a).normalized();
            rIn = std::min(rIn, nrm.dot(a));
            for (const auto& v : m.vertices) ASSERT_LE(nrm.dot(v - a), 1e-15);
        }
        const double v = volume(m), round = 4.0 / 3 * M_PI * rad * rad * rad;
        EXPECT_LE(v, round);
        EXPECT_GE(v, round * std::pow(rIn / rad, 3));
        if (s == 3) {
            EXPECT_GT(v / round, 0.99);  // 1280 triangles: within 1 %
        }
    }
}

TEST(MoveitSceneImporter, MeshesFramesPlanesAndRemove) {
    const auto r = importScene(kData / "shapes.yaml");
    ASSERT_EQ(r.status, sdk::ImportStatus::Loaded) << r.diagnostics.format();
    EXPECT_EQ(r.scene.name, "shapes");
    EXPECT_EQ(r.scene.bodies.size(), 5u);  // "gone" has operation 1 (REMOVE)
    for (const auto& b : r.scene.bodies) EXPECT_NE(b.name, "gone");
    // tetra: a shape_msgs/Mesh (map and list vertices, both triangle spellings) in frame
    // "table" = translation (1, 0, 0.5), Rz(90); object pose (0.1, 0, 0) in that frame.
    const auto& t = body(r.scene, "tetra");
    EXPECT_TRUE(sdk::isClosed(t.mesh));
    EXPECT_NEAR(volume(t.mesh), 1.0 / 6, 1e-15);
    EXPECT_LT((t.pose.position - sdk::Vec3(1, 0.1, 0.5)).norm(), 1e-15);
    EXPECT_LT((t.pose.transformVector(sdk::Vec3::UnitX()) - sdk::Vec3::UnitY()).norm(), 1e-15);
    const std::string m = r.diagnostics.format();
    const std::string file = (kData / "shapes.yaml").string();
    EXPECT_NE(m.find(file + ":49:9: warning: collision object \"tetra\": 1 plane skipped: an infinite plane"), std::string::npos) << m;
    EXPECT_NE(m.find(file + ":54:18: note: collision object \"gone\" has operation REMOVE; it is not imported"), std::string::npos) << m;
}

struct Broken {
    std::string file, expected;
};

class BrokenMoveitScene : public ::testing::TestWithParam<Broken> {};

TEST_P(BrokenMoveitScene, IsAnErrorAtItsLineAndColumn) {
    const auto r = importScene(kData / GetParam().file);
    EXPECT_EQ(r.status, sdk::ImportStatus::Error);
    EXPECT_TRUE(r.scene.bodies.empty());
    const std::string m = r.diagnostics.format();
    EXPECT_NE(m.find((kData / GetParam().file).string() + GetParam().expected), std::string::npos) << m;
}

INSTANTIATE_TEST_SUITE_P(
    Files, BrokenMoveitScene,
    ::testing::Values(
        Broken{"broken_syntax.yaml", ":7:22: error: not valid YAML: end of sequence flow not found"},
        Broken{"wrong_dimensions.yaml", ":6:23: error: collision object \"plank\": primitives[0] (box) needs 3 dimensions "
                                        "[x, y, z], got 2"},
        Broken{"unknown_type.yaml", ":5:17: error: collision object \"ring\": primitives[0]: unknown type \"torus\"; valid "
                                    "types: box (1), sphere (2), cylinder (3), cone (4)"},
        Broken{"negative_size.yaml", ":6:29: error: collision object \"can\": primitives[0] (cylinder) radius must be "
                                     "positive, got -0.05; dimensions are [height, radius] in metres"},
        Broken{"pose_count.yaml", ":8:9: error: collision object \"pair\": 2 primitives but 1 primitive_poses; each entry of "
                                  "\"primitives\" needs the pose at the same place in \"primitive_poses\""},
        Broken{"bad_triangle.yaml", ":8:38: error: collision object \"tetra\": meshes[0] triangle 1 has vertex index 4, but "
                                    "the mesh has 4 vertices (valid: 0 to 3)"},
        Broken{"zero_quaternion.yaml", ":8:24: error: collision object \"box\": primitive_poses[0] orientation [0, 0, 0, 0] "
                                       "is the zero quaternion"},
        Broken{"non_unit_quaternion.yaml", ":8:24: error: collision object \"box\": primitive_poses[0] orientation "
                                           "[0, 0, 0.5, 0.5] has norm 0.707107; it must be a unit quaternion [x, y, z, w]"},
        Broken{"unknown_frame.yaml", ":10:19: error: collision object \"box\": header.frame_id \"shelf\" is not a known "
                                     "frame; known frames: world (the planning frame \"world\" and the frames of "
                                     "fixed_frame_transforms)"}),
    [](const auto& info) { return info.param.file.substr(0, info.param.file.find('.')); });

TEST(MoveitSceneImporter, LeavesOtherFilesToOtherImporters) {
    // YAML without a top-level `world` is not a planning scene: not claimed, nothing said.
    const auto request = importScene(kData / "not_a_scene.yaml");
    EXPECT_EQ(request.status, sdk::ImportStatus::NotHandled);
    EXPECT_TRUE(request.diagnostics.empty()) << request.diagnostics.format();
    const auto urdf = importScene(fs::path(PROTOPLAN_SOURCE_DIR) / "tests/data/urdf/primitives.urdf");
    EXPECT_EQ(urdf.status, sdk::ImportStatus::NotHandled);
    EXPECT_EQ(importScene(kData / "no_such_scene.yaml").status, sdk::ImportStatus::NotFound);
    sdk::ImportRequest req;
    req.file = kData / "box_ur5_scene0001.YML";
    EXPECT_TRUE(MoveitSceneImporter().canImport(req));
    req.file = kData / "box_ur5_scene0001.json";
    EXPECT_FALSE(MoveitSceneImporter().canImport(req));
    // Metres and +z up by definition.
    req.file = kData / "box_ur5_scene0001.yaml";
    req.scale = 0.001;
    const auto scaled = MoveitSceneImporter().import(req);
    EXPECT_EQ(scaled.status, sdk::ImportStatus::Error);
    EXPECT_NE(scaled.diagnostics.format().find("\"scale\" and \"up_axis\" do not apply"), std::string::npos);
}

TEST(MoveitSceneImporter, ProviderDeclaresSceneAndItsTessellationParameters) {
    const MoveitSceneImporterProvider provider;
    const auto info = provider.info();
    EXPECT_EQ(info.name, "moveit_scene");
    EXPECT_EQ(info.capabilities, std::vector<std::string>{"scene"});
    std::vector<std::string> names;
    for (const auto& p : info.parameters) names.push_back(p.name);
    EXPECT_EQ(names, (std::vector<std::string>{"segments", "sphere_subdivisions", "root_frame"}));
    EXPECT_EQ(info.parameters[0].defaultValue, 32);
    // The study compiler creates importers with no values (defaults), then imports.
    sdk::ImportRequest req;
    req.file = kData / "box_ur5_scene0001.yaml";
    const auto plain = provider.create(sdk::ParamValues())->import(req);
    ASSERT_EQ(plain.status, sdk::ImportStatus::Loaded) << plain.diagnostics.format();
    EXPECT_EQ(body(plain.scene, "Can1").mesh.triangles.size(), 4u * 32);
    const auto coarse = provider.create(sdk::ParamValues(nlohmann::json{{"segments", 8}}))->import(req);
    ASSERT_EQ(coarse.status, sdk::ImportStatus::Loaded) << coarse.diagnostics.format();
    EXPECT_EQ(body(coarse.scene, "Can1").mesh.triangles.size(), 4u * 8);
}

}  // namespace
