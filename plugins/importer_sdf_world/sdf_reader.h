#pragma once

// Reads a Gazebo SDF world (or a model file) into bodies: one body per top-level model of the
// world (inline or <include>d), its mesh the union of the collision geometry of all its links
// and nested models in the model's frame, its pose the model's pose in the world.

#include "protoplan/importer.h"

namespace protoplan::plugins::importer_sdf_world {

struct ReadOptions {
    int segments = 32;              ///< sides of cylinders
    int sphereSubdivisions = 3;     ///< icosphere subdivisions of spheres and ellipsoids
    double planeThickness = 0.01;   ///< a <plane> becomes a box this thick below its surface
};

/// Reads `request.file` (which exists); bodies go into `scene`, problems into `diag` (errors
/// and warnings with the file and line they are about). The result is usable when `diag` has
/// no errors.
void readSdf(const sdk::ImportRequest& request, const ReadOptions& options, sdk::SceneDescription& scene,
             sdk::Diagnostics& diag);

}  // namespace protoplan::plugins::importer_sdf_world
