#include "contact_roadmap.h"
#include "plane_cache.h"
#include "prm_contact_sampler.h"

#include "protoplan/testing/null_world.h"
#include "protoplan/util/mesh_query.h"
#include "protoplan/testing/scene_builders.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <fstream>

#include <filesystem>

#include <cmath>

namespace {

using namespace protoplan;
using namespace protoplan::plugins::sampler_prm_contact;
using protoplan::testing::at;

using NoWorld = protoplan::testing::NullCollisionWorld;

sdk::Mesh boxAt(const sdk::Vec3& lo, const sdk::Vec3& hi) {
    const sdk::Vec3 c = 0.5 * (lo + hi);
    return sdk::transformed(sdk::makeBox(hi - lo), at(c.x(), c.y(), c.z()));
}

// A closed room, inside [0, L]^3, of six slabs of thickness t that overlap at the edges (every
// slab spans [-t, L + t] on its two other axes), so every face lies at -t, 0, L or L + t: four
// oriented planes per axis, 12 in all. With `partition`, a wall across x = L/2 (thickness t)
// with a doorway y in [a, b], z in [0, h], built of two jambs and a lintel that span the room
// like the slabs: 5 more planes (the two partition faces, the two jamb ends, the lintel's
// underside), 17. With `door` false the partition is one solid slab: its two faces only, 14.
constexpr double L = 1.0, T = 0.05, A = 0.4, B = 0.6, H = 0.6;
std::vector<sdk::Mesh> room(bool partition, bool door = true) {
    std::vector<sdk::Mesh> m;
    for (int axis = 0; axis < 3; ++axis)
        for (int side = 0; side < 2; ++side) {
            sdk::Vec3 lo = sdk::Vec3::Constant(-T), hi = sdk::Vec3::Constant(L + T);
            if (side == 0) hi[axis] = 0;
            else lo[axis] = L;
            m.push_back(boxAt(lo, hi));
        }
    if (partition) {
        const double x0 = L / 2 - T / 2, x1 = L / 2 + T / 2;
        if (door) {
            m.push_back(boxAt({x0, -T, -T}, {x1, A, L + T}));
            m.push_back(boxAt({x0, B, -T}, {x1, L + T, L + T}));
            m.push_back(boxAt({x0, -T, H}, {x1, L + T, L + T}));
        } else {
            m.push_back(boxAt({x0, -T, -T}, {x1, L + T, L + T}));
        }
    }
    return m;
}

Obstacles obstaclesOf(const std::vector<sdk::Mesh>& meshes) {
    Obstacles o;
    for (const auto& m : meshes) o.add(m, sdk::isClosed(m));
    return o;
}

sdk::Mesh combined(const std::vector<sdk::Mesh>& meshes) {
    sdk::Mesh all;
    for (const auto& m : meshes) sdk::append(all, m);
    return all;
}

// The room scene used for plans: cable radius 0.02 m, d' = r, d = 0.05 m.
constexpr double kRadius = 0.02, kOffset = 0.05, kResolution = 0.01;
const sdk::Vec3 kStart(0.2, 0.5, 0.3), kGoal(0.8, 0.5, 0.3);
const sdk::Aabb kBox{sdk::Vec3::Constant(-T), sdk::Vec3::Constant(L + T)};

LocalPlannerOptions local() {
    LocalPlannerOptions o;
    o.cableRadius = kRadius;
    o.clearance = kRadius;
    o.radius = 0.3;
    o.resolution = kResolution;
    o.bounds = kBox;
    return o;
}

ContactOptions contactOptions() {
    ContactOptions o;
    o.local = local();
    o.offset = kOffset;
    o.edgeSpacing = 0.1;
    o.patchTolerance = 1e-4;
    o.mergeDistance = 0.05;
    return o;
}

// Minimum clearance and mean clearance along a path (start first), sampled every `step`.
struct PathClearance {
    double min = 1e9, mean = 0;
};
PathClearance measure(const sdk::MeshDistance& d, const std::vector<sdk::Vec3>& path, double step) {
    PathClearance c;
    double sum = 0;
    int n = 0;
    for (std::size_t k = 1; k < path.size(); ++k) {
        const int m = std::max(1, int(std::ceil((path[k] - path[k - 1]).norm() / step)));
        for (int i = 0; i <= m; ++i) {
            const double x = d.closest(path[k - 1] + (path[k] - path[k - 1]) * (double(i) / m)).distance;
            c.min = std::min(c.min, x);
            sum += x;
            ++n;
        }
    }
    c.mean = sum / n;
    return c;
}

std::vector<sdk::Vec3> withStart(const std::vector<sdk::Vec3>& p) {
    std::vector<sdk::Vec3> out{kStart};
    out.insert(out.end(), p.begin(), p.end());
    return out;
}

TEST(PrmContactPlanes, ABoxHasSixPlanes) {
    const auto planes = extractPlanes(sdk::makeBox({1, 2, 3}));
    ASSERT_EQ(planes.size(), 6u);
    double area = 0;
    for (const auto& p : planes) {
        area += p.area;
        EXPECT_NEAR(p.normal.cwiseAbs().maxCoeff(), 1.0, 1e-12);
        EXPECT_EQ(p.patch.triangleCount(), 2u);
    }
    EXPECT_NEAR(area, 2 * (1 * 2 + 2 * 3 + 1 * 3), 1e-9);
    // A rotated box too: the clustering does not depend on axis alignment.
    sdk::Pose pose;
    pose.orientation = sdk::Quat(Eigen::AngleAxisd(0.3, sdk::Vec3(1, 2, 3).normalized()));
    EXPECT_EQ(extractPlanes(sdk::transformed(sdk::makeBox({1, 2, 3}), pose)).size(), 6u);
}

TEST(PrmContactPlanes, RoomWithPartitionHasTheExpectedCount) {
    EXPECT_EQ(extractPlanes(combined(room(false))).size(), 12u);
    EXPECT_EQ(extractPlanes(combined(room(true))).size(), 17u);
    EXPECT_EQ(extractPlanes(combined(room(true, false))).size(), 14u);
    // A minimum area above the small faces drops them: the lintel's underside is the smallest
    // (0.05 x 1.1 m), the jamb ends 0.05 x 1.1 m too; everything else is at least 1.1 x 0.05 x 4.
    PlaneOptions o;
    o.minArea = 0.2;
    EXPECT_LT(extractPlanes(combined(room(true)), o).size(), 17u);
}

// The clustering as it was first written (every group scanned for each triangle, every pair for
// each merge: O(n^2) and more) on a bumpy, finely tessellated tube: the grid of normals gives the
// same planes, bit for bit.
std::vector<Plane> scanPlanes(const sdk::Mesh& mesh, const PlaneOptions& o) {
    struct G {
        sdk::Vec3 ns = sdk::Vec3::Zero();
        double os = 0, area = 0;
        std::vector<int> tris;
        sdk::Vec3 n() const { return ns.normalized(); }
        double off() const { return os / area; }
    };
    const double cosTol = std::cos(o.angleTolerance);
    std::vector<sdk::Vec3> tn(mesh.triangles.size()), tc(mesh.triangles.size());
    std::vector<double> ta(mesh.triangles.size());
    std::vector<int> order;
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
        const auto& tr = mesh.triangles[t];
        const sdk::Vec3 &a = mesh.vertices[tr[0]], &b = mesh.vertices[tr[1]], &c = mesh.vertices[tr[2]];
        const sdk::Vec3 cr = (b - a).cross(c - a);
        ta[t] = 0.5 * cr.norm();
        tn[t] = ta[t] > 0 ? sdk::Vec3(cr / (2 * ta[t])) : sdk::Vec3::Zero();
        tc[t] = (a + b + c) / 3;
        if (ta[t] > 1e-16) order.push_back(int(t));
    }
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return ta[a] > ta[b]; });
    std::vector<G> gs;
    for (int t : order) {
        G* f = nullptr;
        for (auto& g : gs)
            if (g.n().dot(tn[t]) >= cosTol && std::abs(g.off() - g.n().dot(tc[t])) <= o.distanceTolerance) {
                f = &g;
                break;
            }
        if (!f) f = &gs.emplace_back();
        f->ns += ta[t] * tn[t];
        f->os += ta[t] * tn[t].dot(tc[t]);
        f->area += ta[t];
        f->tris.push_back(t);
    }
    for (bool merged = true; merged;) {
        merged = false;
        for (std::size_t i = 0; i < gs.size() && !merged; ++i)
            for (std::size_t j = i + 1; j < gs.size() && !merged; ++j) {
                sdk::Vec3 cj = sdk::Vec3::Zero();
                for (int t : gs[j].tris) cj += ta[t] * tc[t];
                cj /= gs[j].area;
                if (gs[i].n().dot(gs[j].n()) >= cosTol && std::abs(gs[i].n().dot(cj) - gs[i].off()) <= o.distanceTolerance) {
                    gs[i].ns += gs[j].ns;
                    gs[i].os += gs[j].os;
                    gs[i].area += gs[j].area;
                    gs[i].tris.insert(gs[i].tris.end(), gs[j].tris.begin(), gs[j].tris.end());
                    gs.erase(gs.begin() + long(j));
                    merged = true;
                }
            }
    }
    std::vector<Plane> out;
    for (const auto& g : gs) {
        Plane p;
        p.normal = g.n();
        p.offset = g.off();
        p.area = g.area;
        p.patch.triangles.resize(g.tris.size());
        out.push_back(p);
    }
    std::stable_sort(out.begin(), out.end(), [](const Plane& a, const Plane& b) {
        if (a.area != b.area) return a.area > b.area;
        for (int k = 0; k < 3; ++k)
            if (a.normal[k] != b.normal[k]) return a.normal[k] < b.normal[k];
        return a.offset < b.offset;
    });
    return out;
}

sdk::Mesh bumpyTube(int along, int around) {
    sdk::Mesh m;
    for (int i = 0; i <= along; ++i)
        for (int j = 0; j < around; ++j) {
            const double a = 2 * M_PI * j / around, r = 0.5 + 0.01 * std::sin(7.0 * i) * std::cos(5.0 * j) + (j % 4 == 0 ? 0.0 : 0.002);
            m.vertices.push_back({0.05 * i, r * std::cos(a), r * std::sin(a)});
        }
    for (int i = 0; i < along; ++i)
        for (int j = 0; j < around; ++j) {
            const int a = i * around + j, b = i * around + (j + 1) % around, c = a + around, d = b + around;
            m.triangles.push_back({a, b, d});
            m.triangles.push_back({a, d, c});
        }
    return m;
}

TEST(PrmContactPlanes, TheNormalGridFindsTheSamePlanesAsAScanOfEveryGroup) {
    for (const double angleDeg : {1.0, 4.0, 15.0}) {
        PlaneOptions o;
        o.angleTolerance = angleDeg * M_PI / 180;
        o.distanceTolerance = 0.01;
        o.minArea = 1e-12;
        const sdk::Mesh m = bumpyTube(60, 24);
        const auto fast = extractPlanes(m, o);
        const auto scan = scanPlanes(m, o);
        ASSERT_EQ(fast.size(), scan.size()) << angleDeg;
        for (std::size_t i = 0; i < fast.size(); ++i) {
            EXPECT_EQ(fast[i].normal, scan[i].normal) << angleDeg << " plane " << i;
            EXPECT_EQ(fast[i].offset, scan[i].offset) << angleDeg << " plane " << i;
            EXPECT_EQ(fast[i].area, scan[i].area) << angleDeg << " plane " << i;
            EXPECT_EQ(fast[i].patch.triangleCount(), scan[i].patch.triangleCount()) << angleDeg << " plane " << i;
        }
    }
}

// A finely tessellated curved surface with tight tolerances gives thousands of planes: the plan
// stops after the clustering and says which parameters give fewer, rather than pairing them all.
TEST(PrmContactPlan, TooManyPlanesStopsWithTheParametersThatGiveFewer) {
    sdk::Mesh tube = bumpyTube(130, 48);
    Obstacles obs;
    obs.add(tube, false);
    ContactOptions o = contactOptions();
    o.planes.distanceTolerance = 1e-5;
    sdk::Rng rng(1);
    const auto r = planContact(obs, {1.0, 0, 0}, {5.0, 0, 0}, o, rng, sdk::NeverTerminate());
    EXPECT_EQ(r.status, PlanStatus::NotFound);
    EXPECT_GT(r.planes, kMaxPlanes);
    EXPECT_NE(r.message.find("too many for corner and edge candidates"), std::string::npos) << r.message;
    EXPECT_NE(r.message.find("angle_tolerance ("), std::string::npos) << r.message;
    EXPECT_NE(r.message.find("min_plane_area ("), std::string::npos) << r.message;
}

// The planes of a mesh are kept on disk: a second plan reads them back, the same; a damaged
// file is clustered again; other options are another entry.
TEST(PrmContactPlanes, PlanesAreCachedByMeshAndOptions) {
    const auto dir = std::filesystem::temp_directory_path() / ("protoplan_planes_" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir);
    ::setenv("PROTOPLAN_CACHE_DIR", dir.c_str(), 1);
    const sdk::Mesh m = combined(room(true));
    bool cached = true;
    const auto first = cachedPlanes(m, {}, &cached);
    EXPECT_FALSE(cached);
    const auto second = cachedPlanes(m, {}, &cached);
    EXPECT_TRUE(cached);
    ASSERT_EQ(first.size(), 17u);
    ASSERT_EQ(second.size(), first.size());
    for (std::size_t i = 0; i < first.size(); ++i) {
        EXPECT_EQ(second[i].normal, first[i].normal);
        EXPECT_EQ(second[i].offset, first[i].offset);
        EXPECT_EQ(second[i].area, first[i].area);
        EXPECT_EQ(second[i].patch.vertices, first[i].patch.vertices);
        EXPECT_EQ(second[i].bounds.min, first[i].bounds.min);
    }
    for (const auto& e : std::filesystem::recursive_directory_iterator(dir))
        if (e.is_regular_file()) std::ofstream(e.path(), std::ios::trunc) << "damaged";
    EXPECT_EQ(cachedPlanes(m, {}, &cached).size(), 17u);
    EXPECT_FALSE(cached);
    PlaneOptions o;
    o.minArea = 0.2;
    EXPECT_LT(cachedPlanes(m, o, &cached).size(), 17u);
    EXPECT_FALSE(cached);
    ::unsetenv("PROTOPLAN_CACHE_DIR");
    std::filesystem::remove_all(dir);
}

TEST(PrmContactCandidates, BoxRoomCornersAreOffsetAlongTheDiagonal) {
    const PlaneSet planes(extractPlanes(combined(room(false))));
    const auto corners = cornerCandidates(planes, kOffset, 1e-6);
    // Every plane normal is exact (axis-aligned, area-weighted mean of exact normals) and the
    // 3x3 solve is exact up to rounding on unit-scale numbers: 1e-9 m covers it.
    const double tol = 1e-9;
    const Obstacles obs = obstaclesOf(room(false));
    const LocalPlanner lp(obs, local());  // keeps a reference: obs must outlive it
    int inside = 0;
    for (int c = 0; c < 8; ++c) {
        const sdk::Vec3 corner((c & 1) * L, ((c >> 1) & 1) * L, ((c >> 2) & 1) * L);
        const sdk::Vec3 inward = (sdk::Vec3::Constant(L / 2) - corner).normalized().array().sign().matrix().normalized();
        const sdk::Vec3 expected = corner + kOffset * inward;
        bool found = false;
        for (const auto& k : corners) found = found || (k.point - expected).norm() < tol;
        EXPECT_TRUE(found) << "no candidate at " << expected.transpose();
    }
    for (const auto& k : corners)
        if (lp.milestoneFree(k.point)) {
            ++inside;
            EXPECT_NEAR(obs.clearance(k.point), kOffset / std::sqrt(3.0), tol);
        }
    EXPECT_EQ(inside, 8);  // only the inner corners are free and in the box
}

TEST(PrmContactCandidates, EdgesAndRays) {
    const PlaneSet planes(extractPlanes(combined(room(false))));
    const auto edges = edgeCandidates(planes, kOffset, 0.1, 1e-6);
    const Obstacles obs = obstaclesOf(room(false));
    const LocalPlanner lp(obs, local());
    int free = 0;
    for (const auto& e : edges)
        if (lp.milestoneFree(e.point)) {
            ++free;
            // At d / sqrt 2 from two walls.
            EXPECT_NEAR(obs.clearance(e.point), kOffset / std::sqrt(2.0), 1e-9);
        }
    // 12 inner edges of length L at spacing 0.1: 10 points each.
    EXPECT_EQ(free, 120);
    sdk::Vec3 hit;
    ASSERT_TRUE(shootRay(planes, {0.3, 0.5, 0.5}, {1, 0, 0}, kOffset, 1e-6, hit));
    EXPECT_NEAR((hit - sdk::Vec3(L - kOffset, 0.5, 0.5)).norm(), 0, 1e-12);
    ASSERT_TRUE(shootRay(planes, {0.3, 0.5, 0.5}, {0, 0, -1}, kOffset, 1e-6, hit));
    EXPECT_NEAR((hit - sdk::Vec3(0.3, 0.5, kOffset)).norm(), 0, 1e-12);
}

TEST(PrmContactPlan, GuidingPathGoesThroughTheDoorwayAtClearance) {
    const auto meshes = room(true);
    const Obstacles obs = obstaclesOf(meshes);
    sdk::Rng rng(7);
    const auto r = planContact(obs, kStart, kGoal, contactOptions(), rng, sdk::NeverTerminate());
    ASSERT_EQ(r.status, PlanStatus::Found) << r.message;
    EXPECT_EQ(r.planes, 17);
    EXPECT_NE(r.message.find("17 planes"), std::string::npos) << r.message;
    EXPECT_NE(r.message.find("edges"), std::string::npos) << r.message;
    EXPECT_NE(r.message.find(" s"), std::string::npos) << r.message;
    ASSERT_FALSE(r.path.empty());
    EXPECT_EQ(r.path.back(), kGoal);
    const auto path = withStart(r.path);
    // Where the path crosses the partition's mid-plane it is inside the doorway.
    int crossings = 0;
    for (std::size_t k = 1; k < path.size(); ++k) {
        const sdk::Vec3 a = path[k - 1], b = path[k];
        if ((a.x() - L / 2) * (b.x() - L / 2) > 0) continue;
        const sdk::Vec3 p = a + (b - a) * ((L / 2 - a.x()) / (b.x() - a.x()));
        ++crossings;
        EXPECT_GT(p.y(), A + kRadius);
        EXPECT_LT(p.y(), B - kRadius);
        EXPECT_LT(p.z(), H - kRadius);
        EXPECT_GT(p.z(), kRadius);
    }
    EXPECT_EQ(crossings, 1);
    // Clearance d' = r everywhere: milestones exactly, segments up to half the resolution
    // between samples (a point between two samples is within resolution / 2 of one).
    const sdk::MeshDistance d(combined(meshes));
    for (const auto& m : r.path) EXPECT_GE(d.closest(m).distance, kRadius);
    EXPECT_GE(measure(d, path, 0.001).min, kRadius - kResolution / 2);
}

TEST(PrmContactPlan, ContactPathHugsTheWallsMoreThanRandom) {
    const auto meshes = room(true);
    const Obstacles obs = obstaclesOf(meshes);
    const sdk::MeshDistance d(combined(meshes));
    sdk::Rng rng(3);
    const auto c = planContact(obs, kStart, kGoal, contactOptions(), rng, sdk::NeverTerminate());
    ASSERT_EQ(c.status, PlanStatus::Found) << c.message;
    RandomOptions ro;
    ro.local = local();
    ro.samples = 600;
    // Mean distance to the nearest surface over the path's milestones (the goal, a query node
    // the caller chose, left out), and along the whole path sampled every 5 mm.
    auto milestoneMean = [&](const std::vector<sdk::Vec3>& p) {
        double sum = 0;
        for (std::size_t k = 0; k + 1 < p.size(); ++k) sum += d.closest(p[k]).distance;
        return p.size() > 1 ? sum / double(p.size() - 1) : 0.0;
    };
    double randomMilestones = 0, randomAlong = 0;
    int found = 0;
    for (std::uint64_t seed : {1, 2, 3}) {
        sdk::Rng rr(seed);
        const auto r = planRandom(obs, kStart, kGoal, ro, rr, sdk::NeverTerminate());
        if (r.status != PlanStatus::Found) continue;
        ++found;
        randomMilestones += milestoneMean(r.path);
        randomAlong += measure(d, withStart(r.path), 0.005).mean;
    }
    ASSERT_GT(found, 0);
    randomMilestones /= found;
    randomAlong /= found;
    const double contactMilestones = milestoneMean(c.path), contactAlong = measure(d, withStart(c.path), 0.005).mean;
    std::printf("mean clearance: milestones contact %.4f m, random %.4f m; along the path contact %.4f m, random %.4f m\n",
                contactMilestones, randomMilestones, contactAlong, randomAlong);
    // Contact milestones sit at d / sqrt 3 to d / sqrt 2 (0.029 to 0.035 m) from the walls, or d
    // (0.05 m) for ray hits; random ones anywhere. Measured (seed 3; random seeds 1-3, 600
    // samples): milestones 0.050 vs 0.112 m (ratio 0.45), along the path 0.136 vs 0.148 m (the
    // straight legs from the start and to the goal, both mid-room, dominate there). Asserted
    // with margin: contact milestones under 0.7 of the random mean, and the along-path mean lower.
    EXPECT_LT(contactMilestones, 0.7 * randomMilestones);
    EXPECT_LT(contactAlong, randomAlong);
}

TEST(PrmContactPlan, Deterministic) {
    const Obstacles obs = obstaclesOf(room(true));
    sdk::Rng a(11), b(11);
    const auto x = planContact(obs, kStart, kGoal, contactOptions(), a, sdk::NeverTerminate());
    const auto y = planContact(obs, kStart, kGoal, contactOptions(), b, sdk::NeverTerminate());
    ASSERT_EQ(x.status, PlanStatus::Found);
    EXPECT_EQ(x.path, y.path);
    EXPECT_EQ(x.roadmap.nodes, y.roadmap.nodes);
    EXPECT_EQ(a.next(), b.next());
    RandomOptions ro;
    ro.local = local();
    ro.samples = 200;
    sdk::Rng c(4), e(4);
    EXPECT_EQ(planRandom(obs, kStart, kGoal, ro, c, sdk::NeverTerminate()).roadmap.nodes,
              planRandom(obs, kStart, kGoal, ro, e, sdk::NeverTerminate()).roadmap.nodes);
}

TEST(PrmContactPlan, Failures) {
    sdk::Rng rng(1);
    // Start inside the partition.
    const Obstacles obs = obstaclesOf(room(true));
    auto r = planContact(obs, {L / 2, 0.2, 0.3}, kGoal, contactOptions(), rng, sdk::NeverTerminate());
    EXPECT_EQ(r.status, PlanStatus::NotFound);
    EXPECT_NE(r.message.find("start"), std::string::npos) << r.message;
    EXPECT_NE(r.message.find("collision"), std::string::npos) << r.message;
    // Goal within the cable radius of the floor.
    r = planContact(obs, kStart, {0.8, 0.5, 0.01}, contactOptions(), rng, sdk::NeverTerminate());
    EXPECT_NE(r.message.find("goal"), std::string::npos) << r.message;
    // No doorway: disconnected after ray shooting.
    const Obstacles closed = obstaclesOf(room(true, false));
    ContactOptions o = contactOptions();
    o.rayRounds = 1;
    r = planContact(closed, kStart, kGoal, o, rng, sdk::NeverTerminate());
    EXPECT_EQ(r.status, PlanStatus::NotFound);
    EXPECT_NE(r.message.find("not joined"), std::string::npos) << r.message;
    EXPECT_NE(r.message.find("ray shooting"), std::string::npos) << r.message;
    // The hint names every parameter that can join them, with its value.
    for (const char* p : {"radius (", "edge_spacing (", "ray_rounds (1)", "ray_count (", "angle_tolerance (", "distance_tolerance (",
                          "min_plane_area (", "patch_tolerance (", "offset (", "clearance ("})
        EXPECT_NE(r.message.find(p), std::string::npos) << p << " in " << r.message;
    RandomOptions ro;
    ro.local = local();
    ro.samples = 50;
    r = planRandom(closed, kStart, kGoal, ro, rng, sdk::NeverTerminate());
    EXPECT_EQ(r.status, PlanStatus::NotFound);
    EXPECT_NE(r.message.find("more samples"), std::string::npos) << r.message;
}

// Through the providers: a SceneModel with a small head sphere and the room as obstacles.
struct Scene {
    sdk::SceneModel model;
    Scene() {
        model.bodies.push_back(protoplan::testing::makeTestBody("head", sdk::makeIcosphere(kRadius, 1), at(kStart.x(), kStart.y(), kStart.z()), true));
        model.bodies[0].robot = 0;
        sdk::Robot r;
        r.name = "cable";
        r.type = "deformable";
        r.bodies = {0};
        r.referenceBody = 0;
        r.start = model.bodies[0].initialPose;
        r.goal.position = kGoal;
        model.robots.push_back(r);
        int k = 0;
        for (const auto& m : room(true)) model.bodies.push_back(protoplan::testing::makeTestBody("wall" + std::to_string(k++), m, {}, false));
        protoplan::testing::addAllPairs(model);
    }
    template <class P>
    std::unique_ptr<sdk::Sampler> create(const nlohmann::json& given, std::string* error = nullptr) const {
        sdk::Diagnostics diag;
        sdk::NameContext names;
        const auto p = sdk::resolveParams(P().info().parameters, given, "", {"name"}, &names, "sampler", diag);
        if (diag.hasErrors()) {
            if (error) *error = diag.format();
            return nullptr;
        }
        auto s = P().create(model, p, diag);
        if (error) *error = diag.format();
        return s;
    }
    sdk::SamplerResult plan(sdk::Sampler& s, std::uint64_t seed = 1) const {
        NoWorld world(model);
        sdk::Rng rng(seed);
        sdk::SamplerQuery q{model, 0, model.robots[0].start, world, rng, sdk::NeverTerminate()};
        return s.plan(q);
    }
};

TEST(PrmContactProviders, PlanAndReport) {
    const Scene scene;
    const nlohmann::json given = {{"cable_radius", kRadius}, {"offset", kOffset}, {"edge_spacing", 0.1}, {"radius", 0.3},
                                  {"resolution", kResolution}, {"bounds_min", {-T, -T, -T}}, {"bounds_max", {L + T, L + T, L + T}}};
    std::string error;
    auto s = scene.create<PrmContactSamplerProvider>(given, &error);
    ASSERT_TRUE(s) << error;
    const auto r = scene.plan(*s);
    ASSERT_EQ(r.status, sdk::SamplerStatus::Found) << r.message;
    EXPECT_EQ(r.path.milestones.back(), kGoal);
    EXPECT_NE(r.message.find("prm_contact"), std::string::npos);
    EXPECT_NE(r.message.find("17 planes"), std::string::npos) << r.message;
    EXPECT_NE(r.message.find("milestones"), std::string::npos) << r.message;
    auto given2 = given;
    given2.erase("offset");
    given2.erase("edge_spacing");
    given2["samples"] = 600;
    auto rnd = scene.create<PrmRandomSamplerProvider>(given2, &error);
    ASSERT_TRUE(rnd) << error;
    const auto rr = scene.plan(*rnd);
    EXPECT_NE(rr.message.find("prm_random"), std::string::npos) << rr.message;
    EXPECT_NE(rr.message.find("600 samples"), std::string::npos) << rr.message;
}

TEST(PrmContactProviders, RefusesBadParameters) {
    const Scene scene;
    std::string error;
    EXPECT_FALSE(scene.create<PrmContactSamplerProvider>({{"cable_radius", 0.05}, {"clearance", 0.01}}, &error));
    EXPECT_NE(error.find("clearance"), std::string::npos) << error;
    EXPECT_FALSE(scene.create<PrmContactSamplerProvider>({{"cable_radius", 0.02}, {"offset", 0.01}}, &error));
    EXPECT_NE(error.find("offset"), std::string::npos) << error;
    EXPECT_FALSE(scene.create<PrmRandomSamplerProvider>({{"bounds_min", {0, 0, 0}}}, &error));
    EXPECT_NE(error.find("both"), std::string::npos) << error;
    EXPECT_FALSE(scene.create<PrmRandomSamplerProvider>({{"bounds_min", {1, 0, 0}}, {"bounds_max", {0, 1, 1}}}, &error));
    EXPECT_NE(error.find("below"), std::string::npos) << error;
    EXPECT_FALSE(scene.create<PrmContactSamplerProvider>({{"angle_tolerance", 90.0}}, &error));
    EXPECT_FALSE(scene.create<PrmContactSamplerProvider>({{"distance_tolerance", 0.0}}, &error));
    EXPECT_FALSE(scene.create<PrmRandomSamplerProvider>({{"samples", 0}}, &error));
}

}  // namespace
