#pragma once

// Spray coverage of a surface region, measured on the recorded trajectory: the region's
// triangles are split into samples of about `resolution` edge; a sample is covered when, at some
// recorded state, it lies inside the spray cone of the robot's tool — within `coneHalfAngle` of
// the tool axis and no farther than `maxDistance` along it. No occlusion test: a sample behind
// another part of the surface counts when it is in the cone.

#include "report/trajectory.h"
#include "protoplan/scene_model.h"

#include <nlohmann/json.hpp>

namespace protoplan::app {

struct CoverageSpec {
    int robot = -1;
    int target = -1;
    std::string region;
    sdk::Vec3 axis = sdk::Vec3::UnitZ();  ///< tool axis in the robot's reference frame, unit
    double coneHalfAngle = 0.26;          ///< rad
    double maxDistance = 0.3;             ///< m
    double resolution = 0.01;             ///< m
};

/// Reads outputs.coverage of a compiled study; nothing when the study asks for none.
std::optional<CoverageSpec> coverageSpec(const nlohmann::json& outputs, const sdk::SceneModel& model);

/// {region, target, robot, area_m2, covered_area_m2, fraction, samples, ...} for metrics.json.
nlohmann::json sprayCoverage(const sdk::SceneModel& model, const Trajectory& trajectory, const CoverageSpec& spec);

}  // namespace protoplan::app
