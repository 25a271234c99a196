#pragma once

// The state of one study's compilation, shared by the readers of its sections (scene, robots,
// obstacles, components, simulation and outputs) and the final assembly (attachments,
// collision pairs). study_compiler.cpp orchestrates them in the order the sections depend on
// each other; each reader reports every problem it finds and leaves the model unfinished when
// there are errors (the loader then returns no model).

#include "plugins/plugin_registry.h"
#include "study/imports.h"
#include "study/study_document.h"
#include "study/study_loader.h"

#include "protoplan/diagnostics.h"
#include "protoplan/params.h"
#include "protoplan/scene_model.h"

#include <nlohmann/json.hpp>

#include <memory>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace protoplan::app {

struct StudyCompilation {
    StudyCompilation(const StudyDocument& d, const PluginRegistry& r, sdk::Diagnostics& dg)
        : doc(d), registry(r), diag(dg), imports(d, r, dg) {}

    const StudyDocument& doc;
    const PluginRegistry& registry;
    sdk::Diagnostics& diag;
    std::unique_ptr<sdk::SceneModel> model = std::make_unique<sdk::SceneModel>();
    EngineSettings engine;
    nlohmann::json outputs = nlohmann::json::object();
    StudyImports imports;
    /// Names defined so far: every robot's (first), then the bodies of robots and obstacles.
    sdk::NameContext names;
    /// Pairs of body names that are never collision pairs (allow_contact, an SRDF's).
    std::set<std::pair<std::string, std::string>> allowed;
    std::set<std::pair<std::string, std::string>> initialContact;
    std::string initialContactPtr;
    std::vector<std::string> robotPointers;  ///< per robot of the model: its entry's pointer
    /// A robot's base or goal on another body, resolved once every body exists.
    struct Attachment {
        int robot;
        sdk::RobotAttachment what;
    };
    std::vector<Attachment> attachments;

    /// Registers a body name; a second body of that name is an error at `pointer`.
    void addName(const std::string& name, const std::string& pointer);
};

// The section readers (each in a file of its own).
void readScene(StudyCompilation& c, const nlohmann::json& scene);                                  // scene_section.cpp
void readRobot(StudyCompilation& c, const nlohmann::json& entry, const std::string& pointer, std::size_t index);  // robots.cpp
void resolveAttachments(StudyCompilation& c);                                                    // robots.cpp
void readObstacle(StudyCompilation& c, const nlohmann::json& entry, const std::string& pointer);  // obstacles.cpp
void readComponents(StudyCompilation& c, const nlohmann::json& components);                       // components_section.cpp
/// components.importers: each importer's parameters, read before anything is imported.
void readImporterSettings(StudyCompilation& c, const nlohmann::json& importers);                  // components_section.cpp
void readConstraints(StudyCompilation& c, const nlohmann::json& constraints);                     // components_section.cpp
/// A component the study names (a provider name or {name, parameters...}) checked against the
/// provider's declared parameters; `what` names the kind in messages ("collision backend").
sdk::ComponentSpec readComponent(StudyCompilation& c, const nlohmann::json& j, const std::string& pointer,
                                 sdk::ProviderKind kind, const std::string& what);               // components_section.cpp
void readSimulation(StudyCompilation& c, const nlohmann::json& simulation);                       // settings_section.cpp
void readOutputs(StudyCompilation& c, const nlohmann::json& outputs);                             // settings_section.cpp
/// The scene against study/limits.h (mesh extents, positions relative to the scene's size,
/// obstacles' velocities, the study's triangles), once every body exists.
void checkSceneLimits(StudyCompilation& c);                                                       // scene_limits.cpp
/// Collision pairs, the initial-contact pairs, the constraints the scene's joints imply, and
/// the check that the dynamics simulates every robot's type.
void assemblePairs(StudyCompilation& c);                                                          // collision_pairs.cpp

}  // namespace protoplan::app
