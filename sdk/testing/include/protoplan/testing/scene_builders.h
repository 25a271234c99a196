#pragma once

/// @file
/// Helpers for building small SceneModels by hand in tests (used by the conformance suites
/// and by plugin unit tests): bodies with mass properties from their meshes, all-pairs
/// collision filters, poses.

#include "protoplan/mesh.h"
#include "protoplan/scene_model.h"

#include <memory>
#include <string>

namespace protoplan::testing {

/// A body for hand-built test models: mass properties from the mesh at unit density.
inline sdk::Body makeTestBody(const std::string& name, sdk::Mesh mesh, const sdk::Pose& pose, bool robot) {
    sdk::Body b;
    b.name = name;
    b.role = robot ? sdk::BodyRole::Robot : sdk::BodyRole::Obstacle;
    b.mesh = std::make_shared<const sdk::Mesh>(std::move(mesh));
    b.meshHash = sdk::contentHash(*b.mesh);
    b.closed = sdk::isClosed(*b.mesh);
    b.initialPose = pose;
    if (auto mp = sdk::massProperties(*b.mesh, 1.0)) {
        b.mass = mp->mass;
        b.centerOfMass = mp->centerOfMass;
        b.inertia = mp->inertia;
    }
    b.localBounds = sdk::bounds(*b.mesh);
    b.featureSize = sdk::smallestExtent(*b.mesh);
    b.boundingRadius = sdk::radiusAbout(*b.mesh, b.centerOfMass);
    return b;
}

/// Every pair of bodies with at least one robot becomes a collision pair.
inline void addAllPairs(sdk::SceneModel& m) {
    m.collisionPairs.clear();
    for (int a = 0; a < int(m.bodies.size()); ++a)
        for (int b = a + 1; b < int(m.bodies.size()); ++b)
            if (m.bodies[a].role == sdk::BodyRole::Robot || m.bodies[b].role == sdk::BodyRole::Robot)
                m.collisionPairs.emplace_back(a, b);
}

inline sdk::Pose at(double x, double y = 0, double z = 0, double yawRad = 0) {
    sdk::Pose p;
    p.position = {x, y, z};
    p.orientation = sdk::Quat(Eigen::AngleAxisd(yawRad, sdk::Vec3::UnitZ()));
    return p;
}

}  // namespace protoplan::testing
