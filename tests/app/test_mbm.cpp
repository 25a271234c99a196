// MotionBenchMaker problems end to end, as tools/moveit_studies.py writes their studies: the
// UR5 + Robotiq of resources/robots/ur5_robotiq (the shared description with coarse gripper
// meshes), the recorded scene as an obstacle (moveit_scene), the start and goal from the
// recorded request (moveit_request), OMPL RRTConnect in joint space, the path followed in
// reduced coordinates and the trajectory verified. The full benchmark (300 problems, against
// OMPL alone) is tests/bench/mbm.py.

#include "run_study.h"
#include "study/study_loader.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace {

using namespace protoplan;
namespace fs = std::filesystem;

const std::string kRobot = std::string(PROTOPLAN_SOURCE_DIR) + "/resources/robots/ur5_robotiq/";
const std::string kProblems = std::string(PROTOPLAN_TEST_DATA_DIR) + "/moveit/";

class Mbm : public testing_support::StudyTest, public ::testing::WithParamInterface<std::string> {
protected:
    Mbm() : StudyTest("mbm") {}
};

TEST_P(Mbm, AProblemIsPlannedFollowedAndVerified) {
    const std::string p = GetParam();
    const nlohmann::json study = {
        {"protoplan", 1},
        {"name", p},
        {"seed", 1},
        {"scene",
         {{"obstacles", {{{"name", "scene"}, {"mesh", kProblems + p + "_scene0001.yaml"}}}},
          {"robots",
           {{{"name", "arm"},
             {"coordinates", "reduced"}, {"urdf", {{"file", kRobot + "ur5_robotiq85.urdf"}, {"srdf", kRobot + "ur5_robotiq85.srdf"}}},
             {"moveit_request", kProblems + p + "_request0001.yaml"},
             {"end_effector", "tool0"}}}}}},
        {"constraints", {{{"type", "joint_path_following"}, {"robot", "arm"}}}},
        {"components", {{"dynamics", "articulated"}, {"collision", "fcl"}, {"solver", "gauss_seidel"},
                        {"sampler", {{"name", "ompl"}, {"time_limit", 30}}}}},
        {"simulation", {{"time_step", 0.004}, {"max_steps", 20000}}}};
    const fs::path file = dir_ / "study.json";
    std::ofstream(file) << study.dump(2);
    auto s = app::loadStudy(file.string(), *registry_);
    ASSERT_TRUE(s.ok()) << s.diagnostics.format();
    const auto r = testing_support::runStudy(s, *registry_);
    EXPECT_EQ(r.status, "reached_goal") << r.reason;
    ASSERT_TRUE(r.verification);
    EXPECT_TRUE(r.verification->valid());
    EXPECT_LE(r.robots.at(0).finalJointError, s.model->robots[0].goal.jointTolerance);
    ASSERT_EQ(r.plans.size(), 1u);
    EXPECT_TRUE(r.plans[0].found);
}

INSTANTIATE_TEST_SUITE_P(MotionBenchMaker, Mbm, ::testing::Values("box_ur5", "bookshelf_small_ur5"));

}  // namespace
