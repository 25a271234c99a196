#pragma once

/// @file
/// Importer kind: reads a resource (a mesh file, a robot description, a procedural
/// specification) into a SceneDescription. "Not mine" is not an error: an importer that does
/// not read a format answers NotHandled and the host asks the next one; Error is for a file
/// it should read and could not (shaped after osgDB's ReaderWriter::ReadResult).

#include "protoplan/diagnostics.h"
#include "protoplan/mesh.h"
#include "protoplan/plugin.h"
#include "protoplan/scene_model.h"

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace protoplan::sdk {

/// Which axis of the file points up. The host's world is +z up; importers rotate
/// y-up files by +90 degrees about x so that file +y becomes world +z.
enum class UpAxis { Z, Y };

struct ImportRequest {
    std::filesystem::path file;  ///< absolute, or relative to the working directory
    double scale = 1.0;          ///< multiplies file units to get metres (0.001 for mm)
    UpAxis upAxis = UpAxis::Z;
    /// Importer-specific options from the study (already validated against the provider's
    /// declared parameters when the study names the importer).
    ParamValues options;
    /// Roots for resolving package:// and relative URIs inside the resource.
    std::vector<std::filesystem::path> searchRoots;
};

enum class ImportStatus { NotHandled, NotFound, Error, Loaded };

/// One body of an imported description; `mesh` is in the body's frame, `pose` places that
/// frame in the description's root frame.
struct ImportedBody {
    std::string name;
    Mesh mesh;
    Pose pose;
};

struct SceneDescription {
    std::vector<ImportedBody> bodies;
    std::vector<Joint> joints;  ///< parent/child index into `bodies`
};

struct ImportResult {
    ImportStatus status = ImportStatus::NotHandled;
    SceneDescription scene;
    /// Problems found; for Error at least one error naming the file and what was wrong.
    Diagnostics diagnostics;
};

/// Importers are stateless: both methods are const and thread-safe.
class Importer {
public:
    virtual ~Importer();
    /// Cheap test (by extension or signature) whether this importer reads `request.file`.
    virtual bool canImport(const ImportRequest& request) const = 0;
    /// Reads the resource. Never throws for bad input; returns Error with diagnostics.
    virtual ImportResult import(const ImportRequest& request) const = 0;
};

class ImporterProvider : public Provider {
public:
    ProviderKind kind() const final { return ProviderKind::Importer; }
    virtual std::unique_ptr<Importer> create(const ParamValues& params) const = 0;
};

}  // namespace protoplan::sdk
