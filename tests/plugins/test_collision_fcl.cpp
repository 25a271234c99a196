#include "fcl_provider.h"
#include "assimp_importer.h"
#include "protoplan/testing/collision_conformance.h"

#include <cmath>

namespace {

using namespace protoplan;
using protoplan::testing::CollisionBackendUnderTest;
using protoplan::testing::makeTestBody;

}  // namespace

PROTOPLAN_COLLISION_CONFORMANCE(Fcl, (CollisionBackendUnderTest{
    "fcl", [] { return std::make_unique<::protoplan::plugins::collision_fcl::FclCollisionProvider>(); }, {}}))

namespace {

sdk::Mesh loadSceneMesh(const std::string& name) {
    plugins::importer_assimp::AssimpImporter importer;
    sdk::ImportRequest req;
    req.file = std::string(PROTOPLAN_SOURCE_DIR) + "/scenes/peg_removal/meshes/" + name;
    auto r = importer.import(req);
    EXPECT_EQ(r.status, sdk::ImportStatus::Loaded) << r.diagnostics.format();
    return r.scene.bodies.at(0).mesh;
}

class FclPegInHole : public ::testing::Test {
protected:
    void SetUp() override {
        model_.bodies.push_back(makeTestBody("peg", loadSceneMesh("round_peg_12mm_loose.obj"), {}, true));
        model_.bodies.push_back(makeTestBody("block", loadSceneMesh("round_hole_12mm.obj"), {}, false));
        protoplan::testing::addAllPairs(model_);
        sdk::Diagnostics d;
        world_ = provider_.createWorld(model_, sdk::ParamValues(nlohmann::json{{"containment", true}}), d);
        ASSERT_TRUE(world_);
    }
    bool collidesAt(const sdk::Vec3& offset) {
        sdk::Pose p;
        p.position = offset;
        world_->updateBody(0, p);
        sdk::CollisionResult res;
        world_->collide({{{0, 1}}, false}, res);
        return res.colliding();
    }
    plugins::collision_fcl::FclCollisionProvider provider_;
    sdk::SceneModel model_;
    std::unique_ptr<sdk::CollisionWorld> world_;
};

TEST_F(FclPegInHole, AssembledPegIsFreeWithItsRadialClearance) {
    EXPECT_TRUE(model_.bodies[0].closed);
    EXPECT_TRUE(model_.bodies[1].closed);
    EXPECT_FALSE(collidesAt({0, 0, 0}));
    sdk::DistanceResult res;
    world_->distance({{{0, 1}}, true}, res);
    // Peg: 288-gon with vertices at r = 5.9915 mm; bore: 288-gon with vertices at 6.1 mm, so its
    // facets are at 6.1 cos(pi/288) mm. The gap lies between the two, widened by the bore's
    // OBJ coordinates, which are rounded to 1 um (at most 0.71 um radially).
    const double round = 0.5e-6 * std::sqrt(2.0);
    const double lo = 6.1e-3 * std::cos(M_PI / 288) - 5.9915e-3 - round, hi = 6.1e-3 - 5.9915e-3 + round;
    EXPECT_GE(res.pairs[0].distance, lo - 1e-7);
    EXPECT_LE(res.pairs[0].distance, hi + 1e-7);
}

TEST_F(FclPegInHole, SidewaysByMoreThanTheClearanceCollides) {
    EXPECT_FALSE(collidesAt({0.00005, 0, 0}));
    EXPECT_TRUE(collidesAt({0.0002, 0, 0}));
    EXPECT_TRUE(collidesAt({0, -0.0002, 0.004}));
    EXPECT_FALSE(collidesAt({0.0002, 0, 0.0095}));  // bottom of the peg above the block
}

TEST(FclContainment, WithoutTheContainmentTestFclMissesABodyInside) {
    // The FCL trap (TOOLCHAIN.md, 6): mesh-mesh collision tests surfaces only.
    sdk::SceneModel model;
    model.bodies.push_back(makeTestBody("inner", sdk::makeIcosphere(0.1, 2), {}, true));
    model.bodies.push_back(makeTestBody("outer", sdk::makeBox({1, 1, 1}), {}, false));
    protoplan::testing::addAllPairs(model);
    plugins::collision_fcl::FclCollisionProvider provider;
    sdk::Diagnostics d;
    sdk::CollisionResult res;
    auto plain = provider.createWorld(model, sdk::ParamValues(nlohmann::json{{"containment", false}}), d);
    plain->collide({{{0, 1}}, false}, res);
    EXPECT_FALSE(res.colliding());
    auto withTest = provider.createWorld(model, sdk::ParamValues(nlohmann::json{{"containment", true}}), d);
    withTest->collide({{{0, 1}}, true}, res);
    ASSERT_TRUE(res.colliding());
    ASSERT_EQ(res.contacts.size(), 1u);
    // The contained vertex lies on the sphere (r = 0.1) about the centre of the unit cube, so
    // its distance to the nearest face is in [0.5 - 0.1, 0.5 - 0.1 / sqrt(3)].
    EXPECT_GE(res.contacts[0].depth, 0.4 - 1e-9);
    EXPECT_LE(res.contacts[0].depth, 0.5 - 0.1 / std::sqrt(3.0) + 1e-9);
}

}  // namespace
