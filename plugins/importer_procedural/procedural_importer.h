#pragma once

// The "procedural" importer: meshes made reproducibly from a JSON description of parts
// (`*.shape.json`), so scenes need no binary CAD files:
//
//   {"protoplan_shape": 1,
//    "parts": [{"tube": {"inner_radius": 0.005, "outer_radius": 0.01, "height": 0.002, "segments": 64},
//               "position": [0, 0, 0.01], "rpy_deg": [90, 0, 0]}, ...]}
//
// Part kinds (each centred on its origin, axis +z): box {size}, cylinder {radius, height,
// segments}, tube {inner_radius, outer_radius, height, segments}, hex_prism {across_flats,
// height}, plate_with_hole {size [x, y], thickness, hole_radius, hole_center [x, y], segments},
// sphere {radius, subdivisions}. Lengths in metres (the study's mesh scale applies on top).
// All parts are merged into one body; every part is closed, so the body is too.

#include "protoplan/importer.h"

namespace protoplan::plugins::importer_procedural {

class ProceduralImporter final : public sdk::Importer {
public:
    bool canImport(const sdk::ImportRequest& request) const override;
    sdk::ImportResult import(const sdk::ImportRequest& request) const override;
    /// Builds the mesh of a parsed description (diagnostics carry JSON pointers only).
    static std::optional<sdk::Mesh> build(const nlohmann::json& description, sdk::Diagnostics& diag);
};

class ProceduralImporterProvider final : public sdk::ImporterProvider {
public:
    sdk::ProviderInfo info() const override;
    std::unique_ptr<sdk::Importer> create(const sdk::ParamValues& params) const override;
};

}  // namespace protoplan::plugins::importer_procedural
