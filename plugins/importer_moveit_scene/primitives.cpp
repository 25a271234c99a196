#include "primitives.h"

#include <cmath>

namespace protoplan::plugins::importer_moveit_scene {

sdk::Mesh box(const sdk::Vec3& size) { return sdk::makeBox(size); }

sdk::Mesh sphere(double radius, const Tessellation& t) { return sdk::makeIcosphere(radius, t.sphereSubdivisions); }

sdk::Mesh cylinder(double height, double radius, const Tessellation& t) {
    sdk::Pose down;
    down.position = sdk::Vec3(0, 0, -0.5 * height);  // the SDK's cylinder stands on z = 0
    return sdk::transformed(sdk::makeCylinder(radius, height, t.segments), down);
}

sdk::Mesh cone(double height, double radius, const Tessellation& t) {
    // The SDK has no cone: base centre, tip, then the base ring counter-clockwise seen from +z.
    sdk::Mesh m;
    const int n = t.segments;
    m.vertices.emplace_back(0, 0, -0.5 * height);
    m.vertices.emplace_back(0, 0, 0.5 * height);
    for (int i = 0; i < n; ++i) {
        const double a = 2 * M_PI * i / n;
        m.vertices.emplace_back(radius * std::cos(a), radius * std::sin(a), -0.5 * height);
    }
    for (int i = 0; i < n; ++i) {
        const int b0 = 2 + i, b1 = 2 + (i + 1) % n;
        m.triangles.push_back({0, b1, b0});  // base, facing -z
        m.triangles.push_back({b0, b1, 1});  // side, facing out
    }
    return m;
}

}  // namespace protoplan::plugins::importer_moveit_scene
