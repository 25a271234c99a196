// Chains in studies (SPEC §3): the "chain" robot type and the "articulated" dynamics. The links
// follow their joint coordinates exactly and stay joined, the provider integrates exactly as the
// core DCA does, contacts keep links out of an obstacle, joint limits hold under forcing,
// adaptive dynamics moves only its active joints, runs repeat bit for bit, and bad chain
// parameters are errors at their place. A free-base chain (its head a free body) keeps its
// momentum under internal torques, falls freely and lands without penetrating, and verifies.

#include "chain_model.h"
#include "dca.h"
#include "run_study.h"
#include "engine/components.h"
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
namespace da = protoplan::plugins::dynamics_articulated;

constexpr double kLength = 0.05, kRadius = 0.005, kMass = 0.02;

class Chain : public testing_support::StudyTest {
protected:
    Chain() : StudyTest("chain") {}

    // A chain of `links` along +x from the origin (or `base`). Unless given, the goal is straight
    // above the base at half the chain's reach: within reach (validate and run refuse a goal out
    // of reach of a fixed base), never reached by a chain that falls or is pushed sideways.
    static nlohmann::json chain(int links, double bendLimitDeg = 0, nlohmann::json goal = nullptr) {
        if (goal.is_null()) goal = {{"position", {0, 0, 0.5 * links * kLength}}};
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
    void expectMomentumKept(const nlohmann::json& dynamics);

    // The chain model the compiler describes: link i at the tip of link i-1, hinges about
    // alternating z and y.
    static da::ChainModel reference(int links) {
        da::ChainModel m = da::makeCylinderChain(links, kLength, kRadius, kMass);
        return m;
    }

};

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

// The provider's `metrics` `forces` (Redon's quadratic forms in the handle forces) with the exact
// `changed` refresh selects what the full pass selects, so the run is the same (its metrics
// equal the full pass's to ~1e-12, far from the gaps between the joints' ranks here); `rigid`
// still moves only its k joints and keeps the chain joined.
TEST_F(Chain, AdaptiveMetricsFromTheHandleForcesSelectAsTheFullPass) {
    const int n = 40, k = 6;
    auto make = [&](const std::string& metrics, const std::string& refresh) {
        return load(chain(n), {{"name", "articulated"}, {"gravity", {0, -6, -8}}, {"adaptive", "count"}, {"active_joints", k},
                               {"joint_damping", 1e-4}, {"metrics", metrics}, {"metric_refresh", refresh}},
                    nlohmann::json::array(), nlohmann::json::array(), 200);
    };
    auto full = make("full_pass", "changed"), forces = make("forces", "changed"), rigid = make("forces", "rigid");
    ASSERT_TRUE(full.ok() && forces.ok() && rigid.ok()) << full.diagnostics.format() << forces.diagnostics.format();
    const auto rf = run(*full.model), rc = run(*forces.model), rr = run(*rigid.model);
    ASSERT_EQ(rf.trajectory.states.size(), rc.trajectory.states.size());
    double worst = 0;
    for (std::size_t t = 0; t < rf.trajectory.states.size(); ++t)
        for (int i = 0; i < n; ++i)
            worst = std::max(worst, std::abs(rf.trajectory.states[t].joints[i] - rc.trajectory.states[t].joints[i]));
    EXPECT_LT(worst, 1e-9);  // the same selections: the same run (joints read back from poses)
    int most = 0;
    double gap = 0;
    const auto& st = rr.trajectory.states;
    for (std::size_t t = 1; t < st.size(); ++t) {
        int moved = 0;
        for (int i = 0; i < n; ++i) moved += std::abs(st[t].joints[i] - st[t - 1].joints[i]) > 1e-10;
        most = std::max(most, moved);
        for (int i = 0; i + 1 < n; ++i) gap = std::max(gap, (st[t].poses[i].transformPoint({kLength, 0, 0}) - st[t].poses[i + 1].position).norm());
    }
    EXPECT_LE(most, k);
    EXPECT_GE(most, k - 1);
    EXPECT_LT(gap, 1e-12);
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

// Mass-weighted centre of mass of a robot's links in a recorded state.
sdk::Vec3 centreOfMass(const sdk::SceneModel& m, const app::TrajectoryState& st, double* total = nullptr) {
    sdk::Vec3 c = sdk::Vec3::Zero();
    double mass = 0;
    for (int b : m.robots[0].bodies) {
        c += m.bodies[b].mass * st.poses[b].transformPoint(m.bodies[b].centerOfMass);
        mass += m.bodies[b].mass;
    }
    if (total) *total = mass;
    return c / mass;
}

nlohmann::json freeChain(int links) {
    nlohmann::json robot = {{"name", "snake"},
                            {"chain", {{"links", links}, {"link_length", kLength}, {"radius", kRadius}, {"link_mass", kMass},
                                       {"free_base", true}}},
                            {"goal", {{"position", {50, 0, 0}}}}};
    return robot;
}

// Torsion springs towards 0.5 rad bend every joint of a straight, resting chain in zero
// gravity: only internal torque pairs act (no external force), so the total linear momentum
// stays 0 and the centre of mass stays where it was. A head that did not take the joints'
// reactions (a fixed base) would let the centre of mass swing by centimetres. `dynamics`: the
// articulated provider's parameters (full DCA, or adaptive: joints locked by internal impulses,
// which keep the momentum too).
void Chain::expectMomentumKept(const nlohmann::json& dynamics) {
    const int n = 8, steps = 400;
    const double h = 1e-3;
    auto s = load(freeChain(n), dynamics,
                  nlohmann::json::array({{{"type", "torsion_springs"}, {"robot", "snake"}, {"stiffness", 5e-4},
                                          {"damping", 0.0}, {"rest", {0.5}}}}),
                  nlohmann::json::array(), steps, h);
    ASSERT_TRUE(s.ok()) << s.diagnostics.format();
    const sdk::SceneModel& m = *s.model;
    ASSERT_EQ(m.robots[0].bodies.size(), std::size_t(n));
    ASSERT_EQ(m.robots[0].joints.size(), std::size_t(n - 1));
    const auto r = run(m);
    const auto& st = r.trajectory.states;
    ASSERT_EQ(st.size(), std::size_t(steps + 1));
    // Semi-implicit Euler with exact accelerations (momentum rate 0) moves the joints and the
    // head by h u_{k+1}, but the links' centres of mass X_i are nonlinear in them:
    //   X_i(k+1) - X_i(k) = h J_i u_{k+1} + (h^2/2) c_i + O(h^3),
    // c_i the velocity-product (centripetal) acceleration of link i, at most about its whole
    // acceleration: h^2 |c_i| <~ 2 |X_i(k+1) - 2 X_i(k) + X_i(k-1)| =: 2 |D2_i|. So per step the
    // centre of mass moves h P/M plus at most sum m_i |D2_i| / M (P starts at 0: bound boundX,
    // summed over the steps). The true momentum J(x) u changes per step by the O(h^2) terms of
    // J(x_{k+1}) - J(x_k) along u (the links' jerk: h^2 |d^3 X_i/dt^3| ~ |D3_i| / h, D3 the third
    // difference; factor 1 for the 1/2 of the Taylor term plus the joint accelerations' share),
    // summed over the steps; the momentum read from the recorded positions, M (C_{k+1} - C_k)/h,
    // adds the current chord term (h/2) sum m_i |c_i| <= sum m_i |D2_i| / h. Round-off:
    // positions ~0.4 m, eps 2e-16, / h: 1e-12.
    double M = 0;
    const sdk::Vec3 c0 = centreOfMass(m, st[0], &M);
    auto com = [&](int b, std::size_t k) { return st[k].poses[b].transformPoint(m.bodies[b].centerOfMass); };
    double boundX = 0, driftP = 0, worstX = 0, worstP = 0, bend = 0;
    for (std::size_t k = 1; k + 1 < st.size(); ++k) {
        double chord = 0;
        for (int b : m.robots[0].bodies) {
            const double d2 = (com(b, k + 1) - 2 * com(b, k) + com(b, k - 1)).norm();
            boundX += 2 * m.bodies[b].mass / M * d2;
            chord += m.bodies[b].mass * d2 / h;
            if (k >= 2)
                driftP += m.bodies[b].mass / h * (com(b, k + 1) - 3 * com(b, k) + 3 * com(b, k - 1) - com(b, k - 2)).norm();
        }
        const double dx = (centreOfMass(m, st[k + 1]) - c0).norm();
        const double p = M * (centreOfMass(m, st[k + 1]) - centreOfMass(m, st[k])).norm() / h;
        EXPECT_LE(dx, boundX + 1e-12) << "step " << k;
        EXPECT_LE(p, driftP + chord + 1e-12) << "step " << k;
        worstX = std::max(worstX, dx);
        worstP = std::max(worstP, p);
        for (double q : st[k + 1].joints) bend = std::max(bend, std::abs(q));
    }
    // It moved a lot (not a vacuous bound): joints beyond 0.3 rad, the links' centres by
    // centimetres, while the bound on the centre of mass stays millimetres.
    EXPECT_GT(bend, 0.3);
    double swing = 0;
    for (int b : m.robots[0].bodies) swing = std::max(swing, (com(b, st.size() - 1) - com(b, 0)).norm());
    EXPECT_GT(swing, 5e-3);
    EXPECT_LT(boundX, 0.1 * swing) << "worst " << worstX;
    // The momentum scale it is judged against: the links' own, M * (swing / run time).
    EXPECT_LT(worstP, 0.02 * M * swing / (steps * h)) << "bound " << driftP;
}

TEST_F(Chain, AFreeBaseChainKeepsItsMomentumUnderInternalTorques) { expectMomentumKept({{"name", "articulated"}}); }

TEST_F(Chain, AFreeBaseChainKeepsItsMomentumWithAdaptiveDynamics) {
    // Joints taken until the acceleration left is below epsilon, re-selected every step: joints
    // leave the active set (five times here), locked by inelastic joint impulses that move the
    // head too (without the head's share the centre of mass leaves its bound from step 132).
    expectMomentumKept({{"name", "articulated"}, {"adaptive", "threshold"}, {"epsilon", 1e-2}, {"reprioritize_every", 1}});
}

TEST_F(Chain, AFreeBaseChainWithEveryJointActiveRunsAsFullDca) {
    // Adaptive with more active joints than the chain has selects them all and rigidifies
    // nothing: the same run as full DCA, bit for bit (the metrics' extra pass changes no state).
    const nlohmann::json springs = nlohmann::json::array(
        {{{"type", "torsion_springs"}, {"robot", "snake"}, {"stiffness", 5e-4}, {"damping", 0.0}, {"rest", {0.5}}}});
    auto full = load(freeChain(8), {{"name", "articulated"}, {"gravity", {0, 0, -9.81}}}, springs, nlohmann::json::array(), 200);
    ASSERT_TRUE(full.ok()) << full.diagnostics.format();
    const auto a = run(*full.model);
    auto adaptive = load(freeChain(8),
                         {{"name", "articulated"}, {"gravity", {0, 0, -9.81}}, {"adaptive", "count"}, {"active_joints", 100}},
                         springs, nlohmann::json::array(), 200);
    ASSERT_TRUE(adaptive.ok()) << adaptive.diagnostics.format();
    const auto b = run(*adaptive.model);
    ASSERT_EQ(a.trajectory.states.size(), b.trajectory.states.size());
    for (std::size_t k = 0; k < a.trajectory.states.size(); ++k) {
        ASSERT_EQ(a.trajectory.states[k].joints, b.trajectory.states[k].joints) << "state " << k;
        for (std::size_t i = 0; i < a.trajectory.states[k].poses.size(); ++i) {
            ASSERT_EQ(a.trajectory.states[k].poses[i].position, b.trajectory.states[k].poses[i].position) << k;
            ASSERT_EQ(a.trajectory.states[k].poses[i].orientation.coeffs(), b.trajectory.states[k].poses[i].orientation.coeffs()) << k;
        }
    }
}

TEST_F(Chain, AFreeBaseChainFallsFreelyLandsOnTheFloorAndVerifies) {
    // The 10-link free chain (axis at z = 0) falls onto a box floor whose top is at z = -0.03.
    const int n = 10, steps = 700;
    const double top = -0.03, h = 1e-3, g = 9.81;
    std::ofstream(dir_ / "floor.shape.json") << R"({"protoplan_shape": 1, "parts": [{"box": {"size": [2, 1, 0.1]}}]})";
    const nlohmann::json floor = {{"name", "floor"}, {"mesh", (dir_ / "floor.shape.json").string()},
                                  {"pose", {{"position", {0.2, 0, top - 0.05}}}}};
    auto s = load(freeChain(n), {{"name", "articulated"}, {"gravity", {0, 0, -g}}, {"joint_damping", 1e-4}},
                  nlohmann::json::array(), nlohmann::json::array({floor}), steps, h);
    ASSERT_TRUE(s.ok()) << s.diagnostics.format();
    const sdk::SceneModel& m = *s.model;
    const auto r = run(m);
    const auto& st = r.trajectory.states;
    ASSERT_EQ(st.size(), std::size_t(steps + 1));
    // Free fall until the shells come within one step's approach of the floor: a straight chain
    // in uniform gravity has qddot = 0 and every link accelerates at g, and semi-implicit Euler
    // is exact for a constant acceleration: z_{k+1} - 2 z_k + z_{k-1} = -g h^2 (9.8e-6 m), x and
    // y second differences 0; round-off of z ~ 0.03 m and of the DCA's accelerations ~ 1e-15:
    // 1e-12. Judged while every axis point is more than two radii above the top (the shell is
    // 1.118 r, the step's approach < 1 mm).
    int freeSteps = 0;
    double lowest = 1e9;
    for (std::size_t k = 1; k + 1 < st.size(); ++k) {
        double low = 1e9;
        for (int i = 0; i < n; ++i)
            for (double x : {0.0, kLength}) low = std::min(low, st[k + 1].poses[i].transformPoint({x, 0, 0}).z());
        if (low < top + 2 * kRadius) break;
        ++freeSteps;
        for (int i = 0; i < n; ++i) {
            const sdk::Vec3 d2 = st[k + 1].poses[i].position - 2 * st[k].poses[i].position + st[k - 1].poses[i].position;
            EXPECT_NEAR(d2.z(), -g * h * h, 1e-12) << "link " << i << " step " << k;
            EXPECT_NEAR(d2.x(), 0, 1e-12);
            EXPECT_NEAR(d2.y(), 0, 1e-12);
        }
    }
    // sqrt(2 (0.03 - 0.01) / g) = 64 ms of fall before that band.
    EXPECT_GE(freeSteps, 55);
    for (const auto& state : st)
        for (int i = 0; i < n; ++i)
            for (double x : {0.0, kLength}) lowest = std::min(lowest, state.poses[i].transformPoint({x, 0, 0}).z());
    // Never into the floor (as for a fixed base: the shell, 1.118 r, keeps the mesh out) ...
    EXPECT_GE(lowest - kRadius, top - 1e-6) << "lowest axis point " << lowest;
    // ... and it lies on it at the end: every link's middle within its shell (+1 mm) of the top.
    for (int i = 0; i < n; ++i)
        EXPECT_LE(st.back().poses[i].transformPoint({kLength / 2, 0, 0}).z(), top + 1.2 * kRadius + 1e-3) << "link " << i;
    EXPECT_GT(r.contactSteps, 0);
    // verify: every state and the motion between them (each link of a free-base chain rigidly)
    // free of the floor.
    sdk::Diagnostics diag;
    const auto* provider = registry_->get<sdk::CollisionProvider>(sdk::ProviderKind::Collision, m.collision.name);
    ASSERT_TRUE(provider);
    auto world = provider->createWorld(m, m.collision.params, diag);
    ASSERT_TRUE(world) << diag.format();
    // A 0.1 mm resolution (the default, a tenth of the 1 cm link diameter, exceeds a step's
    // motion) makes it sample between the states.
    // Every pair at every sample (the shortcut would leave out the links it shows apart).
    app::VerifyOptions vo;
    vo.resolution = 1e-4;
    vo.shortcut = false;
    const auto rep = app::verifyTrajectory(m, r.trajectory, *world, vo);
    ASSERT_TRUE(rep.errors.empty()) << rep.errors.front();
    EXPECT_TRUE(rep.violations.empty()) << rep.violations.size() << " violations, first: " << rep.violations.front();
    EXPECT_GT(rep.samples, st.size() + 100);  // 910 samples for 701 states
    vo.shortcut = true;
    const auto fast = app::verifyTrajectory(m, r.trajectory, *world, vo);
    EXPECT_TRUE(fast.valid());
    EXPECT_LE(fast.samples, rep.samples);
}

// goal_attraction's `links` (SPEC 3: the whole body, some links or the end effector), on a free
// chain bent at random: each listed link's centre of mass c_i is pulled by m_i' k (target - c_i),
// the pull's mass M (the chain's) shared by mass (m_i' = M m_i / sum of the listed m_j), nothing
// else is pulled, and the total is M k (target - the listed links' mass-weighted centre): for
// "all" the centre of mass's own pull, as a chain's tip gets by default (unsaturated, undamped:
// 1e-12 relative, the rounding of a few products).
TEST_F(Chain, GoalAttractionPullsTheWholeBodySomeLinksOrTheTip) {
    const int n = 10;
    const double k = 25;
    const sdk::Vec3 target(0.3, 0.4, 0.2);
    auto check = [&](const nlohmann::json& links) {
        nlohmann::json robot = freeChain(n);
        robot["goal"] = {{"position", {target.x(), target.y(), target.z()}}};
        nlohmann::json c = {{"type", "goal_attraction"}, {"robot", "snake"}, {"stiffness", k}, {"damping", 0}, {"max_acceleration", 1e3}};
        if (!links.is_null()) c["links"] = links;
        auto s = load(robot, {{"name", "articulated"}}, nlohmann::json::array({c}));
        ASSERT_TRUE(s.ok()) << s.diagnostics.format();
        const sdk::SceneModel& m = *s.model;
        sdk::Diagnostics diag;
        const auto* provider = registry_->get<sdk::ConstraintProvider>(sdk::ProviderKind::Constraint, "goal_attraction");
        ASSERT_TRUE(provider);
        auto made = provider->create(m, m.constraints[0].params, diag);
        auto* soft = dynamic_cast<sdk::SoftConstraint*>(made.get());
        ASSERT_TRUE(soft) << diag.format();
        auto world = registry_->get<sdk::CollisionProvider>(sdk::ProviderKind::Collision, m.collision.name)->createWorld(m, m.collision.params, diag);
        ASSERT_TRUE(world) << diag.format();
        // A bent chain at rest: every link turned a little about z and y from the last.
        sdk::RunState state;
        state.bodies.resize(m.bodies.size());
        state.robots.resize(1);
        state.robots[0].target = target;
        sdk::Pose pose = m.bodies[m.robots[0].bodies[0]].initialPose;
        for (std::size_t i = 0; i < m.robots[0].bodies.size(); ++i) {
            state.bodies[m.robots[0].bodies[i]].pose = pose;
            pose = pose * sdk::Pose{sdk::Vec3(kLength, 0, 0), sdk::Quat(Eigen::AngleAxisd(0.3, sdk::Vec3(0, std::sin(0.7 * i), std::cos(0.7 * i))))};
        }
        std::vector<sdk::Wrench> w(m.bodies.size());
        soft->addForces({m, state, *world}, w);
        std::vector<int> listed;
        if (links.is_null()) listed = {};
        else if (links == nlohmann::json::array({"all"})) listed = m.robots[0].bodies;
        else for (const auto& name : links) listed.push_back(m.findBody(name.get<std::string>()));
        const double M = m.pullMass(0);
        sdk::Vec3 total = sdk::Vec3::Zero(), centre = sdk::Vec3::Zero();
        double listedMass = 0;
        for (int b : listed) listedMass += m.bodies[b].mass;
        for (int b : m.robots[0].bodies) {
            total += w[b].force;
            const bool pulled = std::find(listed.begin(), listed.end(), b) != listed.end();
            const sdk::Vec3 c = state.bodies[b].pose.transformPoint(m.bodies[b].centerOfMass);
            if (pulled) centre += m.bodies[b].mass / listedMass * c;
            if (listed.empty()) continue;
            const sdk::Vec3 expected = pulled ? sdk::Vec3(M * m.bodies[b].mass / listedMass * k * (target - c)) : sdk::Vec3::Zero();
            EXPECT_LT((w[b].force - expected).norm(), 1e-12 * (M * k)) << links.dump() << " body " << m.bodies[b].name;
            EXPECT_EQ(w[b].torque.norm(), 0.0);  // at the centre of mass
        }
        if (listed.empty()) centre = m.robots[0].reference(state.bodies[m.robots[0].referenceBody].pose).position;  // the tip
        EXPECT_LT((total - M * k * (target - centre)).norm(), 1e-12 * (M * k)) << links.dump();
    };
    check(nlohmann::json::array({"all"}));
    check(nlohmann::json::array({"snake/link_0", "snake/link_9", "snake/link_4"}));
    check(nullptr);  // the tip
    // A name that is not one of the robot's bodies: an error at its place, naming the valid ones.
    auto bad = load(freeChain(3), {{"name", "articulated"}},
                    nlohmann::json::array({{{"type", "goal_attraction"}, {"robot", "snake"}, {"links", {"snake/link_0", "snake/link_7"}}}}));
    sdk::Diagnostics diag;
    if (bad.ok()) {
        EXPECT_FALSE(app::createComponents(*bad.model, *registry_, diag));
    }
    const std::string text = bad.ok() ? diag.format() : bad.diagnostics.format();
    EXPECT_NE(text.find("/constraints/0/links/1"), std::string::npos) << text;
    EXPECT_NE(text.find("snake/link_2"), std::string::npos) << text;
}

TEST_F(Chain, AFreeBaseHasNoFirstJointAndRefusesAFeed) {
    auto ok = load(freeChain(4), {{"name", "articulated"}});
    ASSERT_TRUE(ok.ok()) << ok.diagnostics.format();
    ASSERT_EQ(ok.model->robots[0].bodies.size(), 4u);
    ASSERT_EQ(ok.model->robots[0].joints.size(), 3u);
    EXPECT_EQ(ok.model->joints[ok.model->robots[0].joints[0]].name, "snake/joint_1");
    EXPECT_EQ(ok.model->joints[ok.model->robots[0].joints[0]].parent, ok.model->robots[0].bodies[0]);
    // A feed needs joint 0: an error at the insertion.
    nlohmann::json fed = freeChain(4);
    fed["chain"]["insertion"] = 0.3;
    auto s = load(fed, {{"name", "articulated"}});
    ASSERT_FALSE(s.ok());
    EXPECT_NE(s.diagnostics.format().find("/scene/robots/0/chain/insertion"), std::string::npos) << s.diagnostics.format();
    EXPECT_NE(s.diagnostics.format().find("free base"), std::string::npos) << s.diagnostics.format();
}

}  // namespace
