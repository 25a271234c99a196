// importer_urdf on the robots of resources/robots (UR5, Panda, ABB IRB 2400) and on broken
// files: structure, link frames at zero against the arms' published geometry, package://
// resolution, inertials, visuals, SRDF pairs, mimic joints, and located errors (also where
// urdfdom rejects a file without saying where).
#include "assimp_importer.h"
#include "urdf_importer.h"
#include "urdf_model.h"

#include "protoplan/util/io.h"

#include <gtest/gtest.h>

#include <map>

namespace {

using namespace protoplan;
namespace fs = std::filesystem;

const fs::path kRobots = fs::path(PROTOPLAN_SOURCE_DIR) / "resources/robots";
const fs::path kBroken = fs::path(PROTOPLAN_SOURCE_DIR) / "tests/data/urdf";

sdk::ImportResult importUrdf(const fs::path& file, std::vector<fs::path> roots = {}, const std::string& srdf = "") {
    sdk::ImportRequest req;
    req.file = file;
    req.searchRoots = std::move(roots);
    req.options = sdk::ParamValues(nlohmann::json{{"srdf", srdf}});
    req.importNested = [](const sdk::ImportRequest& r) {
        return plugins::importer_assimp::AssimpImporter().import(r);
    };
    return plugins::importer_urdf::UrdfImporter().import(req);
}

int body(const sdk::SceneDescription& s, const std::string& name) {
    for (std::size_t i = 0; i < s.bodies.size(); ++i)
        if (s.bodies[i].name == name) return int(i);
    ADD_FAILURE() << "no body " << name;
    return 0;
}

std::string messages(const sdk::Diagnostics& d) { return d.format(); }

TEST(UrdfImporter, Ur5LinksJointsAndTheToolAtZero) {
    const auto r = importUrdf(kRobots / "ur5/urdf/ur5_joint_limited_robot.urdf", {kRobots / "ur5"},
                              (kRobots / "ur5/srdf/ur5.srdf").string());
    ASSERT_EQ(r.status, sdk::ImportStatus::Loaded) << messages(r.diagnostics);
    const auto& s = r.scene;
    EXPECT_EQ(s.name, "ur5");
    EXPECT_EQ(s.bodies.size(), 11u);
    EXPECT_EQ(s.joints.size(), 10u);
    int revolute = 0;
    for (const auto& j : s.joints)
        if (j.type == sdk::JointType::Revolute) {
            ++revolute;
            EXPECT_TRUE(j.limited);
            EXPECT_NEAR(j.upper, M_PI, 1e-9);
        }
    EXPECT_EQ(revolute, 6);
    // UR5 at zero: the flange 0.425 + 0.39225 m out, offsets 0.13585 - 0.1197 + 0.093 + 0.0823
    // sideways and 0.089159 - 0.09465 up (Universal Robots' DH parameters).
    const sdk::Vec3 ee = s.bodies[body(s, "ee_link")].pose.position - s.bodies[body(s, "base_link")].pose.position;
    EXPECT_NEAR(ee.x(), 0.81725, 1e-6);
    EXPECT_NEAR(ee.y(), 0.19145, 1e-6);
    EXPECT_NEAR(ee.z(), -0.005491, 1e-6);
    // Collision STLs found through package:// against the root; visuals (DAE) are not there.
    const auto& upper = s.bodies[body(s, "upper_arm_link")];
    EXPECT_GT(upper.mesh.triangles.size(), 100u);
    EXPECT_FALSE(upper.visual);
    ASSERT_TRUE(upper.inertial);
    EXPECT_DOUBLE_EQ(upper.inertial->mass, 8.393);
    EXPECT_NEAR(upper.inertial->centerOfMass.z(), 0.28, 1e-12);
    EXPECT_TRUE(s.bodies[body(s, "tool0")].mesh.triangles.empty());  // a frame without geometry
    EXPECT_EQ(s.disabledCollisions.size(), 10u);
    // Each missing visual is a warning naming the file and the line of its <visual>.
    const std::string w = messages(r.diagnostics);
    EXPECT_NE(w.find("ur5_joint_limited_robot.urdf:42: warning: visual mesh \"package://example-robot-data/robots/"
                     "ur_description/meshes/ur5/visual/base.dae\" of link \"base_link\" not found"),
              std::string::npos)
        << w;
}

TEST(UrdfImporter, PandaPrismaticFingersAndSrdf) {
    const auto r = importUrdf(kRobots / "panda/urdf/panda.urdf", {kRobots / "panda"}, (kRobots / "panda/srdf/panda.srdf").string());
    ASSERT_EQ(r.status, sdk::ImportStatus::Loaded) << messages(r.diagnostics);
    int prismatic = 0;
    for (const auto& j : r.scene.joints)
        if (j.type == sdk::JointType::Prismatic) {
            ++prismatic;
            EXPECT_DOUBLE_EQ(j.lower, 0.0);
            EXPECT_DOUBLE_EQ(j.upper, 0.04);
            EXPECT_TRUE(j.axis.isApprox(sdk::Vec3::UnitY()) || j.axis.isApprox(-sdk::Vec3::UnitY()));
        }
    EXPECT_EQ(prismatic, 2);
    EXPECT_GT(r.scene.disabledCollisions.size(), 20u);
}

TEST(UrdfImporter, AbbVisualDaeAndCollisionStl) {
    const auto r = importUrdf(kRobots / "abb_irb2400/urdf/irb2400.urdf", {kRobots / "abb_irb2400"});
    ASSERT_EQ(r.status, sdk::ImportStatus::Loaded) << messages(r.diagnostics);
    const auto& l1 = r.scene.bodies[body(r.scene, "link_1")];
    ASSERT_TRUE(l1.visual);
    EXPECT_GT(l1.visual->triangles.size(), l1.mesh.triangles.size());  // the DAE is the finer one
    // The visual and the collision mesh describe the same part: their boxes agree to a few cm.
    const sdk::Aabb v = sdk::bounds(*l1.visual), c = sdk::bounds(l1.mesh);
    EXPECT_LT((v.min - c.min).norm(), 0.05) << v.min.transpose() << " vs " << c.min.transpose();
    EXPECT_LT((v.max - c.max).norm(), 0.05) << v.max.transpose() << " vs " << c.max.transpose();
}

TEST(UrdfImporter, PrimitivesInertialsAndColours) {
    const auto r = importUrdf(kBroken / "primitives.urdf");
    ASSERT_EQ(r.status, sdk::ImportStatus::Loaded) << messages(r.diagnostics);
    const auto& s = r.scene;
    const auto& upper = s.bodies[body(s, "upper")];
    const sdk::Aabb b = sdk::bounds(upper.mesh);
    EXPECT_NEAR(b.min.x(), 0.0, 1e-12);
    EXPECT_NEAR(b.max.x(), 0.4, 1e-12);
    ASSERT_TRUE(upper.color);
    EXPECT_FLOAT_EQ((*upper.color)[2], 0.8f);  // the named material
    // The cylinder is centred on its origin, as URDF says.
    const sdk::Aabb base = sdk::bounds(s.bodies[body(s, "base")].mesh);
    EXPECT_NEAR(base.min.z(), -0.05, 1e-12);
    EXPECT_NEAR(base.max.z(), 0.05, 1e-12);
    // The forearm's inertia is given in a frame turned 90 degrees about z: iyy and ixx swap.
    const auto& fore = *s.bodies[body(s, "fore")].inertial;
    EXPECT_NEAR(fore.inertia(0, 0), 0.001, 1e-12);
    EXPECT_NEAR(fore.inertia(1, 1), 0.01, 1e-12);
    EXPECT_NEAR(s.bodies[body(s, "tip")].pose.position.x(), 0.7, 1e-12);
}

struct Broken {
    std::string file, expected;
};

class BrokenUrdf : public ::testing::TestWithParam<Broken> {};

TEST_P(BrokenUrdf, IsAnErrorWithItsLine) {
    const auto r = importUrdf(kBroken / GetParam().file);
    EXPECT_EQ(r.status, sdk::ImportStatus::Error);
    const std::string m = messages(r.diagnostics);
    EXPECT_NE(m.find((kBroken / GetParam().file).string() + GetParam().expected), std::string::npos) << m;
}

INSTANTIATE_TEST_SUITE_P(
    Files, BrokenUrdf,
    ::testing::Values(Broken{"malformed.urdf", ":6: error: not well-formed XML: error parsing element"},
                      Broken{"floating_joint.urdf", ":5: error: joint \"free\" has type \"floating\"; supported: continuous, fixed, "
                                                    "prismatic, revolute (floating and planar joints are not)"},
                      Broken{"missing_link.urdf", ":4: error: joint \"j\" names link \"nowhere\", which is not defined"},
                      Broken{"two_roots.urdf", ":2: error: the robot has 2 root links (a, b); a URDF is one tree"},
                      Broken{"revolute_without_limits.urdf", ":5: error: joint \"hinge\" is revolute and needs <limit"},
                      Broken{"missing_meshes.urdf", ":12: error: collision mesh \"package://nowhere/meshes/collision/b.stl\" of link "
                                                    "\"b\" not found"},
                      // urdfdom rejects these without a position: placed at the element it means.
                      Broken{"box_without_size.urdf", ":5: error: urdfdom rejects the file: Box shape has no size attribute"},
                      Broken{"limit_without_effort.urdf", ":8: error: urdfdom rejects the file: joint limit: no effort"},
                      Broken{"unknown_geometry.urdf", ":5: error: unknown geometry <capsule>; valid: mesh, box, cylinder, sphere"},
                      // A fuzzer's input (fuzz_urdf): a second <robot> element after the first, whose root
                      // urdfdom takes from elsewhere (was: std::out_of_range, a crash).
                      Broken{"second_robot_element.urdf", ":55: error: the URDF's root link \"base\" is not one of the links of its <robot> element"},
                      // urdfdom lets the second joint take the child: our check.
                      Broken{"child_of_two_joints.urdf", ":10: error: link \"b\" is the child of two joints (\"ab\" and \"cb\"); a "
                                                         "URDF is a tree"}),
    [](const auto& info) { return info.param.file.substr(0, info.param.file.find('.')); });

TEST(UrdfImporter, UrdfdomSaysNothingOnStderr) {
    // Its messages are the diagnostics (console_bridge's output is captured).
    testing::internal::CaptureStderr();
    const auto r = importUrdf(kBroken / "box_without_size.urdf");
    EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
    EXPECT_EQ(r.status, sdk::ImportStatus::Error);
}

TEST(UrdfImporter, MimicIsRead) {
    const fs::path file = kBroken / "mimic.urdf";
    sdk::Diagnostics d;
    const auto m = plugins::importer_urdf::parseUrdf(*sdk::readFile(file.string()), file.string(), d);
    ASSERT_TRUE(m) << d.format();
    EXPECT_TRUE(d.empty()) << d.format();
    ASSERT_EQ(m->joints.size(), 2u);
    EXPECT_FALSE(m->joints[0].mimic);
    ASSERT_TRUE(m->joints[1].mimic);
    EXPECT_EQ(m->joints[1].mimic->joint, "left_finger");
    EXPECT_DOUBLE_EQ(m->joints[1].mimic->multiplier, -1.0);
    EXPECT_DOUBLE_EQ(m->joints[1].mimic->offset, 0.01);
    // The Panda's second finger follows the first with urdfdom's defaults (1, 0).
    const fs::path panda = kRobots / "panda/urdf/panda.urdf";
    const auto p = plugins::importer_urdf::parseUrdf(*sdk::readFile(panda.string()), panda.string(), d);
    ASSERT_TRUE(p) << d.format();
    int mimics = 0;
    for (const auto& j : p->joints)
        if (j.mimic) {
            ++mimics;
            EXPECT_EQ(j.name, "panda_finger_joint2");
            EXPECT_EQ(j.mimic->joint, "panda_finger_joint1");
            EXPECT_DOUBLE_EQ(j.mimic->multiplier, 1.0);
            EXPECT_DOUBLE_EQ(j.mimic->offset, 0.0);
        }
    EXPECT_EQ(mimics, 1);
}

TEST(UrdfImporter, AMissingVisualIsOnlyAWarning) {
    const auto r = importUrdf(kBroken / "missing_meshes.urdf");
    const std::string m = messages(r.diagnostics);
    EXPECT_NE(m.find("missing_meshes.urdf:4: warning: visual mesh \"package://nowhere/meshes/visual/a.dae\" of link \"a\" not found"),
              std::string::npos)
        << m;
}

TEST(UrdfImporter, PackageUrisResolveAgainstEachRootByTheLongestTail) {
    // The UR5's URIs name example-robot-data/robots/ur_description/meshes/...; a root that is a
    // copy of the mesh folder's parent still finds them; no root finds none.
    const auto none = importUrdf(kRobots / "ur5/urdf/ur5_joint_limited_robot.urdf", {});
    EXPECT_EQ(none.status, sdk::ImportStatus::Error);
    EXPECT_NE(messages(none.diagnostics).find("(no search roots to look in)"), std::string::npos);
    const auto wrongThenRight = importUrdf(kRobots / "ur5/urdf/ur5_joint_limited_robot.urdf", {kRobots / "panda", kRobots / "ur5"});
    EXPECT_EQ(wrongThenRight.status, sdk::ImportStatus::Loaded) << messages(wrongThenRight.diagnostics);
}

}  // namespace
