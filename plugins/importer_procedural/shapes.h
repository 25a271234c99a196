#pragma once

// Closed triangle meshes of the parts machines are made of, centred on the origin with +z as
// their axis: boxes, cylinders, tubes, hexagonal prisms, rectangular plates with a round hole,
// spheres. All are watertight with outward normals.

#include "protoplan/mesh.h"

namespace protoplan::plugins::importer_procedural {

sdk::Mesh box(const sdk::Vec3& size);
/// `rings` > 1 splits the side into that many bands of equal height.
sdk::Mesh cylinder(double radius, double height, int segments, int rings = 1);
sdk::Mesh tube(double innerRadius, double outerRadius, double height, int segments);
/// A hexagonal prism (a bolt head or nut) with the given width across flats.
sdk::Mesh hexPrism(double acrossFlats, double height);
/// A size.x by size.y plate of the given thickness with a round hole of `radius` at `center`
/// (plate coordinates); the hole must lie inside the plate.
sdk::Mesh plateWithHole(const Eigen::Vector2d& size, double thickness, double radius, const Eigen::Vector2d& center,
                        int segments);
sdk::Mesh sphere(double radius, int subdivisions);

}  // namespace protoplan::plugins::importer_procedural
