#pragma once

// Reads a MoveIt planning scene (moveit_msgs/PlanningScene written as YAML) into bodies: one
// per collision object of `world.collision_objects`, named by its id, posed by its header frame
// (through `fixed_frame_transforms`) and its object pose, with the union of its primitives and
// meshes — each placed by its own pose — as its mesh. Problems are located errors (file,
// line and column from yaml-cpp's marks).

#include "primitives.h"

#include "protoplan/importer.h"

#include <string>

namespace protoplan::plugins::importer_moveit_scene {

struct ReadOptions {
    Tessellation tessellation;
    /// The planning frame: objects in it, or with no frame_id, are placed as given. A frame
    /// that `fixed_frame_transforms` lists as a child is placed by its transform instead.
    std::string rootFrame = "world";
};

enum class ReadOutcome {
    NotAScene,  ///< YAML, but no top-level map with a `world` key: another importer's file
    Error,      ///< at least one error was added to the diagnostics
    Loaded
};

/// Reads `text`, the contents of `file` (which names the diagnostics). Never throws.
ReadOutcome readPlanningScene(const std::string& text, const std::string& file, const ReadOptions& options,
                              sdk::SceneDescription& scene, sdk::Diagnostics& diag);

}  // namespace protoplan::plugins::importer_moveit_scene
