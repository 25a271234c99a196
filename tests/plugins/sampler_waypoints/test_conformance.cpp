// The SDK's sampler conformance suite on the "waypoints" sampler: the robot's two waypoints and
// its goal, segments split at 0.1 m. It does no search, so it never polls the termination.
#include "waypoint_sampler.h"

#include "common/sampler_scenes.h"

namespace {

protoplan::testing::SamplerUnderTest waypoints() {
    return {"waypoints",
            [] {
                return std::make_unique<
                    protoplan::plugins::sampler_waypoints::WaypointSamplerProvider>();
            },
            {{"max_segment", 0.1}},
            [] {
                auto s = protoplan::tests::plannerScene(protoplan::sdk::makeBox({0.05, 0.05, 0.05}),
                                                        {0, 0, 0}, {1, 0.5, 0.2});
                s.model.robots[0].waypoints = {{0.5, 0, 0}, {0.5, 0.5, 0}};
                return s;
            },
            false};
}

}  // namespace

PROTOPLAN_SAMPLER_CONFORMANCE(Waypoints, waypoints())

namespace {

// The "screw" sampler: two turns of 5 cm pitch about z from the start, then the goal.
protoplan::testing::SamplerUnderTest screw() {
    return {"screw",
            [] {
                return std::make_unique<
                    protoplan::plugins::sampler_waypoints::ScrewSamplerProvider>();
            },
            {{"axis", {0, 0, 1}}, {"pitch", 0.05}, {"turns", 2}},
            [] {
                return protoplan::tests::plannerScene(protoplan::sdk::makeBox({0.05, 0.05, 0.05}),
                                                      {0, 0, 0}, {0, 0, 0.3});
            },
            false};
}

}  // namespace

PROTOPLAN_SAMPLER_CONFORMANCE(Screw, screw())
