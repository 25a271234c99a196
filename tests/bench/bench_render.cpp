// Off-screen rendering cost per frame (OSMesa llvmpipe) at 1280x720 with 4x multisampling, for
// scenes of about 20k and 100k triangles (icospheres on a grid, one robot trace and a guiding
// path), and the video encoding cost per frame at that size.
//
//   build/release/bin/bench_render --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include "render/image_io.h"
#include "render/renderer.h"

#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>

namespace {

using namespace protoplan;
using namespace protoplan::app;

RenderScene scene(int spheres) {
    RenderScene s;
    s.meshes.push_back(std::make_shared<const sdk::Mesh>(sdk::makeIcosphere(0.4, 4)));  // 5,120 triangles
    const int side = int(std::ceil(std::sqrt(double(spheres))));
    for (int i = 0; i < spheres; ++i) {
        sdk::Pose p;
        p.position = {double(i % side), double(i / side), 0.4};
        s.objects.push_back({0, p, {0.6f, 0.62f, 0.66f, 1}});
    }
    Polyline trace;
    trace.color = {0.85f, 0.15f, 0.1f, 1};
    for (int k = 0; k < 2000; ++k) trace.points.push_back({side * 0.5 + std::cos(k * 0.01) * side * 0.4, side * 0.5 + std::sin(k * 0.01) * side * 0.4, 1.0});
    s.lines.push_back(trace);
    return s;
}

void BM_Render(benchmark::State& state) {
    std::string error;
    auto r = Renderer::create(1280, 720, 4, error);
    if (!r) {
        state.SkipWithError(error.c_str());
        return;
    }
    const RenderScene s = scene(int(state.range(0)));
    std::size_t triangles = 0;
    for (const auto& o : s.objects) triangles += s.meshes[o.mesh]->triangleCount();
    sdk::Aabb box;
    for (const auto& o : s.objects) box.extend(sdk::bounds(*s.meshes[0]).transformed(o.pose));
    const Camera cam = autoCamera(box, 1280.0 / 720.0);
    Image img;
    for (auto _ : state)
        if (!r->render(s, cam, img, error)) state.SkipWithError(error.c_str());
    state.counters["triangles"] = double(triangles);
}

// One rendered 1280 x 720 frame of the four-sphere scene, the input of the encoders; false
// (the benchmark skipped with the reason) when there is no renderer.
bool encoderInput(benchmark::State& state, Image& img) {
    std::string error;
    auto r = Renderer::create(1280, 720, 4, error);
    if (!r) {
        state.SkipWithError(error.c_str());
        return false;
    }
    const RenderScene s = scene(4);
    sdk::Aabb box;
    for (const auto& o : s.objects) box.extend(sdk::bounds(*s.meshes[0]).transformed(o.pose));
    if (r->render(s, autoCamera(box, 1280.0 / 720.0), img, error)) return true;
    state.SkipWithError(error.c_str());
    return false;
}

void BM_EncodeVideoFrame(benchmark::State& state) {
    Image img;
    if (!encoderInput(state, img)) return;
    const std::string path = (std::filesystem::temp_directory_path() / "protoplan_bench_video.mp4").string();
    VideoWriter w(path, 1280, 720, 30);
    for (auto _ : state) w.write(img);
    w.close();
    std::filesystem::remove(path);
    state.SetLabel(w.codec());
}

void BM_EncodePng(benchmark::State& state) {
    Image img;
    if (!encoderInput(state, img)) return;
    std::size_t bytes = 0;
    for (auto _ : state) bytes += encodePng(img).size();
    benchmark::DoNotOptimize(bytes);
}

BENCHMARK(BM_Render)->Arg(0)->Arg(4)->Arg(20)->Unit(benchmark::kMillisecond);  // empty, 20,480 and 102,400 triangles
BENCHMARK(BM_EncodeVideoFrame)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_EncodePng)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
