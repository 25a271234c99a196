// OMPL's RRTConnect on scenes/nut_unscrewing's pair (issue 17): the same meshes (the procedural
// importer reads the scene's shape files), FCL as the validity checker, the nut's pose in SE(3)
// from its start on the bolt to its goal 25 mm up. A path OMPL returns is then checked as
// `protoplan verify` checks ours: interpolated so that no vertex moves more than the study's
// resolution (the smallest clearance at the start, 0.1 mm play: about 4.6e-5 m along the
// flanks), each sample an FCL collision test; "time to a verified path" includes that check.
//
//   bench_nut_ompl [SECONDS_PER_TRY] [TRIES]     (default 60 s, 5 seeds)
//
// Prints one line per try and the median. OMPL's seed is 1; the tries draw one stream after another. Built only where Debian's libompl-dev is installed.

#include "procedural_importer.h"

#include <fcl/fcl.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/spaces/SE3StateSpace.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

namespace {

using namespace protoplan;
namespace ob = ompl::base;
namespace og = ompl::geometric;
using Bvh = fcl::BVHModel<fcl::OBBRSSd>;

sdk::Mesh load(const std::string& file) {
    sdk::ImportRequest req;
    req.file = std::string(PROTOPLAN_SOURCE_DIR) + "/scenes/nut_unscrewing/meshes/" + file;
    const auto r = plugins::importer_procedural::ProceduralImporter().import(req);
    if (r.status != sdk::ImportStatus::Loaded || r.scene.bodies.empty()) {
        std::fprintf(stderr, "%s: %s\n", file.c_str(), r.diagnostics.format().c_str());
        std::exit(2);
    }
    return r.scene.bodies.front().mesh;
}

std::shared_ptr<Bvh> bvh(const sdk::Mesh& m) {
    auto model = std::make_shared<Bvh>();
    model->beginModel();
    for (const auto& t : m.triangles) model->addTriangle(m.vertices[t[0]], m.vertices[t[1]], m.vertices[t[2]]);
    model->endModel();
    return model;
}

struct Pair {
    std::shared_ptr<Bvh> boltModel, nutModel;
    double nutReach = 0;  // largest vertex distance from the nut's origin, m
    bool free(const Eigen::Vector3d& p, const Eigen::Quaterniond& q) const {
        fcl::CollisionObjectd bolt(boltModel), nut(nutModel);
        nut.setTransform(q.toRotationMatrix(), p);
        nut.computeAABB();
        bolt.computeAABB();
        fcl::CollisionRequestd req(1, false);
        fcl::CollisionResultd res;
        fcl::collide(&nut, &bolt, req, res);
        return !res.isCollision();
    }
};

Eigen::Vector3d position(const ob::State* s) {
    const auto* se3 = s->as<ob::SE3StateSpace::StateType>();
    return {se3->getX(), se3->getY(), se3->getZ()};
}
Eigen::Quaterniond orientation(const ob::State* s) {
    const auto& r = s->as<ob::SE3StateSpace::StateType>()->rotation();
    return Eigen::Quaterniond(r.w, r.x, r.y, r.z).normalized();
}

// The path at `resolution` of vertex motion: every sample free (as `verify` checks).
bool verified(const Pair& pair, const og::PathGeometric& path, double resolution, std::size_t& checks) {
    for (std::size_t i = 0; i + 1 < path.getStateCount(); ++i) {
        const Eigen::Vector3d p0 = position(path.getState(i)), p1 = position(path.getState(i + 1));
        const Eigen::Quaterniond q0 = orientation(path.getState(i)), q1 = orientation(path.getState(i + 1));
        const double motion = (p1 - p0).norm() + q0.angularDistance(q1) * pair.nutReach;
        const int n = std::max(1, int(std::ceil(motion / resolution)));
        for (int j = 0; j <= n; ++j) {
            const double u = double(j) / n;
            ++checks;
            if (!pair.free(p0 + u * (p1 - p0), q0.slerp(u, q1))) return false;
        }
    }
    return true;
}

}  // namespace

int main(int argc, char** argv) {
    const double budget = argc > 1 ? std::atof(argv[1]) : 60.0;
    const int tries = argc > 2 ? std::atoi(argv[2]) : 5;
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    const sdk::Mesh bolt = load("bolt.shape.json"), nut = load("nut.shape.json");
    Pair pair{bvh(bolt), bvh(nut)};
    for (const auto& v : nut.vertices) pair.nutReach = std::max(pair.nutReach, v.norm());
    // The study's start and goal (scenes/nut_unscrewing/study.json), and verify's resolution for
    // it: the smallest start clearance (printed by `protoplan verify` on that study).
    const Eigen::Vector3d start(0, 0, 0.00875), goal(0, 0, 0.025);
    const double resolution = argc > 3 ? std::atof(argv[3]) : 4.6e-5;
    if (!pair.free(start, Eigen::Quaterniond::Identity())) {
        std::fprintf(stderr, "the start is in collision\n");
        return 2;
    }

    std::vector<double> verifiedTimes;
    int found = 0, valid = 0;
    ompl::RNG::setSeed(1);  // once, before any sampler exists: the tries' streams follow from it
    for (int t = 0; t < tries; ++t) {
        auto space = std::make_shared<ob::SE3StateSpace>();
        ob::RealVectorBounds bounds(3);
        bounds.setLow(0, -0.005), bounds.setHigh(0, 0.005);
        bounds.setLow(1, -0.005), bounds.setHigh(1, 0.005);
        bounds.setLow(2, 0.0), bounds.setHigh(2, 0.03);
        space->setBounds(bounds);
        og::SimpleSetup ss(space);
        ss.setStateValidityChecker([&](const ob::State* s) { return pair.free(position(s), orientation(s)); });
        // OMPL's discrete motion check at about the same vertex motion as verify's: SE(3)
        // distance is metres + radians, so a fraction of the space's extent (~0.034 + pi).
        ss.getSpaceInformation()->setStateValidityCheckingResolution(resolution / space->getMaximumExtent());
        ob::ScopedState<ob::SE3StateSpace> a(space), b(space);
        a->setXYZ(start.x(), start.y(), start.z());
        a->rotation().setIdentity();
        b->setXYZ(goal.x(), goal.y(), goal.z());
        b->rotation().setIdentity();
        ss.setStartAndGoalStates(a, b);
        ss.setPlanner(std::make_shared<og::RRTConnect>(ss.getSpaceInformation()));
        const auto t0 = std::chrono::steady_clock::now();
        const ob::PlannerStatus status = ss.solve(budget);
        const bool exact = status == ob::PlannerStatus::EXACT_SOLUTION;
        std::size_t checks = 0;
        bool ok = false;
        if (exact) {
            ++found;
            ok = verified(pair, ss.getSolutionPath(), resolution, checks);
            valid += ok;
        }
        const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        if (ok) verifiedTimes.push_back(seconds);
        std::printf("try %d: %s in %.2f s%s\n", t + 1,
                    exact ? "path found" : "no path", seconds,
                    exact ? (ok ? ", verified" : ", rejected at verify's resolution") : "");
    }
    std::printf("RRTConnect, %.0f s per try: %d of %d found a path, %d verified", budget, found, tries, valid);
    if (!verifiedTimes.empty()) {
        std::sort(verifiedTimes.begin(), verifiedTimes.end());
        std::printf("; median time to a verified path %.2f s", verifiedTimes[verifiedTimes.size() / 2]);
    }
    std::printf("\n");
    return 0;
}
