#pragma once

// The "moveit_scene" importer: MoveIt planning scenes (moveit_msgs/PlanningScene written as
// YAML, *.yaml / *.yml) as obstacles. Each collision object of `world.collision_objects` is
// one body named by its id: the union of its box, sphere, cylinder and cone primitives and its
// triangle meshes, each placed by its own pose in the object's frame; the body sits at the
// object's pose in its header frame, resolved through `fixed_frame_transforms`. YAML that is
// not a planning scene (no top-level `world`) is left to other importers (NotHandled).

#include "scene_reader.h"

#include "protoplan/importer.h"

namespace protoplan::plugins::importer_moveit_scene {

class MoveitSceneImporter final : public sdk::Importer {
public:
    /// `defaults` apply where the request's options do not say otherwise.
    explicit MoveitSceneImporter(ReadOptions defaults = {}) : defaults_(std::move(defaults)) {}
    bool canImport(const sdk::ImportRequest& request) const override;
    sdk::ImportResult import(const sdk::ImportRequest& request) const override;

private:
    ReadOptions defaults_;
};

class MoveitSceneImporterProvider final : public sdk::ImporterProvider {
public:
    sdk::ProviderInfo info() const override;
    std::unique_ptr<sdk::Importer> create(const sdk::ParamValues& params) const override;
};

}  // namespace protoplan::plugins::importer_moveit_scene
