#pragma once

// The "sdf_world" importer: Gazebo SDF worlds (*.world, *.sdf) as obstacles. Each top-level
// model of the world — defined inline or brought in with <include><uri>model://NAME</uri> — is
// one body: the union of the <collision> geometry of its links and nested models (boxes,
// cylinders, spheres, ellipsoids, planes as thin boxes, and meshes read by the host's other
// importers through ImportRequest::importNested), in the model's frame, placed at the model's
// pose in the world. model:// URIs are resolved against the request's search roots, then the
// world's ../models, models/ and own directory.

#include "sdf_reader.h"

#include "protoplan/importer.h"

namespace protoplan::plugins::importer_sdf_world {

class SdfWorldImporter final : public sdk::Importer {
public:
    /// `defaults` apply where the request's options do not say otherwise.
    explicit SdfWorldImporter(ReadOptions defaults = {}) : defaults_(defaults) {}
    bool canImport(const sdk::ImportRequest& request) const override;
    sdk::ImportResult import(const sdk::ImportRequest& request) const override;

private:
    ReadOptions defaults_;
};

class SdfWorldImporterProvider final : public sdk::ImporterProvider {
public:
    sdk::ProviderInfo info() const override;
    std::unique_ptr<sdk::Importer> create(const sdk::ParamValues& params) const override;
};

}  // namespace protoplan::plugins::importer_sdf_world
