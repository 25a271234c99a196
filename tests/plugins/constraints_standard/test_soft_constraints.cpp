#include "aim.h"
#include "distance_field.h"
#include "goal_attraction.h"
#include "non_penetration.h"
#include "path_following.h"
#include "sim_harness.h"
#include "surface_repulsion.h"

#include "protoplan/util/mesh_query.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>

namespace {

using namespace protoplan;
using namespace protoplan::plugins::constraints_standard;
using protoplan::testing::at;
using tests::Harness;

// Tests write distance fields into their own cache, never the user's.
class CacheDir : public ::testing::Environment {
public:
    void SetUp() override {
        dir_ = std::filesystem::temp_directory_path() / ("protoplan_cache_" + std::to_string(::getpid()));
        ::setenv("PROTOPLAN_CACHE_DIR", dir_.c_str(), 1);
    }
    void TearDown() override { std::filesystem::remove_all(dir_); }

private:
    std::filesystem::path dir_;
};
const auto* const kCache = ::testing::AddGlobalTestEnvironment(new CacheDir);

TEST(MeshDistance, MatchesBruteForce) {
    const sdk::Mesh m = sdk::makeIcosphere(0.5, 2);
    sdk::MeshDistance md(m);
    sdk::Rng rng(3);
    for (int i = 0; i < 500; ++i) {
        const sdk::Vec3 p = rng.uniformIn({sdk::Vec3::Constant(-1), sdk::Vec3::Constant(1)});
        const double brute = (sdk::closestSurfacePoint(m, p) - p).norm();
        EXPECT_NEAR(md.closest(p).distance, brute, 1e-12);
    }
    EXPECT_EQ(md.closest(sdk::Vec3(3, 0, 0), 1.0).triangle, -1);  // nothing within the limit
}

// overlapsAny is the brute-force answer (some triangle's box overlaps the query box) on random
// boxes of all sizes round a sphere, and so never misses a closest point inside a box.
TEST(MeshDistance, OverlapsAnyIsTheBruteForceBroadPhase) {
    const sdk::Mesh m = sdk::makeIcosphere(0.5, 2);
    sdk::MeshDistance md(m);
    sdk::Rng rng(4);
    int hits = 0, misses = 0;
    for (int i = 0; i < 2000; ++i) {
        const sdk::Vec3 c = rng.uniformIn({sdk::Vec3::Constant(-0.9), sdk::Vec3::Constant(0.9)});
        const double half = 0.002 + 0.2 * rng.uniform();
        const sdk::Aabb box{c.array() - half, c.array() + half};
        bool brute = false;
        for (const auto& t : m.triangles) {
            sdk::Aabb tb;
            for (int k = 0; k < 3; ++k) tb.extend(m.vertices[std::size_t(t[k])]);
            brute = brute || tb.overlaps(box);
        }
        ASSERT_EQ(md.overlapsAny(box), brute) << "box " << i;
        (brute ? hits : misses) += 1;
        // A point at the box's centre whose closest surface point is within half the box's size
        // lies in the box: then overlapsAny must hold.
        if (md.closest(c, half).triangle >= 0) EXPECT_TRUE(md.overlapsAny(box));
    }
    EXPECT_GT(hits, 200);  // both answers are exercised
    EXPECT_GT(misses, 200);
    EXPECT_FALSE(md.overlapsAny(sdk::Aabb{}));  // an empty box
}

TEST(DistanceField, ExactAtNodesAndCachedByHash) {
    const sdk::Mesh box = sdk::makeBox({0.2, 0.2, 0.2});
    bool fromCache = true;
    const DistanceField f = DistanceField::cached(box, sdk::contentHash(box), 0.005, 0.02, &fromCache);
    EXPECT_FALSE(fromCache);
    bool again = false;
    const DistanceField g = DistanceField::cached(box, sdk::contentHash(box), 0.005, 0.02, &again);
    EXPECT_TRUE(again);
    EXPECT_EQ(f.serialize(), g.serialize());
    // Above a face the distance is linear, so trilinear interpolation is exact there.
    const auto s = f.sample({0.013, 0.02, 0.1 + 0.0123});
    ASSERT_TRUE(s);
    EXPECT_NEAR(s->distance, 0.0123, 1e-6);  // float storage
    EXPECT_NEAR(s->gradient.normalized().z(), 1.0, 1e-6);
    EXPECT_NEAR(f.sample({0, 0, 0.1 + 0.5}).has_value(), false, 0);  // outside the grid
}

TEST(SurfaceRepulsion, ZeroBeyondThresholdAndGrowingAsTheGapCloses) {
    const double r = 0.01;
    for (const bool exact : {false, true}) {
        Harness h;
        const int robot = h.addRobot("r", sdk::makeBox({0.05, 0.05, 0.05}), at(0, 0, 0.2));
        h.addObstacle("floor", sdk::makeBox({0.4, 0.4, 0.05}), at(0, 0, -0.025));
        h.finish(false);
        RepulsionOptions o;
        o.robot = 0;
        o.obstacles = {1};
        o.threshold = r;
        o.spacing = 0.001;
        o.exact = exact;
        SurfaceRepulsion rep(h.model, 1.0, o);
        auto forceAt = [&](double gap) {
            h.state.bodies[robot].pose.position.z() = 0.025 + gap;
            std::vector<sdk::Wrench> w(2);
            h.world->update(h.state.poses());
            rep.addForces({h.model, h.state, *h.world}, w);
            return w[robot];
        };
        EXPECT_EQ(forceAt(r + 1e-4).force.norm(), 0.0);
        EXPECT_EQ(forceAt(0.05).force.norm(), 0.0);
        double last = 0;
        for (double gap : {0.009, 0.006, 0.004, 0.002, 0.001, 0.0005}) {
            const sdk::Wrench w = forceAt(gap);
            EXPECT_GT(w.force.z(), last) << gap;  // grows as the gap closes, and points up
            EXPECT_NEAR(w.force.x(), 0.0, 1e-9 * w.force.z());
            // Symmetric up to the sample pattern, which is not: the centre of pressure may sit off
            // the axis by a small fraction of the 25 mm half-width.
            EXPECT_LT(w.torque.norm(), 2e-3 * 0.025 * w.force.z());
            last = w.force.z();
        }
        // The law, integrated: the bottom face (A = 0.05 x 0.05 m) at gap d gets k A (1/d - 1/r);
        // each of the four sides (width w = 0.05 m) gets k w (ln(r/d) - (r - d)/r) from its strip
        // within r of the floor.
        const double d = 0.004, wdt = 0.05;
        const double expected = wdt * wdt * (1 / d - 1 / r) + 4 * wdt * (std::log(r / d) - (r - d) / r);
        EXPECT_NEAR(forceAt(d).force.z(), expected, 0.02 * expected) << (exact ? "exact" : "field");
    }
}

TEST(PathFollowing, VisitsMilestonesInOrder) {
    Harness h;
    const int b = h.addRobot("r", sdk::makeBox({0.02, 0.02, 0.02}), at(0));
    h.finish(false);
    const std::vector<sdk::Vec3> path{{0.3, 0, 0}, {0.3, 0.3, 0}, {0, 0.3, 0.1}, {0, 0, 0.2}};
    h.state.robots[0].guide.milestones = path;
    PathFollowingOptions o;
    o.robot = 0;
    o.threshold = 0.02;
    o.speed = 0.2;
    auto pf = std::make_unique<PathFollowing>(h.model, 1.0, o);
    auto* raw = pf.get();
    h.soft.push_back(std::move(pf));
    std::vector<int> visitedAt(path.size(), -1);
    int lastSegment = 0;
    for (int i = 0; i < 4000; ++i) {
        h.step();
        ASSERT_GE(raw->segment(), lastSegment);  // never goes back
        lastSegment = raw->segment();
        for (std::size_t k = 0; k < path.size(); ++k)
            if (visitedAt[k] < 0 && (h.state.bodies[b].pose.position - path[k]).norm() < o.threshold) visitedAt[k] = i;
    }
    for (std::size_t k = 0; k < path.size(); ++k) ASSERT_GE(visitedAt[k], 0) << "milestone " << k << " never reached";
    for (std::size_t k = 1; k < path.size(); ++k) EXPECT_GT(visitedAt[k], visitedAt[k - 1]);
    EXPECT_LT((h.state.bodies[b].pose.position - path.back()).norm(), 0.005);  // it stops at the goal
}

TEST(NonPenetration, TwoRobotsNeverInterpenetrate) {
    Harness h;
    const int a = h.addRobot("a", sdk::makeBox({0.1, 0.1, 0.1}), at(-0.3, 0.01, 0));
    const int b = h.addRobot("b", sdk::makeBox({0.1, 0.1, 0.1}), at(0.3, -0.01, 0.02));
    h.hard.push_back(std::make_unique<NonPenetration>(h.model, NonPenetrationOptions{}));
    // Each is pulled towards the other's start: they must meet and stay apart.
    h.extraForces = [&](const sdk::RunState& s, std::span<sdk::Wrench> w) {
        w[a].force += h.model.bodies[a].mass * (sdk::Vec3(0.3, 0, 0) - s.bodies[a].pose.position) * 10;
        w[b].force += h.model.bodies[b].mass * (sdk::Vec3(-0.3, 0, 0) - s.bodies[b].pose.position) * 10;
    };
    h.finish(true);
    bool touched = false;
    for (int i = 0; i < 1500; ++i) {
        ASSERT_NE(h.step().status, sdk::SolverStatus::Infeasible);
        ASSERT_FALSE(h.colliding()) << "step " << i;
        touched |= !h.state.contacts.empty();
    }
    EXPECT_TRUE(touched);
    EXPECT_GE((h.state.bodies[a].pose.position - h.state.bodies[b].pose.position).norm(), 0.1 - 1e-6);
}

TEST(NonPenetration, AMovingObstaclePushesARestingRobot) {
    Harness h;
    const int robot = h.addRobot("r", sdk::makeBox({0.1, 0.1, 0.1}), at(0));
    const int wall = h.addObstacle("pusher", sdk::makeBox({0.05, 0.4, 0.4}), at(-0.3));
    h.model.bodies[wall].motion.type = sdk::MotionScript::Type::Velocity;
    h.model.bodies[wall].motion.linearVelocity = {0.25, 0, 0};
    h.hard.push_back(std::make_unique<NonPenetration>(h.model, NonPenetrationOptions{}));
    h.finish(true);
    for (int i = 0; i < 1000; ++i) {
        ASSERT_NE(h.step().status, sdk::SolverStatus::Infeasible);
        ASSERT_FALSE(h.colliding()) << "step " << i;
    }
    // 2 s at 0.25 m/s: the pusher's face went from -0.275 to 0.225; the robot is ahead of it.
    const double face = -0.275 + 0.25 * 2.0;
    EXPECT_GE(h.state.bodies[robot].pose.position.x() - 0.05, face - 1e-6);
    EXPECT_NEAR(h.state.bodies[robot].linearVelocity.x(), 0.25, 0.01);  // carried along
}

// A tool held 0.2 m above a plate, its axis tilted 0.6 rad from straight down: aim turns it
// onto the plate's normal and holds it there; a tool beyond the range is left alone.
TEST(Aim, TurnsTheToolAxisOntoTheSurfaceNormal) {
    for (const double range : {0.0, 0.1}) {
        Harness h;
        const sdk::Quat tilt(Eigen::AngleAxisd(M_PI - 0.6, sdk::Vec3::UnitX()));  // tool +z 0.6 rad from -z
        const int tool = h.addRobot("tool", sdk::makeBox({0.05, 0.05, 0.1}), sdk::Pose{sdk::Vec3(0.02, -0.01, 0.2), tilt});
        const int plate = h.addObstacle("plate", sdk::makeBox({1, 1, 0.02}), at(0, 0, -0.01));
        AimOptions o;
        o.robot = 0;
        o.target = plate;
        o.stiffness = 40;
        o.damping = 12;
        o.maxAngularAcceleration = 50;
        if (range > 0) o.range = range;
        h.soft.push_back(std::make_unique<Aim>(h.model, 1.0, o));
        h.finish(false);
        auto error = [&] {
            const sdk::Vec3 axis = h.state.bodies[tool].pose.orientation * sdk::Vec3::UnitZ();
            return std::acos(std::clamp(axis.dot(-sdk::Vec3::UnitZ()), -1.0, 1.0));
        };
        EXPECT_NEAR(error(), 0.6, 1e-12);
        for (int i = 0; i < 1500; ++i) ASSERT_EQ(h.step().status, sdk::SolverStatus::Converged);
        if (range > 0) {
            EXPECT_NEAR(error(), 0.6, 1e-12);  // 0.19 m from the plate, beyond the 0.1 m range
        } else {
            // theta'' + 12 theta' + 40 theta = 0 (unsaturated: 40 x 0.6 < 50): roots -4 and -8 1/s,
            // so after 3 s about 0.6 e^-12 = 4e-6 rad remain.
            EXPECT_LT(error(), 1e-4);
            EXPECT_LT(h.state.bodies[tool].angularVelocity.norm(), 1e-3);
        }
    }
}

}  // namespace

