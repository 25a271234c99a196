#include "verify/verifier.h"

#include "plugins/plugin_registry.h"
#include "protoplan/testing/scene_builders.h"

#include <gtest/gtest.h>

#include <random>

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
    app::VerifyOptions exhaustive;
    exhaustive.shortcut = false;
    const auto rep = app::verifyTrajectory(model_, traj_, *world_, exhaustive);
    EXPECT_TRUE(rep.violations.empty());
    EXPECT_EQ(rep.states, 11u);
    EXPECT_EQ(rep.motions, 10u);
    EXPECT_NEAR(rep.resolution, 0.1 * 0.02, 1e-12);  // a tenth of the wall's thickness
    EXPECT_GE(rep.samples, 10u * 0.08 / 0.002);
    // The shortcut shows the box apart from the wall over every motion: no sample is tested.
    const auto fast = app::verifyTrajectory(model_, traj_, *world_, {});
    EXPECT_TRUE(fast.valid());
    EXPECT_LT(fast.samples, 10u);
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


// ---- The shortcut (VerifyOptions::shortcut): pairs proven apart are left out of a sample's
// test. It must never skip a sample at which a pair collides, and must find what the
// exhaustive check finds.

sdk::Mesh shifted(sdk::Mesh m, const sdk::Vec3& by) {
    for (auto& v : m.vertices) v += by;
    return m;
}

// Two meshes as one (a slab with a bump on it).
sdk::Mesh joined(sdk::Mesh a, const sdk::Mesh& b) {
    const auto base = std::int32_t(a.vertices.size());
    a.vertices.insert(a.vertices.end(), b.vertices.begin(), b.vertices.end());
    for (auto t : b.triangles) a.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
    return a;
}

sdk::Pose pose(double x, double y, double z, double yaw, double pitch = 0) {
    sdk::Pose p;
    p.position = {x, y, z};
    p.orientation = sdk::Quat(Eigen::AngleAxisd(yaw, sdk::Vec3::UnitZ()) * Eigen::AngleAxisd(pitch, sdk::Vec3::UnitY()));
    return p;
}

class Shortcut : public ::testing::Test {
protected:
    void SetUp() override { registry_.loadDirectories({PROTOPLAN_PLUGIN_DIR}); }
    void add(const std::string& name, sdk::Mesh mesh, const sdk::Pose& p, bool robot) {
        model_.bodies.push_back(protoplan::testing::makeTestBody(name, std::move(mesh), p, robot));
        traj_.bodies.push_back(name);
    }
    void state(std::int64_t step, std::vector<sdk::Pose> poses) {
        app::TrajectoryState s;
        s.step = step;
        s.time = 0.01 * double(step);
        s.poses = std::move(poses);
        traj_.states.push_back(std::move(s));
    }
    // `known`: the states are handed over with what queries in a world of their own showed
    // there, as the run hands over its loop's: every other state the exact distances of its
    // pairs not in contact, the others the pairs a collision test found free.
    app::VerifyReport verify(bool shortcut, bool known = false) {
        auto* p = registry_.get<sdk::CollisionProvider>(sdk::ProviderKind::Collision, "fcl");
        EXPECT_TRUE(p);
        sdk::Diagnostics d;
        const sdk::ParamValues params(nlohmann::json{{"containment", true}});
        auto world = p->createWorld(model_, params, d);
        app::VerifyOptions o;
        o.shortcut = shortcut;
        if (!known) return app::verifyTrajectory(model_, traj_, *world, o);
        auto measuring = p->createWorld(model_, params, d);
        app::TrajectoryVerifier v(model_, traj_, *world, o);
        for (std::size_t i = 0; i < traj_.states.size(); ++i) {
            std::vector<app::KnownPair> k;
            measuring->update(traj_.states[i].poses);
            if (i % 2 == 0) {
                sdk::DistanceRequest req;
                sdk::DistanceResult res;
                measuring->distance(req, res);
                for (const auto& pd : res.pairs)
                    if (!pd.penetrating) k.push_back({pd.pair, pd.distance, true});
            } else {
                sdk::CollisionRequest req;
                req.containment = true;
                sdk::CollisionResult res;
                measuring->collide(req, res);
                for (const auto& p : model_.collisionPairs)
                    if (std::find(res.collidingPairs.begin(), res.collidingPairs.end(), p) == res.collidingPairs.end())
                        k.push_back({p, 0, false, true, true});
            }
            v.add(traj_.states[i], k.empty() ? nullptr : &k);
        }
        return v.report();
    }
    // The checks, which must agree on everything they report but the counts: every pair at
    // every sample, the shortcut, the shortcut given distances measured at the states.
    app::VerifyReport both() {
        const auto reuse = verify(true, true);
        EXPECT_EQ(reuse.violations, verify(false).violations);
        const auto fast = verify(true), full = verify(false);
        EXPECT_EQ(fast.valid(), full.valid());
        EXPECT_EQ(fast.violations, full.violations);
        EXPECT_EQ(fast.details.size(), full.details.size());
        for (std::size_t i = 0; i < std::min(fast.details.size(), full.details.size()); ++i) {
            EXPECT_EQ(fast.details[i].step, full.details[i].step);
            EXPECT_EQ(fast.details[i].fraction, full.details[i].fraction);
            EXPECT_EQ(fast.details[i].depth, full.details[i].depth);
        }
        EXPECT_EQ(fast.resolution, full.resolution);
        EXPECT_EQ(fast.states, full.states);
        EXPECT_EQ(fast.motions, full.motions);
        EXPECT_LE(fast.samples, full.samples);
        EXPECT_EQ(fast.exemptions.size(), full.exemptions.size());
        for (std::size_t i = 0; i < std::min(fast.exemptions.size(), full.exemptions.size()); ++i) {
            EXPECT_EQ(fast.exemptions[i].releasedAt, full.exemptions[i].releasedAt);
            EXPECT_EQ(fast.exemptions[i].largestGrowth, full.exemptions[i].largestGrowth);
        }
        return fast;
    }
    app::PluginRegistry registry_;
    sdk::SceneModel model_;
    app::Trajectory traj_;
};

// A small box tunnels through a 2 cm wall between two recorded states, each well clear of it
// (0.45 m): the distances at the ends do not cover the motion, so its middle is sampled.
TEST_F(Shortcut, ThinWallBetweenFreeStatesIsNotSkipped) {
    add("box", sdk::makeBox({0.05, 0.05, 0.05}), at(-0.5), true);
    add("wall", sdk::makeBox({0.02, 2, 2}), at(0), false);
    add("far", sdk::makeBox({0.1, 0.1, 0.1}), at(0, 5), false);
    protoplan::testing::addAllPairs(model_);
    state(0, {at(-0.5), at(0), at(0, 5)});
    state(10, {at(-0.48), at(0), at(0, 5)});  // slow: nothing to sample
    state(20, {at(0.5), at(0), at(0, 5)});
    state(30, {at(0.52), at(0), at(0, 5)});
    const auto rep = both();
    ASSERT_EQ(rep.violations.size(), 1u);
    EXPECT_EQ(rep.details[0].step, 20);
    EXPECT_EQ(rep.violations[0].rfind("between steps 10 and 20", 0), 0u) << rep.violations[0];
    EXPECT_NE(rep.violations[0].find("\"box\" with \"wall\" collide"), std::string::npos) << rep.violations[0];
    EXPECT_GT(rep.distances + rep.boxQueries, 0u);
}

// A 1 m bar turns a quarter about its end (its mesh-frame origin, which does not move) and
// sweeps through a post at 45 degrees; both recorded states are clear of the post. Only the
// rotation times the bar's reach says it can get there.
TEST_F(Shortcut, RotationDominatedSwingIsNotSkipped) {
    add("bar", shifted(sdk::makeBox({1.0, 0.02, 0.02}), {0.5, 0, 0}), pose(0, 0, 0, 0), true);
    add("post", sdk::makeBox({0.05, 0.05, 0.5}), at(0.5, 0.5), false);
    protoplan::testing::addAllPairs(model_);
    state(0, {pose(0, 0, 0, 0), at(0.5, 0.5)});
    state(1, {pose(0.001, 0, 0, M_PI / 2), at(0.5, 0.5)});
    const auto rep = both();
    ASSERT_EQ(rep.violations.size(), 1u);
    EXPECT_EQ(rep.details[0].step, 1);
    EXPECT_GT(rep.details[0].fraction, 0.3);
    EXPECT_LT(rep.details[0].fraction, 0.7);
    EXPECT_NE(rep.violations[0].find("\"bar\" with \"post\" collide"), std::string::npos) << rep.violations[0];
}

// The same bar clear of the post by 2 cm at the end of a small turn: its motion is less than
// the distances at both ends, so the shortcut tests no sample at all; a turn that brings it
// to the post is caught at the state where it touches.
TEST_F(Shortcut, ClearMotionNeedsNoSamplesButContactIsFound) {
    add("bar", shifted(sdk::makeBox({1.0, 0.02, 0.02}), {0.5, 0, 0}), pose(0, 0, 0, 0), true);
    add("post", sdk::makeBox({0.05, 0.05, 0.5}), at(0.5, 0.5), false);
    protoplan::testing::addAllPairs(model_);
    for (int i = 0; i <= 10; ++i) state(i, {pose(0, 0, 0, 0.02 * i), at(0.5, 0.5)});
    auto rep = both();
    EXPECT_TRUE(rep.valid());
    EXPECT_LT(rep.samples, verify(false).samples);
    traj_.states.clear();
    for (int i = 0; i <= 40; ++i) state(i, {pose(0, 0, 0, 0.02 * i), at(0.5, 0.5)});
    rep = both();
    EXPECT_FALSE(rep.valid());
}

// An exempt pair (allowed to start in contact) slides along its base at a constant 1 mm
// overlap, recorded only at the two ends, over a 5 mm bump in the middle: it deepens between
// samples, never at a recorded state, and must be caught there.
TEST_F(Shortcut, ExemptPairDeepeningBetweenStatesIsCaught) {
    const sdk::Mesh slab = shifted(sdk::makeBox({1.0, 0.4, 0.1}), {0, 0, -0.05});
    const sdk::Mesh bump = shifted(sdk::makeBox({0.1, 0.4, 0.01}), {0, 0, 0});  // top at z = 0.005
    add("block", shifted(sdk::makeBox({0.1, 0.1, 0.1}), {0, 0, 0.05}), at(-0.3, 0, -0.001), true);
    add("base", joined(slab, bump), at(0), false);
    protoplan::testing::addAllPairs(model_);
    model_.initialContactPairs = {{0, 1}};
    state(0, {at(-0.3, 0, -0.001), at(0)});
    state(1, {at(0.3, 0, -0.001), at(0)});
    const auto rep = both();
    ASSERT_FALSE(rep.details.empty()) << "the deepening went unseen";
    EXPECT_EQ(rep.details[0].kind, app::Violation::Kind::Exemption);
    EXPECT_EQ(rep.details[0].step, 1);
    EXPECT_LT(rep.details[0].fraction, 1.0);
    ASSERT_EQ(rep.exemptions.size(), 1u);
    EXPECT_EQ(rep.exemptions[0].releasedAt, -1);
}

// Random motions of three boxes and a bar among walls and posts, recorded coarsely, some
// through obstacles: the shortcut's report equals the exhaustive check's, violation for
// violation (both() compares them).
TEST_F(Shortcut, SameVerdictAndViolationsAsExhaustive) {
    add("a", sdk::makeBox({0.05, 0.05, 0.05}), at(0), true);
    add("b", sdk::makeBox({0.1, 0.03, 0.03}), at(0), true);
    add("bar", shifted(sdk::makeBox({0.6, 0.02, 0.02}), {0.3, 0, 0}), at(0), true);
    add("wall", sdk::makeBox({0.02, 1.5, 1.5}), at(0.4), false);
    add("post", sdk::makeBox({0.05, 0.05, 1.0}), at(-0.3, 0.3), false);
    add("floor", sdk::makeBox({3, 3, 0.02}), at(0, 0, -0.3), false);
    protoplan::testing::addAllPairs(model_);
    std::mt19937 rng(17);
    std::uniform_real_distribution<double> x(-0.6, 0.8), y(-0.5, 0.5), z(-0.28, 0.3), turn(-M_PI, M_PI);
    int invalid = 0, valid = 0;
    for (int run = 0; run < 12; ++run) {
        traj_.states.clear();
        std::vector<sdk::Pose> p = {pose(x(rng), y(rng), z(rng), turn(rng)), pose(x(rng), y(rng), z(rng), turn(rng)),
                                    pose(x(rng), y(rng), z(rng), turn(rng), 0.3), at(0.4), at(-0.3, 0.3), at(0, 0, -0.3)};
        for (int i = 0; i < 8; ++i) {
            state(i * 10, p);
            const double step = run % 3 == 0 ? 0.02 : 0.15;  // some slow, some coarse
            for (int k = 0; k < 3; ++k) {
                std::uniform_real_distribution<double> d(-step, step);
                p[std::size_t(k)].position += sdk::Vec3(d(rng), d(rng), 0.3 * d(rng));
                p[std::size_t(k)].orientation = (p[std::size_t(k)].orientation * sdk::Quat(Eigen::AngleAxisd(4 * d(rng), sdk::Vec3::UnitZ()))).normalized();
            }
        }
        const auto rep = both();
        (rep.valid() ? valid : invalid) += 1;
    }
    EXPECT_GT(invalid, 0);
    EXPECT_GT(valid, 0);
}

// A bar sliding through a square ring with 1 mm of play, 0.9 mm a state: its box is
// inside the ring's and the ring's faces span it, so the shortcut tests every state — unless
// it is given the distances the run measured at them (the clearance metric's), which show each
// state apart: then none is tested but the first, and the verdict is the same.
TEST_F(Shortcut, DistancesMeasuredAtTheStatesAreReusedNotRetested) {
    sdk::Mesh ring = shifted(sdk::makeBox({0.05, 0.1, 0.02}), {0, 0, 0.031});
    ring = joined(ring, shifted(sdk::makeBox({0.05, 0.1, 0.02}), {0, 0, -0.031}));
    ring = joined(ring, shifted(sdk::makeBox({0.05, 0.02, 0.1}), {0, 0.031, 0}));
    ring = joined(ring, shifted(sdk::makeBox({0.05, 0.02, 0.1}), {0, -0.031, 0}));
    // Both turned 45 degrees about the bar's axis, so that no face is axis-aligned.
    sdk::Pose turned = at(0);
    turned.orientation = sdk::Quat(Eigen::AngleAxisd(M_PI / 4, sdk::Vec3::UnitX()));
    add("bar", sdk::makeBox({0.3, 0.04, 0.04}), turned, true);  // 1 mm from each face
    add("ring", ring, turned, false);
    protoplan::testing::addAllPairs(model_);
    for (int i = 0; i <= 20; ++i) {
        sdk::Pose b = turned;
        b.position.x() = 0.0009 * i;
        state(i, {b, turned});
    }
    const auto fast = verify(true);
    EXPECT_TRUE(fast.valid());
    EXPECT_GE(fast.samples, 21u);
    auto* p = registry_.get<sdk::CollisionProvider>(sdk::ProviderKind::Collision, "fcl");
    sdk::Diagnostics d;
    const sdk::ParamValues params(nlohmann::json{{"containment", true}});
    auto world = p->createWorld(model_, params, d);
    auto measuring = p->createWorld(model_, params, d);
    app::TrajectoryVerifier v(model_, traj_, *world, {});
    for (const auto& s : traj_.states) {
        measuring->update(s.poses);
        sdk::DistanceRequest req;
        sdk::DistanceResult res;
        measuring->distance(req, res);
        ASSERT_EQ(res.pairs.size(), 1u);
        EXPECT_NEAR(res.pairs[0].distance, 0.001, 1e-9);
        const std::vector<app::KnownPair> k = {{res.pairs[0].pair, res.pairs[0].distance, true}};
        v.add(s, &k);
    }
    EXPECT_TRUE(v.report().valid());
    EXPECT_EQ(v.report().samples, 1u);  // the first state, checked in full
    EXPECT_EQ(v.report().reused, 20u);
    // The same bar pushed 2 mm into a face at one state: a violation with or without the
    // distances (the state's distance is 0, so nothing is reused there).
    traj_.states[10].poses[0].position += turned.orientation * sdk::Vec3(0, 0, 0.002);
    EXPECT_FALSE(both().valid());
}

}  // namespace
