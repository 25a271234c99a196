#include "verify/verifier.h"

#include "plugins/plugin_registry.h"
#include "protoplan/testing/scene_builders.h"

#include <gtest/gtest.h>

namespace {

using namespace protoplan;
using protoplan::testing::at;

class Verifier : public ::testing::Test {
protected:
    void SetUp() override {
        registry_.loadDirectories({PROTOPLAN_PLUGIN_DIR});
        model_.bodies.push_back(protoplan::testing::makeTestBody("box", sdk::makeBox({0.1, 0.1, 0.1}), at(-1), true));
        model_.bodies.push_back(protoplan::testing::makeTestBody("wall", sdk::makeBox({0.02, 2, 2}), at(0), false));
        protoplan::testing::addAllPairs(model_);
        auto* p = registry_.get<sdk::CollisionProvider>(sdk::ProviderKind::Collision, "fcl");
        ASSERT_TRUE(p);
        sdk::Diagnostics d;
        world_ = p->createWorld(model_, sdk::ParamValues(nlohmann::json{{"containment", true}}), d);
        traj_.bodies = {"box", "wall"};
    }
    void state(std::int64_t step, double x) {
        app::TrajectoryState s;
        s.step = step;
        s.time = 0.01 * step;
        s.poses = {at(x), at(0)};
        traj_.states.push_back(std::move(s));
    }
    app::PluginRegistry registry_;
    sdk::SceneModel model_;
    std::unique_ptr<sdk::CollisionWorld> world_;
    app::Trajectory traj_;
};

TEST_F(Verifier, CleanMotionPasses) {
    for (int i = 0; i <= 10; ++i) state(i, -1 + 0.08 * i);  // stops short of the wall (at x = -0.2)
    const auto rep = app::verifyTrajectory(model_, traj_, *world_, {});
    EXPECT_TRUE(rep.violations.empty());
    EXPECT_EQ(rep.states, 11u);
    EXPECT_EQ(rep.motions, 10u);
    EXPECT_NEAR(rep.resolution, 0.1 * 0.02, 1e-12);  // a tenth of the wall's thickness
    EXPECT_GE(rep.samples, 10u * 0.08 / 0.002);
}

TEST_F(Verifier, TunnellingBetweenFreeStatesIsCaught) {
    state(0, -0.5);
    state(1, 0.5);  // both states are free; the motion crosses the 2 cm wall
    const auto rep = app::verifyTrajectory(model_, traj_, *world_, {});
    ASSERT_EQ(rep.violations.size(), 1u);
    EXPECT_EQ(rep.violations[0].rfind("between steps 0 and 1", 0), 0u) << rep.violations[0];
    EXPECT_NE(rep.violations[0].find("\"box\" with \"wall\" collide"), std::string::npos);
}

TEST_F(Verifier, CollidingStateIsCaughtAndMismatchesAreErrors) {
    state(0, 0.0);
    auto rep = app::verifyTrajectory(model_, traj_, *world_, {});
    ASSERT_EQ(rep.violations.size(), 1u);
    EXPECT_EQ(rep.violations[0].rfind("step 0 (t = 0 s)", 0), 0u) << rep.violations[0];
    traj_.bodies = {"box", "floor"};
    rep = app::verifyTrajectory(model_, traj_, *world_, {});
    ASSERT_EQ(rep.errors.size(), 1u);
    EXPECT_EQ(rep.errors[0], "body 1 is \"floor\" in the trajectory but \"wall\" in the study");
}

}  // namespace
