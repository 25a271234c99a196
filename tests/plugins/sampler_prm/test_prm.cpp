#include "roadmap.h"

#include <gtest/gtest.h>

namespace {

using namespace protoplan;
using namespace protoplan::plugins::sampler_prm;

// A 10 x 10 square with a wall across the middle, open only at its top end: free points are
// outside the wall box grown by the robot radius.
const sdk::Aabb kWall{sdk::Vec3(4.5, 0, 0), sdk::Vec3(5.5, 8, 0)};
bool freeOf(const sdk::Vec3& p, double r = 0.2) { return kWall.distance({p, p}) > r; }

TEST(Roadmap, FindsTheWayRoundAWall) {
    sdk::Rng rng(1);
    RoadmapOptions o;
    o.samples = 300;
    o.neighbours = 8;
    o.radius = 3;
    o.resolution = 0.05;
    const sdk::Aabb box{sdk::Vec3(0, 0, 0), sdk::Vec3(10, 10, 0)};
    auto map = buildRoadmap(box, o, rng, [](const sdk::Vec3& p) { return freeOf(p); }, sdk::NeverTerminate());
    ASSERT_TRUE(map);
    for (const auto& n : map->nodes) EXPECT_TRUE(freeOf(n));
    const int s = connect(*map, {1, 1, 0}, o, [](const sdk::Vec3& p) { return freeOf(p); });
    const int g = connect(*map, {9, 1, 0}, o, [](const sdk::Vec3& p) { return freeOf(p); });
    const auto ids = shortestPath(*map, s, g);
    ASSERT_FALSE(ids.empty());
    std::vector<sdk::Vec3> path;
    double top = 0;
    for (int i : ids) {
        path.push_back(map->nodes[i]);
        top = std::max(top, map->nodes[i].y());
    }
    EXPECT_GT(top, 8.0);  // it goes round the top of the wall
    for (std::size_t k = 1; k < path.size(); ++k) EXPECT_TRUE(segmentValid(path[k - 1], path[k], 0.05, [](auto& p) { return freeOf(p); }));
    const auto shorter = shortcut(path, 0.05, [](const sdk::Vec3& p) { return freeOf(p); });
    EXPECT_LE(shorter.size(), path.size());
    for (std::size_t k = 1; k < shorter.size(); ++k) EXPECT_TRUE(segmentValid(shorter[k - 1], shorter[k], 0.05, [](auto& p) { return freeOf(p); }));
    // Round trip through the cache format.
    auto back = Roadmap::deserialize(map->serialize());
    ASSERT_TRUE(back);
    EXPECT_EQ(back->nodes.size(), map->nodes.size());
    EXPECT_EQ(back->serialize(), map->serialize());
}

TEST(Roadmap, SameSeedSameRoadmapAndNoPathWhenClosed) {
    const sdk::Aabb box{sdk::Vec3(0, 0, 0), sdk::Vec3(10, 10, 0)};
    RoadmapOptions o;
    o.samples = 100;
    sdk::Rng a(5), b(5);
    auto valid = [](const sdk::Vec3& p) { return freeOf(p); };
    EXPECT_EQ(buildRoadmap(box, o, a, valid, sdk::NeverTerminate())->serialize(),
              buildRoadmap(box, o, b, valid, sdk::NeverTerminate())->serialize());
    // A wall across the whole square: no path.
    auto closed = [](const sdk::Vec3& p) { return std::abs(p.x() - 5) > 0.7; };
    sdk::Rng c(2);
    auto map = buildRoadmap(box, o, c, closed, sdk::NeverTerminate());
    const int s = connect(*map, {1, 1, 0}, o, closed), g = connect(*map, {9, 1, 0}, o, closed);
    EXPECT_TRUE(shortestPath(*map, s, g).empty());
}

}  // namespace
