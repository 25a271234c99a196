#include "medial_axis_sampler.h"

#include "assimp_importer.h"
#include "protoplan/testing/null_world.h"
#include "protoplan/testing/scene_builders.h"

#include <gtest/gtest.h>

#include <cmath>

namespace {

using namespace protoplan;
using plugins::sampler_medial_axis::MedialAxisSampler;
using plugins::sampler_medial_axis::MedialAxisSamplerProvider;
using protoplan::testing::at;

// The sampler never queries the collision world; it only has to exist.
using NoWorld = protoplan::testing::NullCollisionWorld;

class StopAtOnce final : public sdk::Termination {
public:
    bool shouldStop() const override { return true; }
};

// A small robot (its reference point is what the path is for) and obstacles, all paired with it.
struct Scene {
    sdk::SceneModel model;

    Scene(const sdk::Vec3& start, const sdk::Vec3& goal) {
        model.bodies.push_back(protoplan::testing::makeTestBody("robot", sdk::makeIcosphere(0.01, 1), at(start.x(), start.y(), start.z()), true));
        model.bodies[0].robot = 0;
        sdk::Robot r;
        r.name = "robot";
        r.type = "deformable";
        r.bodies = {0};
        r.referenceBody = 0;
        r.start = model.bodies[0].initialPose;
        r.goal.position = goal;
        model.robots.push_back(r);
    }
    void obstacle(const std::string& name, const sdk::Mesh& mesh, const sdk::Pose& pose = {}) {
        model.bodies.push_back(protoplan::testing::makeTestBody(name, mesh, pose, false));
        protoplan::testing::addAllPairs(model);
    }
    void box(const std::string& name, const sdk::Vec3& lo, const sdk::Vec3& hi) {
        const sdk::Vec3 c = 0.5 * (lo + hi);
        obstacle(name, sdk::makeBox(hi - lo), at(c.x(), c.y(), c.z()));
    }
    // The parameters as the host hands them over: checked against the declarations, defaults in.
    sdk::ParamValues params(const nlohmann::json& given, sdk::Diagnostics& diag) const {
        sdk::NameContext names;
        for (const auto& b : model.bodies) names.bodies.push_back(b.name);
        for (const auto& r : model.robots) names.robots.push_back(r.name);
        return sdk::resolveParams(MedialAxisSamplerProvider().info().parameters, given, "", {"name"}, &names,
                                  "sampler \"medial_axis\"", diag);
    }
    std::unique_ptr<MedialAxisSampler> create(const nlohmann::json& given) const {
        sdk::Diagnostics diag;
        const auto p = params(given, diag);
        EXPECT_FALSE(diag.hasErrors()) << diag.format();
        auto s = MedialAxisSamplerProvider().create(model, p, diag);
        EXPECT_TRUE(s) << diag.format();
        return std::unique_ptr<MedialAxisSampler>(dynamic_cast<MedialAxisSampler*>(s.release()));
    }
    // The error create() reports for these parameters ("" when it accepts them).
    std::string refusal(const nlohmann::json& given) const {
        sdk::Diagnostics diag;
        const auto p = params(given, diag);
        if (diag.hasErrors()) return diag.format();
        auto s = MedialAxisSamplerProvider().create(model, p, diag);
        EXPECT_EQ(!s, diag.hasErrors());
        return diag.format();
    }
    sdk::SamplerResult plan(sdk::Sampler& s, const sdk::Termination& stop = sdk::NeverTerminate()) const {
        NoWorld world(model);
        sdk::Rng rng(1);
        sdk::SamplerQuery q{model, 0, model.robots[0].start, world, rng, stop};
        return s.plan(q);
    }
};

// A thick-walled tube along +x from x0 to x1: inner radius r, outer r2, n sides, closed.
sdk::Mesh tube(double x0, double x1, double r, double r2, int n) {
    sdk::Mesh m;
    for (double x : {x0, x1})
        for (double rad : {r2, r})
            for (int k = 0; k < n; ++k)
                m.vertices.emplace_back(x, rad * std::cos(2 * M_PI * k / n), rad * std::sin(2 * M_PI * k / n));
    auto O0 = [&](int k) { return std::int32_t(k % n); };
    auto I0 = [&](int k) { return std::int32_t(n + k % n); };
    auto O1 = [&](int k) { return std::int32_t(2 * n + k % n); };
    auto I1 = [&](int k) { return std::int32_t(3 * n + k % n); };
    for (int k = 0; k < n; ++k) {
        m.triangles.push_back({O0(k), O0(k + 1), O1(k + 1)});  // outside, facing out
        m.triangles.push_back({O0(k), O1(k + 1), O1(k)});
        m.triangles.push_back({I0(k), I1(k + 1), I0(k + 1)});  // inside, facing the axis
        m.triangles.push_back({I0(k), I1(k), I1(k + 1)});
        m.triangles.push_back({O0(k), I0(k), I0(k + 1)});  // end at x0, facing -x
        m.triangles.push_back({O0(k), I0(k + 1), O0(k + 1)});
        m.triangles.push_back({O1(k), I1(k + 1), I1(k)});  // end at x1, facing +x
        m.triangles.push_back({O1(k), O1(k + 1), I1(k + 1)});
    }
    return m;
}

double radial(const sdk::Vec3& p) { return std::hypot(p.y(), p.z()); }

// In a tube of n sides the voxels on the θ-simplified axis lie within
//   v / (2 sin((θ - 2π/n) / 2) cos(π/n))
// of the axis: a medial voxel p and the face neighbour q it was found with (|p - q| = v) see
// facets whose normals differ by more than θ, so their polar angles differ by ψ > θ - 2π/n and
// the nearer to the axis lies within v / (2 sin(ψ/2)) of it; p is the deeper of the two, and a
// point at polar offset β from its facet's normal has depth apothem - r cos β, |β| <= π/n, so
// r_p <= r_q / cos(π/n). Laplacian smoothing averages neighbours (a convex combination stays in
// that cylinder) and the simplified path keeps a subset of the smoothed points.
double tubeTolerance(double v, double theta, int n) {
    return v / (2 * std::sin((theta - 2 * M_PI / n) / 2) * std::cos(M_PI / n));
}

TEST(MedialAxis, StraightTubeOnAxisStartAndGoalStayOnTheAxis) {
    const int n = 96;
    const double v = 0.04, theta = 100 * M_PI / 180;
    Scene s({0.4, 0, 0}, {2.6, 0, 0});
    s.obstacle("tube", tube(0, 3, 0.2, 0.25, n));
    ASSERT_TRUE(s.model.bodies[1].closed);
    auto sampler = s.create({{"voxel_size", v}, {"angle_deg", 100}});
    const auto r = s.plan(*sampler);
    ASSERT_EQ(r.status, sdk::SamplerStatus::Found) << r.message;
    const double tol = tubeTolerance(v, theta, n);
    EXPECT_LT(tol, v);
    const auto& run = sampler->lastRun();
    // Every voxel of the path is on the axis (start and goal voxels included: both are on it).
    for (std::size_t i = 1; i + 1 < run.voxelPath.size(); ++i) {
        EXPECT_TRUE(run.voxelMedial[i]) << i;
        EXPECT_LE(radial(run.voxelPath[i]), tol) << i;
    }
    for (const auto& p : run.smoothed) EXPECT_LE(radial(p), tol);
    ASSERT_FALSE(r.path.milestones.empty());
    for (const auto& p : r.path.milestones) EXPECT_LE(radial(p), tol);
    EXPECT_EQ(r.path.milestones.back(), sdk::Vec3(2.6, 0, 0));
    // On a straight axis the simplified path is the straight segment: one milestone, the goal.
    EXPECT_EQ(r.path.milestones.size(), 1u) << r.message;
}

TEST(MedialAxis, StraightTubeOffAxisStartJoinsTheAxis) {
    const int n = 96;
    const double v = 0.04, theta = 100 * M_PI / 180, R = 0.2;
    const sdk::Vec3 start(0.4, 0.1, 0.06), goal(2.6, -0.08, 0.03);
    Scene s(start, goal);
    s.obstacle("tube", tube(0, 3, R, 0.25, n));
    auto sampler = s.create({{"voxel_size", v}, {"angle_deg", 100}});
    const auto r = s.plan(*sampler);
    ASSERT_EQ(r.status, sdk::SamplerStatus::Found) << r.message;
    const double tol = tubeTolerance(v, theta, n);
    // Joining the axis costs off_axis_penalty (10) per metre against 1 along it, so the path
    // turns onto the axis within a radius of the start along x (tan = 1/10); smoothing mixes a
    // point with neighbours up to smoothing_passes (5) steps of at most sqrt(3) v away.
    const double margin = R + 6 * std::sqrt(3.0) * v;
    const auto& run = sampler->lastRun();
    int checked = 0;
    for (std::size_t i = 0; i < run.smoothed.size(); ++i) {
        const auto& p = run.smoothed[i];
        if (p.x() < start.x() + margin || p.x() > goal.x() - margin) continue;
        EXPECT_LE(radial(p), tol) << p.transpose();
        ++checked;
    }
    EXPECT_GT(checked, 20);
    // The milestones between those x keep within the tolerance too (a subset of the points).
    for (const auto& p : r.path.milestones) {
        if (p.x() >= start.x() + margin && p.x() <= goal.x() - margin) {
            EXPECT_LE(radial(p), tol);
        }
    }
    EXPECT_EQ(r.path.milestones.back(), goal);
}

// A closed 2 x 1 x 1 m room (walls 0.1 m) split at x = 0 by a wall 0.3 m thick with a square
// hole of half-width a = 0.15 m centred at (y, z) = (0.15, -0.1).
struct Room {
    static constexpr double a = 0.15, yc = 0.15, zc = -0.1, T = 0.3;
    static void build(Scene& s, bool withHole = true) {
        s.box("wall_-x", {-1.1, -0.6, -0.6}, {-1.0, 0.6, 0.6});
        s.box("wall_+x", {1.0, -0.6, -0.6}, {1.1, 0.6, 0.6});
        s.box("wall_-y", {-1.1, -0.6, -0.6}, {1.1, -0.5, 0.6});
        s.box("wall_+y", {-1.1, 0.5, -0.6}, {1.1, 0.6, 0.6});
        s.box("floor", {-1.1, -0.6, -0.6}, {1.1, 0.6, -0.5});
        s.box("ceiling", {-1.1, -0.6, 0.5}, {1.1, 0.6, 0.6});
        // The dividing wall, overlapping the outer walls by 0.05 m so no seam is left.
        s.box("below_hole", {-T / 2, -0.55, -0.55}, {T / 2, 0.55, zc - a});
        s.box("above_hole", {-T / 2, -0.55, zc + a}, {T / 2, 0.55, 0.55});
        if (withHole) {
            s.box("left_of_hole", {-T / 2, -0.55, zc - a}, {T / 2, yc - a, zc + a});
            s.box("right_of_hole", {-T / 2, yc + a, zc - a}, {T / 2, 0.55, zc + a});
        } else {
            s.box("plug", {-T / 2, -0.55, zc - a}, {T / 2, 0.55, zc + a});
        }
    }
};

double offCentre(const sdk::Vec3& p) { return std::max(std::abs(p.y() - Room::yc), std::abs(p.z() - Room::zc)); }

// Where the polyline crosses the plane x = 0 (the first time).
std::optional<sdk::Vec3> crossing(const std::vector<sdk::Vec3>& path) {
    for (std::size_t i = 1; i < path.size(); ++i) {
        const double a = path[i - 1].x(), b = path[i].x();
        if ((a <= 0) != (b <= 0)) return path[i - 1] + (path[i] - path[i - 1]) * (a / (a - b));
    }
    return std::nullopt;
}

TEST(MedialAxis, WallWithAHoleIsCrossedThroughTheHoleCentre) {
    const double v = 0.05;
    const sdk::Vec3 start(-0.6, -0.2, 0.2), goal(0.6, 0.3, -0.3);
    Scene s(start, goal);
    Room::build(s);
    auto sampler = s.create({{"voxel_size", v}, {"angle_deg", 100}});
    const auto r = s.plan(*sampler);
    ASSERT_EQ(r.status, sdk::SamplerStatus::Found) << r.message;
    const auto& run = sampler->lastRun();
    // Inside the hole the nearest walls are its four faces (normals ±y, ±z); with θ above 90°
    // a voxel is medial only against the opposite face, found with the face neighbour across
    // the hole's centre plane: the deeper of the two lies within v/2 of that plane, and as its
    // nearest face is that one, its offset along the other axis is no larger. So the medial
    // voxels in the hole are within v/2 (max-norm) of the centre line.
    int inHole = 0;
    for (std::size_t i = 1; i + 1 < run.voxelPath.size(); ++i) {
        const auto& p = run.voxelPath[i];
        if (std::abs(p.x()) > Room::T / 2) continue;
        ++inHole;
        EXPECT_TRUE(run.voxelMedial[i]) << p.transpose();
        EXPECT_LE(offCentre(p), v / 2 + 1e-12) << p.transpose();
    }
    EXPECT_GE(inHole, int(Room::T / v));
    // Smoothing keeps each point's clearance within one voxel of its voxel's, so a smoothed
    // point in the hole whose voxel was on the centre line has clearance a - offCentre >=
    // (a - v/2) - v: offCentre <= 1.5 v, and so has the polyline between two such points.
    for (std::size_t i = 1; i + 1 < run.smoothed.size(); ++i) {
        const auto& p = run.smoothed[i];
        if (std::abs(p.x()) >= Room::T / 2) continue;
        ASSERT_LE(std::abs(run.voxelPath[i].x()), Room::T / 2);
        EXPECT_LE(offCentre(p), 1.5 * v + 1e-12) << p.transpose();
    }
    const auto cross = crossing(run.smoothed);
    ASSERT_TRUE(cross);
    EXPECT_LE(offCentre(*cross), 1.5 * v);
    // The milestones keep within the simplification tolerance (v / 2) of the smoothed path.
    std::vector<sdk::Vec3> withStart{start};
    withStart.insert(withStart.end(), r.path.milestones.begin(), r.path.milestones.end());
    const auto mcross = crossing(withStart);
    ASSERT_TRUE(mcross);
    EXPECT_LE(offCentre(*mcross), 2 * v);
    EXPECT_EQ(r.path.milestones.back(), goal);

    // Deterministic: a fresh sampler over the same inputs gives the same bytes.
    auto again = s.create({{"voxel_size", v}, {"angle_deg", 100}});
    EXPECT_EQ(s.plan(*again).path.milestones, r.path.milestones);
    EXPECT_EQ(s.plan(*sampler).path.milestones, r.path.milestones);
}

TEST(MedialAxis, SealedRoomIsDisconnectedAndStopIsInterrupted) {
    Scene s({-0.6, -0.2, 0.2}, {0.6, 0.3, -0.3});
    Room::build(s, false);
    auto sampler = s.create({{"voxel_size", 0.05}});
    const auto r = s.plan(*sampler);
    EXPECT_EQ(r.status, sdk::SamplerStatus::NotFound);
    EXPECT_NE(r.message.find("start and goal lie in separate free regions"), std::string::npos) << r.message;
    EXPECT_NE(r.message.find("try a smaller voxel_size"), std::string::npos) << r.message;
    const auto stopped = s.plan(*sampler, StopAtOnce());
    EXPECT_EQ(stopped.status, sdk::SamplerStatus::Interrupted);
    EXPECT_NE(stopped.message.find("interrupted"), std::string::npos) << stopped.message;
}

// A solid wall whose faces lie on voxel boundaries puts the centres of the voxels on either side of
// a face exactly half a voxel from it, so D(a) + D(b) equals the link length up to rounding: no
// such pair may be linked (the segment between their centres touches the face), or the search
// walks into the wall and out of its other face. Several placements, so that rounding goes
// either way in some of them.
TEST(MedialAxis, WallOnVoxelBoundariesIsNotCrossed) {
    const double v = 0.01;
    for (int k = 0; k < 12; ++k) {
        const double x0 = 0.29 + 0.07 * k;  // faces at x0 and x0 + 2v: voxel boundaries of the box below
        Scene s({0.0, 0.0, 0.0}, {x0 + 0.2, 0.0, 0.0});
        s.box("wall", {x0, -0.1, -0.1}, {x0 + 2 * v, 0.1, 0.1});
        auto sampler = s.create({{"voxel_size", v},
                                 {"bounds_min", {-0.1, -0.06, -0.06}},
                                 {"bounds_max", {x0 + 0.3, 0.06, 0.06}}});
        const auto r = s.plan(*sampler);
        EXPECT_EQ(r.status, sdk::SamplerStatus::NotFound) << "wall at x = " << x0 << ": " << r.message;
    }
}

TEST(MedialAxis, StartOrGoalOutsideTheBoxOrInsideAnObstacleIsRefused) {
    {
        Scene s({-0.6, 0, 0}, {0.6, 0, 0});
        s.box("block", {-0.1, -0.1, -0.1}, {0.1, 0.1, 0.1});
        auto sampler = s.create({{"voxel_size", 0.05}, {"bounds_min", {-0.5, -0.5, -0.5}}, {"bounds_max", {0.5, 0.5, 0.5}}});
        const auto r = s.plan(*sampler);
        EXPECT_EQ(r.status, sdk::SamplerStatus::NotFound);
        EXPECT_NE(r.message.find("the start (-0.6, 0, 0) lies outside the voxel box"), std::string::npos) << r.message;
        EXPECT_NE(r.message.find("bounds_min/bounds_max"), std::string::npos) << r.message;
    }
    {
        Scene s({-0.6, 0, 0}, {0.05, 0.02, 0});
        s.box("block", {-0.1, -0.1, -0.1}, {0.1, 0.1, 0.1});
        auto sampler = s.create({{"voxel_size", 0.05}});
        const auto r = s.plan(*sampler);
        EXPECT_EQ(r.status, sdk::SamplerStatus::NotFound);
        EXPECT_NE(r.message.find("the goal (0.05, 0.02, 0) lies inside obstacle \"block\""), std::string::npos) << r.message;
    }
    {
        Scene s({0.1, 0, 0}, {0.6, 0, 0});
        s.box("block", {-0.1, -0.1, -0.1}, {0.1, 0.1, 0.1});
        auto sampler = s.create({{"voxel_size", 0.05}});
        const auto r = s.plan(*sampler);
        EXPECT_NE(r.message.find("the start (0.1, 0, 0) lies on the surface of obstacle \"block\""), std::string::npos) << r.message;
    }
    {
        // A gap of 0.02 m between two blocks, voxels of 0.05 m: the start in it reaches no voxel.
        Scene s({0, 0, 0}, {0.6, 0, 0});
        s.box("left", {-0.3, -0.3, -0.3}, {-0.01, 0.3, 0.3});
        s.box("right", {0.01, -0.3, -0.3}, {0.3, 0.3, 0.3});
        auto sampler = s.create({{"voxel_size", 0.05}, {"clearance", 0.02}});
        const auto r = s.plan(*sampler);
        EXPECT_NE(r.message.find("the start (0, 0, 0) reaches no free voxel"), std::string::npos) << r.message;
    }
}

TEST(MedialAxis, ParametersAreCheckedWithClearMessages) {
    Scene s({-0.6, 0, 0}, {0.6, 0, 0});
    s.box("block", {-0.1, -0.1, -0.1}, {0.1, 0.1, 0.1});
    EXPECT_EQ(s.refusal(nlohmann::json::object()), "");
    EXPECT_NE(s.refusal({{"bounds_min", {0, 0, 0}}}).find("give both bounds_min and bounds_max, or neither"), std::string::npos);
    EXPECT_NE(s.refusal({{"bounds_min", {0, 2, 0}}, {"bounds_max", {1, 1, 1}}}).find("bounds_min (0, 2, 0) exceeds bounds_max (1, 1, 1)"),
              std::string::npos);
    EXPECT_NE(s.refusal({{"angle_deg", 180}}).find("angle_deg must be below 180"), std::string::npos);
    EXPECT_NE(s.refusal({{"angle_deg", 0}}), "");
    EXPECT_NE(s.refusal({{"voxel_size", -1}}), "");
    EXPECT_NE(s.refusal({{"off_axis_penalty", 0.5}}), "");
    EXPECT_NE(s.refusal({{"voxel_size", 0.001}, {"bounds_min", {0, 0, 0}}, {"bounds_max", {1, 1, 1}}})
                  .find("gives 1e+09 voxels, more than max_voxels 4000000"),
              std::string::npos);
    // Flat along two axes: refused when planning, with the reason.
    auto sampler = s.create({{"voxel_size", 0.1}, {"bounds_min", {-1, 0, 0}}, {"bounds_max", {1, 0, 0}}});
    const auto r = s.plan(*sampler);
    EXPECT_NE(r.message.find("one voxel thick along two axes"), std::string::npos) << r.message;
    // Too many voxels over the default box is a planning failure with the figures.
    auto fine = s.create({{"voxel_size", 1e-4}});
    const auto rf = s.plan(*fine);
    EXPECT_NE(rf.message.find("exceeds max_voxels 4000000; raise voxel_size or max_voxels"), std::string::npos) << rf.message;
}

sdk::Mesh loadMaze() {
    plugins::importer_assimp::AssimpImporter importer;
    sdk::ImportRequest req;
    req.file = std::string(PROTOPLAN_SOURCE_DIR) + "/scenes/maze_prm/meshes/maze_easy.stl";
    auto r = importer.import(req);
    EXPECT_EQ(r.status, sdk::ImportStatus::Loaded) << r.diagnostics.format();
    return sdk::weldVertices(r.scene.bodies.at(0).mesh);
}

// The maze of scenes/maze_prm in its plane at the ball's height (a planar grid): the path joins
// entrance and exit without crossing a wall and keeps farther from the walls than the shortest
// path through the same free voxels does.
TEST(MedialAxis, MazeInItsPlaneKeepsToTheMiddleOfTheCorridors) {
    const sdk::Vec3 start(0.9, 2.9, 0.4), goal(17.5, 14.9, 0.4);
    Scene s(start, goal);
    s.obstacle("maze", loadMaze());
    const nlohmann::json base = {{"voxel_size", 0.1}, {"bounds_min", {0, 0, 0.4}}, {"bounds_max", {18, 24, 0.4}}};
    auto medial = s.create(base);
    const auto r = s.plan(*medial);
    ASSERT_EQ(r.status, sdk::SamplerStatus::Found) << r.message;
    const auto run = medial->lastRun();
    EXPECT_EQ(run.grid.n[2], 1);
    // No milestone segment crosses a wall: sampled every centimetre against the maze's walls.
    // The maze stands on a floor plate; its vertical faces alone, which span the ball's height,
    // give a point of the plane its distance to the walls' cross-section.
    sdk::Mesh walls = *s.model.bodies[1].mesh;
    std::erase_if(walls.triangles, [&](const auto& t) {
        const sdk::Vec3 n = (walls.vertices[std::size_t(t[1])] - walls.vertices[std::size_t(t[0])])
                                .cross(walls.vertices[std::size_t(t[2])] - walls.vertices[std::size_t(t[0])]);
        return std::abs(n.normalized().z()) > 0.1;
    });
    const sdk::MeshDistance maze(walls);
    std::vector<sdk::Vec3> path{start};
    path.insert(path.end(), r.path.milestones.begin(), r.path.milestones.end());
    double least = 1e9;
    for (std::size_t i = 1; i < path.size(); ++i) {
        const int pieces = int(std::ceil((path[i] - path[i - 1]).norm() / 0.01));
        for (int k = 0; k <= pieces; ++k) least = std::min(least, maze.closest(path[i - 1] + (path[i] - path[i - 1]) * (double(k) / pieces)).distance);
    }
    // Each point of a milestone segment lies within the simplification tolerance (v / 2) of the
    // smoothed polyline, whose points on an edge of length l are at most l / 2 nearer a wall
    // than the edge's ends (the distance is 1-Lipschitz).
    double longest = 0;
    for (std::size_t i = 1; i < run.smoothed.size(); ++i) longest = std::max(longest, (run.smoothed[i] - run.smoothed[i - 1]).norm());
    EXPECT_GE(least, run.minClearance - 0.05 - longest / 2 - 1e-9) << r.message;
    EXPECT_GT(least, 0.3);  // the 0.6 m ball of scenes/maze_prm fits along it
    // Against the same search without the axis (off_axis_penalty 1: shortest free path).
    nlohmann::json plain = base;
    plain["off_axis_penalty"] = 1.0;
    auto shortest = s.create(plain);
    const auto rs = s.plan(*shortest);
    ASSERT_EQ(rs.status, sdk::SamplerStatus::Found) << rs.message;
    auto meanClearance = [&](const std::vector<sdk::Vec3>& pts) {
        double sum = 0;
        for (const auto& p : pts) sum += maze.closest(p).distance;
        return sum / double(pts.size());
    };
    const double medialMean = meanClearance(run.smoothed), shortestMean = meanClearance(shortest->lastRun().smoothed);
    EXPECT_GT(medialMean, 1.5 * shortestMean) << medialMean << " vs " << shortestMean;
    EXPECT_GT(run.minClearance, shortest->lastRun().minClearance);
    // Deterministic.
    EXPECT_EQ(s.plan(*s.create(base)).path.milestones, r.path.milestones);
}

}  // namespace
