#include "waypoint_sampler.h"

#include <cmath>

namespace protoplan::plugins::sampler_waypoints {

sdk::SamplerResult WaypointSampler::doPlan(sdk::SamplerQuery& query) {
    const auto& robot = query.model.robots[query.robot];
    std::vector<sdk::Vec3> points = robot.waypoints;
    points.push_back(robot.goal.position);
    sdk::SamplerResult result;
    sdk::Vec3 last = query.start.position;
    for (const auto& p : points) {
        if (maxSegment_ > 0) {
            const int pieces = std::max(1, int(std::ceil((p - last).norm() / maxSegment_)));
            for (int k = 1; k < pieces; ++k)
                result.path.milestones.push_back(last + (p - last) * (double(k) / pieces));
        }
        result.path.milestones.push_back(p);
        last = p;
    }
    result.status = sdk::SamplerStatus::Found;
    return result;
}

sdk::ProviderInfo WaypointSamplerProvider::info() const {
    sdk::ProviderInfo i;
    i.name = "waypoints";
    i.version = PROTOPLAN_PLUGIN_VERSION;
    i.summary = "guiding path through the robot's user waypoints to its goal";
    i.parameters = {sdk::param("max_segment", sdk::ParamType::Double,
                               "split longer segments into equal pieces; 0 = keep them")
                        .withDefault(0.0).range(0, 1e6).inUnit("m")};
    return i;
}

std::unique_ptr<sdk::Sampler> WaypointSamplerProvider::create(const sdk::SceneModel&,
                                                              const sdk::ParamValues& params,
                                                              sdk::Diagnostics&) const {
    return std::make_unique<WaypointSampler>(params.getDouble("max_segment"));
}

}  // namespace protoplan::plugins::sampler_waypoints
