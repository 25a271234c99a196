#pragma once

// The "urdf" importer: a robot description (*.urdf) as bodies — one per link, with its
// collision geometry, visual geometry, colour and inertial — and joints, every joint at 0.
// Mesh files are read by the host's other importers (ImportRequest::importNested); package://
// URIs are resolved against the request's search roots (package_resolver.h). An SRDF named
// in the options adds its disable_collisions pairs.

#include "protoplan/importer.h"

namespace protoplan::plugins::importer_urdf {

class UrdfImporter final : public sdk::Importer {
public:
    bool canImport(const sdk::ImportRequest& request) const override;
    sdk::ImportResult import(const sdk::ImportRequest& request) const override;
};

class UrdfImporterProvider final : public sdk::ImporterProvider {
public:
    sdk::ProviderInfo info() const override;
    std::unique_ptr<sdk::Importer> create(const sdk::ParamValues& params) const override;
};

}  // namespace protoplan::plugins::importer_urdf
