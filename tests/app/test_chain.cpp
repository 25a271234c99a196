// Chains in studies (SPEC §3): the "chain" robot type and the "articulated" dynamics. The links
// follow their joint coordinates exactly and stay joined, the provider integrates exactly as the
// core DCA does, contacts keep links out of an obstacle, joint limits hold under forcing,
// adaptive dynamics moves only its active joints, runs repeat bit for bit, and bad chain
// parameters are errors at their place.

#include "chain_model.h"
#include "dca.h"
#include "run_study.h"
#include "engine/components.h"
#include "study/study_loader.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

namespace {

using namespace protoplan;
namespace fs = std::filesystem;
namespace da = protoplan::plugins::dynamics_articulated;

constexpr double kLength = 0.05, kRadius = 0.005, kMass = 0.02;

class Chain : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        registry_ = new app::PluginRegistry;
        registry_->loadDirectories({PROTOPLAN_PLUGIN_DIR});
    }
    static void TearDownTestSuite() { delete registry_; }

    void SetUp() override {
        dir_ = fs::temp_directory_path() / ("protoplan_chain_" + std::to_string(::getpid()));
        fs::create_directories(dir_);
    }
    void TearDown() override { fs::remove_all(dir_); }

    // A chain of `links` along +x from the origin (or `base`), goal far away unless given.
    static nlohmann::json chain(int links, double bendLimitDeg = 0, const nlohmann::json& goal = {{"position", {50, 0, 0}}}) {
        return {{"name", "snake"},
                {"chain", {{"links", links}, {"link_length", kLength}, {"radius", kRadius}, {"link_mass", kMass},
                           {"bend_limit_deg", bendLimitDeg}}},
                {"goal", goal}};
    }

    app::LoadedStudy load(const nlohmann::json& robot, const nlohmann::json& dynamics,
                          const nlohmann::json& constraints = nlohmann::json::array(),
                          const nlohmann::json& obstacles = nlohmann::json::array(), std::int64_t maxSteps = 400,
                          double h = 1e-3) {
        nlohmann::json study = {
            {"protoplan", 1},
            {"name", "chain"},
            {"scene", {{"robots", {robot}}, {"obstacles", obstacles}}},
            {"constraints", constraints},
            {"components", {{"dynamics", dynamics}, {"collision", "fcl"}, {"solver", "gauss_seidel"}}},
            {"simulation", {{"time_step", h}, {"max_steps", maxSteps}, {"stuck_steps", 1000000}}}};
        const fs::path file = dir_ / "study.json";
        std::ofstream(file) << study.dump(2);
        return app::loadStudy(file.string(), *registry_);
    }

    static app::RunResult run(const sdk::SceneModel& model) { return testing_support::runStudy(model, *registry_); }

    // The chain model the compiler describes: link i at the tip of link i-1, hinges about
    // alternating z and y.
    static da::ChainModel reference(int links) {
        da::ChainModel m = da::makeCylinderChain(links, kLength, kRadius, kMass);
        return m;
    }

    static app::PluginRegistry* registry_;
    fs::path dir_;
};

app::PluginRegistry* Chain::registry_ = nullptr;

double poseDistance(const sdk::Pose& a, const Eigen::Isometry3d& b) {
    return (a.position - b.translation()).norm() + sdk::angleBetween(a.orientation, sdk::Quat(b.linear()));
}

TEST_F(Chain, LinksFollowTheirJointsAndTheProviderIntegratesLikeTheCore) {
    const int n = 12;
    auto s = load(chain(n), {{"name", "articulated"}, {"gravity", {0, 0, -9.81}}}, nlohmann::json::array(),
                  nlohmann::json::array(), 300);
    ASSERT_TRUE(s.ok()) << s.diagnostics.format();
    ASSERT_EQ(s.model->robots[0].type, "chain");
    ASSERT_EQ(s.model->bodies.size(), std::size_t(n));
    const auto r = run(*s.model);
    ASSERT_EQ(r.trajectory.states.size(), 301u);

    // The same chain stepped by the core: qd += h qdd, q += h qd (semi-implicit Euler).
    const da::ChainModel m = reference(n);
    da::Dca dca(m);
    Eigen::VectorXd q = Eigen::VectorXd::Zero(n), qd = q, tau = q, qdd;
    double worstPose = 0, worstJoint = 0, worstGap = 0;
    for (std::size_t k = 0; k < r.trajectory.states.size(); ++k) {
        const auto& st = r.trajectory.states[k];
        if (k > 0) {
            dca.forwardDynamics(q, qd, tau, {}, qdd);
            qd += 1e-3 * qdd;
            q += 1e-3 * qd;
        }
        const auto frames = da::forwardKinematics(m, q);
        for (int i = 0; i < n; ++i) {
            worstPose = std::max(worstPose, poseDistance(st.poses[i], frames[i]));
            worstJoint = std::max(worstJoint, std::abs(st.joints[i] - q[i]));
            // Joined: link i's tip is link i+1's origin.
            if (i + 1 < n)
                worstGap = std::max(worstGap, (st.poses[i].transformPoint({kLength, 0, 0}) - st.poses[i + 1].position).norm());
        }
    }
    // Same operations in the same order up to the pose conversion (quaternions, 1e-15 each).
    EXPECT_LT(worstPose, 1e-12);
    // Joint positions read back from poses: angle of a quaternion product, ~1e-15 rad per joint.
    EXPECT_LT(worstJoint, 1e-9);
    EXPECT_LT(worstGap, 1e-12);
    // It fell: the tip dropped under gravity.
    EXPECT_LT(r.trajectory.states.back().poses[n - 1].position.z(), -0.05);
}

TEST_F(Chain, ContactsKeepTheLinksOutOfTheFloor) {
    // A 20-link chain (its axis at z = 0) drops onto a box floor whose top is at z = -0.03; its
    // surface reaches the floor when the axis is one radius above the top.
    const int n = 20;
    const double top = -0.03;
    std::ofstream(dir_ / "floor.shape.json") << R"({"protoplan_shape": 1, "parts": [{"box": {"size": [2, 1, 0.1]}}]})";
    const nlohmann::json floor = {{"name", "floor"}, {"mesh", (dir_ / "floor.shape.json").string()},
                                  {"pose", {{"position", {0.5, 0, top - 0.05}}}}};
    auto s = load(chain(n), {{"name", "articulated"}, {"gravity", {0, 0, -9.81}}, {"joint_damping", 1e-4}},
                  nlohmann::json::array(), nlohmann::json::array({floor}), 1500);
    ASSERT_TRUE(s.ok()) << s.diagnostics.format();
    const auto r = run(*s.model);
    double lowest = 1e9, restingMax = -1e9;
    for (const auto& st : r.trajectory.states)
        for (int i = 0; i < n; ++i)
            for (double x : {0.0, kLength}) lowest = std::min(lowest, st.poses[i].transformPoint({x, 0, 0}).z());
    // Links from the fourth on reach the floor (the first hangs from the base at z = 0).
    for (int i = 3; i < n; ++i)
        restingMax = std::max(restingMax, r.trajectory.states.back().poses[i].transformPoint({kLength / 2, 0, 0}).z());
    // The mesh's lowest point is its axis minus the radius: never below the top (the contact
    // shell is 1.118 radii, so penetration of the mesh needs the shell 12 % of a radius deep).
    EXPECT_GE(lowest - kRadius, top - 1e-6) << "lowest axis point " << lowest;
    // It came to rest on the floor: those links within their shell (+1 mm) of the top.
    EXPECT_LE(restingMax, top + 1.2 * kRadius + 1e-3);
    EXPECT_GT(r.contactSteps, 0);
}

TEST_F(Chain, JointLimitsHoldWhileTheGoalPullsTheTipBehindTheBase) {
    // Reaching (-0.1, 0.1, 0) from a 10 x 5 cm chain along +x needs bends far beyond 15 degrees.
    const int n = 10;
    const double limit = 15 * M_PI / 180;
    auto s = load(chain(n, 15, {{"position", {-0.1, 0.1, 0}}}), {{"name", "articulated"}, {"joint_damping", 1e-4}},
                  nlohmann::json::array({{{"type", "goal_attraction"}, {"robot", "snake"}, {"stiffness", 40}, {"damping", 4},
                                          {"max_acceleration", 20}}}),
                  nlohmann::json::array(), 1500);
    ASSERT_TRUE(s.ok()) << s.diagnostics.format();
    const auto r = run(*s.model);
    EXPECT_EQ(r.status, "failed");  // out of reach
    double worst = 0;
    for (const auto& st : r.trajectory.states)
        for (double q : st.joints) worst = std::max(worst, std::abs(q));
    EXPECT_GT(worst, limit - 1e-6);  // pushed onto a limit ...
    EXPECT_LE(worst, limit + 1e-9);  // ... not past it (read back from poses: 1e-15 rad per joint)
    EXPECT_LE(r.maxJointLimitExcess, 1e-9);
}

TEST_F(Chain, AdaptiveDynamicsMovesOnlyItsActiveJoints) {
    const int n = 40, k = 6;
    auto s = load(chain(n), {{"name", "articulated"}, {"gravity", {0, -6, -8}}, {"adaptive", "count"}, {"active_joints", k}},
                  nlohmann::json::array(), nlohmann::json::array(), 200);
    ASSERT_TRUE(s.ok()) << s.diagnostics.format();
    const auto r = run(*s.model);
    const auto& states = r.trajectory.states;
    ASSERT_EQ(states.size(), 201u);
    int most = 0;
    for (std::size_t t = 1; t < states.size(); ++t) {
        int moved = 0;
        for (int i = 0; i < n; ++i)
            if (std::abs(states[t].joints[i] - states[t - 1].joints[i]) > 1e-10) ++moved;
        most = std::max(most, moved);
    }
    // No step moves more than its k joints (gravity is oblique, so every joint is driven).
    EXPECT_LE(most, k);
    EXPECT_GE(most, k - 1);
    // With every joint active it is the full chain: many more joints move (those near the tip
    // fall with the links around them at first, their bending grows as t^3).
    auto full = load(chain(n), {{"name", "articulated"}, {"gravity", {0, -6, -8}}, {"adaptive", "count"}, {"active_joints", n}},
                     nlohmann::json::array(), nlohmann::json::array(), 20);
    ASSERT_TRUE(full.ok());
    const auto rf = run(*full.model);
    int moved = 0;
    for (int i = 0; i < n; ++i)
        if (std::abs(rf.trajectory.states.back().joints[i]) > 1e-10) ++moved;
    EXPECT_GT(moved, 3 * k);
}

TEST_F(Chain, TheSameStudyGivesTheSameTrajectoryBitForBit) {
    const nlohmann::json wall = {{"name", "wall"}, {"mesh", (dir_ / "wall.shape.json").string()},
                                 {"pose", {{"position", {0.15, 0, 0}}, {"rpy_deg", {0, 90, 0}}}}};
    std::ofstream(dir_ / "wall.shape.json")
        << R"({"protoplan_shape": 1, "parts": [{"plate_with_hole": {"size": [0.5, 0.5], "thickness": 0.01,
              "hole_radius": 0.03, "hole_center": [0, 0.05], "segments": 16}}]})";
    auto make = [&] {
        nlohmann::json robot = chain(16, 40, {{"position", {0.3, 0.05, 0}}, {"tolerance", 0.02}});
        robot["chain"]["insertion"] = 0.5;  // fed in from behind the wall
        robot["base"] = {{"position", {-0.8, 0, 0}}};
        return load(robot,
                    {{"name", "articulated"}, {"adaptive", "threshold"}, {"epsilon", 1e-3}, {"joint_damping", 1e-4}},
                    nlohmann::json::array({{{"type", "goal_attraction"}, {"robot", "snake"}, {"stiffness", 10}, {"damping", 4},
                                            {"max_acceleration", 2}},
                                           {{"type", "torsion_springs"}, {"robot", "snake"}, {"stiffness", 0.001}}}),
                    nlohmann::json::array({wall}), 800);
    };
    auto a = make(), b = make();
    ASSERT_TRUE(a.ok()) << a.diagnostics.format();
    const auto ra = run(*a.model), rb = run(*b.model);
    ASSERT_EQ(ra.trajectory.states.size(), rb.trajectory.states.size());
    for (std::size_t t = 0; t < ra.trajectory.states.size(); ++t)
        for (std::size_t i = 0; i < ra.trajectory.states[t].poses.size(); ++i) {
            ASSERT_EQ(ra.trajectory.states[t].poses[i].position, rb.trajectory.states[t].poses[i].position) << t;
            ASSERT_EQ(ra.trajectory.states[t].poses[i].orientation.coeffs(), rb.trajectory.states[t].poses[i].orientation.coeffs());
        }
}

TEST_F(Chain, BadChainParametersAreErrorsAtTheirPlace) {
    auto s = load({{"name", "snake"}, {"chain", {{"links", 0}, {"link_length", 0.05}, {"radius", 0.01}}}, {"goal", {{"position", {1, 0, 0}}}}},
                  {{"name", "articulated"}});
    ASSERT_FALSE(s.ok());
    EXPECT_NE(s.diagnostics.format().find("/scene/robots/0/chain/links"), std::string::npos) << s.diagnostics.format();
    auto t = load({{"name", "snake"}, {"chain", {{"links", 3}, {"radius", 0.01}}}, {"goal", {{"position", {1, 0, 0}}}}},
                  {{"name", "articulated"}});
    ASSERT_FALSE(t.ok());
    EXPECT_NE(t.diagnostics.format().find("link_length"), std::string::npos) << t.diagnostics.format();
    // A chain needs the articulated dynamics; the rigid one says what it simulates.
    auto u = load(chain(3), {{"name", "rigid"}});
    ASSERT_FALSE(u.ok());
    EXPECT_NE(u.diagnostics.format().find("does not simulate robots of type \"chain\""), std::string::npos)
        << u.diagnostics.format();
    // Count mode without a count: an error at the dynamics' parameter.
    auto v = load(chain(3), {{"name", "articulated"}, {"adaptive", "count"}});
    ASSERT_TRUE(v.ok()) << v.diagnostics.format();
    sdk::Diagnostics diag;
    EXPECT_FALSE(app::createComponents(*v.model, *registry_, diag));
    EXPECT_NE(diag.format().find("/components/dynamics/active_joints"), std::string::npos) << diag.format();
}

}  // namespace
