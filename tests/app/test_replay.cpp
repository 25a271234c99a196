// replay.glb of a run with every kind of content — a rigid robot, a deformable one, an obstacle,
// guiding paths, a state that is not finite — read back as glTF and checked by the Khronos
// validator (npm gltf-validator, run with node).
#include "replay/replay_gltf.h"
#include "protoplan/testing/scene_builders.h"

#include <gtest/gtest.h>

#include <QProcess>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>

namespace {

using namespace protoplan;
using namespace protoplan::app;

// The JSON chunk of a GLB.
nlohmann::json glbJson(const std::string& glb) {
    std::uint32_t length = 0;
    std::memcpy(&length, glb.data() + 12, 4);
    return nlohmann::json::parse(glb.substr(20, length));
}

nlohmann::json validate(const std::string& glb) {
    const auto path = std::filesystem::temp_directory_path() / ("protoplan_replay_" + std::to_string(::getpid()) + ".glb");
    std::ofstream(path, std::ios::binary) << glb;
    QProcess p;
    p.start(PROTOPLAN_NODE, {PROTOPLAN_SOURCE_DIR "/tests/tools/validate_gltf.mjs", QString::fromStdString(path.string()), PROTOPLAN_VIEWER_MODULES});
    EXPECT_TRUE(p.waitForFinished(120000));
    std::filesystem::remove(path);
    const std::string out = p.readAllStandardOutput().toStdString();
    EXPECT_FALSE(out.empty()) << p.readAllStandardError().toStdString();
    return out.empty() ? nlohmann::json() : nlohmann::json::parse(out);
}

TEST(Replay, EveryKindOfBodyMakesValidGltf) {
    sdk::SceneModel m;
    m.name = "replay test";
    m.bodies.push_back(protoplan::testing::makeTestBody("part", sdk::makeBox({0.1, 0.1, 0.1}), {}, true));
    m.bodies.push_back(protoplan::testing::makeTestBody("ball", sdk::makeIcosphere(0.05, 1), protoplan::testing::at(0.3), true));
    m.bodies.push_back(protoplan::testing::makeTestBody("wall", sdk::makeBox({1, 0.05, 0.5}), protoplan::testing::at(0, 0.3), false));
    m.bodies[2].color = {0.6f, 0.6f, 0.6f, 0.5f};
    for (int r = 0; r < 2; ++r) {
        sdk::Robot robot;
        robot.name = m.bodies[r].name;
        robot.bodies = {r};
        robot.referenceBody = r;
        robot.start = m.bodies[r].initialPose;
        robot.goal.position = {0.2, 0.0, 0.3};
        m.bodies[r].robot = r;
        m.robots.push_back(robot);
    }
    Trajectory t;
    t.bodies = {"part", "ball", "wall"};
    t.deformable = {"ball"};
    t.guides = {{{0.1, 0, 0.1}, {0.2, 0, 0.3}}, {}};
    const auto& ball = *m.bodies[1].mesh;
    for (int k = 0; k <= 40; ++k) {
        TrajectoryState s;
        s.step = k;
        s.time = 0.01 * k;
        s.poses = {protoplan::testing::at(0.005 * k, 0, 0.0075 * k, 0.05 * k), protoplan::testing::at(0.3), protoplan::testing::at(0, 0.3)};
        std::vector<sdk::Vec3> squeezed;
        for (const auto& v : ball.vertices) squeezed.push_back(s.poses[1].transformPoint(sdk::Vec3(v.x() * (1 + 0.01 * k), v.y(), v.z() * (1 - 0.01 * k))));
        s.vertices = {squeezed};
        t.states.push_back(s);
    }
    // A diverging run's last state: not finite.
    TrajectoryState bad = t.states.back();
    bad.step = 41;
    bad.time = 0.41;
    bad.poses[0].position.x() = std::numeric_limits<double>::quiet_NaN();
    t.states.push_back(bad);

    ReplaySummary sum;
    const std::string glb = replayGlb(m, t, sum);
    ASSERT_EQ(glb.substr(0, 4), "glTF");
    EXPECT_EQ(sum.bytes, glb.size());
    EXPECT_EQ(sum.unusable, 1u);
    EXPECT_EQ(sum.samples, 41u);
    EXPECT_EQ(sum.animatedBodies, 2u);
    const auto j = glbJson(glb);
    // A root, three bodies, the part's guide and both traces.
    EXPECT_EQ(j["nodes"].size(), 7u);
    EXPECT_EQ(j["nodes"][1]["name"], "part");
    EXPECT_EQ(j["nodes"][1]["extras"]["role"], "robot");
    EXPECT_EQ(j["nodes"][3]["extras"]["role"], "obstacle");
    const auto& anim = j["animations"][0];
    EXPECT_EQ(anim["channels"].size(), 5u);  // two bodies' translation and rotation, the ball's weights
    const auto& ballMesh = j["meshes"][j["nodes"][2]["mesh"].get<int>()];
    EXPECT_EQ(ballMesh["primitives"][0]["targets"].size(), kReplayShapesMax);
    EXPECT_EQ(j["materials"][j["meshes"][j["nodes"][3]["mesh"].get<int>()]["primitives"][0]["material"].get<int>()]["alphaMode"], "BLEND");
    EXPECT_TRUE(j["scenes"][0]["extras"]["protoplan"]["view"]["eye"].is_array());

    const auto v = validate(glb);
    EXPECT_EQ(v["numErrors"], 0) << v.dump();
    EXPECT_EQ(v["numWarnings"], 0) << v.dump();
    EXPECT_EQ(v["info"]["hasMorphTargets"], true) << v.dump();
    EXPECT_EQ(v["info"]["animationCount"], 1);
}

// A long run keeps every Nth state (and the last) within the sample budget.
TEST(Replay, LongRunsAreDecimatedToTheBudget) {
    sdk::SceneModel m;
    for (int i = 0; i < 100; ++i) {
        m.bodies.push_back(protoplan::testing::makeTestBody("link" + std::to_string(i), sdk::makeBox({0.01, 0.01, 0.01}), {}, true));
        m.bodies.back().robot = 0;
    }
    sdk::Robot r;
    r.name = "chain";
    for (int i = 0; i < 100; ++i) r.bodies.push_back(i);
    r.referenceBody = 0;
    m.robots.push_back(r);
    Trajectory t;
    for (const auto& b : m.bodies) t.bodies.push_back(b.name);
    t.guides = {{}};
    for (int k = 0; k < 3001; ++k) {
        TrajectoryState s;
        s.step = k;
        s.time = 0.002 * k;
        for (int i = 0; i < 100; ++i) s.poses.push_back(protoplan::testing::at(0.01 * i, 1e-4 * k));
        t.states.push_back(s);
    }
    ReplaySummary sum;
    const std::string glb = replayGlb(m, t, sum);
    EXPECT_EQ(sum.stride, 3);  // 100 bodies x 3001 states over 120,000
    EXPECT_EQ(sum.samples, 1001u);  // 0, 3, ..., 3000
    EXPECT_LE(sum.samples * sum.animatedBodies, kReplaySamplesMax + sum.animatedBodies);
    const auto v = validate(glb);
    EXPECT_EQ(v["numErrors"], 0) << v.dump();
}

}  // namespace
