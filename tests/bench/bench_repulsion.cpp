// Surface repulsion from the cached distance field against exact FCL distance queries for the
// same sample points: the maintainability bolt (11,232 surface samples at 2 mm) near the pump
// housing (18,904 triangles), threshold r = 5 mm, at 120 poses (lowered towards the compartment
// floor, then rising through the lid's slot). Both sides sum k a (1/d - 1/r) along the
// direction away from the housing over the same samples and cull the same clusters (the FCL
// side with an exact distance at the cluster centre). Prints the force error after the timings.
//
//   build/release/bin/bench_repulsion --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include "fcl_provider.h"
#include "procedural_importer.h"
#include "surface_repulsion.h"
#include "protoplan/testing/scene_builders.h"

#include <benchmark/benchmark.h>
#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/narrowphase/distance.h>

#include <cstdio>
#include <cstdlib>

namespace {

using namespace protoplan;
using plugins::constraints_standard::RepulsionOptions;
using plugins::constraints_standard::SurfaceRepulsion;

constexpr double kR = 0.005, kK = 1.0;

sdk::Mesh shape(const std::string& name) {
    plugins::importer_procedural::ProceduralImporter imp;
    sdk::ImportRequest req;
    req.file = std::string(PROTOPLAN_SOURCE_DIR) + "/scenes/maintainability/parts/" + name;
    return imp.import(req).scene.bodies.at(0).mesh;
}

struct Scene {
    sdk::SceneModel model;
    std::vector<sdk::Pose> poses;
    std::unique_ptr<sdk::CollisionWorld> world;
    std::unique_ptr<SurfaceRepulsion> field;
    Scene() {
        ::setenv("PROTOPLAN_CACHE_DIR", (std::string(PROTOPLAN_BINARY_DIR) + "/bench_cache").c_str(), 0);
        sdk::Pose start;
        start.orientation = sdk::Quat(Eigen::AngleAxisd(M_PI / 2, sdk::Vec3::UnitY()));
        model.bodies.push_back(protoplan::testing::makeTestBody("bolt", shape("bolt.shape.json"), start, true));
        model.bodies.push_back(protoplan::testing::makeTestBody("housing", shape("housing.shape.json"), {}, false));
        sdk::Robot r;
        r.name = "bolt";
        r.bodies = {0};
        r.referenceBody = 0;
        model.robots.push_back(r);
        protoplan::testing::addAllPairs(model);
        sdk::Diagnostics d;
        world = plugins::collision_fcl::FclCollisionProvider().createWorld(model, sdk::ParamValues(nlohmann::json{{"containment", true}}), d);
        for (int i = 0; i < 60; ++i) {  // lowered: head 10.8 mm above the floor down to 1.3 mm
            sdk::Pose p = start;
            p.position = {-0.045, 0, -0.02 - 0.0095 * i / 59.0};
            poses.push_back(p);
        }
        for (int i = 0; i < 60; ++i) {  // rising through the slot: 3.3 mm on either side of the head
            sdk::Pose p = start;
            p.position = {-0.045, 0.001 * std::sin(0.3 * i), 0.02 + 0.04 * i / 59.0};
            poses.push_back(p);
        }
        RepulsionOptions o;
        o.robot = 0;
        o.obstacles = {1};
        o.threshold = kR;
        o.coefficient = kK;
        o.spacing = 0.002;
        field = std::make_unique<SurfaceRepulsion>(model, 1.0, o);
    }
};

Scene& scene() {
    static Scene s;
    return s;
}

sdk::Wrench fieldForce(Scene& s, const sdk::Pose& p) {
    sdk::RunState st;
    st.bodies.resize(2);
    st.bodies[0].pose = p;
    std::vector<sdk::Wrench> w(2);
    s.field->addForces({s.model, st, *s.world}, w);
    return w[0];
}

// The same law, with exact distances from FCL (a point against the housing's BVH).
class FclExact {
public:
    explicit FclExact(const Scene& s) : s_(s) {
        auto bvh = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
        std::vector<fcl::Triangle> tris;
        const auto& m = *s.model.bodies[1].mesh;
        for (const auto& t : m.triangles) tris.emplace_back(t[0], t[1], t[2]);
        bvh->beginModel(int(tris.size()), int(m.vertices.size()));
        bvh->addSubModel(m.vertices, tris);
        bvh->endModel();
        housing_ = std::make_unique<fcl::CollisionObjectd>(bvh);
        housing_->computeAABB();
        // A point as a tetrahedron of 1e-7 m (FCL 0.7 fills no nearest points for sphere-mesh
        // distance; mesh-mesh distance does).
        auto tet = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
        const std::vector<sdk::Vec3> v{{0, 0, 0}, {1e-7, 0, 0}, {0, 1e-7, 0}, {0, 0, 1e-7}};
        const std::vector<fcl::Triangle> t{{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
        tet->beginModel(4, 4);
        tet->addSubModel(v, t);
        tet->endModel();
        point_ = std::make_unique<fcl::CollisionObjectd>(tet);
    }
    // Distance and closest point of the housing to p.
    double distance(const sdk::Vec3& p, sdk::Vec3& nearest) {
        point_->setTranslation(p);
        point_->computeAABB();
        fcl::DistanceRequestd req(true);
        fcl::DistanceResultd res;
        fcl::distance(point_.get(), housing_.get(), req, res);
        nearest = res.nearest_points[1];
        return res.min_distance;
    }
    sdk::Wrench force(const sdk::Pose& pose) {
        sdk::Wrench w;
        const auto& body = s_.model.bodies[0];
        const sdk::Aabb rbox = body.localBounds.transformed(pose);
        const sdk::Aabb obox = s_.model.bodies[1].localBounds.grown(kR);
        const sdk::Aabb region = sdk::Aabb{obox.min.cwiseMax(rbox.min), obox.max.cwiseMin(rbox.max)}.grown(1e-9);
        const sdk::Vec3 com = pose.transformPoint(body.centerOfMass);
        const auto& samples = s_.field->samples();
        sdk::Vec3 nearest;
        for (const auto& cl : s_.field->clusters()) {
            const sdk::Vec3 cw = pose.transformPoint(cl.center);
            if (!region.grown(cl.radius).overlaps({cw, cw})) continue;
            if (distance(cw, nearest) >= kR + cl.radius) continue;
            for (int i = cl.first; i < cl.first + cl.count; ++i) {
                const sdk::Vec3 p = pose.transformPoint(samples.points[i]);
                if (!region.overlaps({p, p})) continue;
                const double d = distance(p, nearest);
                if (d >= kR || d <= 0) continue;
                const sdk::Vec3 f = SurfaceRepulsion::magnitude(kK, samples.areas[i], d, kR) * (p - nearest).normalized();
                w.force += f;
                w.torque += (p - com).cross(f);
            }
        }
        return w;
    }

private:
    const Scene& s_;
    std::unique_ptr<fcl::CollisionObjectd> housing_, point_;
};

void BM_RepulsionField(benchmark::State& state) {
    Scene& s = scene();
    std::size_t i = 0;
    double sum = 0;
    for (auto _ : state) sum += fieldForce(s, s.poses[i++ % s.poses.size()]).force.norm();
    benchmark::DoNotOptimize(sum);
}

void BM_RepulsionExactFcl(benchmark::State& state) {
    Scene& s = scene();
    FclExact exact(s);
    std::size_t i = 0;
    double sum = 0;
    for (auto _ : state) sum += exact.force(s.poses[i++ % s.poses.size()]).force.norm();
    benchmark::DoNotOptimize(sum);
}

BENCHMARK(BM_RepulsionField)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_RepulsionExactFcl)->Unit(benchmark::kMicrosecond);

void reportError() {
    Scene& s = scene();
    FclExact exact(s);
    std::vector<double> rel;
    double worstAbs = 0, peak = 0;
    int withForce = 0;
    for (const auto& p : s.poses) {
        const sdk::Wrench a = fieldForce(s, p), b = exact.force(p);
        peak = std::max(peak, b.force.norm());
        worstAbs = std::max(worstAbs, (a.force - b.force).norm());
        if (b.force.norm() > 1e-9) {
            ++withForce;
            rel.push_back((a.force - b.force).norm() / b.force.norm());
        }
    }
    std::sort(rel.begin(), rel.end());
    std::printf("force error of the field against exact FCL distances over %zu poses (%d with force): "
                "median %.3g %%, max %.3g %% relative; max %.3g N absolute (peak force %.3g N); %zu samples\n",
                s.poses.size(), withForce, rel.empty() ? 0.0 : 100 * rel[rel.size() / 2], rel.empty() ? 0.0 : 100 * rel.back(),
                worstAbs, peak, s.field->sampleCount());
}

}  // namespace

int main(int argc, char** argv) {
    benchmark::Initialize(&argc, argv);
    benchmark::RunSpecifiedBenchmarks();
    reportError();
    return 0;
}
