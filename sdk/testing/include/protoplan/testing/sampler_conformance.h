#pragma once

/// @file
/// Conformance suite for samplers (GoogleTest). Every sampler provider, first- or third-party,
/// instantiates it with its parameters and a small scene in which it finds a path:
///
///     #include "protoplan/testing/sampler_conformance.h"
///     PROTOPLAN_SAMPLER_CONFORMANCE(MySampler, (protoplan::testing::SamplerUnderTest{
///         "mine", [] { return std::make_unique<MySamplerProvider>(); }, {{"samples", 50}},
///         [] { return protoplan::testing::SamplerScene{myScene()}; }}));
///
/// What it checks is the sampler kind's contract (protoplan/sampler.h), which the host's runs
/// and its reproducibility rest on:
///  - a Found path has milestones, every one finite, and the last is the robot's goal position
///    (for an end_of_path goal the path's end is the goal, so that is not compared);
///  - the same seed gives the same path bit for bit, and leaves the run's Rng in the same state
///    (the rest of the run draws from it), whether the sampler is fresh or has planned before;
///  - a termination condition that is already raised is polled and honoured: the sampler
///    returns Interrupted, or a path, after a few polls. No clock is involved (a time limit in a
///    unit test fails on a slow machine): the condition counts its polls, and a sampler that
///    honours it leaves its loops at the first poll each makes on the way out, where one that
///    ignores it polls on every iteration. A sampler that does no search (it lays out a path
///    it is given) need not poll: it declares so (`searches` false) and must return its path;
///  - plan() refuses a robot the model does not have and a non-finite start with
///    std::logic_error naming what was wrong (the SDK's checks in Sampler::plan, which a
///    provider must not bypass).

#include "protoplan/sampler.h"
#include "protoplan/testing/conformance_support.h"
#include "protoplan/testing/null_world.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <string>

namespace protoplan::testing {

/// A scene to plan in: the model, the robot to plan for (from its Robot::start), and the
/// collision world the query hands the sampler (empty: a NullCollisionWorld, for samplers that
/// never ask it).
struct SamplerScene {
    sdk::SceneModel model;
    int robot = 0;
    std::function<std::unique_ptr<sdk::CollisionWorld>(const sdk::SceneModel&)> makeWorld = {};
};

/// One sampler to test: its provider, its parameters as a study gives them (keep them small
/// and switch caches off: the suite plans several times), and its scene.
struct SamplerUnderTest {
    std::string name;
    std::function<std::unique_ptr<sdk::SamplerProvider>()> make;
    nlohmann::json params = nlohmann::json::object();
    std::function<SamplerScene()> scene;
    /// false for a sampler that does no search (it returns a path it is given at once) and so
    /// never polls the termination condition.
    bool searches = true;
    std::uint64_t seed = 1;
};

inline void PrintTo(const SamplerUnderTest& s, std::ostream* os) {
    *os << s.name;
}

/// A raised termination condition that counts how often it was asked (thread-safe, as
/// Termination::shouldStop must be).
class CountingTermination final : public sdk::Termination {
public:
    explicit CountingTermination(bool raised) : raised_(raised) {}
    bool shouldStop() const override {
        polls_.fetch_add(1, std::memory_order_relaxed);
        return raised_;
    }
    int polls() const { return polls_.load(); }

private:
    bool raised_;
    mutable std::atomic<int> polls_{0};
};

/// How many polls of a raised condition a sampler may make before it returns: one per loop it
/// leaves on the way out (roadmap, search, smoothing...), not one per iteration.
inline constexpr int kPromptPolls = 8;

class SamplerConformance : public ::testing::TestWithParam<SamplerUnderTest> {
protected:
    void SetUp() override {
        scene_ = GetParam().scene();
        ASSERT_GE(scene_.robot, 0);
        ASSERT_LT(scene_.robot, int(scene_.model.robots.size()));
        provider_ = GetParam().make();
        ASSERT_TRUE(provider_);
        world_ = scene_.makeWorld ? scene_.makeWorld(scene_.model)
                                  : std::make_unique<NullCollisionWorld>(scene_.model);
        ASSERT_TRUE(world_);
        const sdk::NameContext names = namesOf(scene_.model);
        sdk::Diagnostics d;
        params_ = resolvedParams(*provider_, GetParam().params, &names, d);
        ASSERT_FALSE(d.hasErrors()) << d.format();
    }

    /// A fresh sampler for the scene (ASSERT through ASSERT_NO_FATAL_FAILURE).
    void create(std::unique_ptr<sdk::Sampler>& out) {
        sdk::Diagnostics d;
        out = provider_->create(scene_.model, params_, d);
        ASSERT_TRUE(out) << "sampler \"" << GetParam().name
                         << "\" refused the scene: " << d.format();
        ASSERT_FALSE(d.hasErrors()) << d.format();
    }

    sdk::SamplerResult plan(sdk::Sampler& s, sdk::Rng& rng, const sdk::Termination& stop) {
        sdk::SamplerQuery q{
            scene_.model, scene_.robot, scene_.model.robots[std::size_t(scene_.robot)].start,
            *world_,      rng,          stop};
        return s.plan(q);
    }

    SamplerScene scene_;
    std::unique_ptr<sdk::SamplerProvider> provider_;
    std::unique_ptr<sdk::CollisionWorld> world_;
    sdk::ParamValues params_;
};

TEST_P(SamplerConformance, FindsAFinitePathEndingAtTheGoal) {
    std::unique_ptr<sdk::Sampler> s;
    ASSERT_NO_FATAL_FAILURE(create(s));
    sdk::Rng rng(GetParam().seed);
    const auto r = plan(*s, rng, sdk::NeverTerminate());
    ASSERT_EQ(r.status, sdk::SamplerStatus::Found) << r.message;
    ASSERT_FALSE(r.path.milestones.empty());
    for (const auto& m : r.path.milestones) EXPECT_TRUE(m.allFinite());
    const auto& goal = scene_.model.robots[std::size_t(scene_.robot)].goal;
    if (!goal.endOfPath) {
        const sdk::Vec3 end = r.path.milestones.back();
        EXPECT_LE((end - goal.position).norm(), 1e-12 * (1 + goal.position.norm()))
            << "the last milestone is the goal: got (" << end.transpose() << "), goal ("
            << goal.position.transpose() << ")";
    }
}

TEST_P(SamplerConformance, SameSeedGivesTheSamePathBitForBit) {
    std::unique_ptr<sdk::Sampler> a, b;
    ASSERT_NO_FATAL_FAILURE(create(a));
    ASSERT_NO_FATAL_FAILURE(create(b));
    sdk::Rng ra(GetParam().seed), rb(GetParam().seed), rc(GetParam().seed);
    const auto first = plan(*a, ra, sdk::NeverTerminate());
    ASSERT_EQ(first.status, sdk::SamplerStatus::Found) << first.message;
    const auto fresh = plan(*b, rb, sdk::NeverTerminate());
    const auto again = plan(*a, rc, sdk::NeverTerminate());  // a sampler that has planned before
    EXPECT_EQ(fresh.status, first.status);
    EXPECT_EQ(again.status, first.status);
    // operator== on the milestones: every coordinate, bit for bit (no tolerance).
    EXPECT_EQ(fresh.path.milestones, first.path.milestones);
    EXPECT_EQ(again.path.milestones, first.path.milestones);
    // The run's generator goes on from the same state.
    const std::uint64_t next = ra.next();
    EXPECT_EQ(rb.next(), next);
    EXPECT_EQ(rc.next(), next);
}

TEST_P(SamplerConformance, ARaisedTerminationIsPolledAndHonoured) {
    std::unique_ptr<sdk::Sampler> s;
    ASSERT_NO_FATAL_FAILURE(create(s));
    sdk::Rng rng(GetParam().seed);
    const CountingTermination stop(true);
    const auto r = plan(*s, rng, stop);
    RecordProperty("polls", stop.polls());
    if (!GetParam().searches) {
        EXPECT_EQ(r.status, sdk::SamplerStatus::Found)
            << "a sampler that does no search returns its path: " << r.message;
        return;
    }
    EXPECT_GT(stop.polls(), 0) << "a searching sampler polls the termination condition";
    EXPECT_LE(stop.polls(), kPromptPolls)
        << "it went on polling a raised condition: it did not stop";
    EXPECT_TRUE(r.status == sdk::SamplerStatus::Interrupted ||
                r.status == sdk::SamplerStatus::Found)
        << "a stopped sampler is Interrupted (or returns a path it has): " << r.message;
}

TEST_P(SamplerConformance, PlanRefusesARobotOutOfRangeAndANonFiniteStart) {
    std::unique_ptr<sdk::Sampler> s;
    ASSERT_NO_FATAL_FAILURE(create(s));
    sdk::Rng rng(GetParam().seed);
    const sdk::NeverTerminate never;
    const int n = int(scene_.model.robots.size());
    sdk::SamplerQuery beyond{scene_.model, n, scene_.model.robots[0].start, *world_, rng, never};
    PROTOPLAN_EXPECT_THROW_MESSAGE(
        s->plan(beyond), std::logic_error,
        "no robot " + std::to_string(n) + " in a model of " + std::to_string(n));
    sdk::SamplerQuery negative{scene_.model, -1, scene_.model.robots[0].start, *world_, rng, never};
    PROTOPLAN_EXPECT_THROW_MESSAGE(s->plan(negative), std::logic_error, "no robot -1");
    sdk::Pose bad = scene_.model.robots[std::size_t(scene_.robot)].start;
    bad.position.x() = std::numeric_limits<double>::quiet_NaN();
    sdk::SamplerQuery nan{scene_.model, scene_.robot, bad, *world_, rng, never};
    PROTOPLAN_EXPECT_THROW_MESSAGE(s->plan(nan), std::logic_error, "the start pose is not finite");
}

}  // namespace protoplan::testing

/// Instantiates the suite for one sampler (or several: more SamplerUnderTest values).
#define PROTOPLAN_SAMPLER_CONFORMANCE(Name, ...)                                       \
    namespace protoplan::testing {                                                     \
    INSTANTIATE_TEST_SUITE_P(Name, SamplerConformance, ::testing::Values(__VA_ARGS__), \
                             PROTOPLAN_CONFORMANCE_TEST_NAME);                         \
    }
