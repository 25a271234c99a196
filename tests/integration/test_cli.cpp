// The CLI contract (docs/cli.md) on the shipped peg_removal study.
#include "cli_runner.h"

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include <QProcess>
#include <QThread>

#include <csignal>
#include <filesystem>
#include <fstream>

namespace {

using namespace protoplan::tests;
namespace fs = std::filesystem;

// One planned run shared by the tests that only read its outputs.
class PegRun : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        out_ = freshDir("peg_run");
        result_ = runCli({"run", QString::fromStdString(kPegStudy), "--out", QString::fromStdString(out_), "--quiet"});
    }
    static std::string out_;
    static CliResult result_;
};
std::string PegRun::out_;
CliResult PegRun::result_;

TEST_F(PegRun, ReachesTheGoalAndWritesEveryOutput) {
    ASSERT_EQ(result_.exitCode, 0) << result_.err;
    EXPECT_EQ(listDir(out_), (std::vector<std::string>{"frames", "metrics.json", "replay.glb", "report.html", "run.log", "series.json",
                                                        "trajectory.csv", "trajectory.json", "video.mp4"}));
    const auto m = readJson(out_ + "/metrics.json");
    EXPECT_EQ(m["status"], "reached_goal");
    EXPECT_GT(m["steps"].get<int>(), 100);
    EXPECT_NEAR(m["sim_time_s"].get<double>(), m["steps"].get<int>() * 0.002, 1e-9);
    EXPECT_GT(m["wall_time_s"].get<double>(), 0.0);
    for (const char* k : {"median", "p95", "max"}) EXPECT_GT(m["step_ms"][k].get<double>(), 0.0) << k;
    EXPECT_LE(m["step_ms"]["median"].get<double>(), m["step_ms"]["p95"].get<double>());
    for (const char* k : {"forces", "dynamics", "constraints", "collision", "metrics", "record"})
        EXPECT_TRUE(m["phase_ms"][k].is_number()) << k;
    // The peg never touches the bore: clearance about 0.108 mm (between the two 288-gons).
    EXPECT_GT(m["min_clearance_m"].get<double>(), 0.5e-4);
    EXPECT_LT(m["min_clearance_m"].get<double>(), 1.2e-4);
    EXPECT_EQ(m["max_penetration_m"].get<double>(), 0.0);
    EXPECT_TRUE(m["max_hard_residual"].is_number());
    ASSERT_EQ(m["robots"].size(), 1u);
    EXPECT_EQ(m["robots"][0]["name"], "peg");
    EXPECT_EQ(m["robots"][0]["reached"], true);
    EXPECT_LE(m["robots"][0]["final_distance_to_goal_m"].get<double>(), 0.0005);
    EXPECT_GT(m["robots"][0]["path_length_m"].get<double>(), 0.06 - 0.0005);
    const auto& p = m["provenance"];
    for (const char* k : {"program_version", "sdk_version", "git_revision", "host", "cpu", "date", "study_sha256"})
        EXPECT_TRUE(p[k].is_string() && !p[k].get<std::string>().empty()) << k;
    EXPECT_EQ(p["seed"], 1);
    EXPECT_EQ(p["study_sha256"].get<std::string>().size(), 64u);
    EXPECT_EQ(p["components"].size(), 6u);  // dynamics, collision, solver, sampler, 2 constraints
    for (const auto& c : p["components"]) {
        EXPECT_TRUE(c["version"].is_string());
        EXPECT_TRUE(c["parameters"].is_object());
    }
}

TEST_F(PegRun, TrajectoryFilesAgree) {
    ASSERT_EQ(result_.exitCode, 0);
    const auto t = readJson(out_ + "/trajectory.json");
    EXPECT_EQ(t["format"], "protoplan-trajectory");
    EXPECT_EQ(t["bodies"], (nlohmann::json{"peg", "hole_block"}));
    const auto& states = t["states"];
    const auto m = readJson(out_ + "/metrics.json");
    EXPECT_EQ(states.size(), m["steps"].get<std::size_t>() + 1);  // recorded every step, plus the start
    EXPECT_EQ(states.back()["poses"][0][2].get<double>() >= 0.0595, true);
    const std::string csv = readFile(out_ + "/trajectory.csv");
    EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), long(states.size()) + 1);
    EXPECT_EQ(csv.rfind("step,time,hard_residual,peg.px,peg.py,peg.pz,peg.qw,peg.qx,peg.qy,peg.qz,hole_block.px", 0), 0u);
    for (const auto& s : states) EXPECT_LE(s["residual"].get<double>(), m["max_hard_residual"].get<double>());
}

TEST_F(PegRun, VerifyPassesAndCatchesATamperedTrajectory) {
    ASSERT_EQ(result_.exitCode, 0);
    const CliResult v = runCli({"verify", QString::fromStdString(kPegStudy), QString::fromStdString(out_ + "/trajectory.json")});
    EXPECT_EQ(v.exitCode, 0) << v.out << v.err;
    EXPECT_NE(v.out.find("valid: no collisions"), std::string::npos) << v.out;
    // The run's own check made the same check, reusing the loop's clearance distances at every
    // state after the first (clearance every step): one collision query of its own, where
    // verify, without them, tests the peg in its bore at many states.
    const auto m = readJson(out_ + "/metrics.json");
    const auto& check = m["verification"];
    EXPECT_EQ(check["valid"], true);
    EXPECT_EQ(check["states"].get<std::size_t>(), m["steps"].get<std::size_t>() + 1);
    EXPECT_EQ(check["reused_distances"].get<std::size_t>(), m["steps"].get<std::size_t>());
    EXPECT_EQ(check["collision_checks"].get<std::size_t>(), 1u);
    const auto at = v.out.find(" collision checks");
    ASSERT_NE(at, std::string::npos) << v.out;
    const auto open = v.out.rfind('(', at);
    EXPECT_GT(std::stoi(v.out.substr(open + 1, at - open - 1)), 100) << v.out;
    // Push the peg 1 mm sideways while it is still in the bore: verify must object.
    auto t = readJson(out_ + "/trajectory.json");
    t["states"][20]["poses"][0][0] = 0.001;
    const std::string bad = freshDir("tampered") + ".json";
    std::ofstream(bad) << t.dump();
    const CliResult b = runCli({"verify", QString::fromStdString(kPegStudy), QString::fromStdString(bad)});
    EXPECT_EQ(b.exitCode, 3) << b.out << b.err;
    EXPECT_NE(b.out.find("step 20 "), std::string::npos) << b.out;
    EXPECT_NE(b.out.find("\"peg\" with \"hole_block\" collide"), std::string::npos) << b.out;
}

TEST_F(PegRun, SameStudyAndSeedGiveTheSameTrajectoryBytes) {
    ASSERT_EQ(result_.exitCode, 0);
    const std::string again = freshDir("peg_again");
    const CliResult r = runCli({"run", QString::fromStdString(kPegStudy), "--out", QString::fromStdString(again), "--quiet"});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_EQ(readFile(out_ + "/trajectory.json"), readFile(again + "/trajectory.json"));
    EXPECT_EQ(readFile(out_ + "/trajectory.csv"), readFile(again + "/trajectory.csv"));
}

TEST(Cli, StepLimitIsAFailureWithItsReason) {
    const std::string out = freshDir("peg_limit");
    const CliResult r = runCli({"run", QString::fromStdString(kPegStudy), "--out", QString::fromStdString(out),
                                "--quiet", "--max-steps", "50", "--seed", "9"});
    EXPECT_EQ(r.exitCode, 3) << r.err;
    const auto m = readJson(out + "/metrics.json");
    EXPECT_EQ(m["status"], "failed");
    EXPECT_EQ(m["reason"].get<std::string>().rfind("step limit: 50 steps done", 0), 0u) << m["reason"];
    EXPECT_EQ(m["steps"], 50);
    EXPECT_EQ(m["provenance"]["seed"], 9);
    EXPECT_EQ(m["robots"][0]["reached"], false);
}

TEST(Cli, InterruptStopsAtTheEndOfAStepWithTruthfulOutputs) {
    const std::string out = freshDir("interrupted");
    const std::string study = kSource + "/tests/data/studies/peg_slow.json";
    bool sawProgress = false;
    const CliResult r = runCli({"run", QString::fromStdString(study), "--out", QString::fromStdString(out)},
                               [&](QProcess& p) {
                                   // Wait for the first progress line, then Ctrl-C.
                                   p.setReadChannel(QProcess::StandardError);
                                   for (int i = 0; i < 300 && !sawProgress; ++i)
                                       sawProgress = p.waitForReadyRead(100) && p.peek(4096).contains("step ");
                                   ::kill(pid_t(p.processId()), SIGINT);
                               });
    ASSERT_TRUE(sawProgress);
    EXPECT_EQ(r.exitCode, 3) << r.err;
    const auto m = readJson(out + "/metrics.json");
    EXPECT_EQ(m["status"], "interrupted");
    EXPECT_EQ(m["reason"].get<std::string>().rfind("interrupted by a signal at step ", 0), 0u);
    const auto t = readJson(out + "/trajectory.json");
    EXPECT_EQ(t["states"].back()["step"], m["steps"]);
    for (const auto& f : listDir(out)) EXPECT_EQ(f.find(".tmp"), std::string::npos) << f;
}

TEST(Cli, VersionAndPluginsJson) {
    const CliResult v = runCli({"--version"});
    EXPECT_EQ(v.exitCode, 0);
    EXPECT_EQ(v.out.rfind("protoplan 0.1.0 (SDK 3.1, ", 0), 0u) << v.out;
    const CliResult p = runCli({"plugins", "--json", "--plugin-dir", PROTOPLAN_BROKEN_PLUGIN_DIR});
    ASSERT_EQ(p.exitCode, 0) << p.err;
    const auto j = nlohmann::json::parse(p.out);
    EXPECT_EQ(j["sdk"]["major"], 3);
    EXPECT_EQ(j["sdk"]["minor"], 1);
    bool fcl = false;
    for (const auto& e : j["providers"]) {
        for (const char* k : {"kind", "name", "version", "library", "parameters"}) EXPECT_TRUE(e.contains(k)) << k;
        fcl |= e["kind"] == "collision" && e["name"] == "fcl";
    }
    EXPECT_TRUE(fcl);
    EXPECT_EQ(j["rejected"].size(), 9u);
    for (const auto& e : j["rejected"]) {
        EXPECT_TRUE(e["path"].is_string());
        EXPECT_FALSE(e["reason"].get<std::string>().empty());
    }
    const CliResult text = runCli({"plugins", "--plugin-dir", PROTOPLAN_BROKEN_PLUGIN_DIR});
    EXPECT_NE(text.out.find("broken_sdk_major.so"), std::string::npos);
}

TEST(Cli, PluginPathEnvironmentVariable) {
    QProcess p;
    auto env = QProcessEnvironment::systemEnvironment();
    env.insert("PROTOPLAN_PLUGIN_PATH", PROTOPLAN_BROKEN_PLUGIN_DIR);
    p.setProcessEnvironment(env);
    p.start(PROTOPLAN_EXECUTABLE, {"plugins", "--json"});
    ASSERT_TRUE(p.waitForFinished(60000));
    const auto j = nlohmann::json::parse(p.readAllStandardOutput().toStdString());
    bool valid = false;
    for (const auto& e : j["providers"]) valid |= e["name"] == "valid_test_sampler";
    EXPECT_TRUE(valid);
}

}  // namespace

namespace {

// Scene joints end to end: parsed, enforced by the automatically added "joints" and
// "joint_limits" constraints,
// and their limits re-checked by verify, which catches a state past a limit.
TEST(Cli, JointsAreEnforcedAndTheirLimitsVerified) {
    const std::string study = kSource + "/tests/data/studies/hinged_lid.json";
    const std::string out = freshDir("hinged_lid");
    const CliResult r = runCli({"run", QString::fromStdString(study), "--out", QString::fromStdString(out), "--quiet"});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const std::string log = readFile(out + "/run.log");
    EXPECT_NE(log.find("engine: hard joints(1 joints, 3 point constraints)"), std::string::npos) << log;
    EXPECT_NE(log.find("engine: hard joint_limits(1 joints)"), std::string::npos) << log;
    // The joint-limit metric, its series and its plot.
    const auto m = readJson(out + "/metrics.json");
    ASSERT_TRUE(m.contains("max_joint_limit_violation_rad"));
    EXPECT_LE(m["max_joint_limit_violation_rad"].get<double>(), 1e-4);  // verify's default tolerance
    const auto series = readJson(out + "/series.json");
    EXPECT_EQ(series["series"]["joint_limit_excess"].size(), m["steps"].get<std::size_t>());
    EXPECT_EQ(series["units"]["joint_limit_excess"], "rad");
    ASSERT_EQ(runCli({"report", QString::fromStdString(out)}).exitCode, 0);
    EXPECT_NE(readFile(out + "/report.html").find("id=\"plot-joint_limit_excess\""), std::string::npos);
    const CliResult v = runCli({"verify", QString::fromStdString(study), QString::fromStdString(out + "/trajectory.json")});
    EXPECT_EQ(v.exitCode, 0) << v.out;
    EXPECT_NE(v.out.find("joint limits: 1 limited joints checked"), std::string::npos) << v.out;
    // Turn the lid to 1.2 rad about the hinge (its limit is 1.0) in one state.
    auto t = readJson(out + "/trajectory.json");
    const double a = 1.2, c = std::cos(a), s = std::sin(a);
    t["states"][10]["poses"][0] = {0.0, 0.1 * c - 0.01 * s, 0.1 * s + 0.01 * c, std::cos(a / 2), std::sin(a / 2), 0.0, 0.0};
    const std::string bad = freshDir("lid_tampered") + ".json";
    std::ofstream(bad) << t.dump();
    const CliResult b = runCli({"verify", QString::fromStdString(study), QString::fromStdString(bad)});
    EXPECT_EQ(b.exitCode, 3) << b.out;
    EXPECT_NE(b.out.find("joint \"hinge\" at 1.2 rad, outside [-0.1, 1] by 0.2 rad"), std::string::npos) << b.out;
}

}  // namespace

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

namespace {

// The report opens in a browser: the DOM holds the outcome and every plot, and a screenshot of
// it is not blank.
TEST_F(PegRun, ReportOpensInHeadlessChromium) {
    ASSERT_EQ(result_.exitCode, 0) << result_.err;
    const std::string page = out_ + "/report.html";
    const CliResult dom = runChromium({"--dump-dom"}, page);
    ASSERT_EQ(dom.exitCode, 0) << dom.err;
    EXPECT_NE(dom.out.find("id=\"outcome\" class=\"reached_goal\""), std::string::npos);
    EXPECT_NE(dom.out.find("reached_goal: every robot reached its goal"), std::string::npos);
    for (const char* id : {"plot-phases", "plot-distance", "plot-clearance", "plot-residual", "plot-step-time", "plot-contacts"})
        EXPECT_NE(dom.out.find(std::string("<svg id=\"") + id + "\""), std::string::npos) << id;
    EXPECT_NE(dom.out.find("<video id=\"video\" src=\"video.mp4\""), std::string::npos);
    std::size_t images = 0;
    for (std::size_t at = dom.out.find("src=\"data:image/png;base64,"); at != std::string::npos;
         at = dom.out.find("src=\"data:image/png;base64,", at + 1))
        ++images;
    EXPECT_GE(images, 2u);
    EXPECT_NE(dom.out.find("id=\"provenance\""), std::string::npos);
    const std::string shot = freshDir("report_shot") + ".png";
    const CliResult s = runChromium({"--screenshot=" + QString::fromStdString(shot), "--window-size=1200,2400", "--hide-scrollbars"}, page);
    ASSERT_EQ(s.exitCode, 0) << s.err;
    const cv::Mat img = cv::imread(shot);
    ASSERT_FALSE(img.empty()) << shot;
    EXPECT_EQ(img.cols, 1200);
    cv::Scalar mean, stddev;
    cv::meanStdDev(img, mean, stddev);
    EXPECT_GT(stddev[0] + stddev[1] + stddev[2], 30.0) << "the screenshot is nearly uniform";
}

// replay.glb is glTF 2.0 as the Khronos validator reads it: no error, the two bodies, the
// animation and the guiding path's line.
TEST_F(PegRun, ReplayGlbPassesTheKhronosValidator) {
    ASSERT_EQ(result_.exitCode, 0) << result_.err;
    QProcess p;
    p.start(PROTOPLAN_NODE, {PROTOPLAN_SOURCE_DIR "/tests/tools/validate_gltf.mjs", QString::fromStdString(out_ + "/replay.glb"),
                             PROTOPLAN_VIEWER_MODULES});
    ASSERT_TRUE(p.waitForFinished(120000));
    const std::string out = p.readAllStandardOutput().toStdString();
    ASSERT_EQ(p.exitCode(), 0) << out << p.readAllStandardError().toStdString();
    const auto v = nlohmann::json::parse(out);
    EXPECT_EQ(v["numErrors"], 0) << out;
    EXPECT_EQ(v["numWarnings"], 0) << out;
    EXPECT_EQ(v["info"]["animationCount"], 1) << out;
    EXPECT_GE(v["info"]["drawCallCount"].get<int>(), 3) << out;  // peg, block, guide, trace
    const auto m = readJson(out_ + "/metrics.json");
    EXPECT_EQ(m["replay"]["samples"], m["steps"].get<int>() + 1);  // every recorded state
    EXPECT_EQ(m["replay"]["bytes"].get<std::size_t>(), std::filesystem::file_size(out_ + "/replay.glb"));
}

// The guide as numbers: the waypoints sampler's milestones in metrics.json and the report.
TEST_F(PegRun, GuidingPathMilestonesAreListed) {
    ASSERT_EQ(result_.exitCode, 0) << result_.err;
    const auto m = readJson(out_ + "/metrics.json");
    ASSERT_EQ(m["plans"].size(), 1u);
    const auto& p = m["plans"][0];
    EXPECT_EQ(p["robot"], "peg");
    EXPECT_EQ(p["milestones"], (nlohmann::json{{0.0, 0.0, 0.012}, {0.0, 0.0, 0.03}, {0.0, 0.0, 0.06}}));
    EXPECT_EQ(p["start_position"], (nlohmann::json{0.0, 0.0, 0.0}));
    const std::string html = readFile(out_ + "/report.html");
    EXPECT_NE(html.find("<h2>Guiding paths</h2>"), std::string::npos);
    EXPECT_NE(html.find("<tr><td>goal (3)</td><td>0</td><td>0</td><td>0.06</td></tr>"), std::string::npos);
}

// The report's 3D viewer in headless Chromium: no error on the console or in the page, and the
// canvas shows the scene at the first and the last state, differently.
TEST_F(PegRun, ReportReplayDrawsInHeadlessChromium) {
    ASSERT_EQ(result_.exitCode, 0) << result_.err;
    const std::string page = out_ + "/report.html#replay-selftest";
    const CliResult dom = runChromium({"--dump-dom", "--virtual-time-budget=20000", "--enable-unsafe-swiftshader", "--use-angle=swiftshader",
                                       "--enable-logging=stderr", "--v=0"},
                                      page);
    ASSERT_EQ(dom.exitCode, 0) << dom.err;
    const std::string open = "<pre id=\"replay-selftest\">";
    const auto at = dom.out.find(open);
    ASSERT_NE(at, std::string::npos) << dom.out.substr(0, 2000) << dom.err;
    const auto end = dom.out.find("</pre>", at);
    const std::string escaped = dom.out.substr(at + open.size(), end - at - open.size());
    std::string text;  // the DOM dump writes quotes as &quot;
    for (std::size_t i = 0; i < escaped.size(); ++i) {
        if (escaped.compare(i, 6, "&quot;") == 0) {
            text += '"';
            i += 5;
        } else {
            text += escaped[i];
        }
    }
    const auto r = nlohmann::json::parse(text);
    EXPECT_TRUE(r["errors"].empty()) << text;
    const int pixels = r["width"].get<int>() * r["height"].get<int>();
    // The peg and the block fill about 2 % of the canvas.
    EXPECT_GT(r["lit_first"].get<int>(), pixels / 200) << text;
    EXPECT_GT(r["lit_last"].get<int>(), pixels / 200) << text;
    EXPECT_GT(r["changed"].get<int>(), 100) << text;  // the peg moved 6 cm
    EXPECT_EQ(dom.err.find(":ERROR:CONSOLE"), std::string::npos) << dom.err;
    EXPECT_EQ(dom.err.find("Uncaught"), std::string::npos) << dom.err;
}

TEST_F(PegRun, ReportRebuildsFromTheRunDirectoryAndRenderReRenders) {
    ASSERT_EQ(result_.exitCode, 0);
    const std::string before = readFile(out_ + "/report.html");
    std::filesystem::remove(out_ + "/report.html");
    const CliResult r = runCli({"report", QString::fromStdString(out_)});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_EQ(readFile(out_ + "/report.html"), before);  // built from the files alone
    EXPECT_EQ(runCli({"report", "/nonexistent/run"}).exitCode, 2);
    const std::string again = freshDir("rerender");
    const CliResult rr = runCli({"render", QString::fromStdString(kPegStudy), QString::fromStdString(out_ + "/trajectory.json"), "--out",
                                 QString::fromStdString(again), "--every", "500", "--view", "main"});
    ASSERT_EQ(rr.exitCode, 0) << rr.err;
    EXPECT_EQ(listDir(again + "/frames/main"), (std::vector<std::string>{"step_000000.png", "step_000500.png", "step_001000.png", "step_001131.png"}));
    // Same trajectory, same renderer: the frame equals the run's own.
    EXPECT_EQ(readFile(again + "/frames/main/step_001000.png"), readFile(out_ + "/frames/main/step_001000.png"));
    EXPECT_EQ(runCli({"render", QString::fromStdString(kPegStudy), QString::fromStdString(out_ + "/trajectory.json"), "--out",
                      QString::fromStdString(again), "--view", "nope"}).exitCode, 2);
}

// Without its rendering module protoplan still plans and writes everything else, and says why
// the pictures are missing (metrics.json, stderr) — the exit code stays the planning's.
TEST(Cli, AMissingRenderingModuleCostsOnlyThePictures) {
    const std::string out = freshDir("no_render_module");
    qputenv("PROTOPLAN_RENDER_MODULE", "/nonexistent/protoplan_render.so");
    const CliResult r = runCli({"run", QString::fromStdString(kPegStudy), "--out", QString::fromStdString(out), "--quiet"});
    qunsetenv("PROTOPLAN_RENDER_MODULE");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const std::string why = "the rendering module could not be loaded: /nonexistent/protoplan_render.so (missing)";
    EXPECT_NE(r.err.find(why), std::string::npos) << r.err;
    const auto m = readJson(out + "/metrics.json");
    EXPECT_EQ(m["status"], "reached_goal");
    EXPECT_EQ(m["outputs"]["render_error"], why);
    // replay.glb is the host's: it is there without the module.
    EXPECT_EQ(listDir(out), (std::vector<std::string>{"metrics.json", "replay.glb", "report.html", "run.log", "series.json", "trajectory.csv",
                                                      "trajectory.json"}));
    EXPECT_NE(readFile(out + "/report.html").find(why), std::string::npos);
}

}  // namespace
