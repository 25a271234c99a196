#pragma once

// One free rigid body, built two ways, for the dynamics conformance suites
// (protoplan/testing/dynamics_conformance.h): a rigid robot of one body, and a free-base chain of
// two links whose joint the articulated dynamics keeps locked. Both are the same body: two boxes
// of 0.2 x 0.04 x 0.03 m end to end along x at unit density (the rigid body's mesh is the two
// boxes merged), its mesh frame at the first box's far end (the centre of mass off the origin,
// so that a mix-up of the two is seen), starting at the same turned pose.

#include "protoplan/mesh.h"
#include "protoplan/scene_model.h"
#include "protoplan/testing/scene_builders.h"

#include <Eigen/Geometry>

namespace protoplan::tests {

inline constexpr double kLinkLength = 0.2;

/// A box of one link: x from 0 to kLinkLength, centred on the x axis.
inline sdk::Mesh linkBox() {
    return sdk::transformed(sdk::makeBox({kLinkLength, 0.04, 0.03}),
                            protoplan::testing::at(kLinkLength / 2));
}

/// Where the body starts: off the origin, turned about an oblique axis.
inline sdk::Pose freeBodyStart() {
    sdk::Pose p = protoplan::testing::at(0.3, -0.2, 0.5);
    p.orientation = sdk::Quat(Eigen::AngleAxisd(0.4, sdk::Vec3(1, 1, 0).normalized()));
    return p;
}

inline sdk::Robot robotOf(const std::string& name, const std::string& type,
                          std::vector<int> bodies) {
    sdk::Robot r;
    r.name = name;
    r.type = type;
    r.bodies = std::move(bodies);
    r.referenceBody = r.bodies.front();
    r.start = freeBodyStart();
    r.goal.position = r.start.position;
    return r;
}

/// Appends the body as a rigid robot (type "rigid", one body); returns its robot index.
inline int addFreeRigidBody(sdk::SceneModel& m) {
    sdk::Mesh mesh = linkBox();
    sdk::append(mesh, sdk::transformed(linkBox(), protoplan::testing::at(kLinkLength)));
    const int robot = int(m.robots.size());
    const int b = int(m.bodies.size());
    m.bodies.push_back(protoplan::testing::makeTestBody("free_body", mesh, freeBodyStart(), true));
    m.bodies[std::size_t(b)].robot = robot;
    m.robots.push_back(robotOf("free_body", "rigid", {b}));
    return robot;
}

/// Appends the body as a free-base chain of two links (type "chain", its free head and one
/// revolute joint about z at the head's far end); returns its robot index. A free base needs
/// two links in the articulated dynamics (one link alone is refused), so the joint is locked
/// by the dynamics' parameters instead (adaptive "count" with no active joint).
inline int addFreeLockedChain(sdk::SceneModel& m) {
    const int robot = int(m.robots.size());
    const int head = int(m.bodies.size());
    const sdk::Pose start = freeBodyStart();
    m.bodies.push_back(protoplan::testing::makeTestBody("free_head", linkBox(), start, true));
    m.bodies.push_back(protoplan::testing::makeTestBody(
        "free_link", linkBox(), start * protoplan::testing::at(kLinkLength), true));
    m.bodies[std::size_t(head)].robot = m.bodies[std::size_t(head) + 1].robot = robot;
    sdk::Joint j;
    j.name = "free_joint";
    j.type = sdk::JointType::Revolute;
    j.parent = head;
    j.child = head + 1;
    j.origin = protoplan::testing::at(kLinkLength);
    j.axis = sdk::Vec3::UnitZ();
    const int joint = int(m.joints.size());
    m.joints.push_back(j);
    sdk::Robot r = robotOf("free_chain", "chain", {head, head + 1});
    r.joints = {joint};
    r.properties.reducedCoordinates = true;
    r.properties.freeBase = true;
    r.options = {{"free_base", true}};
    m.robots.push_back(r);
    return robot;
}

}  // namespace protoplan::tests
