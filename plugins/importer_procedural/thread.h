#pragma once

// ISO metric threads (ISO 68-1 basic profile, 60 degree flanks, right-handed) along +z from z = 0
// to the length, for part-removal studies that need a screw motion: a threaded rod and a nut
// with the matching internal thread. The play is split evenly: the rod's profile is the basic
// one shrunk radially by play / 2, the nut's grown by play / 2, so that at the same pose the two
// are `play` apart radially (play / 2 along the flank normals). Closed, outward-facing meshes.

#include "protoplan/mesh.h"

namespace protoplan::plugins::importer_procedural {

struct ThreadSpec {
    double diameter = 0.012;  ///< nominal (major) diameter d, m
    double pitch = 0.00175;   ///< P, m
    double length = 0.02;     ///< along +z from 0, m
    double play = 1e-4;       ///< radial clearance between rod and nut, m
    int segments = 32;        ///< meridians per turn
};

sdk::Mesh threadedRod(const ThreadSpec& spec);
/// A round nut of `outerRadius` with the internal thread of `spec`.
sdk::Mesh threadedNut(const ThreadSpec& spec, double outerRadius);

}  // namespace protoplan::plugins::importer_procedural
