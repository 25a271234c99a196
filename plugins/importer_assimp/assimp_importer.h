#pragma once

// Mesh importer over assimp: OBJ, STL, PLY, DAE, glTF/GLB and every other format assimp
// reads. All meshes of a file are merged into one body (node transforms applied), vertices
// welded by position, then the declared unit scale and up axis applied.

#include "protoplan/importer.h"

namespace protoplan::plugins::importer_assimp {

class AssimpImporter final : public sdk::Importer {
public:
    bool canImport(const sdk::ImportRequest& request) const override;
    sdk::ImportResult import(const sdk::ImportRequest& request) const override;
};

class AssimpImporterProvider final : public sdk::ImporterProvider {
public:
    sdk::ProviderInfo info() const override;
    std::unique_ptr<sdk::Importer> create(const sdk::ParamValues& params) const override;
};

}  // namespace protoplan::plugins::importer_assimp
