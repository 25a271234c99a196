// Trees of links in studies (SPEC §3: "chains (and trees)"): the chain key's `branches`. The
// compiled tree has the links, joints and starting poses the study format describes; the
// `articulated` dynamics moves it exactly as the core DCA steps the same tree and keeps every
// branch joined; a free-base tree falls freely as one body; contacts keep the branches out of a
// floor and the run verifies; adaptive dynamics with every joint active is full DCA bit for bit
// and otherwise moves only its k joints; bad branches are errors at their place.

#include "chain_model.h"
#include "dca.h"
#include "run_study.h"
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

class ChainTree : public testing_support::StudyTest {
protected:
    ChainTree() : StudyTest("chain_tree") {}

    // A chain of 6 links along +x with two branches: 4 links from link 2's end turned +60 deg
    // (links 6..9), 3 links from link 7's end (the first branch's second link) turned -90 deg
    // (links 10..12).
    static nlohmann::json tree(bool freeBase = false) {
        return {{"name", "tree"},
                {"chain", {{"links", 6}, {"link_length", kLength}, {"radius", kRadius}, {"link_mass", kMass}, {"free_base", freeBase},
                           {"branches", {{{"from", 2}, {"links", 4}, {"angle_deg", 60}}, {{"from", 7}, {"links", 3}, {"angle_deg", -90}}}}}},
                // Within the main chain's reach (0.3 m) when its base is fixed, never reached.
                {"goal", {{"position", {0, 0, 0.15}}}}};
    }
    static constexpr int kLinks = 13;

    app::LoadedStudy load(const nlohmann::json& robot, const nlohmann::json& dynamics,
                          const nlohmann::json& obstacles = nlohmann::json::array(), std::int64_t maxSteps = 300) {
        nlohmann::json study = {
            {"protoplan", 1},
            {"name", "tree"},
            {"scene", {{"robots", {robot}}, {"obstacles", obstacles}}},
            {"components", {{"dynamics", dynamics}, {"collision", "fcl"}, {"solver", "gauss_seidel"}}},
            {"simulation", {{"time_step", 1e-3}, {"max_steps", maxSteps}, {"stuck_steps", 1000000}}}};
        const fs::path file = dir_ / "study.json";
        std::ofstream(file) << study.dump(2);
        return app::loadStudy(file.string(), *registry_);
    }
    static app::RunResult run(const sdk::SceneModel& model) { return testing_support::runStudy(model, *registry_); }

    // The same tree built by hand for the core: parents, joint offsets, hinge axes alternating
    // z, y along each branch, the branch roots' rest rotations.
    static da::ChainModel reference() {
        const da::ChainModel one = da::makeCylinderChain(1, kLength, kRadius, kMass);
        da::ChainModel m;
        const int parent[kLinks] = {-1, 0, 1, 2, 3, 4, 2, 6, 7, 8, 7, 10, 11};
        const int along[kLinks] = {0, 1, 2, 3, 4, 5, 0, 1, 2, 3, 0, 1, 2};
        for (int i = 0; i < kLinks; ++i) {
            da::Link l = one.links[0];
            l.parent = parent[i];
            l.offset = i == 0 ? Eigen::Vector3d::Zero() : Eigen::Vector3d(kLength, 0, 0);
            // The turn as the study gives it (degrees, through a quaternion), so that the
            // arithmetic is the provider's.
            const double angle = (i == 6 ? 60 : i == 10 ? -90 : 0) * M_PI / 180;
            const sdk::Quat turn(Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()));
            const Eigen::Vector3d axis = along[i] % 2 == 0 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitY();
            l.axis = angle != 0 ? Eigen::Vector3d(turn * axis) : axis;
            if (angle != 0) l.rotated = true, l.rest = turn.toRotationMatrix();
            m.links.push_back(l);
        }
        return m;
    }
};

// Position difference plus rotation-matrix difference (an angle from the quaternions' dot
// product would read ~3e-8 for equal rotations: acos near 1 amplifies rounding to sqrt(eps)).
double poseDistance(const sdk::Pose& a, const Eigen::Isometry3d& b) {
    return (a.position - b.translation()).norm() + (a.orientation.toRotationMatrix() - b.linear()).norm();
}

// Each link's origin is its parent's tip (the joint point), at every recorded state.
double worstJointGap(const sdk::SceneModel& m, const app::Trajectory& t) {
    double worst = 0;
    for (const auto& st : t.states)
        for (int j : m.robots[0].joints) {
            const sdk::Joint& jt = m.joints[j];
            if (jt.parent < 0) continue;
            worst = std::max(worst, (st.poses[jt.parent].transformPoint({kLength, 0, 0}) - st.poses[jt.child].position).norm());
        }
    return worst;
}

TEST_F(ChainTree, BranchesCompileToTheLinksJointsAndPosesDescribed) {
    auto s = load(tree(), {{"name", "articulated"}});
    ASSERT_TRUE(s.ok()) << s.diagnostics.format();
    const sdk::SceneModel& m = *s.model;
    const sdk::Robot& r = m.robots[0];
    ASSERT_EQ(r.bodies.size(), std::size_t(kLinks));
    ASSERT_EQ(r.joints.size(), std::size_t(kLinks));
    EXPECT_EQ(m.bodies[r.bodies[12]].name, "tree/link_12");
    const sdk::Joint& j6 = m.joints[r.joints[6]];
    EXPECT_EQ(j6.name, "tree/joint_6");
    EXPECT_EQ(j6.parent, r.bodies[2]);
    EXPECT_EQ(j6.axis, sdk::Vec3::UnitZ());
    EXPECT_NEAR(sdk::angleBetween(j6.origin.orientation, sdk::Quat::Identity()), M_PI / 3, 1e-12);
    EXPECT_EQ(m.joints[r.joints[7]].axis, sdk::Vec3::UnitY());  // alternating along the branch
    EXPECT_EQ(m.joints[r.joints[10]].parent, r.bodies[7]);
    EXPECT_EQ(m.joints[r.joints[11]].parent, r.bodies[10]);
    // The reference (goal, tip) stays the main chain's last link.
    EXPECT_EQ(r.referenceBody, r.bodies[5]);
    EXPECT_NEAR((r.start.position - sdk::Vec3(6 * kLength, 0, 0)).norm(), 0, 1e-15);
    // Starting poses: branch 0 leaves link 2's end (x = 3 L) at 60 deg in the xy plane; branch 1
    // leaves link 7's end turned -90 deg from that, i.e. at -30 deg.
    const sdk::Vec3 root0(3 * kLength, 0, 0), dir0(std::cos(M_PI / 3), std::sin(M_PI / 3), 0);
    EXPECT_NEAR((m.bodies[r.bodies[6]].initialPose.position - root0).norm(), 0, 1e-15);
    EXPECT_NEAR((m.bodies[r.bodies[9]].initialPose.position - (root0 + 3 * kLength * dir0)).norm(), 0, 1e-15);
    const sdk::Vec3 root1 = root0 + 2 * kLength * dir0, dir1(std::cos(-M_PI / 6), std::sin(-M_PI / 6), 0);
    EXPECT_NEAR((m.bodies[r.bodies[12]].initialPose.transformPoint({kLength, 0, 0}) - (root1 + 3 * kLength * dir1)).norm(), 0, 1e-15);
    // Joint positions read back from the starting poses are all 0.
    std::vector<sdk::Pose> poses;
    for (const auto& b : m.bodies) poses.push_back(b.initialPose);
    for (int j : r.joints) EXPECT_NEAR(m.jointPosition(m.joints[j], poses), 0, 1e-12) << m.joints[j].name;
}

TEST_F(ChainTree, TheProviderMovesTheTreeAsTheCoreDcaStepsIt) {
    auto s = load(tree(), {{"name", "articulated"}, {"gravity", {0, -3, -9}}});
    ASSERT_TRUE(s.ok()) << s.diagnostics.format();
    const auto r = run(*s.model);
    ASSERT_EQ(r.trajectory.states.size(), 301u);
    // The core on the hand-built tree: qd += h qdd, q += h qd (semi-implicit Euler).
    da::ChainModel m = reference();
    m.gravity = Eigen::Vector3d(0, -3, -9);
    ASSERT_FALSE(m.isSerialChain());
    da::Dca dca(m);
    Eigen::VectorXd q = Eigen::VectorXd::Zero(kLinks), qd = q, tau = q, qdd;
    double worstPose = 0, worstJoint = 0;
    for (std::size_t k = 0; k < r.trajectory.states.size(); ++k) {
        const auto& st = r.trajectory.states[k];
        if (k > 0) {
            dca.forwardDynamics(q, qd, tau, {}, qdd);
            qd += 1e-3 * qdd;
            q += 1e-3 * qd;
        }
        const auto frames = da::forwardKinematics(m, q);
        for (int i = 0; i < kLinks; ++i) {
            worstPose = std::max(worstPose, poseDistance(st.poses[i], frames[i]));
            worstJoint = std::max(worstJoint, std::abs(st.joints[i] - q[i]));
        }
    }
    // The same operations in the same order up to the pose conversion: 1e-12; joints read back
    // from poses 1e-9.
    EXPECT_LT(worstPose, 1e-12);
    EXPECT_LT(worstJoint, 1e-9);
    EXPECT_LT(worstJointGap(*s.model, r.trajectory), 1e-12);
    std::printf("[ tree: provider vs core DCA ] 300 steps, worst pose %.2e, joint %.2e\n", worstPose, worstJoint);
    // It moved: the branches swung under the oblique gravity.
    EXPECT_GT(q.cwiseAbs().maxCoeff(), 0.1);
}

TEST_F(ChainTree, AFreeBaseTreeFallsFreelyAsOneBody) {
    // In uniform gravity a free system of links has no internal motion: every link accelerates
    // at g, and semi-implicit Euler is exact for a constant acceleration: second differences of
    // every link position -g h^2, round-off 1e-12 (as for the free chain, test_chain.cpp).
    const double g = 9.81, h = 1e-3;
    auto s = load(tree(true), {{"name", "articulated"}, {"gravity", {0, 0, -g}}}, nlohmann::json::array(), 150);
    ASSERT_TRUE(s.ok()) << s.diagnostics.format();
    ASSERT_EQ(s.model->robots[0].joints.size(), std::size_t(kLinks - 1));
    const auto r = run(*s.model);
    const auto& st = r.trajectory.states;
    ASSERT_EQ(st.size(), 151u);
    double worst = 0;
    for (std::size_t k = 1; k + 1 < st.size(); ++k)
        for (int i = 0; i < kLinks; ++i) {
            const sdk::Vec3 d2 = st[k + 1].poses[i].position - 2 * st[k].poses[i].position + st[k - 1].poses[i].position;
            worst = std::max(worst, (d2 - sdk::Vec3(0, 0, -g * h * h)).norm());
        }
    EXPECT_LT(worst, 1e-12);
    for (double q : st.back().joints) EXPECT_NEAR(q, 0, 1e-9);
    EXPECT_LT(worstJointGap(*s.model, r.trajectory), 1e-12);
}

TEST_F(ChainTree, ContactsKeepTheBranchesOutOfTheFloorAndTheRunVerifies) {
    // The tree (axes at z = 0) drops onto a floor whose top is at z = -0.03; the branches lie
    // flat, so their links land as the main chain's do.
    const double top = -0.03;
    std::ofstream(dir_ / "floor.shape.json") << R"({"protoplan_shape": 1, "parts": [{"box": {"size": [2, 2, 0.1]}}]})";
    const nlohmann::json floor = {{"name", "floor"}, {"mesh", (dir_ / "floor.shape.json").string()},
                                  {"pose", {{"position", {0.2, 0, top - 0.05}}}}};
    auto s = load(tree(), {{"name", "articulated"}, {"gravity", {0, 0, -9.81}}, {"joint_damping", 1e-4}},
                  nlohmann::json::array({floor}), 1200);
    ASSERT_TRUE(s.ok()) << s.diagnostics.format();
    const sdk::SceneModel& m = *s.model;
    const auto r = run(m);
    double lowest = 1e9;
    for (const auto& st : r.trajectory.states)
        for (int i = 0; i < kLinks; ++i)
            for (double x : {0.0, kLength}) lowest = std::min(lowest, st.poses[i].transformPoint({x, 0, 0}).z());
    // Never into the floor: the mesh's lowest point is the axis minus the radius.
    EXPECT_GE(lowest - kRadius, top - 1e-6) << "lowest axis point " << lowest;
    // The branch tips came down onto it (within their shell + 1 mm of the top).
    for (int i : {9, 12}) EXPECT_LE(r.trajectory.states.back().poses[i].transformPoint({kLength / 2, 0, 0}).z(), top + 1.2 * kRadius + 1e-3) << i;
    EXPECT_GT(r.contactSteps, 0);
    EXPECT_LT(worstJointGap(m, r.trajectory), 1e-12);
    // verify, between the states through the interpolated joints of the tree.
    sdk::Diagnostics diag;
    const auto* provider = registry_->get<sdk::CollisionProvider>(sdk::ProviderKind::Collision, m.collision.name);
    ASSERT_TRUE(provider);
    auto world = provider->createWorld(m, m.collision.params, diag);
    ASSERT_TRUE(world) << diag.format();
    app::VerifyOptions vo;
    vo.resolution = 1e-4;
    const auto rep = app::verifyTrajectory(m, r.trajectory, *world, vo);
    ASSERT_TRUE(rep.errors.empty()) << rep.errors.front();
    EXPECT_TRUE(rep.violations.empty()) << rep.violations.size() << " violations, first: " << rep.violations.front();
}

// A tree pulled down onto a floor by its tip and two branch links (goal_attraction `links`),
// half its joints active: with the default contact sweeps the run reaches its goal and verifies
// (with 8 sweeps, the default before, link 22 sank 0.036 mm into the floor at step 160).
TEST_F(ChainTree, APulledAdaptiveTreeStaysOutOfTheFloorWithTheDefaultSweeps) {
    std::ofstream(dir_ / "floor.shape.json") << R"({"protoplan_shape": 1, "parts": [{"box": {"size": [2, 2, 0.1]}}]})";
    nlohmann::json robot = {{"name", "tree"},
                            {"chain", {{"links", 12}, {"link_length", kLength}, {"radius", kRadius}, {"link_mass", kMass},
                                       {"branches", {{{"from", 4}, {"links", 6}, {"angle_deg", 70}}, {{"from", 8}, {"links", 5}, {"angle_deg", -60}}}}}},
                            {"base", {{"position", {0, 0, 0.1}}}},
                            {"goal", {{"position", {0.3, 0.3, 0.0}}, {"tolerance", 0.05}}}};
    nlohmann::json study = {
        {"protoplan", 1},
        {"name", "pulled tree"},
        {"scene", {{"robots", {robot}},
                   {"obstacles", {{{"name", "floor"}, {"mesh", (dir_ / "floor.shape.json").string()}, {"pose", {{"position", {0.3, 0, -0.05}}}}}}}}},
        {"constraints", {{{"type", "goal_attraction"}, {"robot", "tree"}, {"stiffness", 20}, {"damping", 4}, {"max_acceleration", 5}},
                         {{"type", "goal_attraction"}, {"robot", "tree"}, {"links", {"tree/link_17", "tree/link_22"}}, {"stiffness", 5},
                          {"damping", 2}, {"max_acceleration", 2}}}},
        {"components", {{"dynamics", {{"name", "articulated"}, {"gravity", {0, 0, -9.81}}, {"joint_damping", 1e-4}, {"adaptive", "count"},
                                      {"active_joints", 12}}},
                        {"collision", "fcl"},
                        {"solver", "gauss_seidel"}}},
        {"simulation", {{"time_step", 1e-3}, {"max_steps", 3000}}}};
    std::ofstream(dir_ / "study.json") << study.dump(2);
    auto s = app::loadStudy((dir_ / "study.json").string(), *registry_);
    ASSERT_TRUE(s.ok()) << s.diagnostics.format();
    const sdk::SceneModel& m = *s.model;
    const auto r = run(m);
    EXPECT_EQ(r.status, "reached_goal") << r.reason;
    sdk::Diagnostics diag;
    auto world = registry_->get<sdk::CollisionProvider>(sdk::ProviderKind::Collision, m.collision.name)->createWorld(m, m.collision.params, diag);
    ASSERT_TRUE(world) << diag.format();
    const auto rep = app::verifyTrajectory(m, r.trajectory, *world, app::VerifyOptions{});
    ASSERT_TRUE(rep.errors.empty()) << rep.errors.front();
    EXPECT_TRUE(rep.violations.empty()) << rep.violations.size() << " violations, first: " << rep.violations.front();
}

TEST_F(ChainTree, AdaptiveDynamicsOnATree) {
    const nlohmann::json gravity = {0, -6, -8};
    auto full = load(tree(), {{"name", "articulated"}, {"gravity", gravity}}, nlohmann::json::array(), 200);
    auto all = load(tree(), {{"name", "articulated"}, {"gravity", gravity}, {"adaptive", "count"}, {"active_joints", kLinks}},
                    nlohmann::json::array(), 200);
    ASSERT_TRUE(full.ok() && all.ok()) << full.diagnostics.format() << all.diagnostics.format();
    const auto rf = run(*full.model), ra = run(*all.model);
    ASSERT_EQ(rf.trajectory.states.size(), ra.trajectory.states.size());
    // Every joint active: full DCA, bit for bit.
    for (std::size_t t = 0; t < rf.trajectory.states.size(); ++t)
        for (int i = 0; i < kLinks; ++i) {
            ASSERT_EQ(rf.trajectory.states[t].poses[i].position, ra.trajectory.states[t].poses[i].position) << t;
            ASSERT_EQ(rf.trajectory.states[t].poses[i].orientation.coeffs(), ra.trajectory.states[t].poses[i].orientation.coeffs()) << t;
        }
    // k = 4: no step moves more than 4 joints, and what hangs on the others stays joined.
    const int k = 4;
    auto some = load(tree(), {{"name", "articulated"}, {"gravity", gravity}, {"adaptive", "count"}, {"active_joints", k}},
                     nlohmann::json::array(), 200);
    ASSERT_TRUE(some.ok());
    const auto rs = run(*some.model);
    int most = 0;
    for (std::size_t t = 1; t < rs.trajectory.states.size(); ++t) {
        int moved = 0;
        for (int i = 0; i < kLinks; ++i)
            if (std::abs(rs.trajectory.states[t].joints[i] - rs.trajectory.states[t - 1].joints[i]) > 1e-10) ++moved;
        most = std::max(most, moved);
    }
    EXPECT_LE(most, k);
    EXPECT_GE(most, k - 1);
    EXPECT_LT(worstJointGap(*some.model, rs.trajectory), 1e-12);
}

TEST_F(ChainTree, BadBranchesAreErrorsAtTheirPlace) {
    nlohmann::json robot = tree();
    robot["chain"]["branches"] = {{{"from", 6}, {"links", 2}}, {{"from", 0}, {"links", 0}}, {{"from", 1}, {"links", 2}, {"angel_deg", 3}}};
    auto s = load(robot, {{"name", "articulated"}});
    ASSERT_FALSE(s.ok());
    const std::string text = s.diagnostics.format();
    // from 6 on a chain of 6 links (0 .. 5): not an earlier link, and what is valid.
    EXPECT_NE(text.find("/scene/robots/0/chain/branches/0/from"), std::string::npos) << text;
    EXPECT_NE(text.find("valid: 0 .. 5"), std::string::npos) << text;
    EXPECT_NE(text.find("/scene/robots/0/chain/branches/1/links"), std::string::npos) << text;
    EXPECT_NE(text.find("/scene/robots/0/chain/branches/2/angel_deg"), std::string::npos) << text;
}

}  // namespace
