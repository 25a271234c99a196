// prm_contact's plane clustering on a mesh file: the clustering itself (extractPlanes) and the
// plan's way to it through the on-disk cache (cachedPlanes: a miss, then a hit), default
// options. Not a Google Benchmark: one cold run is what a study pays. Figures in
// docs/benchmarks.md.
//
//   bench_plane_clustering MESH.obj|MESH.stl [angle_deg] [distance_m]
#include "contact_roadmap.h"
#include "plane_cache.h"
#include "protoplan/importer.h"
#include "assimp_importer.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

using namespace protoplan;
using namespace protoplan::plugins::sampler_prm_contact;

int main(int argc, char** argv) {
    if (argc < 2) {
        std::fprintf(stderr, "usage: bench_plane_clustering MESH [angle_deg] [distance_m]\n");
        return 2;
    }
    sdk::ImportRequest req;
    req.file = argv[1];
    const sdk::ImportResult r = plugins::importer_assimp::AssimpImporter().import(req);
    if (r.status != sdk::ImportStatus::Loaded) {
        std::fprintf(stderr, "%s: %s\n", argv[1], r.diagnostics.format().c_str());
        return 2;
    }
    sdk::Mesh mesh;
    for (const auto& b : r.scene.bodies) sdk::append(mesh, sdk::transformed(b.mesh, b.pose));
    PlaneOptions o;
    if (argc > 2) o.angleTolerance = std::atof(argv[2]) * M_PI / 180;
    if (argc > 3) o.distanceTolerance = std::atof(argv[3]);
    using Clock = std::chrono::steady_clock;
    auto t0 = Clock::now();
    const auto planes = extractPlanes(mesh, o);
    const double cold = std::chrono::duration<double>(Clock::now() - t0).count();
    const auto dir = std::filesystem::temp_directory_path() / ("protoplan_bench_planes_" + std::to_string(::getpid()));
    ::setenv("PROTOPLAN_CACHE_DIR", dir.c_str(), 1);
    bool cached = true;
    t0 = Clock::now();
    cachedPlanes(mesh, o, &cached);
    const double miss = std::chrono::duration<double>(Clock::now() - t0).count();
    t0 = Clock::now();
    const auto again = cachedPlanes(mesh, o, &cached);
    const double hit = std::chrono::duration<double>(Clock::now() - t0).count();
    std::filesystem::remove_all(dir);
    std::printf("%s: %zu triangles, %zu planes; extractPlanes %.3f s; through the cache: miss %.3f s, hit %.3f s (%s, %zu planes)\n",
                argv[1], mesh.triangles.size(), planes.size(), cold, miss, hit, cached ? "from the cache" : "NOT cached",
                again.size());
    return 0;
}
