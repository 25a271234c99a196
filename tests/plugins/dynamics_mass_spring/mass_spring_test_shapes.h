#pragma once

// Shapes and checks shared by the mass-spring tests (test_mass_spring.cpp,
// test_deformable_constraints.cpp).

#include "protoplan/geometry.h"
#include "protoplan/mesh.h"

#include <cmath>

namespace protoplan::testing {

// A closed washer (a plate with a round hole) centred on the origin, axis z: outer radius R,
// hole radius r, thickness t, `n` segments. Outward-oriented, a closed 2-manifold.
inline sdk::Mesh makeWasher(double R, double r, double t, int n) {
    sdk::Mesh m;
    // vertex 4 i + {0: outer bottom, 1: outer top, 2: inner bottom, 3: inner top}
    for (int i = 0; i < n; ++i) {
        const double a = 2 * M_PI * i / n, c = std::cos(a), s = std::sin(a);
        m.vertices.emplace_back(R * c, R * s, -t / 2);
        m.vertices.emplace_back(R * c, R * s, t / 2);
        m.vertices.emplace_back(r * c, r * s, -t / 2);
        m.vertices.emplace_back(r * c, r * s, t / 2);
    }
    auto quad = [&](int a, int b, int c, int d) {  // counter-clockwise seen from outside
        m.triangles.push_back({a, b, c});
        m.triangles.push_back({a, c, d});
    };
    for (int i = 0; i < n; ++i) {
        const int j = (i + 1) % n;
        const int ob = 4 * i, ot = 4 * i + 1, ib = 4 * i + 2, it = 4 * i + 3;
        const int ob2 = 4 * j, ot2 = 4 * j + 1, ib2 = 4 * j + 2, it2 = 4 * j + 3;
        quad(ob, ob2, ot2, ot);  // outer wall, normal out
        quad(ib, it, it2, ib2);  // inner wall, normal towards the axis
        quad(ot, ot2, it2, it);  // top, normal +z
        quad(ob, ib, ib2, ob2);  // bottom, normal -z
    }
    return m;
}

// Independent penetration check: depth of x inside a closed mesh at `pose` (brute-force
// containment and closest point from the SDK), 0 outside.
inline double depthInside(const sdk::Mesh& mesh, const sdk::Pose& pose, const sdk::Vec3& x) {
    const sdk::Vec3 local = pose.inverseTransformPoint(x);
    if (!sdk::containsPoint(mesh, local)) return 0;
    return (sdk::closestSurfacePoint(mesh, local) - local).norm();
}

}  // namespace protoplan::testing
