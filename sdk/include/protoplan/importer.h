#pragma once

/// @file
/// Importer kind: reads a resource (a mesh file, a robot description, a procedural
/// specification) into a SceneDescription. "Not mine" is not an error: an importer that does
/// not read a format answers NotHandled and the host asks the next one; Error is for a file
/// it should read and could not (shaped after osgDB's ReaderWriter::ReadResult).
///
/// How the host uses them: for every mesh entry of the study (a file name or {file, scale,
/// up_axis}) and for every description a robot builder asks for (RobotBuildServices), it asks
/// the loaded importers in turn, first to last, creating a fresh Importer for each request;
/// the first that answers anything but NotHandled decides. A mesh request merges every body of
/// the result, placed at its pose, into one mesh; meshes are cached by path, scale and up axis.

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
/// y-up files by +90 degrees about x so that file +y becomes world +z. An importer whose
/// format fixes its units and axes (URDF, SDF, MoveIt scenes) answers Error to anything but
/// Z (and a scale of 1).
enum class UpAxis { Z, Y };

struct ImportResult;

/// One resource to read. Built by the host (mesh entries, from the study directory) or by a
/// robot builder (a description), and by importers for the resources a description refers to.
struct ImportRequest {
    /// Absolute, or relative to the working directory; the host resolves a study's relative
    /// file names against the study's directory first.
    std::filesystem::path file;
    double scale = 1.0;          ///< multiplies file units to get metres (0.001 for mm), > 0
    UpAxis upAxis = UpAxis::Z;   ///< which axis of the file is up (see UpAxis)
    /// Options of this one request, set by whoever asks (the urdf robot builder passes
    /// {"srdf": file}); not checked by the host, so an importer reads them leniently and
    /// ignores keys it does not know. The study's per-importer parameters
    /// (components.importers) reach the importer through ImporterProvider::create() instead.
    ParamValues options;
    /// Roots for resolving package:// and relative URIs inside the resource (the host gives
    /// the study's directory for a mesh entry).
    std::vector<std::filesystem::path> searchRoots;
    /// Imports another resource a description refers to (a URDF's meshes) with whichever
    /// importer reads it; set by the host, empty when nested resources cannot be read.
    std::function<ImportResult(const ImportRequest&)> importNested;
};

/// NotHandled: not this importer's format (the host asks the next one). NotFound: the file does
/// not exist (the host also answers it when no importer reads a missing file). Error: this
/// importer's format, and it could not read it (diagnostics say why). Loaded: `scene` holds it.
enum class ImportStatus { NotHandled, NotFound, Error, Loaded };

/// Mass properties of a body, in its frame: centre of mass, and inertia about the centre of
/// mass along the body's axes.
struct Inertial {
    double mass = 1;                   ///< kg
    Vec3 centerOfMass = Vec3::Zero();  ///< body frame, m
    Mat3 inertia = Mat3::Identity();   ///< kg m^2, about the centre of mass, body axes
};

/// One body of an imported description; `mesh` is in the body's frame, `pose` places that
/// frame in the description's root frame (for a robot: with every joint at 0).
struct ImportedBody {
    std::string name;  ///< as the file names it (a URDF link), for joints and disabled pairs
    Mesh mesh;  ///< collision geometry (may be empty: a frame without geometry)
    Pose pose;  ///< the body frame in the description's root frame (see above)
    std::optional<Inertial> inertial;  ///< from the file, when it gives them
    std::optional<Mesh> visual;        ///< geometry to draw instead of `mesh`
    std::optional<std::array<float, 4>> color;  ///< linear RGBA from the file
};

/// What a resource holds: bodies (a mesh file: usually one or a few), joints and, for a robot
/// description, the pairs it exempts from collision checks. Metres, +z up (the importer has
/// applied ImportRequest::scale and upAxis).
struct SceneDescription {
    std::string name;  ///< of the robot or scene, when the file names it
    std::vector<ImportedBody> bodies;  ///< in the file's order
    std::vector<Joint> joints;  ///< parent/child index into `bodies`; parent -1: the root's frame
    /// Body pairs (by name) that never need a collision check: an SRDF's disable_collisions.
    std::vector<std::pair<std::string, std::string>> disabledCollisions;
};

/// The answer to one ImportRequest.
struct ImportResult {
    ImportStatus status = ImportStatus::NotHandled;  ///< see ImportStatus
    SceneDescription scene;  ///< meaningful when Loaded
    /// Problems found; for Error at least one error naming the file and what was wrong.
    Diagnostics diagnostics;
};

/// Importers are stateless: both methods are const and thread-safe. The host creates one per
/// request (ImporterProvider::create()) and destroys it afterwards.
class Importer {
public:
    virtual ~Importer();
    /// Cheap test (by extension or signature) whether this importer reads `request.file`.
    virtual bool canImport(const ImportRequest& request) const = 0;
    /// Reads the resource. Never throws for bad input; returns Error with diagnostics.
    virtual ImportResult import(const ImportRequest& request) const = 0;
};

/// An importer ("assimp", "urdf", ...). Its ProviderInfo::capabilities say what a description
/// it reads is ("robot": offered robot descriptions; "scene"); mesh requests go to every
/// importer. Created once per process; const and thread-safe.
class ImporterProvider : public Provider {
public:
    ProviderKind kind() const final { return ProviderKind::Importer; }  ///< Importer
    /// Creates an importer. `params` are the study's components.importers entry for this
    /// importer, validated against info().parameters with defaults filled in; when the study
    /// configures no entry for it, `params` is empty (defaults are not filled in: read them with
    /// has() or json() and fall back yourself). Called for every import request.
    virtual std::unique_ptr<Importer> create(const ParamValues& params) const = 0;
};

}  // namespace protoplan::sdk
