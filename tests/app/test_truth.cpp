// One truth (principle 8): a run reports a goal reached only along a path that `verify` passes.
// Per robot kind, a case the in-loop contact model cannot see — no non-penetration constraint
// on a rigid part or an arm, a needle between a deformable ball's vertices, a chain driven
// through a sheet faster than its speculative contacts reach — must end invalid_path, naming
// the first violation, and the run's own check must agree with an independent one.

#include "run_study.h"
#include "study/study_loader.h"
#include "verify/verifier.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>

namespace {

using namespace protoplan;

class Truth : public testing_support::StudyTest {
protected:
    Truth() : StudyTest("truth") {}

    app::LoadedStudy load(const nlohmann::json& study) {
        const auto path = dir_ / "study.json";
        std::ofstream(path) << study.dump(2);
        auto s = app::loadStudy(path.string(), *registry_);
        EXPECT_TRUE(s.ok()) << s.diagnostics.format();
        return s;
    }
    void shape(const std::string& name, const std::string& json) { std::ofstream(dir_ / name) << json; }

    // The run's verdict, and the same check made independently on its trajectory.
    void expectInvalid(const app::LoadedStudy& s, const std::string& pair) {
        ASSERT_TRUE(s.ok());
        const app::RunResult r = testing_support::runStudy(s, *registry_);
        EXPECT_EQ(r.status, "invalid_path") << r.reason;
        ASSERT_TRUE(r.verification);
        EXPECT_TRUE(r.verificationComplete);
        ASSERT_FALSE(r.verification->details.empty());
        const auto& first = r.verification->details.front();
        EXPECT_NE(r.reason.find("does not verify"), std::string::npos) << r.reason;
        EXPECT_NE(first.text.find(pair), std::string::npos) << first.text;
        EXPECT_GT(r.maxPenetration, 0);  // the penetration figure is the check's
        // verify, from scratch on a fresh world, finds the same first violation.
        sdk::Diagnostics diag;
        auto components = app::createComponents(*s.model, *registry_, diag);
        ASSERT_TRUE(components) << diag.format();
        const app::VerifyReport again = app::verifyTrajectory(*s.model, r.trajectory, *components->verification, {});
        ASSERT_FALSE(again.violations.empty());
        EXPECT_EQ(again.violations.front(), first.text);
        EXPECT_EQ(again.resolution, r.verification->resolution);
    }
};

// A rigid part with no non_penetration constraint is pulled straight through a wall.
TEST_F(Truth, ARigidPartThroughAWallIsAnInvalidPath) {
    shape("wall.shape.json", R"({"protoplan_shape": 1, "parts": [{"box": {"size": [0.02, 0.4, 0.4]}, "position": [0.15, 0, 0]}]})");
    shape("cube.shape.json", R"({"protoplan_shape": 1, "parts": [{"box": {"size": [0.05, 0.05, 0.05]}}]})");
    const nlohmann::json study = {
        {"protoplan", 1},
        {"name", "through a wall"},
        {"scene",
         {{"robots", {{{"name", "cube"}, {"mesh", "cube.shape.json"}, {"goal", {{"position", {0.3, 0, 0}}, {"tolerance", 0.005}}}}}},
          {"obstacles", {{{"name", "wall"}, {"mesh", "wall.shape.json"}}}}}},
        {"constraints", {{{"type", "goal_attraction"}, {"robot", "cube"}, {"stiffness", 25}, {"damping", 10}, {"max_acceleration", 2}}}},
        {"components", {{"dynamics", "rigid"}, {"collision", "fcl"}, {"solver", "gauss_seidel"}}},
        {"simulation", {{"time_step", 0.002}, {"max_steps", 5000}}}};
    expectInvalid(load(study), "\"cube\" with \"wall\"");
}

// Non-penetration told to sample a motion only every 0.5 m steps a fast cube clean through a
// 1 mm sheet, each recorded state free: the loop's own tests at those states (and its clearance
// distances) are handed to the run's check, which must still sample the motions and refuse.
TEST_F(Truth, ACubeTheLoopSteppedThroughASheetIsAnInvalidPathThoughItsStatesAreReused) {
    shape("sheet.shape.json", R"({"protoplan_shape": 1, "parts": [{"box": {"size": [0.001, 1.0, 1.0]}}]})");
    shape("cube.shape.json", R"({"protoplan_shape": 1, "parts": [{"box": {"size": [0.04, 0.04, 0.04]}}]})");
    const nlohmann::json study = {
        {"protoplan", 1},
        {"name", "stepped through a sheet"},
        {"scene",
         {{"robots",
           {{{"name", "cube"}, {"mesh", "cube.shape.json"}, {"start", {{"position", {-0.5, 0, 0}}}},
             {"goal", {{"position", {0.5, 0, 0}}, {"tolerance", 0.01}}}}}},
          {"obstacles", {{{"name", "sheet"}, {"mesh", "sheet.shape.json"}}}}}},
        {"constraints",
         {{{"type", "non_penetration"}, {"max_substep_motion", 0.5}},
          {{"type", "goal_attraction"}, {"robot", "cube"}, {"stiffness", 1500}, {"damping", 60}, {"max_acceleration", 5000}}}},
        {"components", {{"dynamics", "rigid"}, {"collision", "fcl"}, {"solver", "gauss_seidel"}}},
        {"simulation", {{"time_step", 0.01}, {"max_steps", 3000}, {"milestone_tolerance", 0.01}}}};
    const auto s = load(study);
    expectInvalid(s, "\"cube\" with \"sheet\"");
    const app::RunResult r = testing_support::runStudy(s, *registry_);
    ASSERT_TRUE(r.verification);
    EXPECT_EQ(r.verification->reused, r.verification->states - 1);  // every state after the first
}

// A deformable ball whose non-penetration sees its vertices only, pulled over a needle thinner
// than the gaps between them: the needle pierces its faces.
TEST_F(Truth, ANeedleBetweenADeformablesVerticesIsAnInvalidPath) {
    shape("ball.shape.json", R"({"protoplan_shape": 1, "parts": [{"sphere": {"radius": 0.05, "subdivisions": 1}}]})");
    // A 2 mm needle along z across the ball's path, through the gap between two of its vertices.
    shape("needle.shape.json",
          R"({"protoplan_shape": 1, "parts": [{"cylinder": {"radius": 0.001, "height": 0.3, "segments": 12}, "position": [0.15, 0.011, -0.15]}]})");
    const nlohmann::json study = {
        {"protoplan", 1},
        {"name", "needle"},
        {"scene",
         {{"robots",
           {{{"name", "ball"},
             {"type", "deformable"},
             {"mesh", "ball.shape.json"},
             {"mass", 0.1},
             {"inertia", {1e-4, 1e-4, 1e-4}},
             {"options", {{"stiffness", 3}, {"bending_stiffness", 0.3}}},
             {"goal", {{"position", {0.3, 0, 0}}, {"tolerance", 0.01}}}}}},
          {"obstacles", {{{"name", "needle"}, {"mesh", "needle.shape.json"}}}}}},
        {"constraints",
         {{{"type", "goal_attraction"}, {"robot", "ball"}, {"stiffness", 400}, {"damping", 40}, {"max_acceleration", 40}},
          {{"type", "deformable_non_penetration"}, {"robot", "ball"}, {"contact_margin", 5e-4}}}},
        {"components", {{"dynamics", {{"name", "mass_spring"}, {"linear_damping", 2}}}, {"collision", "fcl"}, {"solver", "gauss_seidel"}}},
        {"simulation", {{"time_step", 1e-3}, {"max_steps", 4000}}},
        {"outputs", {{"clearance_every", 0}}}};
    expectInvalid(load(study), "\"ball\" with \"needle\"");
}

// A UR5 reaching through a box with no non_penetration: its links cross the box.
TEST_F(Truth, AnArmThroughABoxIsAnInvalidPath) {
    shape("box.shape.json", R"({"protoplan_shape": 1, "parts": [{"box": {"size": [0.08, 0.5, 0.08]}, "position": [0.4, 0.1, 0.35]}]})");
    const std::string robots = std::string(PROTOPLAN_SOURCE_DIR) + "/resources/robots/ur5";
    const nlohmann::json study = {
        {"protoplan", 1},
        {"name", "arm through a box"},
        {"scene",
         {{"robots",
           {{{"name", "arm"},
             {"coordinates", "points"},
             {"urdf", {{"file", robots + "/urdf/ur5_joint_limited_robot.urdf"}, {"search_roots", {robots}}, {"srdf", robots + "/srdf/ur5.srdf"}}},
             {"start_configuration", {{"shoulder_lift_joint", -1.5708}, {"elbow_joint", 1.5708}, {"wrist_1_joint", -1.5708}, {"wrist_2_joint", -1.5708}}},
             {"end_effector", "tool0"},
             {"goal", {{"position", {0.45, 0.19, 0.25}}, {"tolerance", 0.005}}}}}},
          {"obstacles", {{{"name", "box"}, {"mesh", "box.shape.json"}}}}}},
        {"constraints", {{{"type", "goal_attraction"}, {"robot", "arm"}, {"stiffness", 20}, {"damping", 8}, {"max_acceleration", 1.0}}}},
        {"components",
         {{"dynamics", {{"name", "rigid"}, {"linear_damping", 2}, {"angular_damping", 2}}},
          {"collision", "fcl"},
          {"solver", {{"name", "gauss_seidel"}, {"max_iterations", 30}, {"inner_iterations", 100}, {"tolerance", 1e-5}}}}},
        {"simulation", {{"time_step", 0.002}, {"max_steps", 5000}}}};
    // Only the link swept through the box is named first; any of the arm's links will do.
    expectInvalid(load(study), "\"box\"");
}

// A chain driven at a thin sheet faster than its contacts' speculative margin reaches within a
// step, recorded every 10 steps: if the dynamics lets it through, the path does not verify;
// if it holds it, the goal is not reached. Either way, no success.
TEST_F(Truth, AChainDrivenThroughASheetIsNoSuccess) {
    shape("sheet.shape.json", R"({"protoplan_shape": 1, "parts": [{"box": {"size": [0.0004, 0.5, 0.5]}, "position": [0.55, 0, 0]}]})");
    const nlohmann::json study = {
        {"protoplan", 1},
        {"name", "chain through a sheet"},
        {"scene",
         {{"robots",
           {{{"name", "chain"},
             {"chain", {{"links", 10}, {"link_length", 0.04}, {"radius", 0.005}, {"insertion", 0.4}}},
             {"goal", {{"position", {0.8, 0, 0}}, {"tolerance", 0.01}}}}}},
          {"obstacles", {{{"name", "sheet"}, {"mesh", "sheet.shape.json"}}}}}},
        {"constraints", {{{"type", "goal_attraction"}, {"robot", "chain"}, {"stiffness", 4000}, {"damping", 10}, {"max_acceleration", 4000}}}},
        {"components", {{"dynamics", {{"name", "articulated"}, {"contact_margin", 0.0005}}}, {"collision", "fcl"}, {"solver", "gauss_seidel"}}},
        {"simulation", {{"time_step", 0.005}, {"max_steps", 3000}, {"record_every", 10}}}};
    const auto s = load(study);
    ASSERT_TRUE(s.ok());
    const app::RunResult r = testing_support::runStudy(s, *registry_);
    EXPECT_NE(r.status, "reached_goal") << r.reason;
    if (r.status == "invalid_path") EXPECT_NE(r.reason.find("\"sheet\""), std::string::npos) << r.reason;
}

// The same check passes the shipped peg (0.1 mm of play), at the clearance's resolution.
TEST_F(Truth, TheResolutionFollowsTheSmallestClearance) {
    auto s = app::loadStudy(std::string(PROTOPLAN_SOURCE_DIR) + "/scenes/peg_removal/study.json", *registry_);
    ASSERT_TRUE(s.ok()) << s.diagnostics.format();
    app::RunOptions o = app::runOptionsOf(s.engine);
    o.maxSteps = 50;  // the peg is still in its hole: the check runs on what was recorded
    const app::RunResult r = testing_support::runStudy(*s.model, *registry_, o);
    ASSERT_TRUE(r.verification);
    EXPECT_TRUE(r.verification->valid()) << (r.verification->violations.empty() ? "" : r.verification->violations.front());
    // 0.108 mm of radial play (the peg's 12 mm in its hole), not a tenth of its 9 mm extent.
    EXPECT_NEAR(r.verification->resolution, 1.08e-4, 0.05e-4);
    EXPECT_NE(r.verification->resolutionRule.find("the smallest clearance at the start"), std::string::npos)
        << r.verification->resolutionRule;
}

// A mass-spring ball far too stiff for its time step blows up: the run says `diverged` at the
// step it happened, keeps no state beyond the scene (the figures a user reads stay finite),
// and never calls it a success.
TEST_F(Truth, ADivergedRunSaysSoAndKeepsOnlyFiniteStates) {
    shape("ball.shape.json", R"({"protoplan_shape": 1, "parts": [{"sphere": {"radius": 0.05, "subdivisions": 1}}]})");
    shape("floor.shape.json", R"({"protoplan_shape": 1, "parts": [{"box": {"size": [1, 1, 0.02]}, "position": [0, 0, -0.2]}]})");
    const nlohmann::json study = {
        {"protoplan", 1},
        {"name", "diverges"},
        {"scene",
         {{"robots",
           {{{"name", "ball"},
             {"type", "deformable"},
             {"mesh", "ball.shape.json"},
             {"mass", 0.1},
             {"inertia", {1e-4, 1e-4, 1e-4}},
             // Springs of 1e7 N/m between 0.005-kg points: a period of about 0.14 ms, 0.02-s steps.
             {"options", {{"stiffness", 1e7}, {"bending_stiffness", 1e6}}},
             {"goal", {{"position", {0.3, 0, 0}}, {"tolerance", 0.01}}}}}},
          {"obstacles", {{{"name", "floor"}, {"mesh", "floor.shape.json"}}}}}},
        {"constraints", {{{"type", "goal_attraction"}, {"robot", "ball"}, {"stiffness", 400}, {"damping", 40}, {"max_acceleration", 40}}}},
        {"components", {{"dynamics", "mass_spring"}, {"collision", "fcl"}, {"solver", "gauss_seidel"}}},
        {"simulation", {{"time_step", 0.02}, {"max_steps", 2000}}}};
    const auto s = load(study);
    ASSERT_TRUE(s.ok());
    const app::RunResult r = testing_support::runStudy(s, *registry_);
    EXPECT_EQ(r.status, "diverged") << r.reason;
    EXPECT_NE(r.reason.find("diverged at step "), std::string::npos) << r.reason;
    EXPECT_LT(r.steps, 2000);
    ASSERT_FALSE(r.trajectory.states.empty());
    // Every recorded state is finite and within a million scene sizes (the divergence bound).
    for (const auto& st : r.trajectory.states) {
        for (const auto& p : st.poses) {
            ASSERT_TRUE(p.position.allFinite()) << "step " << st.step;
            EXPECT_LT(p.position.norm(), 1e6) << "step " << st.step;
        }
        for (const auto& body : st.vertices)
            for (const auto& v : body) ASSERT_TRUE(v.allFinite()) << "step " << st.step;
    }
    if (r.minClearance >= 0) EXPECT_LT(r.minClearance, 1e6);
}

// An open mesh (a box without its lid) given a mass and an inertia but no centre of mass: the
// centre is its surface's centroid — not the mesh origin — and the study is told so, at the
// robot's "center_of_mass", with the point; given one, it is used as it is, with no warning.
TEST_F(Truth, AnOpenMeshsCentreOfMassIsItsSurfaceCentroidAndSaysSo) {
    // A 40-mm box from x 20 to 60 mm, its top (z = 40 mm) missing: five faces of 1600 mm^2, the
    // bottom's centroid at z = 0 and the four sides' at z = 20 mm, so the surface centroid is at
    // [40, 0, 16] mm.
    std::ofstream obj(dir_ / "cup.obj");
    obj << "v 0.02 -0.02 0\nv 0.06 -0.02 0\nv 0.06 0.02 0\nv 0.02 0.02 0\n"
           "v 0.02 -0.02 0.04\nv 0.06 -0.02 0.04\nv 0.06 0.02 0.04\nv 0.02 0.02 0.04\n"
           "f 1 3 2\nf 1 4 3\n"                 // bottom
           "f 1 2 6\nf 1 6 5\nf 2 3 7\nf 2 7 6\n"  // sides
           "f 3 4 8\nf 3 8 7\nf 4 1 5\nf 4 5 8\n";
    obj.close();
    nlohmann::json study = {
        {"protoplan", 1},
        {"name", "open cup"},
        {"scene",
         {{"robots", {{{"name", "cup"}, {"mesh", "cup.obj"}, {"mass", 0.2}, {"inertia", {1e-4, 1e-4, 1e-4}},
                       {"goal", {{"position", {0.3, 0, 0}}}}}}}}},
        {"constraints", {{{"type", "goal_attraction"}, {"robot", "cup"}}}},
        {"components", {{"dynamics", "rigid"}, {"collision", "fcl"}, {"solver", "gauss_seidel"}}},
        {"simulation", {{"time_step", 0.002}, {"max_steps", 10}}}};
    const auto s = load(study);
    ASSERT_TRUE(s.ok());
    const auto& cup = s.model->bodies.at(0);
    // The importer reads vertices in single precision: 0.06 m to within 2^-24 relative, 4 nm.
    EXPECT_NEAR(cup.centerOfMass.x(), 0.040, 1e-8);
    EXPECT_NEAR(cup.centerOfMass.y(), 0.0, 1e-8);
    EXPECT_NEAR(cup.centerOfMass.z(), 0.016, 1e-8);
    bool warned = false;
    for (const auto& d : s.diagnostics.items())
        if (d.severity == sdk::Severity::Warning && d.message.find("its mesh is open") != std::string::npos) {
            warned = true;
            EXPECT_EQ(d.pointer, "/scene/robots/0/center_of_mass");
            EXPECT_NE(d.message.find("[0.040000, 0.000000, 0.016000]"), std::string::npos) << d.message;
            EXPECT_GT(d.line, 0);  // placed in the study file
        }
    EXPECT_TRUE(warned) << s.diagnostics.format();

    study["scene"]["robots"][0]["center_of_mass"] = {0.01, 0.0, 0.0};
    const auto given = load(study);
    ASSERT_TRUE(given.ok());
    EXPECT_NEAR(given.model->bodies.at(0).centerOfMass.x(), 0.01, 1e-15);
    for (const auto& d : given.diagnostics.items()) EXPECT_EQ(d.message.find("its mesh is open"), std::string::npos) << d.message;

    // Without a mass and an inertia an open mesh is refused, saying what is open.
    study["scene"]["robots"][0].erase("mass");
    const auto path = dir_ / "study.json";
    std::ofstream(path) << study.dump(2);
    const auto refused = app::loadStudy(path.string(), *registry_);
    EXPECT_FALSE(refused.ok());
    const std::string text = refused.diagnostics.format();
    EXPECT_NE(text.find("its mesh is not a closed surface"), std::string::npos) << text;
    EXPECT_NE(text.find("boundary"), std::string::npos) << text;  // names the open edges
}

// Two hard constraints that cannot both hold — a point of the cube tied to a world point inside
// a wall, and non-penetration — cap the solver on every step. The run ends `failed`, and its
// reason reports each constraint on its own, named and in its unit (a count of colliding pairs
// with their names, metres of distance error), never only the sum that mixes them, and says
// what can help.
TEST_F(Truth, NonConvergentConstraintsAreReportedEachInItsUnit) {
    shape("wall.shape.json", R"({"protoplan_shape": 1, "parts": [{"box": {"size": [0.02, 0.4, 0.4]}, "position": [0.15, 0, 0]}]})");
    shape("cube.shape.json", R"({"protoplan_shape": 1, "parts": [{"box": {"size": [0.05, 0.05, 0.05]}}]})");
    const nlohmann::json study = {
        {"protoplan", 1},
        {"name", "cannot hold"},
        {"scene",
         {{"robots", {{{"name", "cube"}, {"mesh", "cube.shape.json"}, {"goal", {{"position", {0.3, 0, 0}}, {"tolerance", 0.005}}}}}},
          {"obstacles", {{{"name", "wall"}, {"mesh", "wall.shape.json"}}}}}},
        {"constraints",
         {{{"type", "non_penetration"}},
          {{"type", "point_distance"},
           {"a", {{"body", "cube"}, {"point", {0, 0, 0}}}},
           {"b", {{"body", "world"}, {"point", {0.15, 0, 0}}}},
           {"distance", 0}}}},
        {"components", {{"dynamics", "rigid"}, {"collision", "fcl"}, {"solver", {{"name", "gauss_seidel"}, {"max_iterations", 3}}}}},
        {"simulation", {{"time_step", 0.002}, {"max_steps", 2000}}}};
    const auto s = load(study);
    ASSERT_TRUE(s.ok());
    const app::RunResult r = testing_support::runStudy(s, *registry_);
    EXPECT_EQ(r.status, "failed") << r.reason;
    const auto has = [&](const std::string& part) { EXPECT_NE(r.reason.find(part), std::string::npos) << "expected " << part << " in\n" << r.reason; };
    has("non-convergent constraints: the solver hit its iteration cap on 200 consecutive steps; at step ");
    has("non_penetration(");
    has("1 colliding pair (a count, not metres): \"cube\" with \"wall\"");
    has(" m of distance error (largest ");
    has("adds these up, whatever their units");
    has("a smaller simulation.time_step (now 0.002 s)");
}

}  // namespace
