// URDF arms in reduced coordinates (dynamics "articulated"): the links the DCA moves are where
// the kinematics of the recorded joints puts them; a joint goal is tracked by joint-space path
// following; limits wider than a turn hold and are recorded unwrapped; mimic joints follow
// their sources; the arm's contacts keep it out of an obstacle; the point-constraint arm holds
// wide limits and mimics too; guessed inertials are warnings; MoveIt requests give start and
// goal with located errors; and a goal in collision or out of any path's reach is reported.

#include "run_study.h"
#include "engine/components.h"
#include "study/study_loader.h"

#include "protoplan/util/robot_kinematics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace {

using namespace protoplan;
namespace fs = std::filesystem;

const std::string kUrdf = std::string(PROTOPLAN_TEST_DATA_DIR) + "/urdf/";
const std::string kUr5 = std::string(PROTOPLAN_SOURCE_DIR) + "/resources/robots/ur5/";
const std::string kUr5Robotiq = std::string(PROTOPLAN_SOURCE_DIR) + "/resources/robots/ur5_robotiq/";
const std::string kMoveit = std::string(PROTOPLAN_TEST_DATA_DIR) + "/moveit/";

class Arm : public testing_support::StudyTest {
protected:
    Arm() : StudyTest("arm") {}

    app::LoadedStudy load(const nlohmann::json& robot, const nlohmann::json& constraints, const nlohmann::json& obstacles = nlohmann::json::array(),
                          const nlohmann::json& components = nlohmann::json(), std::int64_t maxSteps = 6000) {
        nlohmann::json study = {
            {"protoplan", 1},
            {"name", "arm"},
            {"scene", {{"robots", {robot}}, {"obstacles", obstacles}}},
            {"constraints", constraints},
            {"components", components.is_null() ? nlohmann::json{{"dynamics", "articulated"}, {"collision", "fcl"}, {"solver", "gauss_seidel"}}
                                                 : components},
            {"simulation", {{"time_step", 0.004}, {"max_steps", maxSteps}}}};
        const fs::path file = dir_ / "study.json";
        std::ofstream(file) << study.dump(2);
        return app::loadStudy(file.string(), *registry_);
    }
    static app::RunResult run(const app::LoadedStudy& s) { return testing_support::runStudy(s, *registry_); }

    static nlohmann::json turret(const nlohmann::json& goal, const nlohmann::json& start = nlohmann::json::object()) {
        return {{"name", "arm"}, {"coordinates", "reduced"}, {"urdf", kUrdf + "turret.urdf"}, {"start_configuration", start}, {"end_effector", "tool"}, {"goal", goal}};
    }
    // A post 6 x 6 cm and 40 cm tall, its pose at its centre.
    void shape() const {
        std::ofstream(dir_ / "post.shape.json") << R"({"protoplan_shape": 1, "parts": [{"box": {"size": [0.06, 0.06, 0.4]}}]})";
    }
    static nlohmann::json follow(double speed = 1.0) {
        return nlohmann::json::array({{{"type", "joint_path_following"}, {"robot", "arm"}, {"speed", speed}}});
    }
};

int column(const app::Trajectory& t, const std::string& joint) {
    for (std::size_t c = 0; c < t.joints.size(); ++c)
        if (t.joints[c] == joint) return int(c);
    return -1;
}

TEST_F(Arm, LinksAreWhereTheKinematicsOfTheRecordedJointsPutThem) {
    auto s = load({{"name", "arm"},
                   {"coordinates", "reduced"}, {"urdf", {{"file", kUr5 + "urdf/ur5_joint_limited_robot.urdf"}, {"search_roots", {kUr5}}, {"srdf", kUr5 + "srdf/ur5.srdf"}}},
                   {"start_configuration", {{"shoulder_lift_joint", -1.5708}, {"elbow_joint", 1.5708}, {"wrist_1_joint", -1.5708}}},
                   {"end_effector", "tool0"},
                   {"goal", {{"configuration", {{"shoulder_pan_joint", 1.2}, {"shoulder_lift_joint", -1.0}, {"elbow_joint", 0.6},
                                                {"wrist_1_joint", -1.0}, {"wrist_2_joint", 0.8}, {"wrist_3_joint", -2.0}}},
                             {"joint_tolerance", 0.005}}}},
                  follow());
    ASSERT_TRUE(s.ok()) << s.diagnostics.format();
    EXPECT_EQ(s.model->robots[0].type, "arm");
    EXPECT_TRUE(s.model->robots[0].properties.reducedCoordinates);
    const auto r = run(s);
    ASSERT_EQ(r.status, "reached_goal") << r.reason;
    ASSERT_TRUE(r.verification && r.verification->valid()) << "the trajectory verifies";
    EXPECT_LE(r.robots.at(0).finalJointError, 0.005);
    // The DCA's link frames (recorded poses) against the SDK's forward kinematics of the recorded
    // joints: the same transforms in another order of products, so rounding only.
    const auto& m = *s.model;
    const sdk::RobotKinematics kin(m, 0);
    std::vector<sdk::Pose> poses = m.initialPoses();
    double worst = 0, turn = 0;
    for (const auto& st : r.trajectory.states) {
        std::vector<double> q = kin.initial();
        for (std::size_t k = 0; k < m.robots[0].joints.size(); ++k)
            if (const int c = column(r.trajectory, m.joints[std::size_t(m.robots[0].joints[k])].name); c >= 0) q[k] = st.joints[std::size_t(c)];
        kin.poses(q, poses);
        for (int b : m.robots[0].bodies) {
            worst = std::max(worst, (poses[std::size_t(b)].position - st.poses[std::size_t(b)].position).norm());
            // The angle of the relative rotation from its vector part, 2 |v| (angleBetween's acos
            // cannot resolve angles under about 3e-8 rad near 0).
            turn = std::max(turn, 2 * (poses[std::size_t(b)].orientation * st.poses[std::size_t(b)].orientation.conjugate()).vec().norm());
        }
    }
    EXPECT_LT(worst, 1e-9);
    EXPECT_LT(turn, 1e-9);
}

TEST_F(Arm, ALimitWiderThanATurnHoldsAndIsRecordedUnwrapped) {
    // A stiff, barely damped servo onto the turn's upper limit at 5.2 rad overshoots it unless the
    // dynamics holds it; the recorded angle goes past pi, as the joint does.
    // From 4 rad (past pi already), so the end effector nears its goal all the way.
    auto s = load(turret({{"configuration", {{"turn", 5.2}, {"lift", 0.3}}}, {"joint_tolerance", 0.01}}, {{"turn", 4.0}}),
                  nlohmann::json::array({{{"type", "joint_path_following"}, {"robot", "arm"}, {"stiffness", 400}, {"damping", 4},
                                          {"max_acceleration", 100}}}));
    ASSERT_TRUE(s.ok()) << s.diagnostics.format();
    const auto r = run(s);
    ASSERT_EQ(r.status, "reached_goal") << r.reason;
    const int c = column(r.trajectory, "arm/turn");
    ASSERT_GE(c, 0);
    double top = -1e9;
    for (const auto& st : r.trajectory.states) top = std::max(top, st.joints[std::size_t(c)]);
    EXPECT_GT(top, M_PI) << "recorded unwrapped";
    EXPECT_LE(top, 5.2 + 1e-12) << "the limit holds (positions are put back on it)";
    EXPECT_NEAR(r.trajectory.states.back().joints[std::size_t(c)], 5.2, 0.01);
    EXPECT_LE(r.maxJointLimitExcess, 1e-12);
    ASSERT_TRUE(r.verification && r.verification->valid());
}

TEST_F(Arm, AMimicJointFollowsItsSource) {
    auto s = load(turret({{"configuration", {{"finger_a_joint", 0.02}, {"lift", 0.4}}}, {"joint_tolerance", 0.001}}), follow(0.5));
    ASSERT_TRUE(s.ok()) << s.diagnostics.format();
    // The goal holds the mimic too: finger_b at -0.02.
    const auto& goal = s.model->robots[0].goal.configuration;
    ASSERT_EQ(goal.size(), 3u);
    EXPECT_EQ(s.model->joints[std::size_t(goal.back().first)].name, "arm/finger_b_joint");
    EXPECT_DOUBLE_EQ(goal.back().second, -0.02);
    const auto r = run(s);
    ASSERT_EQ(r.status, "reached_goal") << r.reason;
    const int a = column(r.trajectory, "arm/finger_a_joint"), b = column(r.trajectory, "arm/finger_b_joint");
    double worst = 0, opened = 0;
    for (const auto& st : r.trajectory.states) {
        worst = std::max(worst, std::abs(st.joints[std::size_t(b)] + st.joints[std::size_t(a)]));
        opened = std::max(opened, st.joints[std::size_t(a)]);
    }
    EXPECT_GT(opened, 0.019);
    // Read back from the poses (finger_b is no prismatic joint with a coordinate of its own in the
    // trajectory's sense: its slide along its axis), rounding only.
    EXPECT_LT(worst, 1e-9);
}

TEST_F(Arm, GuessedInertialsAreAWarningNamingTheLinkAndTheDensity) {
    auto s = load(turret({{"configuration", {{"lift", 0.4}}}}), follow());
    ASSERT_TRUE(s.ok()) << s.diagnostics.format();
    const std::string text = s.diagnostics.format();
    EXPECT_NE(text.find("warning"), std::string::npos) << text;
    EXPECT_NE(text.find("link finger_a (body \"arm/finger_a\") has no <inertial>"), std::string::npos) << text;
    EXPECT_NE(text.find("at 1000 kg/m^3"), std::string::npos) << text;
    // 0.06 x 0.01 x 0.02 m at 1000 kg/m^3: 12 g.
    EXPECT_NE(text.find("0.012 kg"), std::string::npos) << text;
}

TEST_F(Arm, AMimicInTheStartConfigurationIsAnError) {
    auto s = load(turret({{"configuration", {{"lift", 0.4}}}}, {{"finger_b_joint", -0.01}}), follow());
    ASSERT_FALSE(s.ok());
    const std::string text = s.diagnostics.format();
    EXPECT_NE(text.find("/scene/robots/0/start_configuration"), std::string::npos) << text;
    EXPECT_NE(text.find("names joint \"finger_b_joint\", which mimics \"finger_a_joint\""), std::string::npos) << text;
}

TEST_F(Arm, APointConstraintArmHoldsWideLimitsAndMimicsToo) {
    nlohmann::json robot = turret({{"configuration", {{"finger_a_joint", 0.02}, {"lift", 0.4}}}, {"joint_tolerance", 0.002}});
    robot["coordinates"] = "points";
    auto s = load(robot, nlohmann::json::array({{{"type", "joint_attraction"}, {"robot", "arm"}, {"stiffness", 30}, {"damping", 12}}}),
                  nlohmann::json::array(),
                  {{"dynamics", {{"name", "rigid"}, {"linear_damping", 4}, {"angular_damping", 4}}}, {"collision", "fcl"},
                   {"solver", {{"name", "gauss_seidel"}, {"max_iterations", 30}, {"inner_iterations", 100}, {"tolerance", 1e-5}}}});
    ASSERT_TRUE(s.ok()) << s.diagnostics.format();
    EXPECT_EQ(s.model->robots[0].type, "articulated");
    sdk::Diagnostics d;
    auto components = app::createComponents(*s.model, *registry_, d);
    ASSERT_TRUE(components) << d.format();
    bool described = false;
    for (const auto& c : components->constraints) described = described || c->describe() == "joint_limits(4 joints, 1 mimic)";
    EXPECT_TRUE(described) << "the wide turn and both fingers are limited, finger_b mimics finger_a";
    const auto r = run(s);
    ASSERT_EQ(r.status, "reached_goal") << r.reason;
    const int a = column(r.trajectory, "arm/finger_a_joint"), b = column(r.trajectory, "arm/finger_b_joint");
    double worst = 0;
    for (const auto& st : r.trajectory.states) worst = std::max(worst, std::abs(st.joints[std::size_t(b)] + st.joints[std::size_t(a)]));
    EXPECT_LT(worst, 1e-5) << "within the solver's tolerance";
}

TEST_F(Arm, AMoveItRequestGivesTheStartAndTheGoal) {
    auto s = load({{"name", "arm"},
                   {"coordinates", "reduced"}, {"urdf", {{"file", kUr5Robotiq + "ur5_robotiq85.urdf"}, {"srdf", kUr5Robotiq + "ur5_robotiq85.srdf"}}},
                   {"moveit_request", kMoveit + "box_ur5_request0001.yaml"},
                   {"end_effector", "tool0"}},
                  follow());
    ASSERT_TRUE(s.ok()) << s.diagnostics.format();
    const auto& m = *s.model;
    auto joint = [&](const std::string& n) -> const sdk::Joint& {
        for (const auto& j : m.joints)
            if (j.name == "arm/" + n) return j;
        throw std::runtime_error("no joint " + n);
    };
    // box_ur5/request0001.yaml: start [1.57, -1.5707, 0, -1.5707, -1.57, 3.14], goal from its joint constraints.
    EXPECT_DOUBLE_EQ(joint("shoulder_pan_joint").initialPosition, 1.57);
    EXPECT_DOUBLE_EQ(joint("wrist_3_joint").initialPosition, 3.14);
    ASSERT_EQ(m.robots[0].goal.configuration.size(), 6u);
    EXPECT_EQ(m.robots[0].goal.jointTolerance, 0.01);
}

TEST_F(Arm, AMoveItRequestsUnknownJointIsAnErrorAtItsLine) {
    std::ifstream in(kMoveit + "box_ur5_request0001.yaml");
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::size_t at = text.find("joint_name: wrist_2_joint");
    ASSERT_NE(at, std::string::npos);
    text.replace(at, std::string("joint_name: wrist_2_joint").size(), "joint_name: wrist_9_joint");
    std::ofstream(dir_ / "request.yaml") << text;
    const int line = 1 + int(std::count(text.begin(), text.begin() + std::ptrdiff_t(at), '\n'));
    auto s = load({{"name", "arm"},
                   {"coordinates", "reduced"}, {"urdf", {{"file", kUr5Robotiq + "ur5_robotiq85.urdf"}, {"srdf", kUr5Robotiq + "ur5_robotiq85.srdf"}}},
                   {"moveit_request", (dir_ / "request.yaml").string()},
                   {"end_effector", "tool0"}},
                  follow());
    ASSERT_FALSE(s.ok());
    const std::string msg = s.diagnostics.format();
    EXPECT_NE(msg.find("request.yaml:" + std::to_string(line) + ":"), std::string::npos) << msg;
    EXPECT_NE(msg.find("goal_constraints names joint \"wrist_9_joint\", which the URDF"), std::string::npos) << msg;
    EXPECT_NE(msg.find("its movable joints: shoulder_pan_joint, shoulder_lift_joint, elbow_joint, wrist_1_joint, wrist_2_joint, wrist_3_joint"),
              std::string::npos)
        << msg;
}

TEST_F(Arm, AGoalConfigurationInCollisionIsAnErrorAtTheGoal) {
    shape();
    // The arm's goal (turn 0.75, lift 0) lies through the post.
    auto s = load(turret({{"configuration", {{"turn", 0.75}, {"lift", 0.0}}}}), follow(),
                  nlohmann::json::array({{{"name", "post"}, {"mesh", (dir_ / "post.shape.json").string()},
                                          {"pose", {{"position", {0.3 * std::cos(0.75), 0.3 * std::sin(0.75), 0.2}}}}}}));
    ASSERT_TRUE(s.ok()) << s.diagnostics.format();
    sdk::Diagnostics d;
    auto components = app::createComponents(*s.model, *registry_, d);
    ASSERT_TRUE(components) << d.format();
    app::Engine engine(*s.model, *components, app::RunOptions{});
    std::vector<std::string> log;
    EXPECT_FALSE(engine.prepare(d, log));
    const std::string msg = d.format();
    EXPECT_NE(msg.find("/scene/robots/0/goal"), std::string::npos) << msg;
    EXPECT_NE(msg.find("the goal configuration of robot \"arm\" is in collision (\"arm/arm\" with \"post\""), std::string::npos) << msg;
}

TEST_F(Arm, AGoalNoPathReachesFailsWhenThePlannersBudgetIsSpent) {
    // Two tall radial walls at 60 and 120 degrees, from 7 cm off the turn's axis (past the turret,
    // 6 cm) out to 67 cm and from 11 cm (above the base) to 1.61 m: the arm pointing at 90 degrees
    // between them is free, but no turn either way gets it there, not even with the arm lifted
    // to its 1.4 rad limit (its 46 cm then reach 8 cm out, and it is 5 cm thick). The ompl
    // sampler spends its 0.5 s and the run fails at once, saying so.
    std::ofstream(dir_ / "wall.shape.json") << R"({"protoplan_shape": 1, "parts": [{"box": {"size": [0.6, 0.02, 1.5]}, "position": [0.37, 0, 0.86]}]})";
    auto wall = [&](const std::string& name, double deg) {
        return nlohmann::json{{"name", name}, {"mesh", (dir_ / "wall.shape.json").string()}, {"pose", {{"rpy_deg", {0, 0, deg}}}}};
    };
    nlohmann::json components = {{"dynamics", "articulated"}, {"collision", "fcl"}, {"solver", "gauss_seidel"},
                                 {"sampler", {{"name", "ompl"}, {"time_limit", 0.5}}}};
    auto s = load(turret({{"configuration", {{"turn", M_PI / 2}, {"lift", 0.0}}}}), follow(), nlohmann::json::array({wall("w60", 60), wall("w120", 120)}),
                  components);
    ASSERT_TRUE(s.ok()) << s.diagnostics.format();
    const auto r = run(s);
    EXPECT_EQ(r.status, "failed");
    EXPECT_NE(r.reason.find("sampler \"ompl\" found no guiding path for robot \"arm\": no guiding path in 0.5 s (planner RRTConnect"),
              std::string::npos)
        << r.reason;
    EXPECT_EQ(r.steps, 0);
}

}  // namespace
