#pragma once

// Sub-sampled motion of all bodies between two sets of poses: how finely to sample so that no
// vertex moves more than a given distance between samples, and where along the motion the
// first contact happens.

#include "protoplan/collision.h"

#include <span>
#include <vector>

namespace protoplan::plugins::constraints_standard {

/// Upper bound on how far any vertex of `body` moves between poses a and b under
/// interpolate(): |delta origin| + rotation angle * (max vertex distance from the origin).
double maxVertexMotion(const sdk::Body& body, const sdk::Pose& a, const sdk::Pose& b);

/// The largest vertex motion of any body between the two sets of poses (the bound above).
double largestMotion(const sdk::SceneModel& model, std::span<const sdk::Pose> a, std::span<const sdk::Pose> b);

/// Sub-samples so that no vertex of any body moves more than `maxStep` between samples.
int subsampleCount(const sdk::SceneModel& model, std::span<const sdk::Pose> a,
                   std::span<const sdk::Pose> b, double maxStep);

struct FirstContact {
    bool found = false;
    double free = 1;  ///< largest sampled fraction known free
    double hit = 1;   ///< smallest sampled fraction known colliding
    std::vector<sdk::BodyPair> pairs;  ///< pairs colliding at `hit`
};

/// Walks the motion a -> b (all bodies interpolated together) and returns the first contact
/// among `pairs`, refined by halving until no vertex moves more than `tolerance` between the
/// free and the colliding fraction (at most `bisections` halvings). Assumes a itself is free.
FirstContact findFirstContact(sdk::CollisionWorld& world, std::span<const sdk::Pose> a,
                              std::span<const sdk::Pose> b, const std::vector<sdk::BodyPair>& pairs,
                              double maxStep, int bisections, double tolerance, std::vector<sdk::Pose>& scratch);

void interpolateAll(std::span<const sdk::Pose> a, std::span<const sdk::Pose> b, double s,
                    std::vector<sdk::Pose>& out);

}  // namespace protoplan::plugins::constraints_standard
