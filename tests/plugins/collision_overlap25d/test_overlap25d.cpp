// The "overlap25d" collision backend (the SDK's conformance suite: test_conformance.cpp): a
// property test against the
// exact "fcl" backend (never "separate" where FCL finds a contact), exact agreement on clear
// cases, deforming meshes, the GPU culling against no culling, bad parameters, a machine
// without an OpenGL context, and the EGL context (context "egl") against FCL and against OSMesa.
//
// Tolerances. The backend's final answer is the exact stage's: a pair collides iff the
// separating-axis test finds overlap on all 17 axes of some triangle pair, each gap allowed
// up to eps * |axis| with eps = 1e-12 x (the pair's coordinate magnitude + extent), here
// below 1e-11 m; the GPU culling only removes pairs it proves disjoint (overlap25d_world.h).
// So "separate" must match FCL exactly when the distance is large against eps: the clear
// cases below use FCL distance >= 1e-4 m (scenes of about 1 m), 10^7 times eps.
#include "fcl_provider.h"
#include "overlap25d_provider.h"
#include "shapes.h"
#include "tri_tri.h"
#include "protoplan/rng.h"
#include "protoplan/testing/scene_builders.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

namespace o25 = protoplan::plugins::collision_overlap25d;
namespace shapes = protoplan::plugins::importer_procedural;

namespace {

using namespace protoplan;
using protoplan::testing::makeTestBody;

sdk::ParamValues resolved(const nlohmann::json& given) {
    o25::Overlap25dCollisionProvider p;
    sdk::Diagnostics d;
    auto v = sdk::resolveParams(p.info().parameters, given.is_null() ? nlohmann::json::object() : given, "", {}, nullptr,
                                "overlap25d", d);
    EXPECT_FALSE(d.hasErrors()) << d.format();
    return v;
}

// ---- exact triangle test ------------------------------------------------------------------

TEST(Overlap25dTriTri, DecidesTouchingCrossingAndSeparatedTriangles) {
    const o25::Tri a{sdk::Vec3(0, 0, 0), sdk::Vec3(1, 0, 0), sdk::Vec3(0, 1, 0)};
    // Piercing: a vertical triangle through a's interior.
    EXPECT_TRUE(o25::trianglesOverlap(a, {sdk::Vec3(0.2, 0.2, -1), sdk::Vec3(0.3, 0.2, 1), sdk::Vec3(0.2, 0.3, 1)}, 0));
    // Touching at a vertex (closed triangles).
    EXPECT_TRUE(o25::trianglesOverlap(a, {sdk::Vec3(0.25, 0.25, 0), sdk::Vec3(1, 1, 1), sdk::Vec3(0, 1, 1)}, 0));
    // Coplanar overlapping, coplanar disjoint.
    EXPECT_TRUE(o25::trianglesOverlap(a, {sdk::Vec3(0.4, 0.4, 0), sdk::Vec3(2, 0.4, 0), sdk::Vec3(0.4, 2, 0)}, 0));
    EXPECT_FALSE(o25::trianglesOverlap(a, {sdk::Vec3(0.6, 0.6, 0), sdk::Vec3(2, 0.6, 0), sdk::Vec3(0.6, 2, 0)}, 0));
    // Above by 1e-3: separate, unless the tolerance is larger.
    const o25::Tri up{sdk::Vec3(0.2, 0.2, 1e-3), sdk::Vec3(0.3, 0.2, 1), sdk::Vec3(0.2, 0.3, 1)};
    EXPECT_FALSE(o25::trianglesOverlap(a, up, 1e-4));
    EXPECT_TRUE(o25::trianglesOverlap(a, up, 2e-3));
    // Edge against edge, crossing skew lines 1e-6 apart.
    const o25::Tri e1{sdk::Vec3(-1, 0, 0), sdk::Vec3(1, 0, 0), sdk::Vec3(0, 0, -1)};
    const o25::Tri e2{sdk::Vec3(0, -1, 1e-6), sdk::Vec3(0, 1, 1e-6), sdk::Vec3(0, 0, 1)};
    EXPECT_FALSE(o25::trianglesOverlap(e1, e2, 0));
    EXPECT_TRUE(o25::trianglesOverlap(e1, e2, 2e-6));
}

TEST(Overlap25dTriTri, ContactOfAPiercingPairLiesOnBothAndPointsFromAToB) {
    const o25::Tri a{sdk::Vec3(-1, -1, 0), sdk::Vec3(1, -1, 0), sdk::Vec3(0, 1, 0)};  // normal +z
    // b dips 0.1 below a's plane: its lowest vertex is at z = -0.1, and it is wide in x and y.
    const o25::Tri b{sdk::Vec3(0, 0, -0.1), sdk::Vec3(3, 0, 2), sdk::Vec3(0, 3, 2)};
    ASSERT_TRUE(o25::trianglesOverlap(a, b, 0));
    const auto c = o25::triangleContact(a, b);
    EXPECT_NEAR(c.point.z(), 0.0, 1e-12);  // on a's plane
    EXPECT_NEAR(c.normal.norm(), 1.0, 1e-12);
    // Separating them by moving a down by 0.1 along z works; the depth is no larger than that.
    EXPECT_GE(c.depth, 0.0);
    EXPECT_LE(c.depth, 0.1 + 1e-12);
}

// ---- helpers ------------------------------------------------------------------------------

struct Pair {
    sdk::SceneModel model;
    std::unique_ptr<sdk::CollisionWorld> ours, ref;
    Pair(sdk::Mesh robot, sdk::Mesh obstacle, const nlohmann::json& params) {
        model.bodies.push_back(makeTestBody("robot", std::move(robot), {}, true));
        model.bodies.push_back(makeTestBody("obstacle", std::move(obstacle), {}, false));
        protoplan::testing::addAllPairs(model);
        sdk::Diagnostics d;
        ours = o25::Overlap25dCollisionProvider().createWorld(model, resolved(params), d);
        EXPECT_TRUE(ours) << d.format();
        ref = plugins::collision_fcl::FclCollisionProvider().createWorld(
            model, sdk::ParamValues(nlohmann::json{{"containment", true}}), d);
        EXPECT_TRUE(ref) << d.format();
    }
    void place(const sdk::Pose& p) {
        ours->updateBody(0, p);
        ref->updateBody(0, p);
    }
    static bool collides(sdk::CollisionWorld& w) {
        sdk::CollisionResult r;
        w.collide({{{0, 1}}, false}, r);
        return r.colliding();
    }
};

// A surface point of `m` (mesh frame) with its outward unit normal.
std::pair<sdk::Vec3, sdk::Vec3> surfacePoint(const sdk::Mesh& m, sdk::Rng& rng) {
    const auto& t = m.triangles[rng.below(m.triangles.size())];
    double u = rng.uniform(), v = rng.uniform();
    if (u + v > 1) u = 1 - u, v = 1 - v;
    const sdk::Vec3 a = m.vertices[t[0]], b = m.vertices[t[1]], c = m.vertices[t[2]];
    return {a + u * (b - a) + v * (c - a), (b - a).cross(c - a).normalized()};
}

struct Tally {
    int total = 0, refColliding = 0, oursColliding = 0, missed = 0, clearSeparated = 0, clearMismatch = 0;
};

// Random and near-contact poses of `robot` about `obstacle`: FCL colliding => ours colliding;
// clearly separated (FCL distance >= 1e-4) => ours separate.
Tally propertyRun(Pair& pr, int randomPoses, int nearPoses, std::uint64_t seed) {
    Tally t;
    sdk::Rng rng(seed);
    const auto& robot = *pr.model.bodies[0].mesh;
    const auto& obstacle = *pr.model.bodies[1].mesh;
    const sdk::Aabb ob = sdk::bounds(obstacle).grown(3 * pr.model.bodies[0].boundingRadius);
    auto check = [&](const sdk::Pose& p) {
        pr.place(p);
        const bool ref = Pair::collides(*pr.ref), ours = Pair::collides(*pr.ours);
        ++t.total;
        t.refColliding += ref;
        t.oursColliding += ours;
        if (ref && !ours) {
            ++t.missed;
            ADD_FAILURE() << "overlap25d reports separate where fcl finds a contact, robot at " << p.position.transpose()
                          << " q " << p.orientation.coeffs().transpose();
        }
        if (!ref) {
            sdk::DistanceResult d;
            pr.ref->distance({{{0, 1}}, false}, d);
            if (d.pairs[0].distance >= 1e-4) {
                ++t.clearSeparated;
                if (ours) {
                    ++t.clearMismatch;
                    ADD_FAILURE() << "overlap25d reports a collision " << d.pairs[0].distance << " m apart, robot at "
                                  << p.position.transpose();
                }
            }
        }
    };
    for (int i = 0; i < randomPoses; ++i) {
        sdk::Pose p;
        p.position = rng.uniformIn(ob);
        p.orientation = rng.uniformRotation();
        check(p);
    }
    // Near contact: a robot vertex put at distance delta from an obstacle surface point along
    // its normal, delta from exactly 0 (touching) to +-1e-3 (in and out).
    const double deltas[] = {0, 0, 1e-12, -1e-12, 1e-9, -1e-9, 1e-6, -1e-6, 1e-4, -1e-4, 1e-3, -1e-3};
    for (int i = 0; i < nearPoses; ++i) {
        const auto [s, n] = surfacePoint(obstacle, rng);
        const sdk::Vec3 v = robot.vertices[rng.below(robot.vertices.size())];
        sdk::Pose p;
        p.orientation = rng.uniformRotation();
        const double delta = deltas[rng.below(std::size(deltas))];
        p.position = s + delta * n - p.orientation * v;
        check(p);
    }
    return t;
}

// ---- (a) conservative against FCL, (b) exact on clear cases -------------------------------

TEST(Overlap25dProperty, NeverSeparateWhereFclFindsAContactSphereAboutPlateWithHole) {
    // A 320-triangle sphere about a plate with a round hole. First with the GPU culling on
    // every pair (cull_min_pairs 0) at a coarse resolution, where its offsets matter most
    // (software rendering makes these the slow poses); then many more poses through the exact
    // stage alone.
    const sdk::Mesh robot = sdk::makeIcosphere(0.12, 2);
    const sdk::Mesh plate = shapes::plateWithHole({1.0, 0.8}, 0.1, 0.2, {0.0, 0.0}, 48);
    {
        Pair pr(robot, plate, {{"cull_min_pairs", 0}, {"leaf_pairs", 16}, {"resolution", 16}});
        const Tally t = propertyRun(pr, 250, 450, 7);
        std::printf("sphere/plate, GPU culling: %d poses, fcl colliding %d, overlap25d colliding %d, clearly separated %d\n",
                    t.total, t.refColliding, t.oursColliding, t.clearSeparated);
        EXPECT_EQ(t.missed, 0);
        EXPECT_EQ(t.clearMismatch, 0);
        EXPECT_GT(t.refColliding, t.total / 5);     // not vacuous: many contacts
        EXPECT_GT(t.clearSeparated, t.total / 10);  // and many clear misses
        const auto* st = o25::overlap25dStats(*pr.ours);
        ASSERT_TRUE(st);
        std::printf("  pair tests %lld, culled %lld, candidate pairs %lld, PCS pairs %lld, GPU tests %lld, queries %lld\n",
                    st->pairTests, st->culledPairs, st->candidatePairs, st->pcsPairs, st->gpuTests, st->gpuQueries);
        EXPECT_GT(st->culledPairs, 0);
        EXPECT_GT(st->gpuQueries, 0);
        EXPECT_LT(st->pcsPairs, st->candidatePairs);  // the culling removes something
    }
    {
        Pair pr(robot, plate, {{"cull_min_pairs", 1LL << 40}});
        const Tally t = propertyRun(pr, 2000, 4000, 8);
        std::printf("sphere/plate, exact stage only: %d poses, fcl colliding %d, overlap25d colliding %d, clearly separated %d\n",
                    t.total, t.refColliding, t.oursColliding, t.clearSeparated);
        EXPECT_EQ(t.missed, 0);
        EXPECT_EQ(t.clearMismatch, 0);
        EXPECT_GT(t.clearSeparated, t.total / 10);
    }
}

TEST(Overlap25dProperty, NeverSeparateWhereFclFindsAContactBoxAndCylinderAboutTube) {
    // Sharp features: a small box (12 triangles, edges and corners) and a thin cylinder about a
    // tube, GPU culling on every pair.
    {
        Pair pr(shapes::box({0.15, 0.1, 0.05}), shapes::tube(0.2, 0.3, 0.4, 40), {{"cull_min_pairs", 0}});
        const Tally t = propertyRun(pr, 200, 300, 11);
        std::printf("box/tube: %d poses, fcl colliding %d, overlap25d colliding %d, clearly separated %d\n", t.total,
                    t.refColliding, t.oursColliding, t.clearSeparated);
        EXPECT_EQ(t.missed, 0);
        EXPECT_EQ(t.clearMismatch, 0);
        EXPECT_GT(t.refColliding, t.total / 5);
        EXPECT_GT(t.clearSeparated, t.total / 10);
    }
    {
        Pair pr(shapes::cylinder(0.02, 0.3, 16), shapes::tube(0.2, 0.3, 0.4, 40), {{"cull_min_pairs", 0}, {"resolution", 128}});
        const Tally t = propertyRun(pr, 150, 250, 13);
        std::printf("cylinder/tube: %d poses, fcl colliding %d, overlap25d colliding %d, clearly separated %d\n", t.total,
                    t.refColliding, t.oursColliding, t.clearSeparated);
        EXPECT_EQ(t.missed, 0);
        EXPECT_EQ(t.clearMismatch, 0);
        EXPECT_GT(t.refColliding, t.total / 5);
    }
}

TEST(Overlap25dProperty, ExactlyTouchingFacesAndContainment) {
    // Dyadic sizes: the faces meet exactly in floating point.
    Pair pr(shapes::box({0.25, 0.25, 0.25}), shapes::box({1.0, 1.0, 0.125}), {{"cull_min_pairs", 0}});
    sdk::Rng rng(3);
    for (int i = 0; i < 200; ++i) {
        sdk::Pose p;
        p.position = {std::ldexp(double(rng.below(1024)) - 512.0, -10), std::ldexp(double(rng.below(1024)) - 512.0, -10),
                      0.0625 + 0.125};  // bottom face on the plate's top face
        p.orientation = sdk::Quat(Eigen::AngleAxisd(M_PI / 2 * double(rng.below(4)), sdk::Vec3::UnitZ()));
        pr.place(p);
        EXPECT_TRUE(Pair::collides(*pr.ref)) << p.position.transpose();
        EXPECT_TRUE(Pair::collides(*pr.ours)) << p.position.transpose();
        p.position.z() += 1e-4;  // lifted: clearly separate
        pr.place(p);
        EXPECT_FALSE(Pair::collides(*pr.ours)) << p.position.transpose();
    }
    // A small body wholly inside a closed one: no surfaces meet.
    Pair in(sdk::makeIcosphere(0.1, 1), shapes::box({1, 1, 1}), {});
    sdk::CollisionResult r;
    in.ours->collide({{{0, 1}}, true}, r);
    ASSERT_TRUE(r.colliding());
    ASSERT_EQ(r.contacts.size(), 1u);
    EXPECT_GE(r.contacts[0].depth, 0.4 - 1e-9);  // distance of a vertex at r = 0.1 to the faces
    EXPECT_LE(r.contacts[0].depth, 0.5 + 1e-9);
    sdk::Diagnostics d;
    Pair noContainment(sdk::makeIcosphere(0.1, 1), shapes::box({1, 1, 1}), {{"containment", false}});
    EXPECT_FALSE(Pair::collides(*noContainment.ours));
}

TEST(Overlap25dProperty, CullingKeepsEveryCollidingTrianglePair) {
    // All contacts (every intersecting triangle pair) with the GPU culling must equal those
    // without it: the culling only removes pairs it proves disjoint.
    sdk::SceneModel model;
    model.bodies.push_back(makeTestBody("robot", sdk::makeIcosphere(0.12, 2), {}, true));
    model.bodies.push_back(makeTestBody("obstacle", shapes::plateWithHole({1.0, 0.8}, 0.1, 0.2, {0.0, 0.0}, 48), {}, false));
    protoplan::testing::addAllPairs(model);
    sdk::Diagnostics d;
    auto culled = o25::Overlap25dCollisionProvider().createWorld(
        model, resolved({{"cull_min_pairs", 0}, {"leaf_pairs", 4}, {"resolution", 24}}), d);
    auto plain = o25::Overlap25dCollisionProvider().createWorld(model, resolved({{"cull_min_pairs", 1LL << 40}}), d);
    ASSERT_TRUE(culled && plain) << d.format();
    sdk::Rng rng(5);
    int compared = 0;
    for (int i = 0; i < 200; ++i) {
        const auto [s, n] = surfacePoint(*model.bodies[1].mesh, rng);
        sdk::Pose p;
        p.orientation = rng.uniformRotation();
        p.position = s + rng.uniform(-0.1, 0.1) * n;
        culled->updateBody(0, p);
        plain->updateBody(0, p);
        sdk::CollisionRequest req{{{0, 1}}, true, 1 << 20, false};
        sdk::CollisionResult a, b;
        culled->collide(req, a);
        plain->collide(req, b);
        auto key = [](std::vector<sdk::Contact> c) {
            std::vector<std::array<double, 4>> k;
            for (const auto& x : c) k.push_back({x.point.x(), x.point.y(), x.point.z(), x.depth});
            std::sort(k.begin(), k.end());
            return k;
        };
        ASSERT_EQ(key(a.contacts), key(b.contacts)) << "at " << p.position.transpose();
        compared += int(b.contacts.size());
    }
    EXPECT_GT(compared, 1000);
    EXPECT_GT(o25::overlap25dStats(*culled)->gpuQueries, 0);
    EXPECT_EQ(o25::overlap25dStats(*plain)->gpuQueries, 0);
}

TEST(Overlap25dProperty, CullingRemovesAlmostEverythingInANearMiss) {
    // The culling's power (not its correctness): a sphere (r = 5 cm) 2 mm above a wavy sheet
    // z = 0.03 sin(6x) sin(6y) of 8,192 triangles. The common box of the candidates is about
    // 0.1 m wide, so at resolution 256 p = 0.4 mm and the volumes grow by rho = 0.35 mm each:
    // 2 rho is well below the 2 mm gap, and the sheet's slope (at most 0.18) and the sphere's
    // curvature over a pixel (r - sqrt(r^2 - p^2) < 2 um) change that by little. Nearly every
    // candidate pair must be culled, and the pair is separate.
    const int n = 64;
    sdk::Mesh sheet;
    auto h = [](double x, double y) { return 0.03 * std::sin(6 * x) * std::sin(6 * y); };
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) {
            const double x = -0.5 + double(i) / n, y = -0.5 + double(j) / n;
            sheet.vertices.emplace_back(x, y, h(x, y));
        }
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            const std::int32_t a = j * (n + 1) + i, b = a + 1, c = a + n + 2, d = a + n + 1;
            sheet.triangles.push_back({a, b, c});
            sheet.triangles.push_back({a, c, d});
        }
    Pair pr(sdk::makeIcosphere(0.05, 2), sheet, {{"cull_min_pairs", 0}, {"resolution", 256}});
    sdk::Rng rng(21);
    for (int i = 0; i < 20; ++i) {
        const double x = rng.uniform(-0.35, 0.35), y = rng.uniform(-0.35, 0.35);
        sdk::Pose p;
        // The sheet bends by at most 0.03 * 36 * r^2 / 2 = 1.35 mm over the sphere's footprint
        // (curvature 1.08 /m): lift by that too, so the true gap is at least 2 mm.
        p.position = {x, y, h(x, y) + 0.05 + 0.002 + 0.00135};
        p.orientation = rng.uniformRotation();
        pr.place(p);
        EXPECT_FALSE(Pair::collides(*pr.ours));
        EXPECT_FALSE(Pair::collides(*pr.ref));
    }
    const auto* st = o25::overlap25dStats(*pr.ours);
    std::printf("near miss: culled %lld pairs, candidate pairs %lld, PCS pairs %lld, queries %lld\n", st->culledPairs,
                st->candidatePairs, st->pcsPairs, st->gpuQueries);
    EXPECT_GT(st->candidatePairs, 0);
    EXPECT_LE(double(st->pcsPairs), 0.01 * double(st->candidatePairs));
}

TEST(Overlap25dContacts, NormalsPointFromTheRobotIntoTheObstacleAndDepthIsBounded) {
    // Sphere (r = 0.12) sunk 0.02 into the top face (z = 0.05) of a plate.
    Pair pr(sdk::makeIcosphere(0.12, 3), shapes::box({1, 1, 0.1}), {{"cull_min_pairs", 0}});
    sdk::Pose p;
    p.position = {0.1, -0.05, 0.05 + 0.12 - 0.02};
    pr.place(p);
    sdk::CollisionResult r;
    pr.ours->collide({{{0, 1}}, true, 8, false}, r);
    ASSERT_TRUE(r.colliding());
    ASSERT_FALSE(r.contacts.empty());
    EXPECT_LE(r.contacts.size(), 8u);
    for (const auto& c : r.contacts) {
        EXPECT_EQ(c.bodyA, 0);
        EXPECT_EQ(c.bodyB, 1);
        EXPECT_NEAR(c.normal.norm(), 1.0, 1e-9);
        // The contacts lie on the plate's top face, inside the sphere's footprint.
        EXPECT_NEAR(c.point.z(), 0.05, 1e-9);
        // The depth of two triangles never exceeds that of the convex bodies holding them
        // (0.02, or less: the icosphere's facets lie inside the sphere).
        EXPECT_GE(c.depth, 0.0);
        EXPECT_LE(c.depth, 0.02 + 1e-9);
    }
}

// ---- (c) deforming meshes -------------------------------------------------------------------

TEST(Overlap25dDeformable, UpdateVerticesMovesTheSurfaceAndAgreesWithFcl) {
    const sdk::Mesh rest = sdk::makeIcosphere(0.1, 2);
    const sdk::Mesh plate = shapes::box({1, 1, 0.1});
    sdk::SceneModel model;
    model.bodies.push_back(makeTestBody("robot", rest, protoplan::testing::at(0, 0, 0.05 + 0.15), true));
    model.bodies.push_back(makeTestBody("plate", plate, {}, false));
    protoplan::testing::addAllPairs(model);
    sdk::Diagnostics d;
    auto world = o25::Overlap25dCollisionProvider().createWorld(model, resolved({{"cull_min_pairs", 0}}), d);
    ASSERT_TRUE(world) << d.format();
    EXPECT_TRUE(world->capabilities().deformable);
    auto collides = [&] {
        sdk::CollisionResult r;
        world->collide({{{0, 1}}, false}, r);
        return r.colliding();
    };
    EXPECT_FALSE(collides());  // 0.05 above the plate
    // Inflate to r = 0.2: it reaches 0.05 into the plate.
    std::vector<sdk::Vec3> v = rest.vertices;
    for (auto& x : v) x *= 2.0;
    world->updateVertices(0, v);
    EXPECT_TRUE(collides());
    world->updateVertices(0, rest.vertices);
    EXPECT_FALSE(collides());

    // Random smooth deformations (a squash and a wave) against FCL built on each deformed mesh.
    sdk::Rng rng(17);
    int colliding = 0, n = 0;
    for (int i = 0; i < 150; ++i) {
        const double sz = rng.uniform(0.5, 2.2), amp = rng.uniform(0, 0.03), k = rng.uniform(5, 30);
        sdk::Mesh m = rest;
        for (auto& x : m.vertices) x = sdk::Vec3(x.x() / std::sqrt(sz), x.y() / std::sqrt(sz), x.z() * sz) +
                                       amp * std::sin(k * x.x()) * x.normalized();
        world->updateVertices(0, m.vertices);
        sdk::Pose p;
        p.position = {rng.uniform(-0.4, 0.4), rng.uniform(-0.4, 0.4), rng.uniform(0.0, 0.35)};
        p.orientation = rng.uniformRotation();
        world->updateBody(0, p);
        sdk::SceneModel ref;
        ref.bodies.push_back(makeTestBody("robot", m, p, true));
        ref.bodies.push_back(makeTestBody("plate", plate, {}, false));
        protoplan::testing::addAllPairs(ref);
        auto fcl = plugins::collision_fcl::FclCollisionProvider().createWorld(
            ref, sdk::ParamValues(nlohmann::json{{"containment", true}}), d);
        sdk::CollisionResult rr;
        fcl->collide({{{0, 1}}, false}, rr);
        const bool ours = collides();
        ++n;
        colliding += rr.colliding();
        if (rr.colliding()) {
            EXPECT_TRUE(ours) << "deformation " << i;
        } else {
            sdk::DistanceResult dr;
            fcl->distance({{{0, 1}}, false}, dr);
            if (dr.pairs[0].distance >= 1e-4) {
                EXPECT_FALSE(ours) << "deformation " << i;
            }
        }
    }
    EXPECT_GT(colliding, n / 5);
    EXPECT_LT(colliding, n);
}

// ---- (d) bad parameters, no OpenGL ----------------------------------------------------------

TEST(Overlap25dParameters, TheHostRejectsOutOfRangeAndMistypedValues) {
    o25::Overlap25dCollisionProvider p;
    const auto specs = p.info().parameters;
    for (const auto& bad : {nlohmann::json{{"resolution", 2}}, nlohmann::json{{"resolution", 5000}},
                            nlohmann::json{{"resolution", "high"}}, nlohmann::json{{"cull_min_pairs", -1}},
                            nlohmann::json{{"leaf_pairs", 0}}, nlohmann::json{{"containment", 1}},
                            nlohmann::json{{"resolutoin", 64}}, nlohmann::json{{"context", "vulkan"}},
                            nlohmann::json{{"context", 1}}}) {
        sdk::Diagnostics d;
        sdk::resolveParams(specs, bad, "/components/collision", {"name"}, nullptr, "collision \"overlap25d\"", d);
        EXPECT_TRUE(d.hasErrors()) << bad.dump();
        EXPECT_NE(d.format().find(bad.begin().key()), std::string::npos) << d.format();
    }
}

TEST(Overlap25dParameters, CreateWorldReportsBadValuesItIsHandedDirectly) {
    sdk::SceneModel model;
    model.bodies.push_back(makeTestBody("a", sdk::makeBox({1, 1, 1}), {}, true));
    model.bodies.push_back(makeTestBody("b", sdk::makeBox({1, 1, 1}), protoplan::testing::at(3), false));
    protoplan::testing::addAllPairs(model);
    o25::Overlap25dCollisionProvider p;
    {
        sdk::Diagnostics d;
        EXPECT_FALSE(p.createWorld(model, sdk::ParamValues(nlohmann::json{{"resolution", 0}}), d));
        ASSERT_TRUE(d.hasErrors());
        EXPECT_NE(d.format().find("\"resolution\" must be an integer in [4, 4096], got 0"), std::string::npos) << d.format();
    }
    {
        sdk::Diagnostics d;
        EXPECT_FALSE(p.createWorld(model, sdk::ParamValues(nlohmann::json{{"containment", "yes"}, {"pixels", 3}}), d));
        EXPECT_NE(d.format().find("\"containment\" must be true or false"), std::string::npos) << d.format();
        EXPECT_NE(d.format().find("unknown parameter \"pixels\""), std::string::npos) << d.format();
    }
    {
        sdk::Diagnostics d;
        EXPECT_FALSE(p.createWorld(model, sdk::ParamValues(nlohmann::json{{"context", "glx"}}), d));
        EXPECT_NE(d.format().find("\"context\" must be \"osmesa\", \"egl\" or \"auto\", got \"glx\""), std::string::npos)
            << d.format();
    }
    {
        sdk::Diagnostics d;  // empty: every default
        EXPECT_TRUE(p.createWorld(model, sdk::ParamValues(), d)) << d.format();
    }
    // A body without triangles in a collision pair.
    model.bodies[1].mesh = std::make_shared<const sdk::Mesh>();
    sdk::Diagnostics d;
    EXPECT_FALSE(p.createWorld(model, resolved({}), d));
    EXPECT_NE(d.format().find("has no triangles"), std::string::npos) << d.format();
}

TEST(Overlap25dGpu, ContextFailureIsAClearDiagnosticNotACrash) {
    sdk::SceneModel model;
    model.bodies.push_back(makeTestBody("a", sdk::makeBox({1, 1, 1}), {}, true));
    model.bodies.push_back(makeTestBody("b", sdk::makeBox({1, 1, 1}), protoplan::testing::at(3), false));
    protoplan::testing::addAllPairs(model);
    // A real OSMesa failure: no OpenGL 9.9 context exists.
    std::string error;
    EXPECT_FALSE(o25::createOsmesaTester(64, 9, 9, error));
    EXPECT_NE(error.find("OpenGL 9.9"), std::string::npos) << error;
    sdk::Diagnostics d;
    auto w = o25::createOverlap25dWorld(
        model, resolved({}), [](int res, std::string& e) { return o25::createOsmesaTester(res, 9, 9, e); }, d);
    EXPECT_FALSE(w);
    ASSERT_TRUE(d.hasErrors());
    EXPECT_NE(d.format().find("overlap25d: cannot create the off-screen OpenGL context"), std::string::npos) << d.format();
    EXPECT_NE(d.format().find("(context \"osmesa\")"), std::string::npos) << d.format();
    EXPECT_NE(d.format().find("OpenGL 9.9"), std::string::npos) << d.format();
    // A factory that fails without a reason still gives a message.
    sdk::Diagnostics d2;
    EXPECT_FALSE(o25::createOverlap25dWorld(model, resolved({}), [](int, std::string&) { return nullptr; }, d2));
    EXPECT_NE(d2.format().find("unknown reason"), std::string::npos) << d2.format();
}

TEST(Overlap25dGpu, TwoWorldsAndAnotherContextInBetweenDoNotInterfere) {
    // Each world has its own context and makes it current per query.
    Pair a(sdk::makeIcosphere(0.12, 2), shapes::box({1, 1, 0.1}), {{"cull_min_pairs", 0}});
    Pair b(sdk::makeIcosphere(0.12, 2), shapes::box({1, 1, 0.1}), {{"cull_min_pairs", 0}});
    std::string error;
    auto other = o25::createOsmesaTester(32, 3, 3, error);
    ASSERT_TRUE(other) << error;
    sdk::Pose touching, above;
    touching.position = {0, 0, 0.05 + 0.11};
    above.position = {0, 0, 0.05 + 0.13};
    for (int i = 0; i < 4; ++i) {
        a.place(i % 2 ? touching : above);
        b.place(i % 2 ? above : touching);
        EXPECT_TRUE(other->makeCurrent(error));
        EXPECT_EQ(Pair::collides(*a.ours), i % 2 == 1);
        EXPECT_EQ(Pair::collides(*b.ours), i % 2 == 0);
    }
}

TEST(Overlap25dGpu, DistanceIsNotSupported) {
    Pair pr(sdk::makeIcosphere(0.1, 1), shapes::box({1, 1, 0.1}), {});
    EXPECT_FALSE(pr.ours->capabilities().distance);
    EXPECT_EQ(pr.ours->capabilities().accuracy, sdk::CollisionAccuracy::Conservative);
    sdk::DistanceResult d;
    EXPECT_THROW(pr.ours->distance({{{0, 1}}, true}, d), std::logic_error);
}

// ---- (e) the EGL context --------------------------------------------------------------------
//
// On this kind of machine (no GPU) Mesa's EGL (libegl-mesa0) gives a surfaceless llvmpipe
// context, so "egl" must work here (.ci/packages.txt installs it); a machine without it fails
// these tests with EGL's own error.
#define PROTOPLAN_REQUIRE_EGL()                                                                   \
    do {                                                                                          \
        std::string eglError_;                                                                    \
        if (!o25::createEglTester(16, 3, 3, eglError_))                                           \
            FAIL() << "no EGL context (.ci/packages.txt installs Mesa's EGL): " << eglError_;      \
    } while (0)

TEST(Overlap25dEgl, ContextWithoutASurfaceReportsItsRenderer) {
    PROTOPLAN_REQUIRE_EGL();
    std::string error;
    auto t = o25::createEglTester(64, 3, 3, error);
    ASSERT_TRUE(t) << error;
    const auto& info = t->contextInfo();
    std::printf("EGL: %s\n", info.describe().c_str());
    EXPECT_EQ(info.api, "egl");
    EXPECT_FALSE(info.platform.empty());
    EXPECT_FALSE(info.renderer.empty());
    int major = 0, minor = 0;
    ASSERT_EQ(std::sscanf(info.version.c_str(), "%d.%d", &major, &minor), 2) << info.version;
    EXPECT_GE(major * 10 + minor, 33) << info.version;
    EXPECT_TRUE(t->makeCurrent(error)) << error;
    // A real EGL failure: no OpenGL 9.9 context exists; the reason names the version and EGL's error.
    EXPECT_FALSE(o25::createEglTester(64, 9, 9, error));
    EXPECT_NE(error.find("OpenGL 9.9"), std::string::npos) << error;
    EXPECT_NE(error.find("EGL_"), std::string::npos) << error;

    // Through the provider: the world's statistics carry the context.
    Pair pr(sdk::makeIcosphere(0.1, 1), shapes::box({1, 1, 0.1}), {{"context", "egl"}});
    ASSERT_TRUE(pr.ours);
    const auto* st = o25::overlap25dStats(*pr.ours);
    ASSERT_TRUE(st);
    EXPECT_EQ(st->gl.api, "egl");
    EXPECT_EQ(st->gl.renderer, info.renderer);
    EXPECT_EQ(st->gl.version, info.version);
}

TEST(Overlap25dEgl, AutoTakesEglOnlyWithAHardwareRenderer) {
    Pair pr(sdk::makeIcosphere(0.1, 1), shapes::box({1, 1, 0.1}), {{"context", "auto"}});
    ASSERT_TRUE(pr.ours);
    const auto& gl = o25::overlap25dStats(*pr.ours)->gl;
    std::printf("auto: %s\n", gl.describe().c_str());
    EXPECT_FALSE(gl.note.empty());
    if (gl.api == "egl") {
        EXPECT_FALSE(o25::isSoftwareRenderer(gl.renderer)) << gl.describe();
    } else {
        EXPECT_EQ(gl.api, "osmesa");
        EXPECT_NE(gl.note.find("using OSMesa"), std::string::npos) << gl.note;
    }
    EXPECT_TRUE(o25::isSoftwareRenderer("llvmpipe (LLVM 15.0.6, 256 bits)"));
    EXPECT_TRUE(o25::isSoftwareRenderer("Software Rasterizer"));
    EXPECT_FALSE(o25::isSoftwareRenderer("NVIDIA H100 80GB HBM3/PCIe/SSE2"));
}

TEST(Overlap25dEgl, NeverSeparateWhereFclFindsAContact) {
    // The property test above on the EGL context, with fewer poses: GPU culling on every pair.
    PROTOPLAN_REQUIRE_EGL();
    {
        Pair pr(sdk::makeIcosphere(0.12, 2), shapes::plateWithHole({1.0, 0.8}, 0.1, 0.2, {0.0, 0.0}, 48),
                {{"cull_min_pairs", 0}, {"leaf_pairs", 16}, {"resolution", 16}, {"context", "egl"}});
        ASSERT_TRUE(pr.ours);
        ASSERT_EQ(o25::overlap25dStats(*pr.ours)->gl.api, "egl");
        const Tally t = propertyRun(pr, 80, 160, 31);
        std::printf("EGL sphere/plate: %d poses, fcl colliding %d, overlap25d colliding %d, clearly separated %d\n", t.total,
                    t.refColliding, t.oursColliding, t.clearSeparated);
        EXPECT_EQ(t.missed, 0);
        EXPECT_EQ(t.clearMismatch, 0);
        EXPECT_GT(t.refColliding, t.total / 5);
        EXPECT_GT(t.clearSeparated, t.total / 10);
        const auto* st = o25::overlap25dStats(*pr.ours);
        EXPECT_GT(st->gpuQueries, 0);
        EXPECT_LT(st->pcsPairs, st->candidatePairs);
    }
    {
        Pair pr(shapes::box({0.15, 0.1, 0.05}), shapes::tube(0.2, 0.3, 0.4, 40), {{"cull_min_pairs", 0}, {"context", "egl"}});
        ASSERT_TRUE(pr.ours);
        const Tally t = propertyRun(pr, 60, 100, 37);
        std::printf("EGL box/tube: %d poses, fcl colliding %d, overlap25d colliding %d, clearly separated %d\n", t.total,
                    t.refColliding, t.oursColliding, t.clearSeparated);
        EXPECT_EQ(t.missed, 0);
        EXPECT_EQ(t.clearMismatch, 0);
        EXPECT_GT(t.refColliding, t.total / 5);
    }
}

// A closed axis-aligned box as 12 float triangles appended to `xyz`; its range in vertices.
o25::VolumeRange appendBox(std::vector<float>& xyz, const sdk::Aabb& b) {
    const int first = int(xyz.size() / 3);
    static const int tris[12][3] = {{0, 1, 3}, {0, 3, 2}, {4, 6, 7}, {4, 7, 5}, {0, 4, 5}, {0, 5, 1},
                                    {2, 3, 7}, {2, 7, 6}, {0, 2, 6}, {0, 6, 4}, {1, 5, 7}, {1, 7, 3}};
    for (const auto& t : tris)
        for (int c : t) {
            xyz.push_back(float((c & 1) ? b.max.x() : b.min.x()));
            xyz.push_back(float((c & 2) ? b.max.y() : b.min.y()));
            xyz.push_back(float((c & 4) ? b.max.z() : b.min.z()));
        }
    return {first, 36};
}

// Volumes with every face in every part (a superset of what each pass needs: allowed).
o25::Volumes allFaces(const o25::VolumeSet& s) {
    o25::Volumes v;
    for (auto& axis : v.part)
        for (auto& side : axis) side = s;
    return v;
}

TEST(Overlap25dEgl, SameSeparationDecisionsAsOsmesa) {
    // When both contexts are Mesa's llvmpipe (this machine), every 2.5D test must come out the
    // same, bit for bit. On a GPU the hardware rasteriser may decide pixels on the edge of a
    // volume differently: the culling decisions may then differ, but the culling is
    // conservative either way, so the contacts of whole worlds must still be the same, and each
    // context must agree with itself.
    PROTOPLAN_REQUIRE_EGL();
    std::string error;
    auto egl = o25::createEglTester(32, 3, 3, error);
    ASSERT_TRUE(egl) << error;
    auto osm = o25::createOsmesaTester(32, 3, 3, error);
    ASSERT_TRUE(osm) << error;
    const bool sameRasteriser =
        o25::isSoftwareRenderer(egl->contextInfo().renderer) == o25::isSoftwareRenderer(osm->contextInfo().renderer);
    std::printf("EGL renders on %s, OSMesa on %s: %s\n", egl->contextInfo().renderer.c_str(),
                osm->contextInfo().renderer.c_str(), sameRasteriser ? "decisions compared bit for bit" : "contacts compared");

    // (1) The testers themselves on random boxes: separated, separatedBatch, separatedEach.
    sdk::Rng rng(41);
    const sdk::Aabb space{sdk::Vec3(-1, -1, -1), sdk::Vec3(1, 1, 1)};
    int separatedCount = 0, tests = 0;
    for (int round = 0; round < 30; ++round) {
        std::vector<float> xyz;
        auto randomSet = [&](int n) {
            o25::VolumeSet s;
            for (int i = 0; i < n; ++i) {
                const sdk::Vec3 c = rng.uniformIn(space);
                const sdk::Vec3 h(rng.uniform(0.05, 0.5), rng.uniform(0.05, 0.5), rng.uniform(0.05, 0.5));
                s.push_back(appendBox(xyz, {c - h, c + h}));
            }
            return s;
        };
        std::vector<o25::VolumeSet> as, bs;
        for (int i = 0; i < 8; ++i) as.push_back(randomSet(3)), bs.push_back(randomSet(3));
        o25::OverlapView view;
        view.box = space;
        view.pixel = 2.0 / 32 * (1 + 1e-6);
        view.depthMargin = 0.1;
        std::vector<o25::OverlapView> views(8, view);
        for (int i = 0; i < 8; ++i)
            for (int k = 0; k < 3; ++k) views[i].axes[k] = (i + k) % 3;
        std::vector<std::pair<o25::Volumes, o25::Volumes>> pairs;
        std::vector<o25::Volumes> each;
        o25::VolumeSet allB;
        for (int i = 0; i < 8; ++i) {
            pairs.emplace_back(allFaces(as[i]), allFaces(bs[i]));
            each.push_back(allFaces(as[i]));
            allB.insert(allB.end(), bs[i].begin(), bs[i].end());
        }
        auto run = [&](o25::OverlapTester& t) {
            std::string e;
            EXPECT_TRUE(t.makeCurrent(e)) << e;
            t.upload(xyz);
            std::vector<char> out;
            for (int i = 0; i < 8; ++i) out.push_back(t.separated(views[i], pairs[i].first, pairs[i].second));
            const auto batch = t.separatedBatch(views, pairs);
            const auto eachOut = t.separatedEach(view, allFaces(allB), each);
            out.insert(out.end(), batch.begin(), batch.end());
            out.insert(out.end(), eachOut.begin(), eachOut.end());
            return out;
        };
        const auto a = run(*egl), b = run(*osm);
        if (sameRasteriser) {
            ASSERT_EQ(a, b) << "round " << round;
        }
        // separated() and separatedBatch() answer the same question in each context.
        EXPECT_TRUE(std::equal(b.begin(), b.begin() + 8, b.begin() + 8)) << "round " << round;
        for (char x : a) separatedCount += x;
        tests += int(a.size());
        // separated() and separatedBatch() answer the same question.
        EXPECT_TRUE(std::equal(a.begin(), a.begin() + 8, a.begin() + 8)) << "round " << round;
    }
    std::printf("EGL vs OSMesa testers: %d tests, %d separated\n", tests, separatedCount);
    EXPECT_GT(separatedCount, tests / 10);  // not vacuous: both outcomes occur
    EXPECT_LT(separatedCount, tests * 9 / 10);

    // (2) Whole worlds on the same poses: the same contacts and the same culling (every GPU
    // test's outcome steers the recursion, so equal counters mean equal decisions), with the
    // two contexts alternating on this thread.
    sdk::SceneModel model;
    model.bodies.push_back(makeTestBody("robot", sdk::makeIcosphere(0.12, 2), {}, true));
    model.bodies.push_back(makeTestBody("obstacle", shapes::plateWithHole({1.0, 0.8}, 0.1, 0.2, {0.0, 0.0}, 48), {}, false));
    protoplan::testing::addAllPairs(model);
    const nlohmann::json params = {{"cull_min_pairs", 0}, {"leaf_pairs", 4}, {"resolution", 24}};
    nlohmann::json eglParams = params;
    eglParams["context"] = "egl";
    sdk::Diagnostics d;
    auto wo = o25::Overlap25dCollisionProvider().createWorld(model, resolved(params), d);
    auto we = o25::Overlap25dCollisionProvider().createWorld(model, resolved(eglParams), d);
    ASSERT_TRUE(wo && we) << d.format();
    ASSERT_EQ(o25::overlap25dStats(*we)->gl.api, "egl");
    ASSERT_EQ(o25::overlap25dStats(*wo)->gl.api, "osmesa");
    auto key = [](const std::vector<sdk::Contact>& c) {
        std::vector<std::array<double, 4>> k;
        for (const auto& x : c) k.push_back({x.point.x(), x.point.y(), x.point.z(), x.depth});
        std::sort(k.begin(), k.end());
        return k;
    };
    auto counters = [](const sdk::CollisionWorld& w) {
        const auto* s = o25::overlap25dStats(w);
        return std::array<long long, 5>{s->culledPairs, s->candidatePairs, s->pcsPairs, s->gpuTests, s->gpuQueries};
    };
    sdk::Rng prng(43);
    int contacts = 0;
    for (int i = 0; i < 60; ++i) {
        const auto [sp, n] = surfacePoint(*model.bodies[1].mesh, prng);
        sdk::Pose p;
        p.orientation = prng.uniformRotation();
        p.position = sp + prng.uniform(-0.1, 0.1) * n;
        wo->updateBody(0, p);
        we->updateBody(0, p);
        sdk::CollisionRequest req{{{0, 1}}, true, 1 << 20, false};
        sdk::CollisionResult ro, re;
        (i % 2 ? wo : we)->collide(req, i % 2 ? ro : re);  // alternate which context goes first
        (i % 2 ? we : wo)->collide(req, i % 2 ? re : ro);
        ASSERT_EQ(key(re.contacts), key(ro.contacts)) << "at " << p.position.transpose();
        if (sameRasteriser) {
            ASSERT_EQ(counters(*we), counters(*wo)) << "at " << p.position.transpose();
        }
        contacts += int(ro.contacts.size());
    }
    EXPECT_GT(contacts, 100);
    EXPECT_GT(o25::overlap25dStats(*we)->gpuQueries, 0);
}

TEST(Overlap25dEgl, EglAndOsmesaContextsInBetweenDoNotInterfere) {
    // Mesa's EGL and OSMesa share one current context per thread (libglapi): OSMesaMakeCurrent
    // replaces the EGL context that EGL still believes current, and eglMakeCurrent of that
    // same context then changes nothing, so the EGL tester's queries would go to the OSMesa
    // context (the EGL tester must release and bind again).
    PROTOPLAN_REQUIRE_EGL();
    {
        // Testers: each context keeps its own vertex buffer, with geometry whose answers differ.
        std::string e;
        auto egl = o25::createEglTester(32, 3, 3, e);
        ASSERT_TRUE(egl) << e;
        auto osm = o25::createOsmesaTester(32, 3, 3, e);
        ASSERT_TRUE(osm) << e;
        std::vector<float> overlapping, apart;
        const o25::Volumes a = allFaces({appendBox(overlapping, {sdk::Vec3(-0.5, -0.5, -0.5), sdk::Vec3(0.5, 0.5, 0.5)})});
        const o25::Volumes b = allFaces({appendBox(overlapping, {sdk::Vec3(-0.2, -0.2, -0.2), sdk::Vec3(0.8, 0.8, 0.8)})});
        appendBox(apart, {sdk::Vec3(-0.5, -0.5, -0.5), sdk::Vec3(-0.4, -0.4, -0.4)});  // same ranges, far apart
        appendBox(apart, {sdk::Vec3(0.7, 0.7, 0.7), sdk::Vec3(0.8, 0.8, 0.8)});
        o25::OverlapView view;
        view.box = {sdk::Vec3(-0.5, -0.5, -0.5), sdk::Vec3(0.8, 0.8, 0.8)};
        view.pixel = 1.3 / 32 * (1 + 1e-6);
        view.depthMargin = 0.05;
        ASSERT_TRUE(egl->makeCurrent(e)) << e;
        egl->upload(overlapping);
        EXPECT_FALSE(egl->separated(view, a, b));
        ASSERT_TRUE(osm->makeCurrent(e)) << e;
        osm->upload(apart);
        EXPECT_TRUE(osm->separated(view, a, b));
        for (int i = 0; i < 3; ++i) {
            ASSERT_TRUE(egl->makeCurrent(e)) << e;
            EXPECT_FALSE(egl->separated(view, a, b)) << "the EGL tester rendered on the OSMesa context";
            ASSERT_TRUE(osm->makeCurrent(e)) << e;
            EXPECT_TRUE(osm->separated(view, a, b)) << "the OSMesa tester rendered on the EGL context";
        }
    }
    // Worlds, with other contexts of both kinds made current in between.
    Pair a(sdk::makeIcosphere(0.12, 2), shapes::box({1, 1, 0.1}), {{"cull_min_pairs", 0}, {"context", "egl"}});
    Pair b(sdk::makeIcosphere(0.12, 2), shapes::box({1, 1, 0.1}), {{"cull_min_pairs", 0}, {"resolution", 8}});
    ASSERT_TRUE(a.ours && b.ours);
    std::string error;
    auto otherOsmesa = o25::createOsmesaTester(4, 3, 3, error);
    ASSERT_TRUE(otherOsmesa) << error;
    auto otherEgl = o25::createEglTester(4, 3, 3, error);
    ASSERT_TRUE(otherEgl) << error;
    sdk::Pose touching, above;
    touching.position = {0.3, -0.2, 0.05 + 0.11};
    above.position = {0.3, -0.2, 0.05 + 0.13};
    for (int i = 0; i < 6; ++i) {
        const bool ta = i % 2 == 1, tb = !ta;
        a.place(ta ? touching : above);
        b.place(tb ? touching : above);
        EXPECT_EQ(Pair::collides(*a.ours), ta) << i;  // the EGL world's context is current now
        EXPECT_TRUE(otherOsmesa->makeCurrent(error)) << error;
        EXPECT_EQ(Pair::collides(*a.ours), ta) << i << ": after another OSMesa context";
        EXPECT_EQ(Pair::collides(*b.ours), tb) << i;
        EXPECT_EQ(Pair::collides(*a.ours), ta) << i << ": after the OSMesa world";
        EXPECT_TRUE(otherEgl->makeCurrent(error)) << error;
        EXPECT_EQ(Pair::collides(*b.ours), tb) << i << ": after another EGL context";
        EXPECT_EQ(Pair::collides(*a.ours), ta) << i << ": after another EGL context";
    }
    EXPECT_GT(o25::overlap25dStats(*a.ours)->gpuQueries, 0);
    EXPECT_GT(o25::overlap25dStats(*b.ours)->gpuQueries, 0);
}

}  // namespace
