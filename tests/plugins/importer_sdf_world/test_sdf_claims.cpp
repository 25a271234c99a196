// The host picks importer_sdf_world by extension: no other importer claims .world or .sdf.
// Kept in test_plugins, which links every importer (test_importer_sdf_world links only its own
// and assimp).
#include "assimp_importer.h"
#include "moveit_scene_importer.h"
#include "procedural_importer.h"
#include "sdf_world_importer.h"
#include "urdf_importer.h"

#include <gtest/gtest.h>

namespace {

using namespace protoplan;

TEST(SdfWorldImporter, NoOtherImporterClaimsWorldOrSdfFiles) {
    sdk::ImportRequest req;
    for (const char* f : {"a.world", "b.SDF", "c.sdf"}) {
        req.file = f;
        EXPECT_TRUE(plugins::importer_sdf_world::SdfWorldImporter().canImport(req)) << f;
        EXPECT_FALSE(plugins::importer_assimp::AssimpImporter().canImport(req)) << f;
        EXPECT_FALSE(plugins::importer_urdf::UrdfImporter().canImport(req)) << f;
        EXPECT_FALSE(plugins::importer_moveit_scene::MoveitSceneImporter().canImport(req)) << f;
        EXPECT_FALSE(plugins::importer_procedural::ProceduralImporter().canImport(req)) << f;
    }
}

}  // namespace
