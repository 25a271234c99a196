#pragma once

/// @file
/// Robot-builder kind (SDK 3.0): turns one entry of a study's `scene.robots` list into the
/// bodies, joints and declared properties of a robot. Each builder reads entries holding its
/// key — `mesh` (a rigid or deformable part), `urdf` (an arm), `chain`, `cable`, or a key of
/// a third-party kind — so a new kind of robot is a plugin and touches no host code. The host
/// appends the result to the SceneModel, computes each body's derived geometry (hash,
/// closedness, bounds, feature size, bounding radius), resolves the attachments once every
/// body exists, and from then on asks the robot's RobotProperties, never its kind's name.
///
/// Thread-safety: providers are created once per process; build() is const and thread-safe
/// (the host calls it from the compiling thread, one entry at a time, in the order of
/// scene.robots; the robots are built before any obstacle is read).

#include "protoplan/diagnostics.h"
#include "protoplan/importer.h"
#include "protoplan/params.h"
#include "protoplan/plugin.h"
#include "protoplan/scene_model.h"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace protoplan::sdk {

/// What the host offers a builder while it builds: imports through the study's importers, with
/// their problems placed in the study. Implemented by the host (and by tests); one object per
/// study compilation, used from the thread that compiles.
class RobotBuildServices {
public:
    virtual ~RobotBuildServices();
    /// Imports the mesh a study entry names — a file name, or {file, scale, up_axis} — with
    /// whichever importer reads it, every body of the result merged into one mesh in the file's
    /// frame (metres, +z up). Problems (no such file, no importer, a broken file) are errors at
    /// `pointer` that name `owner` (`robot "peg"`); null then. `file` receives the name as the
    /// study gives it (for an object entry, only once the entry checked out). The same entry
    /// imported twice (same resolved file, scale and up axis) returns the same mesh object.
    /// Warnings of an importer that loaded the mesh are not passed on.
    virtual std::shared_ptr<const Mesh> importMesh(const nlohmann::json& entry, const std::string& pointer,
                                                   const std::string& owner, std::string& file) = 0;
    /// Runs the importers that declare `capability` ("robot"), first to last, until one reads
    /// `request` (a URDF), with nested resources (its meshes) read through any importer.
    /// `importer` receives the name of the one that answered, `tried` every importer asked.
    /// Status NotFound when none reads it and the file does not exist, NotHandled when none
    /// reads it; the builder reports those, and passes the result's diagnostics to
    /// reportImport().
    virtual ImportResult importDescription(const ImportRequest& request, const std::string& capability,
                                           std::string& importer, std::vector<std::string>& tried) = 0;
    /// An importer's diagnostics into the study's: those about the file as a whole are placed
    /// at `pointer`, as "<owner>: <message> (file "<file>", importer <importer>)"; those located
    /// in a file of their own (a URDF's line) keep that place, as "<owner> <what> (importer
    /// <importer>): <message>". Warnings too.
    virtual void reportImport(const Diagnostics& diagnostics, const std::string& pointer, const std::string& owner,
                              const std::string& file, const std::string& importer, const std::string& what) = 0;
};

/// One robot entry to build, with where its results will land in the SceneModel.
/// Built by the host for one build() call; the references are valid only during it.
struct RobotBuildRequest {
    const nlohmann::json& entry;  ///< the study's robot entry: a JSON object (build() checks)
    std::string pointer;          ///< its JSON pointer in the study ("/scene/robots/2")
    std::string name;             ///< its "name" ("robot <index>" when the entry has none)
    int robotIndex = 0;           ///< the index the robot will have in SceneModel::robots
    int firstBody = 0;            ///< the index its first body will have in SceneModel::bodies
    int firstJoint = 0;           ///< the index its first joint will have in SceneModel::joints
    std::filesystem::path studyDir;  ///< files the entry names are relative to it
    /// Names of the study so far: every robot's name, and the bodies of the robot entries built
    /// before this one (for RobotName / BodyName parameters). Obstacles are read after the
    /// robots, so their names are not there yet: refer to them through attachments.
    const NameContext& names;
    RobotBuildServices& services;  ///< the study's importers (see RobotBuildServices)
    /// Problems with the entry, as errors at JSON pointers within the study ("/scene/robots/2/goal").
    Diagnostics& diag;
};

/// A part of the robot fixed to another body of the study, which may not exist yet when the
/// robot is built: the host resolves it once every body does.
struct RobotAttachment {
    std::string body;     ///< the carrier's name (a body of another robot or an obstacle)
    std::string pointer;  ///< where the study names it (for errors)
    /// true: the robot's base (its first joint's parent becomes the carrier and every body of
    /// the robot, built as if the carrier were the world, is carried by the carrier's initial
    /// pose); false: its goal, given in the carrier's frame (Goal::local) and moving with it.
    /// An unknown carrier, one of the robot's own bodies, or a base attachment of a robot
    /// without joints is an error at `pointer`.
    bool base = true;
};

/// What a builder returns: the robot and its bodies and joints, ready to be appended.
struct RobotBuild {
    /// Robot::bodies and Robot::joints are SceneModel indices, from RobotBuildRequest::firstBody
    /// and ::firstJoint on, in the order of `bodies` and `joints`; referenceBody is one of them.
    Robot robot;
    /// Name, role (Robot), robot index, mesh, mass properties, initial pose, colour and material
    /// set; the host fills in meshHash, closed, localBounds, featureSize and boundingRadius
    /// (the last about the centre of mass the builder set). Names must be unique in the study
    /// (the host reports a duplicate at the entry's "name").
    std::vector<Body> bodies;
    /// parent / child are SceneModel body indices (-1: the world).
    std::vector<Joint> joints;
    /// Pairs of body names that are never collision pairs (an SRDF's disabled collisions).
    std::vector<std::pair<std::string, std::string>> allowedPairs;
    std::vector<RobotAttachment> attachments;  ///< resolved by the host once every body exists
};

/// A robot kind. Its name (ProviderInfo::name, unique among robot builders) is the key whose
/// presence in a robot entry selects it: the "chain" builder reads {"name": ..., "chain": {...}};
/// an entry holding the keys of two builders is an error. Its ProviderInfo::parameters document
/// the keys of the entries it reads (for `protoplan plugins` and the docs); the builder checks
/// the entries itself (resolveParams), so unknown keys are errors that list the valid ones.
class RobotBuilderProvider : public Provider {
public:
    ProviderKind kind() const final { return ProviderKind::RobotBuilder; }  ///< RobotBuilder
    /// Builds the robot of `request.entry`. Returns nothing when the entry has errors (at least
    /// one in request.diag). Checks the call and what the builder returns, and throws
    /// std::logic_error ("robot builder "<name>": ...") when either breaks the contract, a bug,
    /// not bad input: the entry is not a JSON object; nothing was built but no error reported;
    /// no body; Robot::bodies not firstBody, firstBody + 1, ... in the order of `bodies`; a body
    /// that is not a robot body of robotIndex with a mesh, or whose initial pose is not finite;
    /// a reference body not among them; Robot::joints not firstJoint, ... in the order of
    /// `joints`; a joint whose child is not one of the robot's bodies or whose parent is the
    /// child, above the robot's bodies or below -1; a free-base robot in reduced coordinates
    /// without exactly one joint fewer than bodies. Names, meshes' contents, allowed pairs and
    /// attachments are not checked here (the host checks names and attachments afterwards).
    std::optional<RobotBuild> build(const RobotBuildRequest& request) const;

protected:
    /// Implements build(): reads and checks the entry, reports its problems to request.diag
    /// (at JSON pointers within the study: request.pointer and below).
    virtual std::optional<RobotBuild> doBuild(const RobotBuildRequest& request) const = 0;
};

}  // namespace protoplan::sdk
