// URDF robots in studies: forward kinematics of the compiled bodies against the analytic
// kinematics of a planar two-link arm, joint positions read back from link poses during a run,
// joint limits held while a goal forces the arm against them, and URDF errors located in the
// study.

#include "run_study.h"
#include "engine/components.h"
#include "study/study_loader.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>

namespace {

using namespace protoplan;
namespace fs = std::filesystem;

const std::string kUrdf = std::string(PROTOPLAN_TEST_DATA_DIR) + "/urdf/";
// tests/data/urdf/primitives.urdf: upper arm 0.4 m, forearm 0.3 m, both joints about z, the
// shoulder 0.1 m above the base link's frame; limits shoulder [-2, 2], elbow [-2.5, 2.5].
constexpr double kL1 = 0.4, kL2 = 0.3, kShoulderHeight = 0.1;

class Articulated : public testing_support::StudyTest {
protected:
    Articulated() : StudyTest("articulated") {}

    app::LoadedStudy load(const nlohmann::json& robot, const nlohmann::json& constraints = nlohmann::json::array(),
                          std::int64_t maxSteps = 4000) {
        nlohmann::json study = {
            {"protoplan", 1},
            {"name", "two-link arm"},
            {"scene", {{"robots", {robot}}}},
            {"constraints", constraints},
            {"components",
             {{"dynamics", {{"name", "rigid"}, {"linear_damping", 4}, {"angular_damping", 4}}},
              {"collision", "fcl"},
              {"solver", {{"name", "gauss_seidel"}, {"max_iterations", 30}, {"inner_iterations", 100}, {"tolerance", 1e-5}}}}},
            {"simulation", {{"time_step", 0.002}, {"max_steps", maxSteps}, {"stuck_steps", 100000}}}};
        const fs::path file = dir_ / "study.json";
        std::ofstream(file) << study.dump(2);
        return app::loadStudy(file.string(), *registry_);
    }

    static app::RunResult run(const sdk::SceneModel& model) { return testing_support::runStudy(model, *registry_); }

    static nlohmann::json arm(const nlohmann::json& goal, const nlohmann::json& start = nlohmann::json::object()) {
        return {{"name", "arm"},
                {"coordinates", "points"},
                {"urdf", kUrdf + "primitives.urdf"},
                {"base", {{"position", {0.1, -0.2, 0.3}}, {"rpy", {0, 0, 0.5}}}},
                {"start_configuration", start},
                {"end_effector", "tip"},
                {"goal", goal}};
    }

    // The tip of the planar arm in the world: base at (0.1, -0.2, 0.3) turned 0.5 rad about z.
    static sdk::Vec3 tipAt(double q1, double q2) {
        const double a = 0.5 + q1, b = a + q2;
        return sdk::Vec3(0.1, -0.2, 0.3 + kShoulderHeight) +
               sdk::Vec3(kL1 * std::cos(a) + kL2 * std::cos(b), kL1 * std::sin(a) + kL2 * std::sin(b), 0);
    }

};

int jointIndex(const sdk::SceneModel& m, const std::string& name) {
    for (std::size_t k = 0; k < m.joints.size(); ++k)
        if (m.joints[k].name == name) return int(k);
    return -1;
}

TEST_F(Articulated, TwoLinkArmMatchesItsAnalyticForwardKinematics) {
    const double q1 = 0.7, q2 = -1.1;
    auto s = load(arm({{"configuration", {{"shoulder", -0.4}, {"elbow", 1.9}}}}, {{"shoulder", q1}, {"elbow", q2}}));
    ASSERT_TRUE(s.ok()) << s.diagnostics.format();
    const auto& m = *s.model;
    // base, upper, fore (the tip is lumped into the forearm by its fixed joint)
    ASSERT_EQ(m.bodies.size(), 3u);
    EXPECT_EQ(m.bodies[2].name, "arm/fore");
    const auto& robot = m.robots.at(0);
    EXPECT_EQ(robot.referenceBody, 2);
    const sdk::Pose tip = robot.reference(m.bodies[robot.referenceBody].initialPose);
    EXPECT_LT((tip.position - tipAt(q1, q2)).norm(), 1e-12);
    const double yaw = 2 * std::atan2(tip.orientation.z(), tip.orientation.w());
    EXPECT_NEAR(std::remainder(yaw - (0.5 + q1 + q2), 2 * M_PI), 0.0, 1e-12);
    // The elbow sits at the end of the upper arm.
    const sdk::Pose fore = m.bodies[2].initialPose;
    const double a = 0.5 + q1;
    EXPECT_LT((fore.position - (sdk::Vec3(0.1, -0.2, 0.4) + kL1 * sdk::Vec3(std::cos(a), std::sin(a), 0))).norm(), 1e-12);
    // A joint-space goal's end-effector pose is the same kinematics at the goal configuration.
    EXPECT_LT((robot.goal.position - tipAt(-0.4, 1.9)).norm(), 1e-12);
    // Joint positions read from the start poses are the start configuration.
    std::vector<sdk::Pose> poses;
    for (const auto& b : m.bodies) poses.push_back(b.initialPose);
    EXPECT_NEAR(m.jointPosition(m.joints[jointIndex(m, "arm/shoulder")], poses), q1, 1e-12);
    EXPECT_NEAR(m.jointPosition(m.joints[jointIndex(m, "arm/elbow")], poses), q2, 1e-12);
}

TEST_F(Articulated, JointPositionsAreReadBackFromLinkPosesEveryStep) {
    auto s = load(arm({{"configuration", {{"shoulder", 0.8}, {"elbow", -1.2}}}, {"joint_tolerance", 0.005}}),
                  nlohmann::json::array({{{"type", "joint_attraction"}, {"robot", "arm"}, {"stiffness", 30}, {"damping", 12}}}));
    ASSERT_TRUE(s.ok()) << s.diagnostics.format();
    const auto r = run(*s.model);
    ASSERT_EQ(r.status, "reached_goal") << r.reason;
    const auto& t = r.trajectory;
    ASSERT_EQ(t.joints, (std::vector<std::string>{"arm/shoulder", "arm/elbow"}));
    ASSERT_GT(t.states.size(), 10u);
    const auto& robot = s.model->robots[0];
    double worst = 0;
    for (const auto& st : t.states) {
        ASSERT_EQ(st.joints.size(), 2u);
        // The tip from the recorded joint positions and from the recorded link poses agree to
        // the joints' residual: up to 1e-5 m between a joint's points, which turns a link by up
        // to 1e-5 / s (s = 0.5 x the forearm's bounding radius, about 0.08 m: 1.3e-4 rad), so
        // 1.3e-4 x 0.7 m + 1e-5 = 1e-4 m at the tip.
        const sdk::Vec3 fk = tipAt(st.joints[0], st.joints[1]);
        worst = std::max(worst, (fk - robot.reference(st.poses[robot.referenceBody]).position).norm());
    }
    EXPECT_LT(worst, 2e-4);
    const auto& last = t.states.back().joints;
    EXPECT_NEAR(last[0], 0.8, 0.005);
    EXPECT_NEAR(last[1], -1.2, 0.005);
    EXPECT_LE(r.robots.at(0).finalJointError, 0.005);
    // The joints moved: the run started from zero.
    EXPECT_NEAR(t.states.front().joints[0], 0.0, 0.05);
}

TEST_F(Articulated, JointLimitsHoldWhileTheGoalForcesTheArmAgainstThem) {
    // 0.15 m from the shoulder axis needs the elbow at acos((0.15^2 - 0.4^2 - 0.3^2) / (2 0.4 0.3))
    // = 2.82 rad, beyond its 2.5 rad limit: the arm folds until the elbow stops at the limit.
    const sdk::Vec3 goal = sdk::Vec3(0.1, -0.2, 0.4) + 0.15 * sdk::Vec3(std::cos(0.5), std::sin(0.5), 0);
    auto s = load(arm({{"position", {goal.x(), goal.y(), goal.z()}}, {"tolerance", 0.001}}, {{"elbow", 0.3}}),
                  nlohmann::json::array({{{"type", "goal_attraction"}, {"robot", "arm"}, {"stiffness", 50}, {"damping", 20},
                                          {"max_acceleration", 20}}}),
                  1500);
    ASSERT_TRUE(s.ok()) << s.diagnostics.format();
    const auto r = run(*s.model);
    EXPECT_EQ(r.status, "failed");  // the goal is out of reach
    double maxElbow = 0;
    for (const auto& st : r.trajectory.states) maxElbow = std::max(maxElbow, std::abs(st.joints.at(1)));
    EXPECT_GT(maxElbow, 2.45);  // it was pushed to the limit ...
    // ... and not through it by more than the solver's tolerance allows (1e-5 summed, in
    // rad for an angle).
    EXPECT_LE(maxElbow, 2.5 + 1e-5);
    EXPECT_GE(r.maxJointLimitExcess, 0.0);
    EXPECT_LE(r.maxJointLimitExcess, 1e-5);
    // The tip ends as near the goal as the limit lets it: the elbow at 2.5 rad.
    const auto& robot = s.model->robots[0];
    const double reach = std::sqrt(kL1 * kL1 + kL2 * kL2 + 2 * kL1 * kL2 * std::cos(2.5));
    const sdk::Vec3 tip = robot.reference(r.trajectory.states.back().poses[robot.referenceBody]).position;
    EXPECT_NEAR((tip - sdk::Vec3(0.1, -0.2, 0.4)).norm(), reach, 2e-3);
}

TEST_F(Articulated, UrdfErrorsAreLocatedInTheUrdfAndTheStudy) {
    auto s = load({{"name", "arm"}, {"coordinates", "points"}, {"urdf", kUrdf + "malformed.urdf"}, {"end_effector", "tip"}, {"goal", {{"position", {0, 0, 1}}}}});
    ASSERT_FALSE(s.ok());
    const std::string text = s.diagnostics.format();
    EXPECT_NE(text.find("malformed.urdf:"), std::string::npos) << text;
    EXPECT_NE(text.find("malformed.urdf:6: error: robot \"arm\" urdf"), std::string::npos) << text;
    EXPECT_NE(text.find("not well-formed XML"), std::string::npos) << text;
}

TEST_F(Articulated, StudyErrorsNameTheValidChoices) {
    auto s = load(arm({{"configuration", {{"wrist", 0.1}}}}, {{"elbow", 3.0}}));
    ASSERT_FALSE(s.ok());
    const std::string text = s.diagnostics.format();
    EXPECT_NE(text.find("/scene/robots/0/start_configuration"), std::string::npos) << text;
    EXPECT_NE(text.find("outside its limits"), std::string::npos) << text;
    auto t = load({{"name", "arm"}, {"coordinates", "points"}, {"urdf", kUrdf + "primitives.urdf"}, {"end_effector", "hand"}, {"goal", {{"position", {0, 0, 1}}}}});
    ASSERT_FALSE(t.ok());
    EXPECT_NE(t.diagnostics.format().find("no link named \"hand\"; links: base, fore, tip, upper"), std::string::npos)
        << t.diagnostics.format();
}

TEST_F(Articulated, SelfCollisionPairsAreTheLinksNotJoinedNorDisabledBySrdf) {
    const std::string ur5 = std::string(PROTOPLAN_SOURCE_DIR) + "/resources/robots/ur5/";
    auto s = load({{"name", "arm"},
                   {"coordinates", "points"},
                   {"urdf", {{"file", ur5 + "urdf/ur5_joint_limited_robot.urdf"}, {"search_roots", {ur5}}, {"srdf", ur5 + "srdf/ur5.srdf"}}},
                   {"end_effector", "tool0"},
                   {"goal", {{"position", {0.4, 0.2, 0.3}}}}});
    ASSERT_TRUE(s.ok()) << s.diagnostics.format();
    const auto& m = *s.model;
    std::set<std::pair<std::string, std::string>> pairs;
    for (const auto& [a, b] : m.collisionPairs) pairs.insert(std::minmax(m.bodies[a].name.substr(4), m.bodies[b].name.substr(4)));
    // 7 bodies (base_link lumped into the root link "world"), 21 pairs; 6 joined, and the SRDF
    // disables base-upper arm, forearm-wrist 2, forearm-wrist 3 and wrist 1-wrist 3 besides.
    const std::set<std::pair<std::string, std::string>> expected = {
        {"forearm_link", "world"}, {"world", "wrist_1_link"}, {"world", "wrist_2_link"}, {"world", "wrist_3_link"},
        {"forearm_link", "shoulder_link"}, {"shoulder_link", "wrist_1_link"}, {"shoulder_link", "wrist_2_link"},
        {"shoulder_link", "wrist_3_link"}, {"upper_arm_link", "wrist_1_link"}, {"upper_arm_link", "wrist_2_link"},
        {"upper_arm_link", "wrist_3_link"}};
    EXPECT_EQ(pairs, expected);
}

TEST_F(Articulated, ABaseFixedToAMovingBodyRidesWithIt) {
    nlohmann::json robot = arm({{"configuration", {{"shoulder", 1.0}}}});  // never reached: nothing drives it
    robot["base"] = {{"position", {0.0, 0.0, 0.25}}};
    robot["base_attached_to"] = "cart";
    const fs::path cart = dir_ / "cart.shape.json";
    std::ofstream(cart) << R"({"protoplan_shape": 1, "parts": [{"box": {"size": [0.4, 0.4, 0.2]}}]})";
    nlohmann::json study = nlohmann::json::parse(R"({
        "protoplan": 1, "name": "arm on a cart",
        "scene": {"obstacles": [{"name": "cart", "pose": {"position": [0.1, -0.2, 0.1]},
                                 "motion": {"type": "velocity", "linear_velocity": [0.2, 0.1, 0]}}]},
        "components": {"dynamics": "rigid", "collision": "fcl",
                       "solver": {"name": "gauss_seidel", "max_iterations": 30, "inner_iterations": 100, "tolerance": 1e-7}},
        "simulation": {"time_step": 0.002, "max_steps": 500, "stuck_steps": 100000}})");
    study["scene"]["robots"] = nlohmann::json::array({robot});
    study["scene"]["obstacles"][0]["mesh"] = cart.string();
    const fs::path file = dir_ / "cart.json";
    std::ofstream(file) << study.dump(2);
    auto s = app::loadStudy(file.string(), *registry_);
    ASSERT_TRUE(s.ok()) << s.diagnostics.format();
    const auto& m = *s.model;
    const int cartBody = m.findBody("cart"), base = m.findBody("arm/base");
    const auto r = run(m);
    ASSERT_EQ(r.trajectory.states.size(), 501u);
    // The fixed joint is three point pairs s = half the base's bounding radius apart; a summed
    // residual e leaves the base off by at most e, turned by at most e / s.
    ASSERT_LT(r.maxHardResidual, 1e-4);
    const double e = r.maxHardResidual + 1e-12, span = 0.5 * m.bodies[base].boundingRadius;
    for (const auto& st : r.trajectory.states) {
        // The base frame 0.25 m above the cart's origin, turned with it.
        const sdk::Pose want = st.poses[cartBody] * sdk::Pose{sdk::Vec3(0, 0, 0.25), sdk::Quat::Identity()};
        EXPECT_LE((st.poses[base].position - want.position).norm(), e) << "step " << st.step;
        EXPECT_LE(sdk::angleBetween(st.poses[base].orientation, want.orientation), e / span) << "step " << st.step;
    }
    // It moved: 1 s at (0.2, 0.1) m/s.
    EXPECT_NEAR((r.trajectory.states.back().poses[base].position - r.trajectory.states.front().poses[base].position).norm(),
                std::hypot(0.2, 0.1), 2 * e);
}

TEST_F(Articulated, ARecordedMoveItSceneIsAnObstacle) {
    const std::string ur5 = std::string(PROTOPLAN_SOURCE_DIR) + "/resources/robots/ur5/";
    nlohmann::json study = {
        {"protoplan", 1},
        {"name", "UR5 in a MotionBenchMaker box scene"},
        {"scene",
         {{"robots",
           {{{"name", "arm"},
             {"coordinates", "points"},
             {"urdf", {{"file", ur5 + "urdf/ur5_joint_limited_robot.urdf"}, {"search_roots", {ur5}}}},
             {"end_effector", "tool0"},
             {"goal", {{"position", {0.3, 0.5, 0.6}}}}}}},
          {"obstacles", {{{"name", "box_scene"}, {"mesh", std::string(PROTOPLAN_TEST_DATA_DIR) + "/moveit/box_ur5_scene0001.yaml"}}}}}},
        {"components", {{"dynamics", "rigid"}, {"collision", "fcl"}, {"solver", "gauss_seidel"}}}};
    const fs::path file = dir_ / "scene.json";
    std::ofstream(file) << study.dump(2);
    auto s = app::loadStudy(file.string(), *registry_);
    ASSERT_TRUE(s.ok()) << s.diagnostics.format();
    const auto& b = s.model->bodies[s.model->findBody("box_scene")];
    // The scene's "base" box, 0.7 x 0.7 x 0.04 m centred at (0.4254, 0.5635, 0.3447) and turned
    // about z, lies inside the obstacle's bounds; its collision objects are one closed body each.
    EXPECT_GT(b.mesh->triangleCount(), 12u * 5);
    EXPECT_TRUE((b.localBounds.min.array() <= sdk::Vec3(0.4254, 0.5635, 0.3447).array() - 0.02).all());
    EXPECT_TRUE((b.localBounds.max.array() >= sdk::Vec3(0.4254, 0.5635, 0.3447).array() + 0.02).all());
    // Every arm link is in a collision pair with it.
    int pairs = 0;
    for (const auto& [x, y] : s.model->collisionPairs) pairs += (x == s.model->findBody("box_scene") || y == s.model->findBody("box_scene"));
    EXPECT_EQ(pairs, 7);
}

}  // namespace

