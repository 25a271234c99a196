#pragma once

// How a chain robot (a cable) lies at the end of a run (SPEC §2's path quality): how much of its
// length rests within a stated distance of a supporting surface, how far it is from the nearest
// surface on average, how many unsupported spans are longer than a threshold, its length and its
// bends against the joints' limits. Measured on each link's axis (its frame's x axis, 0 to the
// link length: the chains of the study compiler), every `spacing` at most, against the solid
// obstacles the chain's links form collision pairs with, at the given poses.

#include "protoplan/scene_model.h"
#include "study/study_loader.h"

#include <string>
#include <vector>

namespace protoplan::app {

struct RouteQuality {
    std::string robot;
    double length = 0;             ///< m, the links' axes
    double supportedFraction = 0;  ///< of the length, within supportDistance of a surface
    double meanGap = 0;            ///< m, length-weighted distance from the cable's surface to the nearest obstacle
    double longestSpan = 0;        ///< m, the longest stretch farther than supportDistance
    int longSpans = 0;             ///< stretches longer than spanThreshold
    double largestBend = 0;        ///< rad, |joint position| of its revolute joints
    int bendViolations = 0;        ///< revolute joints beyond their limits (1e-4 rad tolerance)
    RouteQualityOptions options;
};

/// One entry per robot whose kind declares route metrics (RobotProperties: link length, radius), in the
/// order of SceneModel::robots; none for other robots.
std::vector<RouteQuality> measureRoutes(const sdk::SceneModel& model, const std::vector<sdk::Pose>& poses,
                                        const RouteQualityOptions& options);

}  // namespace protoplan::app
