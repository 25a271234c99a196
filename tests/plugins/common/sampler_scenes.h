#pragma once

// Small scenes for the sampler conformance suite (protoplan/testing/sampler_conformance.h): a
// robot whose reference body plans from its start to its goal, and obstacles in collision pairs
// with it.

#include "protoplan/mesh.h"
#include "protoplan/testing/sampler_conformance.h"
#include "protoplan/testing/scene_builders.h"

#include <string>

namespace protoplan::tests {

/// A scene with one robot, `robotMesh` at `start`, of `type`, aiming for `goal`.
inline protoplan::testing::SamplerScene plannerScene(const sdk::Mesh& robotMesh,
                                                     const sdk::Vec3& start, const sdk::Vec3& goal,
                                                     const std::string& type = "rigid") {
    protoplan::testing::SamplerScene s;
    auto& m = s.model;
    m.bodies.push_back(protoplan::testing::makeTestBody(
        "robot", robotMesh, protoplan::testing::at(start.x(), start.y(), start.z()), true));
    m.bodies[0].robot = 0;
    sdk::Robot r;
    r.name = "robot";
    r.type = type;
    r.bodies = {0};
    r.referenceBody = 0;
    r.start = m.bodies[0].initialPose;
    r.goal.position = goal;
    m.robots.push_back(r);
    return s;
}

/// Adds a box obstacle spanning [lo, hi] and pairs it with the robot.
inline void addBoxObstacle(protoplan::testing::SamplerScene& s, const std::string& name,
                           const sdk::Vec3& lo, const sdk::Vec3& hi) {
    const sdk::Vec3 c = 0.5 * (lo + hi);
    s.model.bodies.push_back(protoplan::testing::makeTestBody(
        name, sdk::makeBox(hi - lo), protoplan::testing::at(c.x(), c.y(), c.z()), false));
    protoplan::testing::addAllPairs(s.model);
}

/// A cube of 0.3 m at the origin between a start at x = -0.5 and a goal at x = 0.5: a path must
/// go round it.
inline protoplan::testing::SamplerScene aroundABlock(const sdk::Mesh& robotMesh,
                                                     const std::string& type = "rigid") {
    auto s = plannerScene(robotMesh, {-0.5, 0, 0}, {0.5, 0, 0}, type);
    addBoxObstacle(s, "block", sdk::Vec3::Constant(-0.15), sdk::Vec3::Constant(0.15));
    return s;
}

/// The box the samplers sample in for aroundABlock(), as bounds_min / bounds_max.
inline const nlohmann::json kAroundMin = {-0.7, -0.5, -0.5}, kAroundMax = {0.7, 0.5, 0.5};

}  // namespace protoplan::tests
