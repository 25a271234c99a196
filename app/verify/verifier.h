#pragma once

// `protoplan verify`: re-checks a saved trajectory against its study, independently of the
// run that wrote it: every recorded state, and the motion between consecutive states
// sub-sampled so that no vertex moves more than `resolution` between samples (default: a
// fraction of the smallest bounding-box extent of any body in a collision pair), must be free
// of collisions among the study's collision pairs; joint limits hold where the study has any.
// Deformable robots are checked with their recorded vertices (interpolated linearly between
// states), and every edge of their meshes within the stress (strain) limit of the study's
// material_limits constraint on them, at every recorded state.

#include "report/trajectory.h"
#include "protoplan/collision.h"
#include "protoplan/scene_model.h"

#include <string>
#include <vector>

namespace protoplan::app {

struct VerifyOptions {
    double fraction = 0.1;  ///< of the smallest feature
    double resolution = 0;  ///< m; overrides fraction when > 0
    double jointTolerance = 1e-4;  ///< rad beyond a limit that still counts as within it
    double strainTolerance = 1e-6;  ///< strain beyond a material limit that still counts as within it
};

struct VerifyReport {
    std::size_t states = 0;
    std::size_t motions = 0;
    std::size_t samples = 0;  ///< collision checks made
    double resolution = 0;    ///< m
    std::size_t jointsChecked = 0;  ///< limited joints checked at every state
    double worstJointExcess = 0;    ///< rad, largest excursion beyond a limit
    std::size_t edgesChecked = 0;   ///< mesh edges of deformable robots under a material limit
    double worstStrainRatio = 0;    ///< largest strain / limit over those edges and states
    std::vector<std::string> violations;
    std::vector<std::string> errors;  ///< trajectory does not match the study
};

VerifyReport verifyTrajectory(const sdk::SceneModel& model, const Trajectory& trajectory,
                              sdk::CollisionWorld& world, const VerifyOptions& options);

}  // namespace protoplan::app
