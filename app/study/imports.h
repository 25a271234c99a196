#pragma once

// The study's importers as the compiler and the robot builders use them: a mesh entry of the
// study (a file name, or {file, scale, up_axis}) into one mesh, a description (a URDF) into a
// SceneDescription, and their problems placed in the study. Every importer the registry holds
// is asked in turn ("not mine" is NotHandled); meshes are cached by path, scale and up axis,
// so a file named twice is read once. Importer parameters come from the study's
// components.importers (checked against each importer's declared parameters).

#include "plugins/plugin_registry.h"
#include "study/study_document.h"

#include "protoplan/importer.h"
#include "protoplan/robot_builder.h"

#include <map>
#include <memory>
#include <string>
#include <vector>

namespace protoplan::app {

class StudyImports final : public sdk::RobotBuildServices {
public:
    StudyImports(const StudyDocument& doc, const PluginRegistry& registry, sdk::Diagnostics& diag)
        : doc_(doc), registry_(registry), diag_(diag) {}

    std::shared_ptr<const sdk::Mesh> importMesh(const nlohmann::json& entry, const std::string& pointer,
                                                const std::string& owner, std::string& file) override;
    sdk::ImportResult importDescription(const sdk::ImportRequest& request, const std::string& capability,
                                        std::string& importer, std::vector<std::string>& tried) override;
    void reportImport(const sdk::Diagnostics& diagnostics, const std::string& pointer, const std::string& owner,
                      const std::string& file, const std::string& importer, const std::string& what) override;

    /// The validated parameters of each importer the study configures (components.importers),
    /// by importer name; others are created with their defaults.
    std::map<std::string, sdk::ParamValues> parameters;

    /// Every file an importer was given, absolute and normalised, in the order first read
    /// (provenance `files_read`: a study may name files anywhere, and a run says which it read).
    const std::vector<std::string>& filesRead() const { return files_; }

private:
    /// Runs the importers (those with `capability`, when given) until one reads the request.
    sdk::ImportResult importAny(sdk::ImportRequest req, std::string& importerName, std::vector<std::string>& tried,
                                const std::string& capability);

    void checkImported(sdk::ImportResult& r, const sdk::ImportRequest& req) const;

    const StudyDocument& doc_;
    const PluginRegistry& registry_;
    sdk::Diagnostics& diag_;
    std::map<std::string, std::shared_ptr<const sdk::Mesh>> meshes_;
    std::size_t imports_ = 0;  ///< nested imports so far (kMaxImports)
    std::vector<std::string> files_;
};

}  // namespace protoplan::app
