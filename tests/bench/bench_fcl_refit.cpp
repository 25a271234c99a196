// Per-step cost of a deforming body in the "fcl" backend: updateVertices() + collide() for a
// 320-triangle sphere that breathes (radius 0.1 m +- 10 %, with a travelling bulge) against a
// plate of 2k..80k triangles it keeps touching, with the BVH refitted (rebuilt when degraded,
// the default) or rebuilt on every update. Run:
//   build/release/bin/bench_fcl_refit --benchmark_min_time=0.5
// Counters: rebuilds per step, contacts per step.

#include "fcl_provider.h"
#include "fcl_world.h"
#include "protoplan/testing/scene_builders.h"

#include <benchmark/benchmark.h>

#include <cmath>

namespace {

using namespace protoplan;

// A flat plate of k x k squares (2 k^2 triangles), 1 m across, facing +z, at height z.
sdk::Mesh plate(int k, double z) {
    sdk::Mesh m;
    for (int j = 0; j <= k; ++j)
        for (int i = 0; i <= k; ++i) m.vertices.emplace_back(-0.5 + double(i) / k, -0.5 + double(j) / k, z);
    auto at = [&](int i, int j) { return std::int32_t(j * (k + 1) + i); };
    for (int j = 0; j < k; ++j)
        for (int i = 0; i < k; ++i) {
            m.triangles.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
            m.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
        }
    return m;
}

constexpr int kFrames = 64;

// The sphere's vertices over a cycle of kFrames steps: radius 0.1 (1 + 0.1 sin), a bulge of
// 20 % travelling round the equator.
std::vector<std::vector<sdk::Vec3>> breathing(const sdk::Mesh& rest) {
    std::vector<std::vector<sdk::Vec3>> frames;
    for (int f = 0; f < kFrames; ++f) {
        const double phase = 2 * M_PI * f / kFrames;
        std::vector<sdk::Vec3> v = rest.vertices;
        const sdk::Vec3 bulge(std::cos(phase), std::sin(phase), 0);
        for (auto& p : v) {
            const double towards = std::max(0.0, p.normalized().dot(bulge));
            p *= (1 + 0.1 * std::sin(phase)) * (1 + 0.2 * towards * towards);
        }
        frames.push_back(std::move(v));
    }
    return frames;
}

void deformingSphereAgainstPlate(benchmark::State& state) {
    const int k = int(state.range(0));
    const bool rebuildAlways = state.range(1) != 0;
    const sdk::Mesh sphere = sdk::makeIcosphere(0.1, 2);
    sdk::SceneModel model;
    model.bodies.push_back(protoplan::testing::makeTestBody("sphere", sphere, {}, true));
    // The plate at z = -0.1: the breathing sphere dips into it for half of the cycle.
    model.bodies.push_back(protoplan::testing::makeTestBody("plate", plate(k, -0.1), {}, false));
    protoplan::testing::addAllPairs(model);
    sdk::Diagnostics diag;
    auto world = plugins::collision_fcl::FclCollisionProvider().createWorld(
        model, sdk::ParamValues(nlohmann::json{{"containment", true}, {"deform_update", rebuildAlways ? "rebuild" : "refit"}}), diag);
    const auto frames = breathing(sphere);
    sdk::CollisionRequest req;
    req.pairs = {{0, 1}};
    sdk::CollisionResult res;
    int f = 0;
    std::int64_t contacts = 0;
    for (auto _ : state) {
        world->updateVertices(0, frames[std::size_t(f)]);
        world->collide(req, res);
        contacts += std::int64_t(res.contacts.size());
        f = (f + 1) % kFrames;
    }
    const auto st = plugins::collision_fcl::fclDeformStats(*world, 0);
    state.counters["plate_triangles"] = double(model.bodies[1].mesh->triangleCount());
    state.counters["rebuilds_per_step"] = double(st.rebuilds) / double(std::max(1, st.updates));
    state.counters["contacts_per_step"] = double(contacts) / double(std::max<std::int64_t>(1, state.iterations()));
    state.SetLabel(rebuildAlways ? "rebuild" : "refit");
}

// Plates of 2,048 / 8,192 / 20,000 / 80,000 triangles; refit (0) and rebuild (1).
BENCHMARK(deformingSphereAgainstPlate)
    ->ArgsProduct({{32, 64, 100, 200}, {0, 1}})
    ->ArgNames({"k", "rebuild"})
    ->Unit(benchmark::kMicrosecond);

// The update alone (no query), to separate tree maintenance from the collision test.
void updateOnly(benchmark::State& state) {
    const bool rebuildAlways = state.range(0) != 0;
    const sdk::Mesh sphere = sdk::makeIcosphere(0.1, 2);
    sdk::SceneModel model;
    model.bodies.push_back(protoplan::testing::makeTestBody("sphere", sphere, {}, true));
    sdk::Diagnostics diag;
    auto world = plugins::collision_fcl::FclCollisionProvider().createWorld(
        model, sdk::ParamValues(nlohmann::json{{"containment", true}, {"deform_update", rebuildAlways ? "rebuild" : "refit"}}), diag);
    const auto frames = breathing(sphere);
    int f = 0;
    for (auto _ : state) {
        world->updateVertices(0, frames[std::size_t(f)]);
        f = (f + 1) % kFrames;
    }
    state.SetLabel(rebuildAlways ? "rebuild" : "refit");
}
BENCHMARK(updateOnly)->Arg(0)->Arg(1)->ArgNames({"rebuild"})->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
