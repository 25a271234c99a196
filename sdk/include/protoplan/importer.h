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

#include <array>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace protoplan::sdk {

/// Which axis of the file points up. The host's world is +z up; importers rotate
/// y-up files by +90 degrees about x so that file +y becomes world +z.
enum class UpAxis { Z, Y };

struct ImportResult;

struct ImportRequest {
    std::filesystem::path file;  ///< absolute, or relative to the working directory
    double scale = 1.0;          ///< multiplies file units to get metres (0.001 for mm)
    UpAxis upAxis = UpAxis::Z;
    /// Importer-specific options from the study (already validated against the provider's
    /// declared parameters when the study names the importer).
    ParamValues options;
    /// Roots for resolving package:// and relative URIs inside the resource.
    std::vector<std::filesystem::path> searchRoots;
    /// Imports another resource a description refers to (a URDF's meshes) with whichever
    /// importer reads it; set by the host, empty when nested resources cannot be read.
    std::function<ImportResult(const ImportRequest&)> importNested;
};

enum class ImportStatus { NotHandled, NotFound, Error, Loaded };

/// Mass properties of a body, in its frame: centre of mass, and inertia about the centre of
/// mass along the body's axes.
struct Inertial {
    double mass = 1;
    Vec3 centerOfMass = Vec3::Zero();
    Mat3 inertia = Mat3::Identity();
};

/// One body of an imported description; `mesh` is in the body's frame, `pose` places that
/// frame in the description's root frame (for a robot: with every joint at 0).
struct ImportedBody {
    std::string name;
    Mesh mesh;  ///< collision geometry (may be empty: a frame without geometry)
    Pose pose;
    std::optional<Inertial> inertial;  ///< from the file, when it gives them
    std::optional<Mesh> visual;        ///< geometry to draw instead of `mesh`
    std::optional<std::array<float, 4>> color;  ///< linear RGBA from the file
};

struct SceneDescription {
    std::string name;  ///< of the robot or scene, when the file names it
    std::vector<ImportedBody> bodies;
    std::vector<Joint> joints;  ///< parent/child index into `bodies`; parent -1: the root's frame
    /// Body pairs (by name) that never need a collision check: an SRDF's disable_collisions.
    std::vector<std::pair<std::string, std::string>> disabledCollisions;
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
