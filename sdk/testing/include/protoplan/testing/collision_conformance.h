#pragma once

/// @file
/// Conformance suite for collision backends (GoogleTest). Every collision provider, first-
/// or third-party, instantiates it once:
///
///     #include "protoplan/testing/collision_conformance.h"
///     PROTOPLAN_COLLISION_CONFORMANCE(MyBackend,
///         (protoplan::testing::CollisionBackendUnderTest{
///             "mine", [] { return std::make_unique<MyCollisionProvider>(); }, {}}));
///
/// The cases use exact primitives (boxes, spheres) with answers known in closed form; the
/// tolerances come from the geometry (the icosphere's facet sagitta) and from floating point,
/// not from what a particular backend happens to return. Backends that declare Conservative
/// accuracy may over-report contacts and are exempt from the "separate" cases; every backend
/// must report every real contact. A case a backend's declared capabilities put out of reach
/// (containment without the containment test, distances without distance support) is skipped
/// with the reason, never passed silently; an exact backend must declare containment. Refused
/// calls must throw the documented type with a message that says what was refused. A backend
/// that refuses to build a world for a case fails that case (with its diagnostics), it does not
/// crash the suite.

#include "protoplan/collision.h"
#include "protoplan/mesh.h"
#include "protoplan/testing/conformance_support.h"
#include "protoplan/testing/scene_builders.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <set>
#include <string>

namespace protoplan::testing {

/// One backend to test: a name for the test names, a factory for its provider, and the
/// parameters (as a study would give them) its worlds are built with.
struct CollisionBackendUnderTest {
    std::string name;
    std::function<std::unique_ptr<sdk::CollisionProvider>()> make;
    nlohmann::json params = nlohmann::json::object();
};

inline void PrintTo(const CollisionBackendUnderTest& b, std::ostream* os) { *os << b.name; }

class CollisionConformance : public ::testing::TestWithParam<CollisionBackendUnderTest> {
protected:
    void SetUp() override {
        provider_ = GetParam().make();
        ASSERT_TRUE(provider_);
        sdk::Diagnostics d;
        const auto& info = provider_->info();
        const nlohmann::json given = GetParam().params.is_null() ? nlohmann::json::object() : GetParam().params;
        params_ = sdk::resolveParams(info.parameters, given, "", {}, nullptr, info.name, d);
        ASSERT_FALSE(d.hasErrors()) << d.format();
        caps_ = provider_->capabilities(params_);
    }

    /// Builds the world for `model_` (call after filling it, through ASSERT_NO_FATAL_FAILURE:
    /// a backend that refuses the model fails the case here instead of crashing it later).
    void buildWorld() {
        addAllPairs(model_);
        sdk::Diagnostics d;
        world_ = provider_->createWorld(model_, params_, d);
        ASSERT_TRUE(world_) << "backend \"" << GetParam().name << "\" refused the model: " << d.format();
        world_->update(model_.initialPoses());
    }

    bool collides(int a, int b) {
        sdk::CollisionRequest req;
        req.pairs = {{a, b}};
        sdk::CollisionResult res;
        world_->collide(req, res);
        return res.colliding();
    }

    bool exact() const { return caps_.accuracy == sdk::CollisionAccuracy::Exact; }

    std::unique_ptr<sdk::CollisionProvider> provider_;
    sdk::ParamValues params_;
    sdk::CollisionCapabilities caps_;
    sdk::SceneModel model_;
    std::unique_ptr<sdk::CollisionWorld> world_;
};

TEST_P(CollisionConformance, SeparatedBoxesAreSeparate) {
    if (caps_.accuracy == sdk::CollisionAccuracy::Conservative) GTEST_SKIP() << "conservative backends may over-report";
    model_.bodies.push_back(makeTestBody("a", sdk::makeBox({1, 1, 1}), at(0), true));
    model_.bodies.push_back(makeTestBody("b", sdk::makeBox({1, 1, 1}), at(1.5), false));
    ASSERT_NO_FATAL_FAILURE(buildWorld());
    EXPECT_FALSE(collides(0, 1));
}

TEST_P(CollisionConformance, OverlappingBoxesCollideWithContactsFromAToB) {
    model_.bodies.push_back(makeTestBody("a", sdk::makeBox({1, 1, 1}), at(0), true));
    model_.bodies.push_back(makeTestBody("b", sdk::makeBox({1, 1, 1}), at(0.9, 0.2, 0.1), false));
    ASSERT_NO_FATAL_FAILURE(buildWorld());
    sdk::CollisionRequest req;
    req.pairs = {{0, 1}};
    sdk::CollisionResult res;
    world_->collide(req, res);
    ASSERT_TRUE(res.colliding());
    ASSERT_FALSE(res.contacts.empty());
    for (const auto& c : res.contacts) {
        EXPECT_EQ(c.bodyA, 0);
        EXPECT_EQ(c.bodyB, 1);
        EXPECT_NEAR(c.normal.norm(), 1.0, 1e-9);
        EXPECT_GE(c.depth, 0.0);
        EXPECT_LE(c.depth, 0.1 + 1e-9);  // the overlap along x is 0.1
        // The contact lies in the overlap region (x in [0.4, 0.5]) up to the contact depth.
        EXPECT_GE(c.point.x(), 0.4 - 1e-9);
        EXPECT_LE(c.point.x(), 0.5 + 1e-9);
    }
}

TEST_P(CollisionConformance, RotatedCornerDecidesContact) {
    // A unit cube turned 45 degrees about z reaches sqrt(2)/2 along x.
    const double reach = std::sqrt(0.5);
    model_.bodies.push_back(makeTestBody("a", sdk::makeBox({1, 1, 1}), at(0, 0, 0, M_PI / 4), true));
    model_.bodies.push_back(makeTestBody("b", sdk::makeBox({1, 1, 1}), at(0.5 + reach - 0.01), false));
    model_.bodies.push_back(makeTestBody("c", sdk::makeBox({1, 1, 1}), at(-(0.5 + reach + 0.01)), false));
    ASSERT_NO_FATAL_FAILURE(buildWorld());
    EXPECT_TRUE(collides(0, 1));
    if (exact()) {
        EXPECT_FALSE(collides(0, 2));
    }
}

TEST_P(CollisionConformance, ContainmentIsAContact) {
    if (!caps_.containment) {
        // Without the containment test a body wholly inside another touches no surface, so the
        // case cannot be asked of the backend; only an exact backend is obliged to have it.
        ASSERT_NE(caps_.accuracy, sdk::CollisionAccuracy::Exact)
            << "an exact backend must detect a body wholly inside another (declare containment)";
        GTEST_SKIP() << "backend declares no containment test: a body wholly inside another is not a contact for it";
    }
    model_.bodies.push_back(makeTestBody("inner", sdk::makeIcosphere(0.1, 2), at(0.05, -0.1, 0.2), true));
    model_.bodies.push_back(makeTestBody("outer", sdk::makeBox({1, 1, 1}), at(0), false));
    ASSERT_NO_FATAL_FAILURE(buildWorld());
    sdk::CollisionRequest req;
    req.pairs = {{0, 1}};
    sdk::CollisionResult res;
    world_->collide(req, res);
    ASSERT_TRUE(res.colliding());
    if (caps_.distance) {
        sdk::DistanceRequest dr;
        dr.pairs = {{0, 1}};
        sdk::DistanceResult dres;
        world_->distance(dr, dres);
        ASSERT_EQ(dres.pairs.size(), 1u);
        EXPECT_TRUE(dres.pairs[0].penetrating);
        EXPECT_EQ(dres.pairs[0].distance, 0.0);
    }
}

TEST_P(CollisionConformance, DistanceBetweenBoxesAndClosestPoints) {
    if (!caps_.distance) GTEST_SKIP() << "backend declares no distance support";
    model_.bodies.push_back(makeTestBody("a", sdk::makeBox({1, 1, 1}), at(0), true));
    model_.bodies.push_back(makeTestBody("b", sdk::makeBox({1, 1, 1}), at(1.25, 0.3, -0.2), false));
    ASSERT_NO_FATAL_FAILURE(buildWorld());
    sdk::DistanceRequest req;
    req.pairs = {{0, 1}};
    sdk::DistanceResult res;
    world_->distance(req, res);
    ASSERT_EQ(res.pairs.size(), 1u);
    const auto& d = res.pairs[0];
    EXPECT_FALSE(d.penetrating);
    EXPECT_NEAR(d.distance, 0.25, 1e-9);
    EXPECT_NEAR(d.pointA.x(), 0.5, 1e-9);   // on A's +x face
    EXPECT_NEAR(d.pointB.x(), 0.75, 1e-9);  // on B's -x face
    EXPECT_NEAR((d.pointB - d.pointA).norm(), d.distance, 1e-9);
    EXPECT_EQ(res.closest, 0);
}

TEST_P(CollisionConformance, DistanceBetweenSpheresWithinFacetSagitta) {
    if (!caps_.distance) GTEST_SKIP() << "backend declares no distance support";
    const double r = 0.5;
    const int sub = 3;
    // An icosphere's facets lie inside the sphere by at most r (1 - cos(alpha)), alpha the
    // angular circumradius of a facet: below 1.1 x (icosahedron edge angle / 2^sub) / sqrt(3).
    const double alpha = 1.1 * (1.1071487 / std::pow(2.0, sub)) / std::sqrt(3.0);
    const double sag = r * (1 - std::cos(alpha));
    model_.bodies.push_back(makeTestBody("a", sdk::makeIcosphere(r, sub), at(0), true));
    model_.bodies.push_back(makeTestBody("b", sdk::makeIcosphere(r, sub), at(1.3, 0.4, 0.2), false));
    ASSERT_NO_FATAL_FAILURE(buildWorld());
    sdk::DistanceRequest req;
    req.pairs = {{0, 1}};
    sdk::DistanceResult res;
    world_->distance(req, res);
    ASSERT_EQ(res.pairs.size(), 1u);
    const double exactDistance = sdk::Vec3(1.3, 0.4, 0.2).norm() - 2 * r;
    EXPECT_GE(res.pairs[0].distance, exactDistance - 1e-9);
    EXPECT_LE(res.pairs[0].distance, exactDistance + 2 * sag);
}

TEST_P(CollisionConformance, NearlyTouchingIsSeparateAndMeasured) {
    if (caps_.accuracy == sdk::CollisionAccuracy::Conservative) GTEST_SKIP() << "conservative backends may over-report";
    model_.bodies.push_back(makeTestBody("a", sdk::makeBox({1, 1, 1}), at(0), true));
    model_.bodies.push_back(makeTestBody("b", sdk::makeBox({1, 1, 1}), at(1.0 + 1e-4), false));
    ASSERT_NO_FATAL_FAILURE(buildWorld());
    EXPECT_FALSE(collides(0, 1));
    if (caps_.distance) {
        sdk::DistanceResult res;
        world_->distance({{{0, 1}}, true}, res);
        ASSERT_EQ(res.pairs.size(), 1u);
        EXPECT_NEAR(res.pairs[0].distance, 1e-4, 1e-9);
    }
}

TEST_P(CollisionConformance, UpdateMovesBodies) {
    model_.bodies.push_back(makeTestBody("a", sdk::makeBox({1, 1, 1}), at(0), true));
    model_.bodies.push_back(makeTestBody("b", sdk::makeBox({1, 1, 1}), at(3), false));
    ASSERT_NO_FATAL_FAILURE(buildWorld());
    if (exact()) {
        EXPECT_FALSE(collides(0, 1));
    }
    world_->updateBody(0, at(2.5));
    EXPECT_TRUE(collides(0, 1));
    world_->update(model_.initialPoses());
    if (exact()) {
        EXPECT_FALSE(collides(0, 1));
    }
    EXPECT_GE(world_->stats().updateCalls, 3);
    EXPECT_GE(world_->stats().collideCalls, exact() ? 3 : 1);  // a conservative backend is asked once
}

TEST_P(CollisionConformance, BroadPhaseAgreesWithPairwiseTests) {
    sdk::Rng rng(42);
    for (int i = 0; i < 40; ++i) {
        const sdk::Vec3 e(rng.uniform(0.1, 0.6), rng.uniform(0.1, 0.6), rng.uniform(0.1, 0.6));
        sdk::Pose p;
        p.position = rng.uniformIn({sdk::Vec3(-1.5, -1.5, -1.5), sdk::Vec3(1.5, 1.5, 1.5)});
        p.orientation = rng.uniformRotation();
        std::string name = std::to_string(i);
        name.insert(0, 1, 'b');
        model_.bodies.push_back(makeTestBody(name, sdk::makeBox(e), p, i % 3 == 0));
    }
    ASSERT_NO_FATAL_FAILURE(buildWorld());
    sdk::CollisionRequest all;
    all.computeContacts = false;
    sdk::CollisionResult res;
    world_->collide(all, res);
    std::set<sdk::BodyPair> broad(res.collidingPairs.begin(), res.collidingPairs.end());
    std::set<sdk::BodyPair> pairwise;
    for (const auto& pr : model_.collisionPairs)
        if (collides(pr.first, pr.second)) pairwise.insert(pr);
    EXPECT_EQ(broad, pairwise);
    EXPECT_FALSE(pairwise.empty());  // the random scene is dense enough to have contacts
    for (const auto& pr : broad)     // only pairs the model asks about
        EXPECT_TRUE(std::find(model_.collisionPairs.begin(), model_.collisionPairs.end(), pr) != model_.collisionPairs.end());
}

TEST_P(CollisionConformance, StopAtFirstReportsOnePair) {
    model_.bodies.push_back(makeTestBody("r", sdk::makeBox({1, 1, 1}), at(0), true));
    model_.bodies.push_back(makeTestBody("o1", sdk::makeBox({1, 1, 1}), at(0.5), false));
    model_.bodies.push_back(makeTestBody("o2", sdk::makeBox({1, 1, 1}), at(-0.5), false));
    ASSERT_NO_FATAL_FAILURE(buildWorld());
    sdk::CollisionRequest req;
    req.pairs = {{0, 1}, {0, 2}};
    req.stopAtFirst = true;
    sdk::CollisionResult res;
    world_->collide(req, res);
    EXPECT_EQ(res.collidingPairs.size(), 1u);
    req.stopAtFirst = false;
    world_->collide(req, res);
    EXPECT_EQ(res.collidingPairs.size(), 2u);
}

TEST_P(CollisionConformance, RejectsInvalidRequests) {
    model_.bodies.push_back(makeTestBody("a", sdk::makeBox({1, 1, 1}), at(0), true));
    model_.bodies.push_back(makeTestBody("b", sdk::makeBox({1, 1, 1}), at(3), false));
    ASSERT_NO_FATAL_FAILURE(buildWorld());
    sdk::CollisionRequest req;
    req.pairs = {{0, 7}};
    sdk::CollisionResult res;
    PROTOPLAN_EXPECT_THROW_MESSAGE(world_->collide(req, res), std::invalid_argument, "invalid body pair (0, 7)");
    std::vector<sdk::Pose> tooFew(1);
    PROTOPLAN_EXPECT_THROW_MESSAGE(world_->update(tooFew), std::invalid_argument, "1 poses for 2 bodies");
    if (!caps_.distance) {
        sdk::DistanceResult dres;
        PROTOPLAN_EXPECT_THROW_MESSAGE(world_->distance({{{0, 1}}, true}, dres), std::logic_error,
                                       "does not support distance queries");
    }
    if (!caps_.deformable) {
        std::vector<sdk::Vec3> verts = model_.bodies[0].mesh->vertices;
        PROTOPLAN_EXPECT_THROW_MESSAGE(world_->updateVertices(0, verts), std::logic_error,
                                       "does not support deforming bodies");
    }
}

}  // namespace protoplan::testing

/// Instantiates the suite for one backend.
#define PROTOPLAN_COLLISION_CONFORMANCE(Name, ...)                                              \
    namespace protoplan::testing {                                                               \
    INSTANTIATE_TEST_SUITE_P(Name, CollisionConformance, ::testing::Values(__VA_ARGS__));        \
    }
