// The "overlap25d" backend (2.5D overlap tests with OSMesa occlusion queries, set-based
// culling, exact triangle tests) side by side with "fcl" on the seed's setting: a deformable
// robot of about 300 triangles (an icosphere, r = 5 cm, 320 triangles) against obstacle
// meshes of 2k..80k triangles (a wavy sheet z = 0.03 sin(6x) sin(6y) over 1 m x 1 m, an n x n
// grid of 2 n^2 triangles: n = 32, 64, 128, 200 -> 2,048 / 8,192 / 32,768 / 80,000).
//
// Poses replay a sweep of the sphere over the sheet (200 poses), its lowest point at a height
// `gap` above the sheet's surface below its centre: argument 1 = 0 near miss (gap +2 mm: boxes
// overlap, triangles do not meet in most poses), 1 contact (gap -5 mm: the sphere sinks into
// the sheet). Per call: updateBody + collide (no contacts, first hit). For overlap25d the
// counters give the share of calls that ran the GPU culling, queries per call and the PCS
// pairs left per candidate pair. Backends: 0 fcl, 1 overlap25d defaults, 2 overlap25d with
// the GPU culling on every call (cull_min_pairs 0), 3 overlap25d exact stage only.
//
// The OpenGL context of overlap25d (its parameter "context") comes from the environment
// variable PROTOPLAN_OVERLAP_CONTEXT or the switch --context=..., egl | osmesa | auto (default
// osmesa); the context, GL_RENDERER and GL_VERSION are printed at start (and in the
// benchmark's context block), and each overlap25d row's label names the context.
//
//   build/release/bin/bench_overlap25d --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
//   PROTOPLAN_OVERLAP_CONTEXT=egl build/release/bin/bench_overlap25d   # on a GPU machine's driver
#include "fcl_provider.h"
#include "overlap25d_provider.h"
#include "protoplan/testing/scene_builders.h"

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <string>
#include <vector>

namespace {

using namespace protoplan;
namespace o25 = plugins::collision_overlap25d;

constexpr double kAmp = 0.03, kFreq = 6.0, kRadius = 0.05;

// The overlap25d "context" parameter for every row (main() sets it).
std::string gContext = "osmesa";

double height(double x, double y) { return kAmp * std::sin(kFreq * x) * std::sin(kFreq * y); }

sdk::Mesh sheet(int n) {
    sdk::Mesh m;
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) {
            const double x = -0.5 + double(i) / n, y = -0.5 + double(j) / n;
            m.vertices.emplace_back(x, y, height(x, y));
        }
    auto id = [n](int i, int j) { return std::int32_t(j * (n + 1) + i); };
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            m.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
            m.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
        }
    return m;
}

int gridFor(int index) {
    static const int grids[] = {32, 64, 128, 200};
    return grids[index];
}

struct Scene {
    sdk::SceneModel model;
    std::vector<sdk::Pose> poses;
    Scene(int n, double gap) {
        model.bodies.push_back(protoplan::testing::makeTestBody("robot", sdk::makeIcosphere(kRadius, 2), {}, true));
        model.bodies.push_back(protoplan::testing::makeTestBody("sheet", sheet(n), {}, false));
        protoplan::testing::addAllPairs(model);
        const int count = 200;
        for (int k = 0; k < count; ++k) {
            const double s = double(k) / count;
            sdk::Pose p;
            const double x = 0.35 * std::cos(2 * M_PI * s), y = 0.35 * std::sin(4 * M_PI * s);
            // Lowest point `gap` above the surface under the centre (the sheet curves by at most
            // kAmp kFreq^2 r^2 / 2 ~ 1.4 mm over the sphere's footprint).
            p.position = {x, y, height(x, y) + kRadius + gap};
            p.orientation = sdk::Quat(Eigen::AngleAxisd(3.0 * s, sdk::Vec3(1, 2, 3).normalized()));
            poses.push_back(p);
        }
    }
};

const Scene& scene(int index, int mode) {
    static std::map<std::pair<int, int>, std::unique_ptr<Scene>> cache;
    auto& s = cache[{index, mode}];
    if (!s) s = std::make_unique<Scene>(gridFor(index), mode == 0 ? 0.002 : -0.005);
    return *s;
}

void BM_Collide(benchmark::State& state) {
    const int index = int(state.range(0)), mode = int(state.range(1)), backend = int(state.range(2));
    const Scene& s = scene(index, mode);
    sdk::Diagnostics d;
    std::unique_ptr<sdk::CollisionWorld> world;
    if (backend == 0) {
        world = plugins::collision_fcl::FclCollisionProvider().createWorld(
            s.model, sdk::ParamValues(nlohmann::json{{"containment", true}}), d);
    } else {
        nlohmann::json params = nlohmann::json::object();
        if (backend == 2) params["cull_min_pairs"] = 0;
        if (backend == 3) params["cull_min_pairs"] = 1LL << 40;
        params["context"] = gContext;
        world = o25::Overlap25dCollisionProvider().createWorld(s.model, sdk::ParamValues(params), d);
    }
    if (!world) {
        state.SkipWithError(d.format().c_str());
        return;
    }
    sdk::CollisionRequest req;
    req.pairs = {{0, 1}};
    req.computeContacts = false;
    sdk::CollisionResult res;
    std::size_t i = 0, hits = 0, calls = 0;
    for (auto _ : state) {
        world->updateBody(0, s.poses[i++ % s.poses.size()]);
        world->collide(req, res);
        hits += res.colliding();
        ++calls;
    }
    state.counters["obstacle_tris"] = double(s.model.bodies[1].mesh->triangles.size());
    state.counters["colliding"] = double(hits) / double(calls);
    if (const auto* st = o25::overlap25dStats(*world)) {
        state.counters["culled_share"] = double(st->culledPairs) / double(calls);
        state.counters["queries_per_call"] = double(st->gpuQueries) / double(calls);
        state.counters["pcs_per_candidate"] = st->candidatePairs ? double(st->pcsPairs) / double(st->candidatePairs) : 0.0;
    }
    std::string label = backend == 0 ? "fcl" : backend == 1 ? "overlap25d" : backend == 2 ? "overlap25d cull-always" : "overlap25d exact-only";
    if (const auto* st = o25::overlap25dStats(*world)) label += " [" + st->gl.api + "]";
    state.SetLabel(label);
}

void args(benchmark::internal::Benchmark* b) {
    for (int index = 0; index < 4; ++index)
        for (int mode = 0; mode < 2; ++mode)
            for (int backend = 0; backend < 4; ++backend) b->Args({index, mode, backend});
    b->ArgNames({"sheet", "contact", "backend"});
}

BENCHMARK(BM_Collide)->Apply(args)->Unit(benchmark::kMicrosecond);

}  // namespace

int main(int argc, char** argv) {
    if (const char* env = std::getenv("PROTOPLAN_OVERLAP_CONTEXT"); env && *env) gContext = env;
    std::vector<char*> args;  // argv without --context=...
    for (int i = 0; i < argc; ++i) {
        if (i > 0 && std::strncmp(argv[i], "--context=", 10) == 0) {
            gContext = argv[i] + 10;
            continue;
        }
        args.push_back(argv[i]);
    }
    const auto kind = o25::contextKindFromName(gContext);
    if (!kind) {
        std::fprintf(stderr, "bench_overlap25d: context \"%s\" is not egl, osmesa or auto (PROTOPLAN_OVERLAP_CONTEXT or --context=)\n",
                     gContext.c_str());
        return 2;
    }
    // The context every overlap25d world of this run gets (resolution as the worlds' default).
    std::string error;
    const auto probe = o25::createTester(*kind, 64, 3, 3, error);
    if (!probe) {
        std::fprintf(stderr, "bench_overlap25d: cannot create the overlap25d context \"%s\": %s\n", gContext.c_str(),
                     error.c_str());
        return 1;
    }
    const auto& gl = probe->contextInfo();
    std::printf("overlap25d context \"%s\": %s\n", gContext.c_str(), gl.describe().c_str());
    std::fflush(stdout);
    benchmark::AddCustomContext("overlap25d_context", gContext + " -> " + gl.api);
    benchmark::AddCustomContext("overlap25d_gl_renderer", gl.renderer);
    benchmark::AddCustomContext("overlap25d_gl_version", gl.version);
    int n = int(args.size());
    benchmark::Initialize(&n, args.data());
    if (benchmark::ReportUnrecognizedArguments(n, args.data())) return 1;
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
