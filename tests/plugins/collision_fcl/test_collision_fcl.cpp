#include "fcl_provider.h"
#include "fcl_world.h"
#include "assimp_importer.h"
#include "thread.h"
#include "protoplan/testing/scene_builders.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>

namespace {

using namespace protoplan;
using protoplan::testing::makeTestBody;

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

// ---- Deforming meshes: updateVertices() refits the body's own BVH, rebuilt when degraded ----

namespace {

using plugins::collision_fcl::fclDeformStats;
using protoplan::testing::at;

const sdk::Mesh kRestSphere = sdk::makeIcosphere(0.1, 2);  // 320 triangles

// A deformable sphere (body 0) among a plate, a block and a small box, all paired with it.
sdk::SceneModel deformScene(const sdk::Mesh& robot) {
    sdk::SceneModel m;
    m.bodies.push_back(makeTestBody("sphere", robot, {}, true));
    m.bodies.push_back(makeTestBody("plate", sdk::makeBox({0.8, 0.8, 0.05}), at(0, 0, -0.25), false));
    m.bodies.push_back(makeTestBody("block", sdk::makeBox({0.1, 0.1, 0.1}), at(0.3, 0, 0), false));
    m.bodies.push_back(makeTestBody("small", sdk::makeBox({0.04, 0.04, 0.04}), at(0, 0.3, 0), false));
    protoplan::testing::addAllPairs(m);
    return m;
}

sdk::Mesh withVertices(std::vector<sdk::Vec3> v) {
    sdk::Mesh m = kRestSphere;
    m.vertices = std::move(v);
    return m;
}

std::vector<sdk::Vec3> scaledRest(double s) {
    std::vector<sdk::Vec3> v = kRestSphere.vertices;
    for (auto& p : v) p *= s;
    return v;
}

std::unique_ptr<sdk::CollisionWorld> fclWorld(const sdk::SceneModel& m, nlohmann::json params = nlohmann::json::object()) {
    params["containment"] = true;
    sdk::Diagnostics d;
    auto w = plugins::collision_fcl::FclCollisionProvider().createWorld(m, sdk::ParamValues(params), d);
    EXPECT_TRUE(w) << d.format();
    return w;
}

// `deformed` (body 0 updated to `vertices`) answers like a world built from the deformed mesh,
// with the sphere at a row of positions through the obstacles: the same colliding pairs (explicit
// pairs and broad phase) and the same distances (the same triangles: to rounding).
void expectSameAsRebuilt(sdk::CollisionWorld& deformed, const std::vector<sdk::Vec3>& vertices, int* collisions = nullptr) {
    const sdk::SceneModel freshModel = deformScene(withVertices(vertices));
    auto fresh = fclWorld(freshModel);
    for (double x = -0.4; x <= 0.4 + 1e-12; x += 0.05)
        for (double y : {0.0, 0.25}) {
            const sdk::Pose p = at(x, y, 0.02 * x);
            deformed.updateBody(0, p);
            fresh->updateBody(0, p);
            for (bool broad : {false, true}) {
                sdk::CollisionRequest req;
                if (!broad) req.pairs = {{0, 1}, {0, 2}, {0, 3}};
                sdk::CollisionResult a, b;
                deformed.collide(req, a);
                fresh->collide(req, b);
                EXPECT_EQ(a.collidingPairs, b.collidingPairs) << "x " << x << " y " << y << (broad ? " broad phase" : "");
                if (collisions && !broad) *collisions += int(a.collidingPairs.size());
            }
            sdk::DistanceResult da, db;
            deformed.distance({{{0, 1}, {0, 2}, {0, 3}}, true}, da);
            fresh->distance({{{0, 1}, {0, 2}, {0, 3}}, true}, db);
            ASSERT_EQ(da.pairs.size(), db.pairs.size());
            for (std::size_t k = 0; k < da.pairs.size(); ++k) {
                EXPECT_EQ(da.pairs[k].penetrating, db.pairs[k].penetrating) << "x " << x << " pair " << k;
                EXPECT_NEAR(da.pairs[k].distance, db.pairs[k].distance, 1e-12) << "x " << x << " pair " << k;
            }
        }
}

TEST(FclDeformable, DeclaresTheCapability) {
    const auto caps = plugins::collision_fcl::FclCollisionProvider().capabilities(sdk::ParamValues(nlohmann::json{{"containment", true}}));
    EXPECT_TRUE(caps.deformable);
    const sdk::SceneModel m = deformScene(kRestSphere);
    auto w = fclWorld(m);
    EXPECT_TRUE(w->capabilities().deformable);
    EXPECT_FALSE(fclDeformStats(*w, 0).deformed);
    EXPECT_THROW(w->updateVertices(0, std::vector<sdk::Vec3>(3)), std::invalid_argument);  // count checked by the SDK
}

TEST(FclDeformable, InflatingSphereAnswersLikeAWorldBuiltFromTheDeformedMesh) {
    const sdk::SceneModel m = deformScene(kRestSphere);
    auto w = fclWorld(m);
    int collisions = 0;
    int updates = 0;
    for (double s : {1.0, 1.5, 2.0, 3.0, 0.5, 4.0}) {
        const auto v = scaledRest(s);
        w->updateVertices(0, v);
        ++updates;
        expectSameAsRebuilt(*w, v, &collisions);
        // Uniform inflation keeps the tree's scale-free cost (up to the box fits' sensitivity to
        // rounding where a node's points have nearly equal principal moments, a few per cent):
        // refitted every time, never rebuilt.
        const auto st = fclDeformStats(*w, 0);
        EXPECT_EQ(st.updates, updates);
        EXPECT_EQ(st.rebuilds, 1);
        EXPECT_EQ(st.refits, updates - 1);
        EXPECT_NEAR(st.quality / st.baseline, 1, 0.1) << "scale " << s;
    }
    EXPECT_GT(collisions, 10);  // the row of positions does meet the obstacles
    // At radius 0.4 the small box (corners within 0.3213 m of the centre; the icosphere's
    // facets are at least 0.4 cos(21°) = 0.373 m from it) lies wholly inside: containment is
    // tested on the deformed mesh, not the rest one.
    w->updateBody(0, at(0, 0, 0));
    sdk::CollisionResult res;
    w->collide({{{0, 3}}, true}, res);
    ASSERT_TRUE(res.colliding());
    ASSERT_EQ(res.contacts.size(), 1u);
    // The contact is the small box's vertex inside the sphere, its depth the vertex's distance
    // to the sphere's surface: between 0.4 cos(21°) - 0.3213 and 0.4 - (0.3 - 0.02 sqrt(3)).
    EXPECT_GT(res.contacts[0].depth, 0.4 * std::cos(21 * M_PI / 180) - 0.3213);
    EXPECT_LT(res.contacts[0].depth, 0.1 + 0.02 * std::sqrt(3.0));
}

TEST(FclDeformable, MovingVerticesAnswerLikeAWorldBuiltFromTheDeformedMesh) {
    const sdk::SceneModel m = deformScene(kRestSphere);
    auto w = fclWorld(m);
    sdk::Rng rng(7);
    for (int step = 0; step < 4; ++step) {
        // A bulge growing along +x and a few millimetres of noise on every vertex.
        std::vector<sdk::Vec3> v = kRestSphere.vertices;
        for (auto& p : v) {
            p.x() *= 1 + 0.5 * step * std::max(0.0, p.x() / 0.1);
            p += 0.003 * sdk::Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
        }
        w->updateVertices(0, v);
        expectSameAsRebuilt(*w, v);
    }
}

// The upper half of the sphere lifted off by 1 m (ten radii), the equator's triangles stretched
// across the gap: nodes of the rest shape's tree that hold triangles of both halves now span the
// gap, while a tree built for the new shape keeps the halves apart.
std::vector<sdk::Vec3> split() {
    std::vector<sdk::Vec3> v = kRestSphere.vertices;
    for (auto& p : v)
        if (p.z() > 1e-9) p.z() += 1.0;
    return v;
}

TEST(FclDeformable, RebuildsWhenRefittingHasDegradedTheTree) {
    const sdk::SceneModel m = deformScene(kRestSphere);
    // With an unreachable factor the refitted tree is kept: its cost shows the degradation.
    auto keep = fclWorld(m, {{"rebuild_factor", 1e9}});
    keep->updateVertices(0, scaledRest(1.0));
    keep->updateVertices(0, split());
    const auto kept = fclDeformStats(*keep, 0);
    EXPECT_EQ(kept.rebuilds, 1);
    EXPECT_GT(kept.quality, 2 * kept.baseline) << kept.quality << " vs " << kept.baseline;
    expectSameAsRebuilt(*keep, split());  // a degraded tree is slower, never wrong

    // With the default factor (2) the same update rebuilds, and the rebuilt tree's cost is the
    // baseline again.
    auto w = fclWorld(m);
    w->updateVertices(0, scaledRest(1.0));
    w->updateVertices(0, scaledRest(1.2));
    EXPECT_EQ(fclDeformStats(*w, 0).rebuilds, 1);
    w->updateVertices(0, split());
    const auto st = fclDeformStats(*w, 0);
    EXPECT_EQ(st.updates, 3);
    EXPECT_EQ(st.refits, 2);
    EXPECT_EQ(st.rebuilds, 2);
    EXPECT_EQ(st.quality, st.baseline);
    EXPECT_LT(st.baseline, kept.quality / 2);
    expectSameAsRebuilt(*w, split());

    // deform_update "rebuild" rebuilds on every update.
    auto always = fclWorld(m, {{"deform_update", "rebuild"}});
    for (double s : {1.0, 1.1, 1.2}) always->updateVertices(0, scaledRest(s));
    const auto as = fclDeformStats(*always, 0);
    EXPECT_EQ(as.rebuilds, 3);
    EXPECT_EQ(as.refits, 0);
    expectSameAsRebuilt(*always, scaledRest(1.2));
}

TEST(FclDeformable, BodiesSharingAMeshDeformApart) {
    // Two obstacles with the same mesh share one BVH; deforming a robot with that mesh too
    // must leave them as they are.
    sdk::SceneModel m;
    m.bodies.push_back(makeTestBody("sphere", kRestSphere, {}, true));
    m.bodies.push_back(makeTestBody("twin", kRestSphere, at(0.5, 0, 0), false));
    protoplan::testing::addAllPairs(m);
    auto w = fclWorld(m);
    w->updateVertices(0, scaledRest(4.5));  // radius 0.45: reaches the twin at 0.5 (radius 0.1)
    sdk::CollisionResult res;
    w->collide({{{0, 1}}, false}, res);
    EXPECT_TRUE(res.colliding());
    sdk::DistanceResult d;
    w->updateBody(0, at(-0.3, 0, 0));
    w->distance({{{0, 1}}, false}, d);
    // Sphere of radius 0.45 at -0.3, the twin of radius 0.1 at 0.5: 0.25 apart (a twin
    // inflated with the robot would overlap it); facets lie within 3 % of the radii.
    EXPECT_NEAR(d.pairs[0].distance, 0.25, 0.02);
    EXPECT_FALSE(fclDeformStats(*w, 1).deformed);
}

}  // namespace

namespace {

// A gap of micrometres between surfaces that do not touch is a clearance, not 0 (FCL 0.7 was
// seen answering 0 for some such pairs; the world then measures the distance exactly, and the
// count of such re-measurements is reported by fclExactRechecks()). Faces 12.6 um, 1 um and
// 0.2 nm apart, a sphere's pole over a plate, an M12 nut off its bolt's axis: each distance
// is the gap within rounding, and the pair is neither touching nor penetrating.
TEST(FclDistance, MicrometreGapsReadAsTheGapNotZero) {
    namespace shapes = protoplan::plugins::importer_procedural;
    struct Case {
        std::string name;
        sdk::Mesh robot, obstacle;
        std::function<sdk::Pose(double)> at;  // the robot's pose for a gap
        double tolerance;                     // the geometry's own rounding
    };
    const sdk::Mesh box = sdk::makeBox({0.1, 0.1, 0.1});
    const sdk::Mesh plate = sdk::makeBox({0.4, 0.4, 0.02});
    shapes::ThreadSpec thread;  // M12 x 1.75, 0.1 mm of radial play
    thread.length = 8 * thread.pitch;
    shapes::ThreadSpec nutSpec = thread;
    nutSpec.length = 3 * thread.pitch;
    std::vector<Case> cases = {
        {"faces", box, box, [](double g) { return protoplan::testing::at(0.1 + g, 0.013, 0.021); }, 1e-15},
        {"pole over plate", sdk::makeIcosphere(0.05, 3), plate, [](double g) { return protoplan::testing::at(0, 0, 0.06 + g); }, 1e-15},
    };
    for (const auto& c : cases)
        for (const double gap : {12.6e-6, 1e-6, 2e-10}) {
            sdk::SceneModel m;
            m.bodies.push_back(makeTestBody("robot", c.robot, {}, true));
            m.bodies.push_back(makeTestBody("obstacle", c.obstacle, {}, false));
            protoplan::testing::addAllPairs(m);
            auto w = fclWorld(m);
            ASSERT_TRUE(w);
            w->updateBody(0, c.at(gap));
            sdk::DistanceResult res;
            w->distance({{{0, 1}}, true}, res);
            ASSERT_EQ(res.pairs.size(), 1u);
            EXPECT_FALSE(res.pairs[0].penetrating) << c.name << " at " << gap;
            EXPECT_NEAR(res.pairs[0].distance, gap, c.tolerance + 1e-9 * gap) << c.name << " at " << gap;
            sdk::CollisionResult hit;
            w->collide({{{0, 1}}, false}, hit);
            EXPECT_FALSE(hit.colliding()) << c.name << " at " << gap;
        }
    // The nut 0.1 mm of radial play round its bolt, pushed 0.1 mm - 12.6 um sideways: its flanks
    // come within about 12.6 um x cos(30 deg) of the bolt's (the flank normals are 30 degrees off
    // the radial direction), never touching; and 20 um further they meet.
    sdk::SceneModel m;
    m.bodies.push_back(makeTestBody("nut", shapes::threadedNut(nutSpec, 0.009), {}, true));
    m.bodies.push_back(makeTestBody("bolt", shapes::threadedRod(thread), {}, false));
    protoplan::testing::addAllPairs(m);
    auto w = fclWorld(m);
    ASSERT_TRUE(w);
    w->updateBody(0, protoplan::testing::at(1e-4 - 12.6e-6, 0, 5 * thread.pitch));
    sdk::DistanceResult res;
    w->distance({{{0, 1}}, true}, res);
    EXPECT_FALSE(res.pairs.at(0).penetrating);
    EXPECT_GT(res.pairs[0].distance, 2e-6);
    EXPECT_LT(res.pairs[0].distance, 12.6e-6 + 1e-6);
    sdk::CollisionResult hit;
    w->updateBody(0, protoplan::testing::at(1e-4 + 20e-6, 0, 5 * thread.pitch));
    w->collide({{{0, 1}}, false}, hit);
    EXPECT_TRUE(hit.colliding());
}

}  // namespace
