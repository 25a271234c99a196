#pragma once

// Closed meshes of shape_msgs/SolidPrimitive shapes as MoveIt defines them: every shape's
// bounding box is centred on the origin, cylinders and cones have +z as their axis and the
// cone's tip points along +z. All are watertight with outward normals (counter-clockwise
// seen from outside), so volumes and containment work on them.

#include "protoplan/mesh.h"

namespace protoplan::plugins::importer_moveit_scene {

/// How finely curved primitives are tessellated.
struct Tessellation {
    int segments = 32;           ///< sides of cylinders and cones
    int sphereSubdivisions = 3;  ///< icosahedron subdivisions of spheres (1280 triangles)
};

/// A box with full extents `size`: 12 triangles.
sdk::Mesh box(const sdk::Vec3& size);
/// A sphere: an icosphere with its vertices on the sphere (so it lies inside it).
sdk::Mesh sphere(double radius, const Tessellation& t);
/// A cylinder from z = -height/2 to +height/2; a prism over a regular `segments`-gon
/// inscribed in the circle.
sdk::Mesh cylinder(double height, double radius, const Tessellation& t);
/// A cone with its base (a regular `segments`-gon inscribed in the circle) at z = -height/2
/// and its tip at z = +height/2.
sdk::Mesh cone(double height, double radius, const Tessellation& t);

}  // namespace protoplan::plugins::importer_moveit_scene
