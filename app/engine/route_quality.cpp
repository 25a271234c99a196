#include "engine/route_quality.h"

#include "protoplan/util/mesh_query.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>

namespace protoplan::app {

std::vector<RouteQuality> measureRoutes(const sdk::SceneModel& model, const std::vector<sdk::Pose>& poses,
                                        const RouteQualityOptions& options) {
    std::vector<RouteQuality> out;
    std::map<int, std::unique_ptr<sdk::MeshDistance>> queries;  // per obstacle body, built once
    for (std::size_t r = 0; r < model.robots.size(); ++r) {
        const sdk::Robot& robot = model.robots[r];
        if (!robot.properties.routeMetrics) continue;
        const double L = robot.properties.linkLength, radius = robot.properties.linkRadius;
        std::vector<int> obstacles;
        for (int link : robot.bodies)
            for (const auto& [a, b] : model.pairsOf(link)) {
                const int o = a == link ? b : a;
                const sdk::Body& ob = model.bodies[std::size_t(o)];
                if (ob.role == sdk::BodyRole::Obstacle && ob.solid && ob.mesh && !ob.mesh->empty() &&
                    std::find(obstacles.begin(), obstacles.end(), o) == obstacles.end())
                    obstacles.push_back(o);
            }
        std::sort(obstacles.begin(), obstacles.end());
        for (int o : obstacles)
            if (!queries.count(o)) queries[o] = std::make_unique<sdk::MeshDistance>(*model.bodies[std::size_t(o)].mesh);
        RouteQuality q;
        q.robot = robot.name;
        q.options = options;
        // Each link's axis in k equal pieces, each judged at its midpoint: length-weighted means.
        const double spacing = std::max(1e-6, std::min(0.5 * options.supportDistance, 0.25 * L));
        const int k = std::max(1, int(std::ceil(L / spacing)));
        const double piece = L / k;
        double supported = 0, gapSum = 0, span = 0;
        auto closeSpan = [&] {
            q.longestSpan = std::max(q.longestSpan, span);
            q.longSpans += span > options.spanThreshold;
            span = 0;
        };
        // A branch of a tree starts a stretch of its own: a span does not run on from the link
        // listed before it.
        std::map<int, int> parentOf;
        for (int j : robot.joints) parentOf[model.joints[std::size_t(j)].child] = model.joints[std::size_t(j)].parent;
        int previous = -1;
        for (int link : robot.bodies) {
            const auto parent = parentOf.find(link);
            if (previous >= 0 && (parent == parentOf.end() || parent->second != previous)) closeSpan();
            previous = link;
            if (!(model.bodies[std::size_t(link)].localBounds.max.x() > 0)) continue;  // a cable's knuckle: no length
            const sdk::Pose& pose = poses[std::size_t(link)];
            for (int i = 0; i < k; ++i) {
                const sdk::Vec3 p = pose.transformPoint(sdk::Vec3((i + 0.5) * piece, 0, 0));
                double d = std::numeric_limits<double>::infinity();
                for (int o : obstacles) {
                    const sdk::Pose& op = poses[std::size_t(o)];
                    const auto c = queries[o]->closest(op.inverseTransformPoint(p), d);
                    if (c.triangle >= 0) d = std::min(d, c.distance);
                }
                const double gap = std::isfinite(d) ? std::max(0.0, d - radius) : std::numeric_limits<double>::infinity();
                q.length += piece;
                gapSum += std::isfinite(gap) ? gap * piece : 0;
                if (gap <= options.supportDistance) {
                    supported += piece;
                    closeSpan();
                } else {
                    span += piece;
                }
            }
        }
        closeSpan();
        q.supportedFraction = q.length > 0 ? supported / q.length : 0;
        q.meanGap = q.length > 0 && !obstacles.empty() ? gapSum / q.length : std::numeric_limits<double>::infinity();
        for (int j : robot.joints) {
            const sdk::Joint& joint = model.joints[std::size_t(j)];
            if (joint.type != sdk::JointType::Revolute && joint.type != sdk::JointType::Continuous) continue;
            const double a = model.jointPosition(joint, poses);
            q.largestBend = std::max(q.largestBend, std::abs(a));
            if (joint.limited && (a < joint.lower - 1e-4 || a > joint.upper + 1e-4)) ++q.bendViolations;
        }
        out.push_back(std::move(q));
    }
    return out;
}

}  // namespace protoplan::app
