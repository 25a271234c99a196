// Contacts that do not tunnel (issue 17): a cable under gravity resting for 10 s on a noisy
// triangle-soup floor — open, unwelded, every triangle with vertices of its own — never has a
// point of its axis below the floor, at any recorded step, and the path verifies.

#include "run_study.h"
#include "study/study_loader.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

namespace {

using namespace protoplan;

class SoupFloor : public testing_support::StudyTest {
protected:
    SoupFloor() : StudyTest("soup") {}

    // A 1.2 x 0.6 m heightfield of 2 cm cells, heights of +-4 mm of noise, written as a soup.
    static constexpr int nx = 60, ny = 30;
    static constexpr double cell = 0.02;
    std::vector<double> height = std::vector<double>((nx + 1) * (ny + 1));
    double h(int i, int j) const { return height[std::size_t(i * (ny + 1) + j)]; }
    // The floor's height at (x, y): the triangle of the cell that holds it (the split used below).
    double floorAt(double x, double y) const {
        const double u = (x + 0.6) / cell, v = (y + 0.3) / cell;
        const int i = std::clamp(int(std::floor(u)), 0, nx - 1), j = std::clamp(int(std::floor(v)), 0, ny - 1);
        const double fu = u - i, fv = v - j;
        if (fu >= fv) return h(i, j) + fu * (h(i + 1, j) - h(i, j)) + fv * (h(i + 1, j + 1) - h(i + 1, j));
        return h(i, j) + fv * (h(i, j + 1) - h(i, j)) + fu * (h(i + 1, j + 1) - h(i, j + 1));
    }

    void SetUp() override {
        StudyTest::SetUp();
        std::mt19937 rng(17);
        std::uniform_real_distribution<double> noise(-0.004, 0.004);
        for (auto& z : height) z = noise(rng);
        std::ofstream obj(dir_ / "floor.obj");
        int v = 0;
        auto p = [&](int i, int j) { return std::array<double, 3>{-0.6 + i * cell, -0.3 + j * cell, h(i, j)}; };
        auto tri = [&](std::array<double, 3> a, std::array<double, 3> b, std::array<double, 3> c) {
            for (const auto& q : {a, b, c}) obj << "v " << q[0] << " " << q[1] << " " << q[2] << "\n";
            obj << "f " << v + 1 << " " << v + 2 << " " << v + 3 << "\n";
            v += 3;
        };
        obj.precision(17);
        for (int i = 0; i < nx; ++i)
            for (int j = 0; j < ny; ++j) {
                tri(p(i, j), p(i + 1, j), p(i + 1, j + 1));  // the triangle with fu >= fv
                tri(p(i, j), p(i + 1, j + 1), p(i, j + 1));
            }
    }
};

TEST_F(SoupFloor, ACableRestingOnANoisySoupNeverSinksBelowIt) {
    const nlohmann::json study = {
        {"protoplan", 1},
        {"name", "soup floor"},
        {"scene",
         {{"obstacles", {{{"name", "floor"}, {"mesh", "floor.obj"}}}},
          {"robots",
           {{{"name", "cable"},
             {"cable", {{"length", 0.8}, {"segments", 60}, {"radius", 0.005}, {"mass", 0.08}, {"bend_limit_deg", 30}}},
             {"base", {{"position", {0.4, 0.0, 0.02}}}},
             {"goal", {{"position", {5.0, 0.0, 0.0}}, {"tolerance", 0.01}}}}}}}},
        {"components",
         {{"dynamics",
           {{"name", "articulated"}, {"gravity", {0, 0, -9.81}}, {"joint_damping", 0.0005}, {"link_drag", 2.0}, {"contact_skin", 0.002},
            {"contact_iterations", 20}, {"penalty_stiffness", 50}, {"penalty_damping", 0.2}, {"penalty_distance", 0.005}}},
          {"collision", "fcl"},
          {"solver", "gauss_seidel"}}},
        {"simulation", {{"time_step", 0.002}, {"max_steps", 5000}, {"record_every", 5}, {"stuck_time", 100}}},
        {"outputs", {{"clearance_every", 0}}}};
    std::ofstream(dir_ / "study.json") << study.dump(2);
    const auto s = app::loadStudy((dir_ / "study.json").string(), *registry_);
    ASSERT_TRUE(s.ok()) << s.diagnostics.format();
    const app::RunResult r = testing_support::runStudy(s, *registry_);
    EXPECT_EQ(r.steps, 5000) << r.reason;  // 10 s at rest: the step limit, not a divergence
    const auto& m = *s.model;
    double lowest = std::numeric_limits<double>::infinity();
    std::int64_t at = -1;
    for (const auto& st : r.trajectory.states)
        for (int b : m.robots[0].bodies) {
            const auto& body = m.bodies[std::size_t(b)];
            if (!(body.localBounds.max.x() > 0)) continue;  // a knuckle
            for (double t : {0.0, 0.5, 1.0}) {
                const sdk::Vec3 p = st.poses[std::size_t(b)].transformPoint(sdk::Vec3(t * body.localBounds.max.x(), 0, 0));
                const double above = p.z() - floorAt(p.x(), p.y());
                if (above < lowest) lowest = above, at = st.step;
            }
        }
    // The axis never goes below the floor; it rests about a radius above it.
    EXPECT_GT(lowest, 0) << "an axis point " << -lowest << " m below the floor at step " << at;
    ASSERT_TRUE(r.verification);
    EXPECT_TRUE(r.verification->valid()) << (r.verification->violations.empty() ? "" : r.verification->violations.front());
}

}  // namespace
