// importer_sdf_world on the AWS RoboMaker small house (resources/worlds/small_house, copied from shared/data/building_aws_small_house:
// 87 included models with Collada collision meshes) and on the small worlds of tests/data/sdf:
// include resolution, pose composition (include, model, link, collision, frames), primitives,
// mesh scale, and located errors and warnings.
#include "assimp_importer.h"
#include "sdf_world_importer.h"

#include "protoplan/mesh.h"
#include "protoplan/util/pose_params.h"

#include <gtest/gtest.h>

#include <iostream>

namespace {

using namespace protoplan;
namespace fs = std::filesystem;

const fs::path kData = fs::path(PROTOPLAN_TEST_DATA_DIR) / "sdf";

sdk::ImportResult importSdf(const fs::path& file, std::vector<fs::path> roots = {}) {
    sdk::ImportRequest req;
    req.file = file;
    req.searchRoots = std::move(roots);
    req.importNested = [](const sdk::ImportRequest& r) { return plugins::importer_assimp::AssimpImporter().import(r); };
    return plugins::importer_sdf_world::SdfWorldImporter().import(req);
}

const sdk::ImportedBody* body(const sdk::SceneDescription& s, const std::string& name) {
    for (const auto& b : s.bodies)
        if (b.name == name) return &b;
    ADD_FAILURE() << "no body " << name;
    return nullptr;
}

sdk::Aabb worldBox(const sdk::ImportedBody& b) { return sdk::worldBounds(b.mesh, b.pose); }

sdk::Mesh merged(const sdk::SceneDescription& s) {
    sdk::Mesh m;
    for (const auto& b : s.bodies) sdk::append(m, sdk::transformed(b.mesh, b.pose));
    return m;
}

void expectBox(const sdk::Aabb& box, const sdk::Vec3& lo, const sdk::Vec3& hi, double tol) {
    for (int i = 0; i < 3; ++i) {
        EXPECT_NEAR(box.min[i], lo[i], tol) << "min along axis " << i;
        EXPECT_NEAR(box.max[i], hi[i], tol) << "max along axis " << i;
    }
}

const sdk::Diagnostic* find(const sdk::Diagnostics& d, sdk::Severity severity, const std::string& text) {
    for (const auto& x : d.items())
        if (x.severity == severity && x.message.find(text) != std::string::npos) return &x;
    return nullptr;
}

// The world as copied into the repository (resources/worlds/small_house, MIT-0, from
// shared/data/building_aws_small_house).
fs::path smallHouse() {
    return (fs::path(PROTOPLAN_SOURCE_DIR) / "resources/worlds/small_house/worlds/small_house.world").lexically_normal();
}

// That no other importer claims these files is checked in test_sdf_claims.cpp (test_plugins,
// which links every importer); this executable links importer_sdf_world and assimp only.
TEST(SdfWorldImporter, ClaimsWorldAndSdfFilesOnly) {
    const plugins::importer_sdf_world::SdfWorldImporter sdf;
    sdk::ImportRequest req;
    for (const char* f : {"a.world", "b.SDF", "c.sdf"}) {
        req.file = f;
        EXPECT_TRUE(sdf.canImport(req)) << f;
        EXPECT_FALSE(plugins::importer_assimp::AssimpImporter().canImport(req)) << f;
    }
    for (const char* f : {"a.urdf", "b.dae", "c.yaml", "world"}) {
        req.file = f;
        EXPECT_FALSE(sdf.canImport(req)) << f;
    }
    const auto info = plugins::importer_sdf_world::SdfWorldImporterProvider().info();
    EXPECT_EQ(info.name, "sdf_world");
}

TEST(SdfWorldImporter, SmallHouse) {
    const std::optional<fs::path> world = smallHouse();
    ASSERT_TRUE(fs::is_regular_file(*world)) << *world;
    const auto r = importSdf(*world);
    ASSERT_EQ(r.status, sdk::ImportStatus::Loaded) << r.diagnostics.format();
    EXPECT_FALSE(r.diagnostics.hasErrors());
    const auto& s = r.scene;
    EXPECT_EQ(s.name, "default");
    // 87 <model>s, each wrapping one <include> (the commented-out ceiling and ball do not count).
    EXPECT_EQ(s.bodies.size(), 87u);
    const sdk::Mesh all = merged(s);
    const sdk::Aabb box = sdk::bounds(all);
    std::cout << "small_house: " << s.bodies.size() << " models, " << all.triangles.size() << " triangles, "
              << all.vertices.size() << " vertices, bounds [" << box.min.transpose() << "] .. [" << box.max.transpose()
              << "]\n";
    EXPECT_GT(all.triangles.size(), 2000u);
    EXPECT_LT(all.triangles.size(), 100000u);
    // Every model's origin (poses from x -9.2 to 8.7, y -5.5 to 4.9 in the world file) lies in
    // the combined bounds, and the house's walls (HouseWallB at the origin) enclose them: about
    // 19 m by 11.4 m, 3 m high, the floor at z 0 (a few models sit up to 4 cm below it).
    for (const auto& b : s.bodies) {
        EXPECT_GE(b.pose.position.x(), box.min.x()) << b.name;
        EXPECT_LE(b.pose.position.x(), box.max.x()) << b.name;
        EXPECT_GE(b.pose.position.y(), box.min.y()) << b.name;
        EXPECT_LE(b.pose.position.y(), box.max.y()) << b.name;
    }
    expectBox(box, {-9.5, -5.7, -0.04}, {9.5, 5.7, 3.0}, 0.05);
    const auto* walls = body(s, "HouseWallB_01_001");
    ASSERT_TRUE(walls);
    const sdk::Aabb w = worldBox(*walls);
    std::cout << "HouseWallB_01_001 bounds [" << w.min.transpose() << "] .. [" << w.max.transpose() << "]\n";
    EXPECT_TRUE(walls->pose.position.isZero(1e-12));
    expectBox(w, {-9.5, -5.7, 0}, {9.5, 5.7, 3.0}, 1e-3);
}

// The bed's include (pose -6.165067 2.030560 -0.000010, no rotation) and a folding door turned
// by 3.14159 about z: their meshes land where their own bounds, moved by the pose, say.
TEST(SdfWorldImporter, SmallHouseIncludePosesAreApplied) {
    const std::optional<fs::path> world = smallHouse();
    ASSERT_TRUE(fs::is_regular_file(*world)) << *world;
    const auto r = importSdf(*world);
    ASSERT_EQ(r.status, sdk::ImportStatus::Loaded) << r.diagnostics.format();
    const fs::path models = world->parent_path().parent_path() / "models";
    auto meshBounds = [&](const std::string& file) {
        sdk::ImportRequest q;
        q.file = models / file;
        const auto m = plugins::importer_assimp::AssimpImporter().import(q);
        EXPECT_EQ(m.status, sdk::ImportStatus::Loaded) << m.diagnostics.format();
        return m.status == sdk::ImportStatus::Loaded ? sdk::bounds(m.scene.bodies.at(0).mesh) : sdk::Aabb();
    };
    {
        const sdk::Aabb own = meshBounds("aws_robomaker_residential_Bed_01/meshes/aws_Bed_01_collision.DAE");
        const sdk::Vec3 at(-6.165067, 2.030560, -0.000010);
        const auto* bed = body(r.scene, "Bed_01_001");
        ASSERT_TRUE(bed);
        const sdk::Aabb b = worldBox(*bed);
        std::cout << "bed: own [" << own.min.transpose() << "] .. [" << own.max.transpose() << "], placed ["
                  << b.min.transpose() << "] .. [" << b.max.transpose() << "]\n";
        EXPECT_GT((own.max - own.min).minCoeff(), 0.3);  // a bed-sized mesh, in metres
        EXPECT_LT((own.max - own.min).maxCoeff(), 3.0);
        expectBox(b, own.min + at, own.max + at, 1e-6);
    }
    {
        const sdk::Aabb own = meshBounds("aws_robomaker_residential_FoldingDoor_02/meshes/aws_FoldingDoor_02_collision.DAE");
        const sdk::Vec3 at(4.674231, 2.46451, 0);
        const auto* door = body(r.scene, "FoldingDoor_02_001");
        ASSERT_TRUE(door);
        // A half turn about z: x and y change sign (sin 3.14159 = 2.7e-6, so within 1e-5 m).
        const sdk::Vec3 lo(at.x() - own.max.x(), at.y() - own.max.y(), at.z() + own.min.z());
        const sdk::Vec3 hi(at.x() - own.min.x(), at.y() - own.min.y(), at.z() + own.max.z());
        expectBox(worldBox(*door), lo, hi, 1e-4);
    }
}

TEST(SdfWorldImporter, ShapesIncludesAndPoseComposition) {
    const auto r = importSdf(kData / "worlds/shapes.world");
    ASSERT_EQ(r.status, sdk::ImportStatus::Loaded) << r.diagnostics.format();
    EXPECT_FALSE(find(r.diagnostics, sdk::Severity::Warning, ""));
    const auto& s = r.scene;
    EXPECT_EQ(s.name, "shapes");
    ASSERT_EQ(s.bodies.size(), 5u);  // the light has no geometry
    // The include's pose replaces the model's own (z 0.5); the link's z 0.1 stays.
    const auto* a = body(s, "box_a");
    ASSERT_TRUE(a);
    EXPECT_NEAR(a->pose.position.x(), 10, 1e-12);
    expectBox(worldBox(*a), {9, -0.5, 0}, {11, 0.5, 0.2}, 1e-9);
    // Without a pose in the include, the model's own pose places it.
    const auto* b = body(s, "box_b");
    ASSERT_TRUE(b);
    expectBox(worldBox(*b), {-0.5, -1, 0.5}, {0.5, 1, 0.7}, 1e-9);
    // A unit tetrahedron (STL, read by assimp) scaled 2 3 4; no <name>: the model's name.
    const auto* t = body(s, "tiny_tetra");
    ASSERT_TRUE(t);
    expectBox(worldBox(*t), {0, -10, 0}, {2, -7, 4}, 1e-6);
    EXPECT_EQ(t->mesh.triangles.size(), 4u);
    // Model, link, collision and <frame relative_to> poses compose; a nested model's pose is in
    // its parent's frame; a cylinder is centred on its origin along its z.
    const auto* p = body(s, "primitives");
    ASSERT_TRUE(p);
    expectBox(worldBox(*p), {-4, 8, -1}, {1.5, 12, 6.5}, 0.02);
    const auto* g = body(s, "ground");
    ASSERT_TRUE(g);
    expectBox(worldBox(*g), {-50, -25, -0.01}, {50, 25, 0}, 1e-9);
}

TEST(SdfWorldImporter, MalformedXmlIsAnErrorAtItsLine) {
    const auto r = importSdf(kData / "worlds/malformed.world");
    EXPECT_EQ(r.status, sdk::ImportStatus::Error);
    EXPECT_TRUE(r.scene.bodies.empty());
    const auto* d = find(r.diagnostics, sdk::Severity::Error, "malformed XML");
    ASSERT_TRUE(d) << r.diagnostics.format();
    EXPECT_NE(d->file.find("malformed.world"), std::string::npos);
    EXPECT_EQ(d->line, 5) << d->format();  // the <link> that </model> (line 6) leaves unclosed
}

TEST(SdfWorldImporter, MissingModelIsAnErrorAtItsUri) {
    const auto r = importSdf(kData / "worlds/missing_model.world");
    EXPECT_EQ(r.status, sdk::ImportStatus::Error);
    const auto* d = find(r.diagnostics, sdk::Severity::Error, "model://no_such_model");
    ASSERT_TRUE(d) << r.diagnostics.format();
    EXPECT_NE(d->file.find("missing_model.world"), std::string::npos);
    EXPECT_EQ(d->line, 9);
    EXPECT_NE(d->message.find("not found"), std::string::npos);
    EXPECT_NE(d->message.find("models/no_such_model"), std::string::npos) << d->message;  // where it looked
}

// An include inside an included model that is nowhere: the error is at that model's file and
// the line of its <uri> (libsdformat 12.3 prints it and drops the include: see
// docs/importers_libraries.md).
TEST(SdfWorldImporter, MissingNestedIncludeIsAnErrorAtItsFileAndLine) {
    const auto r = importSdf(kData / "worlds/missing_nested_include.world");
    EXPECT_EQ(r.status, sdk::ImportStatus::Error);
    const auto* d = find(r.diagnostics, sdk::Severity::Error, "model://no_such_part");
    ASSERT_TRUE(d) << r.diagnostics.format();
    EXPECT_EQ(fs::path(d->file).lexically_normal(), (kData / "models/broken_nest/model.sdf").lexically_normal());
    EXPECT_EQ(d->line, 8);
    EXPECT_NE(d->message.find("not found; tried"), std::string::npos) << d->message;
}

// A model that includes itself stops at 32 levels with an error at its <uri> (libsdformat 12.3
// recurses until the stack overflows when it can find the model).
TEST(SdfWorldImporter, SelfIncludeIsAnErrorAtItsUri) {
    const auto r = importSdf(kData / "worlds/self_include.world");
    EXPECT_EQ(r.status, sdk::ImportStatus::Error);
    const auto* d = find(r.diagnostics, sdk::Severity::Error, "includes nested deeper than 32");
    ASSERT_TRUE(d) << r.diagnostics.format();
    EXPECT_EQ(fs::path(d->file).lexically_normal(), (kData / "models/self_include/model.sdf").lexically_normal());
    EXPECT_EQ(d->line, 10);
}

TEST(SdfWorldImporter, MissingMeshIsAnErrorAtItsUri) {
    const auto r = importSdf(kData / "worlds/missing_mesh.world");
    EXPECT_EQ(r.status, sdk::ImportStatus::Error);
    const auto* d = find(r.diagnostics, sdk::Severity::Error, "no_such_mesh.stl");
    ASSERT_TRUE(d) << r.diagnostics.format();
    EXPECT_NE(d->file.find("missing_mesh.world"), std::string::npos);
    EXPECT_EQ(d->line, 9);
    EXPECT_NE(d->message.find("not found"), std::string::npos);
}

TEST(SdfWorldImporter, UnknownGeometryIsAWarningAtItsLine) {
    const auto r = importSdf(kData / "worlds/unknown_geometry.world");
    ASSERT_EQ(r.status, sdk::ImportStatus::Loaded) << r.diagnostics.format();
    const auto* d = find(r.diagnostics, sdk::Severity::Warning, "<heightmap>");
    ASSERT_TRUE(d) << r.diagnostics.format();
    EXPECT_NE(d->file.find("unknown_geometry.world"), std::string::npos);
    EXPECT_EQ(d->line, 8);
    ASSERT_EQ(r.scene.bodies.size(), 1u);
    expectBox(worldBox(r.scene.bodies[0]), {-0.5, -0.5, -0.5}, {0.5, 0.5, 0.5}, 1e-12);
}

TEST(SdfWorldImporter, MissingFileScaleAndNestedImporter) {
    EXPECT_EQ(importSdf(kData / "worlds/nothing_here.world").status, sdk::ImportStatus::NotFound);
    sdk::ImportRequest req;
    req.file = kData / "worlds/shapes.world";
    req.scale = 0.001;
    const auto scaled = plugins::importer_sdf_world::SdfWorldImporter().import(req);
    EXPECT_EQ(scaled.status, sdk::ImportStatus::Error);
    EXPECT_TRUE(find(scaled.diagnostics, sdk::Severity::Error, "metres"));
    // Without a host to read meshes, the tetrahedron's mesh is an error at its <uri>.
    req.scale = 1;
    const auto bare = plugins::importer_sdf_world::SdfWorldImporter().import(req);
    EXPECT_EQ(bare.status, sdk::ImportStatus::Error);
    const auto* d = find(bare.diagnostics, sdk::Severity::Error, "cannot import the meshes");
    ASSERT_TRUE(d) << bare.diagnostics.format();
    EXPECT_EQ(d->line, 8);
    EXPECT_NE(d->file.find("tiny_tetra"), std::string::npos);
}

}  // namespace
