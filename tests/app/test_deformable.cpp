// Deformable robots in studies (SPEC §4) and backtracking: a soft ball squeezed through a hole
// smaller than itself in a plate, run by the host as `protoplan run` does; the trajectory keeps
// its deformed vertices, `verify` checks them (and catches a vertex moved into the plate or an
// edge strained beyond the material limit), the plugins' timings and step values reach the
// metrics, option errors point into the study; a stuck robot backtracks to its last valid
// milestone with a new guiding path, as many times as the study allows.

#include "run_study.h"
#include "engine/components.h"
#include "report/trajectory.h"
#include "study/study_loader.h"
#include "verify/verifier.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

namespace {

using namespace protoplan;
namespace fs = std::filesystem;

class Deformable : public testing_support::StudyTest {
protected:
    Deformable() : StudyTest("deformable") {}

    void SetUp() override {
        StudyTest::SetUp();
        std::ofstream(dir_ / "ball.shape.json") << R"({"protoplan_shape": 1, "parts": [{"sphere": {"radius": 0.05, "subdivisions": 2}}]})";
        // A 20 x 20 cm plate, 2 cm thick, facing x, with an 8 cm hole: smaller than the 10 cm ball.
        std::ofstream(dir_ / "plate.shape.json")
            << R"({"protoplan_shape": 1, "parts": [{"plate_with_hole": {"size": [0.2, 0.2], "thickness": 0.02,)"
               R"( "hole_radius": 0.04, "segments": 64}, "position": [0.15, 0, 0], "rpy_deg": [0, 90, 0]}]})";
    }

    static nlohmann::json ballStudy(const nlohmann::json& options = {{"stiffness", 3}, {"bending_stiffness", 0.3}}) {
        return {
            {"protoplan", 1},
            {"name", "ball through a hole"},
            {"scene",
             {{"obstacles", {{{"name", "plate"}, {"mesh", "plate.shape.json"}}}},
              {"robots",
               {{{"name", "ball"},
                 {"type", "deformable"},
                 {"mesh", "ball.shape.json"},
                 {"mass", 0.1},
                 {"inertia", {1e-4, 1e-4, 1e-4}},
                 {"options", options},
                 {"goal", {{"position", {0.3, 0, 0}}, {"tolerance", 0.01}}}}}}}},
            {"constraints",
             {{{"type", "goal_attraction"}, {"robot", "ball"}, {"stiffness", 400}, {"damping", 40}, {"max_acceleration", 40}},
              {{"type", "material_limits"}, {"robot", "ball"}, {"stress_limit", 0.8}},
              {{"type", "volume_preservation"}, {"robot", "ball"}, {"tolerance", 0.05}},
              {{"type", "deformable_non_penetration"}, {"robot", "ball"}, {"contact_margin", 5e-4}}}},
            {"components",
             {{"dynamics", {{"name", "mass_spring"}, {"linear_damping", 2}}}, {"collision", "fcl"}, {"solver", "gauss_seidel"}}},
            {"simulation", {{"time_step", 1e-3}, {"max_steps", 4000}}}};
    }

    app::LoadedStudy load(const nlohmann::json& study) {
        const fs::path file = dir_ / "study.json";
        std::ofstream(file) << study.dump(2);
        return app::loadStudy(file.string(), *registry_);
    }

};

std::unique_ptr<sdk::CollisionWorld> world(const sdk::SceneModel& model, const app::PluginRegistry& registry) {
    sdk::Diagnostics diag;
    const auto* provider = registry.get<sdk::CollisionProvider>(sdk::ProviderKind::Collision, model.collision.name);
    return provider ? provider->createWorld(model, model.collision.params, diag) : nullptr;
}

TEST_F(Deformable, SoftBallSqueezesThroughAHoleAndTheTrajectoryVerifies) {
    auto s = load(ballStudy());
    ASSERT_TRUE(s.ok()) << s.diagnostics.format();
    const sdk::SceneModel& m = *s.model;
    const auto r = testing_support::runStudy(m, *registry_);
    ASSERT_EQ(r.status, "reached_goal") << r.reason;

    // Every state carries the deformed mesh: 162 vertices, world coordinates, centred on the pose.
    const int ball = m.findBody("ball");
    ASSERT_EQ(r.trajectory.deformable, std::vector<std::string>{"ball"});
    const std::size_t n = m.bodies[ball].mesh->vertices.size();
    ASSERT_EQ(n, 162u);
    // At rest every vertex is R = 5 cm from the centre; to pass the 4 cm radius hole some are
    // pushed in by more than a centimetre; the vertices inside the plate's slab stay within the hole.
    double innermost = 1, slabWorst = 0;
    for (const auto& st : r.trajectory.states) {
        ASSERT_EQ(st.vertices.size(), 1u);
        ASSERT_EQ(st.vertices[0].size(), n);
        const sdk::Vec3 c = st.poses[ball].position;
        for (const auto& v : st.vertices[0]) {
            if (st.step == 0) {
                EXPECT_NEAR((v - c).norm(), 0.05, 1e-9);
            }
            innermost = std::min(innermost, (v - c).norm());
            if (std::abs(v.x() - 0.15) < 0.01) slabWorst = std::max(slabWorst, std::hypot(v.y(), v.z()));
        }
    }
    EXPECT_LT(innermost, 0.04);
    EXPECT_GT(slabWorst, 0.03);   // vertices were in the hole...
    EXPECT_LE(slabWorst, 0.04);   // ...and never in the plate around it
    EXPECT_GT(r.trajectory.states.back().poses[ball].position.x(), 0.29);

    // The same vertices come back from trajectory.json.
    const fs::path file = dir_ / "trajectory.json";
    std::ofstream(file) << app::trajectoryJson(r.trajectory);
    sdk::Diagnostics diag;
    const auto back = app::readTrajectory(file.string(), diag);
    ASSERT_TRUE(back) << diag.format();
    ASSERT_EQ(back->deformable, r.trajectory.deformable);
    EXPECT_EQ(back->states.back().vertices, r.trajectory.states.back().vertices);

    // Hard constraints held at every step (the plugins' own figures) ...
    ASSERT_TRUE(r.stepValueMax.count("max_strain.ball"));
    EXPECT_LE(r.stepValueMax.at("max_strain.ball"), 0.8 + 1e-6);
    EXPECT_GT(r.stepValueMax.at("max_strain.ball"), 0.05);
    EXPECT_LE(std::abs(r.stepValueMax.at("volume_change.ball")), 0.05 + 1e-6);
    EXPECT_GT(r.stepValueMax.at("elastic_energy.ball"), 0.0);
    ASSERT_EQ(r.series.extra.size(), 4u);
    EXPECT_EQ(r.series.extra[0].values.size(), std::size_t(r.steps));
    EXPECT_TRUE(r.subphaseSeconds.count("deformable_non_penetration(ball).detection"));
    EXPECT_TRUE(r.subphaseSeconds.count("dynamics mass_spring.integration"));

    // ... and independently: no collision at any state or between states, every edge within the limit.
    auto w = world(m, *registry_);
    ASSERT_TRUE(w);
    const auto rep = app::verifyTrajectory(m, r.trajectory, *w, {});
    ASSERT_TRUE(rep.errors.empty()) << rep.errors.front();
    EXPECT_TRUE(rep.violations.empty()) << rep.violations.size() << " violations, first: " << rep.violations.front();
    EXPECT_EQ(rep.edgesChecked, 480u);
    EXPECT_LE(rep.worstStrainRatio, 1.0 + 1e-6);
}

TEST_F(Deformable, VerifyChecksTheDeformedVerticesAndTheMaterialLimit) {
    auto s = load(ballStudy());
    ASSERT_TRUE(s.ok()) << s.diagnostics.format();
    const sdk::SceneModel& m = *s.model;
    const auto r = testing_support::runStudy(m, *registry_, {std::nullopt, std::int64_t(50), nullptr, 0});
    ASSERT_EQ(r.trajectory.states.size(), 51u);
    auto w = world(m, *registry_);
    ASSERT_TRUE(w);
    ASSERT_TRUE(app::verifyTrajectory(m, r.trajectory, *w, {}).violations.empty());

    // One vertex moved into the plate (the pose says nothing about it): a collision.
    app::Trajectory bad = r.trajectory;
    bad.states.back().vertices[0][0] = sdk::Vec3(0.15, 0.07, 0.0);
    auto rep = app::verifyTrajectory(m, bad, *w, {});
    ASSERT_FALSE(rep.violations.empty());
    EXPECT_NE(rep.violations.front().find("\"ball\" with \"plate\" collide"), std::string::npos) << rep.violations.front();

    // The ball blown up by 2x about its centre, far from the plate: every edge strained by 1 > 0.8.
    bad = r.trajectory;
    const int ball = m.findBody("ball");
    for (auto& v : bad.states.back().vertices[0]) {
        const sdk::Vec3 c = bad.states.back().poses[ball].position;
        v = c + 2.0 * (v - c);
    }
    rep = app::verifyTrajectory(m, bad, *w, {});
    ASSERT_FALSE(rep.violations.empty());
    EXPECT_NE(rep.violations.back().find("beyond its material limit 0.8"), std::string::npos) << rep.violations.back();
    EXPECT_NEAR(rep.worstStrainRatio, 1.0 / 0.8, 1e-6);
}

TEST_F(Deformable, OptionErrorsPointIntoTheStudy) {
    auto s = load(ballStudy({{"stiffness", 3}, {"stifness", 4}}));
    ASSERT_TRUE(s.ok()) << s.diagnostics.format();  // options are the dynamics' to check
    sdk::Diagnostics diag;
    EXPECT_FALSE(app::createComponents(*s.model, *registry_, diag));
    bool found = false;
    for (const auto& d : diag.items()) found = found || d.pointer.rfind("/scene/robots/0/options", 0) == 0;
    EXPECT_TRUE(found) << diag.format();

    nlohmann::json rigid = ballStudy();
    rigid["scene"]["robots"][0]["type"] = "rigid";
    auto r = load(rigid);
    EXPECT_FALSE(r.ok());
    EXPECT_NE(r.diagnostics.format().find("/scene/robots/0/options"), std::string::npos) << r.diagnostics.format();
}

// A box pulled through a waypoint towards a goal behind a wall it cannot pass: stuck at the wall.
nlohmann::json stuckBox(int backtracks) {
    return {{"protoplan", 1},
            {"name", "stuck"},
            {"scene",
             {{"obstacles", {{{"name", "wall"}, {"mesh", "wall.shape.json"}, {"pose", {{"position", {0.5, 0, 0}}}}}}},
              {"robots",
               {{{"name", "box"},
                 {"mesh", "box.shape.json"},
                 {"waypoints", {{0.2, 0, 0}}},
                 {"goal", {{"position", {0.8, 0, 0}}, {"tolerance", 0.005}}}}}}}},
            {"constraints",
             {{{"type", "non_penetration"}},
              {{"type", "goal_attraction"}, {"robot", "box"}, {"stiffness", 20}, {"damping", 8}, {"max_acceleration", 1}}}},
            {"components", {{"dynamics", "rigid"}, {"collision", "fcl"}, {"solver", "gauss_seidel"}, {"sampler", "waypoints"}}},
            {"simulation",
             {{"time_step", 0.002}, {"max_steps", 20000}, {"stuck_steps", 300}, {"milestone_tolerance", 0.01},
              {"max_backtracks", backtracks}}}};
}

TEST_F(Deformable, StuckRobotBacktracksToItsLastValidMilestone) {
    std::ofstream(dir_ / "wall.shape.json") << R"({"protoplan_shape": 1, "parts": [{"box": {"size": [0.02, 0.4, 0.4]}}]})";
    std::ofstream(dir_ / "box.shape.json") << R"({"protoplan_shape": 1, "parts": [{"box": {"size": [0.04, 0.04, 0.04]}}]})";
    for (int backtracks : {0, 2}) {
        nlohmann::json study = stuckBox(backtracks);
        auto s = load(study);
        ASSERT_TRUE(s.ok()) << s.diagnostics.format();
        EXPECT_EQ(s.engine.maxBacktracks, backtracks);
        app::RunOptions o;
        o.maxBacktracks = s.engine.maxBacktracks;
        const auto r = testing_support::runStudy(*s.model, *registry_, o);
        EXPECT_EQ(r.status, "failed");
        EXPECT_NE(r.reason.find("stuck"), std::string::npos) << r.reason;
        ASSERT_EQ(r.backtracks.size(), std::size_t(backtracks));
        if (backtracks == 0) continue;
        const int box = s.model->findBody("box");
        // Each new path starts at the last valid milestone (the waypoint the box passed) and ends
        // at the goal; after the first the box went back towards it, away from the wall.
        for (const auto& b : r.backtracks) {
            ASSERT_GE(b.path.size(), 2u);
            EXPECT_LT((b.path.front() - sdk::Vec3(0.2, 0, 0)).norm(), 1e-12);
            EXPECT_LT((b.path.back() - sdk::Vec3(0.8, 0, 0)).norm(), 1e-12);
            EXPECT_NE(b.reason.find("stuck"), std::string::npos);
        }
        EXPECT_LT(r.backtracks[0].step, r.backtracks[1].step);
        double xAtFirst = 0, xMinAfter = 1;
        for (const auto& st : r.trajectory.states) {
            if (st.step == r.backtracks[0].step) xAtFirst = st.poses[box].position.x();
            if (st.step > r.backtracks[0].step && st.step < r.backtracks[1].step)
                xMinAfter = std::min(xMinAfter, st.poses[box].position.x());
        }
        EXPECT_GT(xAtFirst, 0.45);            // at the wall when it gave up
        EXPECT_LT(xMinAfter, xAtFirst - 0.1);  // then backed up towards the waypoint
    }
}

}  // namespace
