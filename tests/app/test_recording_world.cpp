#include "engine/recording_world.h"

#include "plugins/plugin_registry.h"
#include "protoplan/testing/scene_builders.h"

#include <gtest/gtest.h>

// The loop's view of the collision world keeps what its queries showed at the current poses,
// for the run's check of a recorded state; it must never claim a pair free at poses it was not
// tested at.

namespace {

using namespace protoplan;
using protoplan::testing::at;

class Recording : public ::testing::Test {
protected:
    void SetUp() override {
        registry_.loadDirectories({PROTOPLAN_PLUGIN_DIR});
        model_.bodies.push_back(protoplan::testing::makeTestBody("box", sdk::makeBox({0.1, 0.1, 0.1}), at(-1), true));
        model_.bodies.push_back(protoplan::testing::makeTestBody("wall", sdk::makeBox({0.02, 2, 2}), at(0), false));
        model_.bodies.push_back(protoplan::testing::makeTestBody("post", sdk::makeBox({0.1, 0.1, 2}), at(0.5), false));
        protoplan::testing::addAllPairs(model_);
        auto* p = registry_.get<sdk::CollisionProvider>(sdk::ProviderKind::Collision, "fcl");
        ASSERT_TRUE(p);
        sdk::Diagnostics d;
        inner_ = p->createWorld(model_, sdk::ParamValues(nlohmann::json{{"containment", true}}), d);
        ASSERT_TRUE(inner_);
        world_ = std::make_unique<app::RecordingWorld>(*inner_);
    }
    const app::KnownPair* find(const std::vector<app::KnownPair>& k, int a, int b) {
        for (const auto& x : k)
            if (x.pair == sdk::BodyPair{a, b}) return &x;
        return nullptr;
    }
    app::PluginRegistry registry_;
    sdk::SceneModel model_;
    std::unique_ptr<sdk::CollisionWorld> inner_;
    std::unique_ptr<app::RecordingWorld> world_;
};

TEST_F(Recording, KeepsWhatWasShownAtTheCurrentPosesOnly) {
    const std::vector<sdk::Pose> free = {at(-1), at(0), at(0.5)}, touching = {at(0.03), at(0), at(0.5)};
    world_->update(free);
    sdk::CollisionRequest req;
    req.containment = false;  // surfaces only
    sdk::CollisionResult res;
    world_->collide(req, res);  // every pair: all free
    auto k = world_->knownAt(free);
    ASSERT_EQ(model_.collisionPairs.size(), 2u);  // the box with each obstacle
    ASSERT_EQ(k.size(), 2u);
    EXPECT_TRUE(find(k, 0, 1)->free);
    EXPECT_FALSE(find(k, 0, 1)->containment);
    EXPECT_TRUE(world_->knownAt(touching).empty());  // other poses: nothing known
    // A distance at the same poses adds its bound; the world placed again at the same poses keeps both.
    world_->update(free);
    sdk::DistanceRequest dreq;
    dreq.pairs = {{0, 1}};
    sdk::DistanceResult dres;
    world_->distance(dreq, dres);
    k = world_->knownAt(free);
    ASSERT_NE(find(k, 0, 1), nullptr);
    EXPECT_TRUE(find(k, 0, 1)->exact);
    EXPECT_NEAR(find(k, 0, 1)->lower, 1 - 0.05 - 0.01, 1e-9);
    EXPECT_TRUE(find(k, 0, 1)->free);
    // Moved: forgotten. The box in the wall: that pair is not free, the others are.
    world_->update(touching);
    EXPECT_TRUE(world_->knownAt(free).empty());
    req.containment = true;
    world_->collide(req, res);
    ASSERT_EQ(res.collidingPairs.size(), 1u);
    k = world_->knownAt(touching);
    EXPECT_EQ(find(k, 0, 1), nullptr);
    ASSERT_NE(find(k, 0, 2), nullptr);
    EXPECT_TRUE(find(k, 0, 2)->free);
    EXPECT_TRUE(find(k, 0, 2)->containment);
    // One body moved on its own: forgotten.
    world_->updateBody(0, at(-1));
    EXPECT_TRUE(world_->knownAt(touching).empty());
}

TEST_F(Recording, ForgetsWhatIsNotKnown) {
    const std::vector<sdk::Pose> touching = {at(0.03), at(0), at(0.5)}, free = {at(-1), at(0), at(0.5)};
    world_->update(touching);
    // Stopped at the first collision: the pairs after it were not tested.
    sdk::CollisionRequest req;
    req.stopAtFirst = true;
    sdk::CollisionResult res;
    world_->collide(req, res);
    ASSERT_TRUE(res.colliding());
    EXPECT_TRUE(world_->knownAt(touching).empty());
    // The backend's world placed directly (by someone else): the next query through us is not
    // known to be at our poses, so it is not kept.
    world_->update(free);
    inner_->update(touching);
    req.stopAtFirst = false;
    world_->collide(req, res);
    EXPECT_TRUE(res.colliding());  // it was answered where the backend's bodies are
    EXPECT_TRUE(world_->knownAt(free).empty());
    EXPECT_TRUE(world_->knownAt(touching).empty());
    // Placed through us again: known again.
    world_->update(free);
    world_->collide(req, res);
    EXPECT_EQ(world_->knownAt(free).size(), 2u);
}

}  // namespace
