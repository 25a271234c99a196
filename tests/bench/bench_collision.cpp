// The collision wrapper's overhead: the "fcl" backend behind the SDK's CollisionWorld (pose
// update, request checking, timing, broad-phase bookkeeping, containment fallback) against
// direct FCL calls on the same BVHs and the same poses. The poses replay a peg removal: the
// loose 12 mm peg rising out of its bore from the assembled pose to 6 cm, with a lateral
// wobble inside the 0.108 mm clearance, so most queries are near contact (the expensive case,
// argument 0); argument 1 replays the same motion 6 cm higher, clear of the block (the cheap
// case, where a wrapper's fixed cost shows most).
//
//   build/release/bin/bench_collision --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include "assimp_importer.h"
#include "fcl_provider.h"
#include "protoplan/testing/scene_builders.h"

#include <benchmark/benchmark.h>
#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include <cmath>

namespace {

using namespace protoplan;

sdk::Mesh load(const std::string& name) {
    plugins::importer_assimp::AssimpImporter importer;
    sdk::ImportRequest req;
    req.file = std::string(PROTOPLAN_SOURCE_DIR) + "/scenes/peg_removal/meshes/" + name;
    return importer.import(req).scene.bodies.at(0).mesh;
}

struct Scene {
    sdk::SceneModel model;
    std::vector<sdk::Pose> poses;  // peg poses: [0] near contact, [1] clear of the block
    std::vector<sdk::Pose> clear;
    Scene() {
        model.bodies.push_back(protoplan::testing::makeTestBody("peg", load("round_peg_12mm_loose.obj"), {}, true));
        model.bodies.push_back(protoplan::testing::makeTestBody("block", load("round_hole_12mm.obj"), {}, false));
        protoplan::testing::addAllPairs(model);
        const int n = 400;
        for (int i = 0; i < n; ++i) {
            const double s = double(i) / (n - 1);
            sdk::Pose p;
            // 0..12 mm rise: the peg's bottom leaves the 9 mm block at about 3/4 of the way.
            p.position = {0.00005 * std::sin(7.0 * s), 0.00005 * std::cos(5.0 * s), 0.012 * s};
            poses.push_back(p);
            p.position.z() += 0.06;  // bottom 6 cm up: the boxes no longer overlap
            clear.push_back(p);
        }
    }
};

const std::vector<sdk::Pose>& poses(const benchmark::State& state) {
    static Scene s;
    return state.range(0) == 0 ? s.poses : s.clear;
}

const Scene& scene() {
    static Scene s;
    return s;
}

std::shared_ptr<fcl::BVHModel<fcl::OBBRSSd>> bvh(const sdk::Mesh& mesh) {
    auto m = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
    std::vector<fcl::Triangle> tris;
    for (const auto& t : mesh.triangles) tris.emplace_back(t[0], t[1], t[2]);
    m->beginModel(int(tris.size()), int(mesh.vertices.size()));
    m->addSubModel(mesh.vertices, tris);
    m->endModel();
    return m;
}

void BM_CollideProtoplan(benchmark::State& state) {
    const Scene& s = scene();
    const auto& P = poses(state);
    sdk::Diagnostics d;
    auto world = plugins::collision_fcl::FclCollisionProvider().createWorld(
        s.model, sdk::ParamValues(nlohmann::json{{"containment", true}}), d);
    sdk::CollisionRequest req;
    req.pairs = {{0, 1}};
    req.computeContacts = false;
    sdk::CollisionResult res;
    std::size_t i = 0, hits = 0;
    for (auto _ : state) {
        world->updateBody(0, P[i++ % P.size()]);
        world->collide(req, res);
        hits += res.colliding();
    }
    benchmark::DoNotOptimize(hits);
}

void BM_CollideDirectFcl(benchmark::State& state) {
    const Scene& s = scene();
    const auto& P = poses(state);
    fcl::CollisionObjectd peg(bvh(*s.model.bodies[0].mesh)), block(bvh(*s.model.bodies[1].mesh));
    block.setTransform(sdk::Mat3::Identity(), sdk::Vec3::Zero());
    block.computeAABB();
    fcl::CollisionRequestd req(1, false);
    fcl::CollisionResultd res;
    std::size_t i = 0, hits = 0;
    for (auto _ : state) {
        const auto& p = P[i++ % P.size()];
        peg.setTransform(p.orientation.toRotationMatrix(), p.position);
        peg.computeAABB();
        res.clear();
        fcl::collide(&peg, &block, req, res);
        hits += res.isCollision();
    }
    benchmark::DoNotOptimize(hits);
}

void BM_DistanceProtoplan(benchmark::State& state) {
    const Scene& s = scene();
    const auto& P = poses(state);
    sdk::Diagnostics d;
    auto world = plugins::collision_fcl::FclCollisionProvider().createWorld(
        s.model, sdk::ParamValues(nlohmann::json{{"containment", true}}), d);
    sdk::DistanceRequest req;
    req.pairs = {{0, 1}};
    req.nearestPoints = true;
    sdk::DistanceResult res;
    std::size_t i = 0;
    double sum = 0;
    for (auto _ : state) {
        world->updateBody(0, P[i++ % P.size()]);
        world->distance(req, res);
        sum += res.pairs[0].distance;
    }
    benchmark::DoNotOptimize(sum);
}

void BM_DistanceDirectFcl(benchmark::State& state) {
    const Scene& s = scene();
    const auto& P = poses(state);
    fcl::CollisionObjectd peg(bvh(*s.model.bodies[0].mesh)), block(bvh(*s.model.bodies[1].mesh));
    block.setTransform(sdk::Mat3::Identity(), sdk::Vec3::Zero());
    block.computeAABB();
    fcl::DistanceRequestd req(true);
    fcl::DistanceResultd res;
    std::size_t i = 0;
    double sum = 0;
    for (auto _ : state) {
        const auto& p = P[i++ % P.size()];
        peg.setTransform(p.orientation.toRotationMatrix(), p.position);
        peg.computeAABB();
        res.clear();
        fcl::distance(&peg, &block, req, res);
        sum += res.min_distance;
    }
    benchmark::DoNotOptimize(sum);
}

BENCHMARK(BM_CollideProtoplan)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_CollideDirectFcl)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_DistanceProtoplan)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_DistanceDirectFcl)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
