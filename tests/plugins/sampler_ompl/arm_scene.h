#pragma once

// Scenes for the ompl sampler's tests: a planar two-link arm (boxes of 0.4 and 0.3 m on hinges
// about z, limits +-2.8 rad) whose straight way in joint space to its goal runs its forearm
// through a post, so a path must fold the elbow; a variant whose goal a wall cuts off; and a
// collision world over it (FCL).

#include "fcl_provider.h"

#include "protoplan/mesh.h"
#include "protoplan/testing/sampler_conformance.h"
#include "protoplan/testing/scene_builders.h"
#include "protoplan/util/robot_kinematics.h"

#include <memory>

namespace protoplan::tests {

inline std::unique_ptr<sdk::CollisionWorld> fclWorld(const sdk::SceneModel& m) {
    sdk::Diagnostics d;
    const plugins::collision_fcl::FclCollisionProvider fcl;
    return fcl.createWorld(m, protoplan::testing::resolvedParams(fcl, nlohmann::json::object(), nullptr, d), d);
}

/// The arm from q = (0, 0) to `goal` (q1, q2), with a post at (0, 0.55) (or, `walled`, a wall
/// along y = 0.22..0.25 that no swing of the upper arm past 33 degrees clears).
inline protoplan::testing::SamplerScene twoLinkArm(double goal1 = 2.5, double goal2 = 0.0, bool walled = false) {
    using protoplan::testing::at;
    protoplan::testing::SamplerScene s;
    auto& m = s.model;
    sdk::Mesh upper = sdk::transformed(sdk::makeBox({0.4, 0.04, 0.04}), at(0.2));
    sdk::Mesh fore = sdk::transformed(sdk::makeBox({0.3, 0.03, 0.03}), at(0.15));
    m.bodies.push_back(protoplan::testing::makeTestBody("arm/base", sdk::makeBox({0.1, 0.1, 0.1}), at(0, 0, 0), true));
    m.bodies.push_back(protoplan::testing::makeTestBody("arm/upper", upper, at(0), true));
    m.bodies.push_back(protoplan::testing::makeTestBody("arm/fore", fore, at(0.4), true));
    for (auto& b : m.bodies) b.robot = 0;
    if (walled) m.bodies.push_back(protoplan::testing::makeTestBody("wall", sdk::makeBox({1.4, 0.03, 0.2}), at(0, 0.235), false));
    else m.bodies.push_back(protoplan::testing::makeTestBody("post", sdk::makeBox({0.1, 0.1, 0.2}), at(0, 0.55), false));
    sdk::Joint base;
    base.name = "arm/base_joint";
    base.type = sdk::JointType::Fixed;
    base.child = 0;
    sdk::Joint j1, j2;
    j1.name = "arm/shoulder", j2.name = "arm/elbow";
    j1.type = j2.type = sdk::JointType::Revolute;
    j1.parent = 0, j1.child = 1;
    j2.parent = 1, j2.child = 2;
    j2.origin.position = {0.4, 0, 0};
    j1.limited = j2.limited = true;
    j1.lower = j2.lower = -2.8;
    j1.upper = j2.upper = 2.8;
    m.joints = {base, j1, j2};
    sdk::Robot r;
    r.name = "arm";
    r.type = "arm";
    r.bodies = {0, 1, 2};
    r.joints = {0, 1, 2};
    r.referenceBody = 2;
    r.referenceFrame.position = {0.3, 0, 0};
    r.selfCollision = true;
    r.start = m.bodies[2].initialPose;
    r.goal.configuration = {{1, goal1}, {2, goal2}};
    m.robots.push_back(r);
    // Obstacle pairs, and the base with the forearm (not joined to each other).
    m.collisionPairs = {{0, 3}, {1, 3}, {2, 3}, {0, 2}};
    std::vector<sdk::Pose> poses = m.initialPoses();
    const sdk::RobotKinematics kin(m, 0);
    m.robots[0].goal.position = kin.referencePose(std::vector<double>{0, goal1, goal2}, poses).position;
    s.makeWorld = fclWorld;
    return s;
}

}  // namespace protoplan::tests
