#include "motion.h"

#include <algorithm>
#include <cmath>

namespace protoplan::plugins::constraints_standard {

double maxVertexMotion(const sdk::Body& body, const sdk::Pose& a, const sdk::Pose& b) {
    const double reach = body.centerOfMass.norm() + body.boundingRadius;
    return (b.position - a.position).norm() + sdk::angleBetween(a.orientation, b.orientation) * reach;
}

double largestMotion(const sdk::SceneModel& model, std::span<const sdk::Pose> a, std::span<const sdk::Pose> b) {
    double worst = 0;
    for (std::size_t i = 0; i < a.size(); ++i) worst = std::max(worst, maxVertexMotion(model.bodies[i], a[i], b[i]));
    return worst;
}

int subsampleCount(const sdk::SceneModel& model, std::span<const sdk::Pose> a,
                   std::span<const sdk::Pose> b, double maxStep) {
    return std::max(1, int(std::ceil(largestMotion(model, a, b) / maxStep)));
}

void interpolateAll(std::span<const sdk::Pose> a, std::span<const sdk::Pose> b, double s,
                    std::vector<sdk::Pose>& out) {
    out.resize(a.size());
    for (std::size_t i = 0; i < a.size(); ++i) out[i] = sdk::interpolate(a[i], b[i], s);
}

FirstContact findFirstContact(sdk::CollisionWorld& world, std::span<const sdk::Pose> a,
                              std::span<const sdk::Pose> b, const std::vector<sdk::BodyPair>& pairs,
                              double maxStep, int bisections, double tolerance, std::vector<sdk::Pose>& scratch) {
    FirstContact fc;
    sdk::CollisionRequest req;
    req.pairs = pairs;
    req.computeContacts = false;
    sdk::CollisionResult res;
    const double worst = largestMotion(world.model(), a, b);
    const int n = std::max(1, int(std::ceil(worst / maxStep)));
    for (int s = 1; s <= n; ++s) {
        const double t = double(s) / n;
        interpolateAll(a, b, t, scratch);
        world.update(scratch);
        world.collide(req, res);
        if (!res.colliding()) continue;
        fc.found = true;
        fc.free = double(s - 1) / n;
        fc.hit = t;
        fc.pairs = res.collidingPairs;
        // Halve until no vertex moves more than the tolerance across the bracket (or the cap).
        for (int k = 0; k < bisections && worst * (fc.hit - fc.free) > tolerance; ++k) {
            const double mid = 0.5 * (fc.free + fc.hit);
            interpolateAll(a, b, mid, scratch);
            world.update(scratch);
            world.collide(req, res);
            if (res.colliding()) {
                fc.hit = mid;
                fc.pairs = res.collidingPairs;
            } else {
                fc.free = mid;
            }
        }
        return fc;
    }
    return fc;
}

}  // namespace protoplan::plugins::constraints_standard
