// The ompl sampler beyond the conformance suite: its joint-space paths are collision-free when
// checked afresh far finer than the planner checked them (the resolution bounds what it can
// miss), they start where the robot is and end at its goal configuration, a goal in collision and
// a goal no path reaches are NotFound with messages that say so (the latter when the budget is
// spent: no hang), a planner parameter it does not have is an error listing the planner's, and
// the single-threaded planners repeat their paths bit for bit from the same seed.
#include "arm_scene.h"
#include "ompl_sampler.h"

#include "protoplan/testing/conformance_support.h"

#include "common/sampler_scenes.h"

#include <gtest/gtest.h>

#include <cmath>

namespace {

using namespace protoplan;
using plugins::sampler_ompl::OmplSamplerProvider;

struct Planned {
    sdk::SamplerResult result;
    std::vector<sdk::StepValue> figures;
};

Planned plan(const protoplan::testing::SamplerScene& scene, const nlohmann::json& params, std::uint64_t seed = 1) {
    OmplSamplerProvider provider;
    sdk::Diagnostics d;
    const sdk::NameContext names = protoplan::testing::namesOf(scene.model);
    const sdk::ParamValues v = protoplan::testing::resolvedParams(provider, params, &names, d);
    EXPECT_FALSE(d.hasErrors()) << d.format();
    auto sampler = provider.create(scene.model, v, d);
    EXPECT_TRUE(sampler) << d.format();
    auto world = scene.makeWorld(scene.model);
    sdk::Rng rng(seed);
    const sdk::NeverTerminate never;
    sdk::SamplerQuery q{scene.model, 0, scene.model.robots[0].start, *world, rng, never};
    Planned p{sampler->plan(q), {}};
    if (auto* f = dynamic_cast<const sdk::PlanFigures*>(sampler.get())) p.figures = f->planFigures();
    return p;
}

double figure(const Planned& p, const std::string& name) {
    for (const auto& f : p.figures)
        if (f.name == name) return f.value;
    ADD_FAILURE() << "no figure " << name;
    return -1;
}

TEST(OmplSampler, JointPathIsCollisionFreeWhenCheckedAfreshTenTimesFiner) {
    const auto scene = tests::twoLinkArm();
    const Planned p = plan(scene, {{"resolution", 0.01}});
    ASSERT_EQ(p.result.status, sdk::SamplerStatus::Found) << p.result.message;
    const auto& path = p.result.path;
    ASSERT_EQ(path.configurations.size(), path.milestones.size());
    ASSERT_GE(path.configurations.size(), 3u) << "the straight way is blocked: the path must turn";
    EXPECT_EQ(path.configurations.front(), (std::vector<double>{0, 0, 0}));
    EXPECT_NEAR(path.configurations.back()[1], 2.5, 1e-9);
    EXPECT_NEAR(path.configurations.back()[2], 0.0, 1e-9);
    // A world of its own, every collision pair, every 0.001 rad along every segment.
    auto world = scene.makeWorld(scene.model);
    const sdk::RobotKinematics kin(scene.model, 0);
    std::vector<sdk::Pose> poses = scene.model.initialPoses();
    sdk::CollisionRequest req;
    req.computeContacts = false;
    sdk::CollisionResult res;
    for (std::size_t i = 1; i < path.configurations.size(); ++i) {
        const auto& a = path.configurations[i - 1];
        const auto& b = path.configurations[i];
        double worst = 0;
        for (std::size_t k = 0; k < a.size(); ++k) worst = std::max(worst, std::abs(b[k] - a[k]));
        const int n = std::max(1, int(std::ceil(worst / 0.001)));
        for (int s = 0; s <= n; ++s) {
            std::vector<double> q(a.size());
            for (std::size_t k = 0; k < a.size(); ++k) q[k] = a[k] + (b[k] - a[k]) * s / n;
            kin.poses(q, poses);
            world->update(poses);
            world->collide(req, res);
            ASSERT_FALSE(res.colliding()) << "segment " << i << " at " << s << "/" << n << ": " << scene.model.bodies[res.collidingPairs[0].first].name
                                          << " with " << scene.model.bodies[res.collidingPairs[0].second].name;
        }
    }
    EXPECT_GT(figure(p, "path_length"), 2.5) << "the joint-space length is at least the shoulder's swing";
    EXPECT_GT(figure(p, "path_clearance"), 0.0);
    EXPECT_GT(figure(p, "validity_checks"), 0.0);
}

TEST(OmplSampler, AGoalInCollisionIsNotFoundAndNamesThePair) {
    // Shoulder at 90 degrees, forearm straight: the forearm runs through the post.
    const Planned p = plan(tests::twoLinkArm(M_PI / 2, 0.0), {});
    EXPECT_EQ(p.result.status, sdk::SamplerStatus::NotFound);
    EXPECT_NE(p.result.message.find("goal configuration of robot \"arm\" is in collision"), std::string::npos) << p.result.message;
    EXPECT_NE(p.result.message.find("\"arm/fore\" with \"post\""), std::string::npos) << p.result.message;
}

TEST(OmplSampler, AGoalNoPathReachesFailsWhenTheBudgetIsSpent) {
    // Behind the wall: free itself, but no swing of the upper arm gets there.
    const Planned p = plan(tests::twoLinkArm(2.7, 0.5, true), {{"time_limit", 0.3}});
    EXPECT_EQ(p.result.status, sdk::SamplerStatus::NotFound);
    EXPECT_NE(p.result.message.find("no guiding path in 0.3 s (planner RRTConnect"), std::string::npos) << p.result.message;
    EXPECT_GT(figure(p, "planner_states"), 1.0);
}

TEST(OmplSampler, AnUnknownPlannerParameterListsThePlannersOwn) {
    OmplSamplerProvider provider;
    const auto scene = tests::twoLinkArm();
    sdk::Diagnostics d;
    const sdk::ParamValues v = protoplan::testing::resolvedParams(provider, {{"planner_params", {{"rnage", 0.1}}}}, nullptr, d);
    ASSERT_FALSE(d.hasErrors()) << d.format();
    EXPECT_FALSE(provider.create(scene.model, v, d));
    EXPECT_NE(d.format().find("/planner_params/rnage"), std::string::npos) << d.format();
    EXPECT_NE(d.format().find("planner RRTConnect has no parameter \"rnage\"; its parameters: intermediate_states, range"),
              std::string::npos)
        << d.format();
}

TEST(OmplSampler, PlannerParametersReachThePlanner) {
    // A range of 0.05 rad makes RRTConnect's tree take steps of at most that: more states.
    const Planned coarse = plan(tests::twoLinkArm(), {{"simplify", false}});
    const Planned fine = plan(tests::twoLinkArm(), {{"simplify", false}, {"planner_params", {{"range", 0.05}}}});
    ASSERT_EQ(fine.result.status, sdk::SamplerStatus::Found) << fine.result.message;
    for (std::size_t i = 1; i < fine.result.path.configurations.size(); ++i) {
        double d2 = 0;
        for (int k = 1; k < 3; ++k) d2 += std::pow(fine.result.path.configurations[i][std::size_t(k)] - fine.result.path.configurations[i - 1][std::size_t(k)], 2);
        EXPECT_LE(std::sqrt(d2), 0.05 + 1e-9) << "segment " << i;
    }
    EXPECT_GT(figure(fine, "planner_states"), figure(coarse, "planner_states"));
}

class SeededPlanners : public ::testing::TestWithParam<std::string> {};

TEST_P(SeededPlanners, TheSameSeedGivesTheSamePath) {
    const nlohmann::json params = {{"planner", GetParam()}, {"time_limit", 60.0}};
    const Planned a = plan(tests::twoLinkArm(), params, 7), b = plan(tests::twoLinkArm(), params, 7);
    ASSERT_EQ(a.result.status, sdk::SamplerStatus::Found) << a.result.message;
    EXPECT_EQ(a.result.path.configurations, b.result.path.configurations);
}

INSTANTIATE_TEST_SUITE_P(Ompl, SeededPlanners, ::testing::Values("RRTConnect", "RRT", "KPIECE1", "BKPIECE1", "LazyPRM", "BITstar", "EST", "SBL"));

}  // namespace

// The SDK's sampler conformance suite on the "ompl" sampler (in this file: the suite's header
// defines its tests, so one translation unit includes it): RRTConnect in the two-link arm's
// joint space (round a post) and in SE(3) for a rigid box round a block, both through an FCL
// world.
namespace {

using protoplan::plugins::sampler_ompl::OmplSamplerProvider;

protoplan::testing::SamplerUnderTest joints() {
    return {"ompl_joints", [] { return std::make_unique<OmplSamplerProvider>(); }, {{"time_limit", 30.0}},
            [] { return protoplan::tests::twoLinkArm(); }};
}

protoplan::testing::SamplerUnderTest pose() {
    return {"ompl_se3", [] { return std::make_unique<OmplSamplerProvider>(); },
            {{"time_limit", 30.0}, {"bounds_min", protoplan::tests::kAroundMin}, {"bounds_max", protoplan::tests::kAroundMax}},
            [] {
                auto s = protoplan::tests::aroundABlock(protoplan::sdk::makeBox({0.1, 0.1, 0.1}));
                s.makeWorld = protoplan::tests::fclWorld;
                return s;
            }};
}

}  // namespace

PROTOPLAN_SAMPLER_CONFORMANCE(Ompl, joints(), pose())
