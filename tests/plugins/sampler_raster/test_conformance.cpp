// The SDK's sampler conformance suite on the "raster_strokes" sampler: strokes over the top of
// a 1 x 0.6 x 0.1 m plate. The robot's goal is the end of the path (end_of_path), so the suite
// does not compare the last milestone with a goal position.
#include "raster_sampler.h"

#include "common/sampler_scenes.h"

namespace {

using namespace protoplan;

protoplan::testing::SamplerScene plate() {
    auto s = tests::plannerScene(sdk::makeBox({0.05, 0.05, 0.05}), {0, 0, 3}, {0, 0, 3});
    s.model.robots[0].goal.endOfPath = true;
    tests::addBoxObstacle(s, "car", {-0.5, -0.3, -0.05}, {0.5, 0.3, 0.05});
    sdk::SurfaceRegion top;
    top.name = "top";
    top.facing = sdk::Vec3::UnitZ();
    top.maxAngle = 40 * M_PI / 180;
    s.model.bodies[1].regions = {top};
    return s;
}

protoplan::testing::SamplerUnderTest raster() {
    return {"raster_strokes",
            [] { return std::make_unique<plugins::sampler_raster::RasterSamplerProvider>(); },
            {{"target", "car"}, {"region", "top"}, {"standoff", 0.2}, {"spray_width", 0.15}},
            plate};
}

}  // namespace

PROTOPLAN_SAMPLER_CONFORMANCE(RasterStrokes, raster())
