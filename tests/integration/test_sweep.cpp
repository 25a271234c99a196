// The sweep, collect and margin commands (docs/cli.md, docs/sweeps.md) on the short peg study:
// a local pool of runs, resuming, Ctrl-C, bad input, the Slurm script of --dry-run, the
// comparison page in headless Chromium, and a margin with a known answer.
#include "cli_runner.h"

#include <gtest/gtest.h>

#include <QProcess>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <regex>

namespace {

using namespace protoplan::tests;
namespace fs = std::filesystem;

const std::string kSweeps = kSource + "/tests/data/sweeps";
const std::string kFour = kSweeps + "/sweep_four.json";

void expectContains(const std::string& text, const std::string& part) {
    EXPECT_NE(text.find(part), std::string::npos) << "expected\n  " << part << "\nin\n" << text;
}

std::size_t lines(const std::string& s) { return std::size_t(std::count(s.begin(), s.end(), '\n')); }

// One local sweep of the four variants, shared by the tests that read it.
class FourVariants : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        out_ = freshDir("sweep_four");
        result_ = runCli({"sweep", QString::fromStdString(kFour), "--out", QString::fromStdString(out_), "--jobs", "2"});
    }
    static std::string out_;
    static CliResult result_;
};
std::string FourVariants::out_;
CliResult FourVariants::result_;

TEST_F(FourVariants, EachVariantIsAnOrdinaryRunAndTheSummaryHasARowEach) {
    ASSERT_EQ(result_.exitCode, 0) << result_.err;
    expectContains(result_.err, "sweep: 4/4 done (0 not successful), 0 running, 0 failed attempts");
    expectContains(result_.out, "sweep: 4 variants (0 already complete): 4 succeeded, 0 ran without success, 0 without a result");
    for (const char* id : {"v0000", "v0001", "v0002", "v0003"}) {
        const std::string d = out_ + "/" + id;
        for (const char* f : {"study.json", "metrics.json", "trajectory.json", "report.html", "run.log", "attempts.json", "console.txt"})
            EXPECT_TRUE(fs::exists(d + "/" + f)) << d << "/" << f;
        const auto m = readJson(d + "/metrics.json");
        EXPECT_EQ(m["status"], "reached_goal");
        EXPECT_EQ(m["verification"]["valid"], true);
        // The variant's own study, and `protoplan verify` accepts its trajectory.
        EXPECT_EQ(m["provenance"]["study_file"], d + "/study.json");
        for (const auto& f : listDir(d)) EXPECT_EQ(f.find(".tmp"), std::string::npos) << f;
    }
    const CliResult v = runCli({"verify", QString::fromStdString(out_ + "/v0002/study.json"),
                                QString::fromStdString(out_ + "/v0002/trajectory.json")});
    EXPECT_EQ(v.exitCode, 0) << v.out << v.err;
    // v0002: scale 1.0 and seed 1, as the grid says (the first axis varies slowest).
    const auto study = readJson(out_ + "/v0002/study.json");
    EXPECT_EQ(study["scene"]["robots"][0]["mesh"]["scale"], 1.0);
    EXPECT_EQ(study["seed"], 1);
    const std::string csv = readFile(out_ + "/summary.csv");
    EXPECT_EQ(lines(csv), 5u) << csv;
    EXPECT_EQ(csv.rfind("variant,peg scale,seed,status,reason,steps,plan_s,wall_s,min_clearance_m,max_penetration_m,verified,"
                        "success,attempts,report\n",
                        0),
              0u)
        << csv;
    expectContains(csv, "\nv0001,0.995,2,reached_goal,every robot reached its goal,");
    const auto s = readJson(out_ + "/summary.json");
    EXPECT_EQ(s["variants"], 4);
    EXPECT_EQ(s["succeeded"], 4);
    ASSERT_EQ(s["per_axis"].size(), 2u);
    EXPECT_EQ(s["per_axis"][0]["values"].size(), 2u);
    EXPECT_EQ(s["per_axis"][0]["values"][0]["success_rate"], 1.0);
    for (const auto& r : s["rows"]) {
        EXPECT_GT(r["wall_s"].get<double>(), r["plan_s"].get<double>());
        EXPECT_GT(r["min_clearance_m"].get<double>(), 0.0);
    }
    // The smaller peg keeps more clearance.
    EXPECT_GT(s["rows"][0]["min_clearance_m"].get<double>(), s["rows"][2]["min_clearance_m"].get<double>());
    ASSERT_EQ(s["sessions"].size(), 1u);
    EXPECT_EQ(s["sessions"][0]["attempts"], 4);
    EXPECT_GT(s["sessions"][0]["wall_over_task"].get<double>(), 0.0);
}

TEST_F(FourVariants, ARerunSkipsCompleteVariantsAndRunsWhatIsMissing) {
    ASSERT_EQ(result_.exitCode, 0) << result_.err;
    const std::string keep = readFile(out_ + "/v0000/trajectory.json");
    fs::remove(out_ + "/v0003/metrics.json");
    const CliResult r = runCli({"sweep", QString::fromStdString(kFour), "--out", QString::fromStdString(out_)});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    expectContains(r.out, "sweep: 4 variants (3 already complete): 4 succeeded");
    EXPECT_EQ(readJson(out_ + "/v0000/attempts.json").size(), 1u);
    EXPECT_EQ(readJson(out_ + "/v0003/attempts.json").size(), 2u);
    EXPECT_EQ(readFile(out_ + "/v0000/trajectory.json"), keep);
    EXPECT_EQ(readJson(out_ + "/sessions.json").size(), 2u);
}

TEST_F(FourVariants, TheSameSweepGivesTheSameVariantsAndTrajectoriesBitForBit) {
    ASSERT_EQ(result_.exitCode, 0) << result_.err;
    const std::string again = freshDir("sweep_four_again");  // as deep as out_: the same base_dir
    const CliResult r = runCli({"sweep", QString::fromStdString(kFour), "--out", QString::fromStdString(again), "--jobs", "1"});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    for (const char* id : {"v0000", "v0001", "v0002", "v0003"}) {
        EXPECT_EQ(readFile(again + "/" + id + "/study.json"), readFile(out_ + "/" + id + "/study.json")) << id;
        EXPECT_EQ(readFile(again + "/" + id + "/trajectory.json"), readFile(out_ + "/" + id + "/trajectory.json")) << id;
    }
}

// collect rebuilds the page from the folder alone; in Chromium it has the rates, the plots
// against each axis and a link to every variant's report; a screenshot of it is not blank.
TEST_F(FourVariants, CollectsAComparisonPageThatOpensInHeadlessChromium) {
    ASSERT_EQ(result_.exitCode, 0) << result_.err;
    fs::remove(out_ + "/sweep.html");
    const CliResult c = runCli({"collect", QString::fromStdString(out_)});
    ASSERT_EQ(c.exitCode, 0) << c.err;
    expectContains(c.out, "4 variants: 4 succeeded, 0 ran without success, 0 without a result\n");
    const std::string page = out_ + "/sweep.html";
    const CliResult dom = runChromium({"--dump-dom"}, page, "chromium_profile_sweep");
    ASSERT_EQ(dom.exitCode, 0) << dom.err;
    expectContains(dom.out, "id=\"overview\" data-variants=\"4\" data-succeeded=\"4\"");
    for (const char* id : {"success-0", "success-1", "plot-time-0", "plot-clearance-0", "plot-time-1", "plot-clearance-1"})
        expectContains(dom.out, std::string("<svg id=\"") + id + "\"");
    for (const char* id : {"v0000", "v0001", "v0002", "v0003"})
        expectContains(dom.out, std::string("<a href=\"") + id + "/report.html\">" + id + "</a>");
    EXPECT_EQ(std::count(dom.out.begin(), dom.out.end(), '\n') > 10, true);
    const std::regex dots("<circle ");
    EXPECT_EQ(std::distance(std::sregex_iterator(dom.out.begin(), dom.out.end(), dots), std::sregex_iterator()), 16);  // 4 x 4 plots
    const std::string shot = freshDir("sweep_shot") + ".png";
    const CliResult s = runChromium({"--screenshot=" + QString::fromStdString(shot), "--window-size=1200,2000", "--hide-scrollbars"}, page, "chromium_profile_sweep");
    ASSERT_EQ(s.exitCode, 0) << s.err;
    const cv::Mat img = cv::imread(shot);
    ASSERT_FALSE(img.empty()) << shot;
    cv::Scalar mean, stddev;
    cv::meanStdDev(img, mean, stddev);
    EXPECT_GT(stddev[0] + stddev[1] + stddev[2], 30.0) << "the screenshot is nearly uniform";
    EXPECT_EQ(runCli({"collect", "/nonexistent/sweep"}).exitCode, 2);
}

TEST(Sweep, CtrlCStopsTheRunsAndARerunFinishesThem) {
    const std::string out = freshDir("sweep_interrupted");
    bool sawDone = false;
    const CliResult r = runCli({"sweep", QString::fromStdString(kFour), "--out", QString::fromStdString(out), "--jobs", "1"},
                               [&](QProcess& p) {
                                   p.setReadChannel(QProcess::StandardError);
                                   for (int i = 0; i < 600 && !sawDone; ++i)
                                       sawDone = p.waitForReadyRead(100) && p.peek(1 << 16).contains("sweep: 1/4 done");
                                   ::kill(pid_t(p.processId()), SIGINT);
                               });
    ASSERT_TRUE(sawDone) << r.err;
    EXPECT_EQ(r.exitCode, 3) << r.err;
    expectContains(r.err, "protoplan sweep: stopped; rerun the same command to go on where it stopped");
    const auto s = readJson(out + "/summary.json");
    EXPECT_LT(s["complete"].get<int>(), 4);
    const CliResult again = runCli({"sweep", QString::fromStdString(kFour), "--out", QString::fromStdString(out)});
    ASSERT_EQ(again.exitCode, 0) << again.err;
    expectContains(again.out, "4 succeeded");
}

TEST(Sweep, AVariantThatFailsValidationStopsTheSweepBeforeAnythingRuns) {
    const std::string dir = freshDir("sweep_bad");
    fs::create_directories(dir);
    const std::string sweep = dir + "/sweep_bad.json";
    std::ofstream(sweep) << "{\n  \"protoplan_sweep\": 1,\n  \"name\": \"too big\",\n  \"study\": \"" << kSweeps << "/peg_short.json\",\n"
                         << "  \"axes\": [\n    { \"name\": \"scale\", \"pointer\": \"/scene/robots/0/mesh/scale\", \"values\": [1.0, 1.03] }\n  ]\n}\n";
    const CliResult r = runCli({"sweep", QString::fromStdString(sweep), "--out", QString::fromStdString(dir + "/out")});
    EXPECT_EQ(r.exitCode, 2) << r.err;
    expectContains(r.err, sweep + ":6:81: error: /axes/0/values/1: scale = 1.03: /scene/robots/0/start: robot \"peg\" starts in "
                                  "collision with \"hole_block\"");
    expectContains(r.err, "(variant v0001)");
    expectContains(r.err, "1 error(s); nothing was run");
    EXPECT_FALSE(fs::exists(dir + "/out"));
    // Options: an unknown backend, a bad --jobs.
    EXPECT_EQ(runCli({"sweep", QString::fromStdString(kFour), "--out", QString::fromStdString(dir + "/o2"), "--backend", "pbs"}).exitCode, 2);
    const CliResult j = runCli({"sweep", QString::fromStdString(kFour), "--out", QString::fromStdString(dir + "/o2"), "--jobs", "0"});
    EXPECT_EQ(j.exitCode, 2);
    expectContains(j.err, "--jobs must be an integer >= 1, got \"0\"");
}

TEST(Sweep, WithoutSbatchTheSlurmBackendSaysWhatIsMissing) {
    const std::string out = freshDir("sweep_no_sbatch");
    QProcess p;
    auto env = QProcessEnvironment::systemEnvironment();
    env.insert("PATH", "/nonexistent");
    p.setProcessEnvironment(env);
    p.start(PROTOPLAN_EXECUTABLE, {"sweep", QString::fromStdString(kFour), "--out", QString::fromStdString(out), "--backend", "slurm"});
    ASSERT_TRUE(p.waitForFinished(60000));
    EXPECT_EQ(p.exitCode(), 2);
    const std::string err = p.readAllStandardError().toStdString();
    expectContains(err, "protoplan sweep: sbatch is not on PATH (PATH=/nonexistent); --backend slurm needs Slurm's client commands");
    EXPECT_FALSE(fs::exists(out + "/v0000"));
}

TEST(Sweep, DryRunWritesTheStudiesAndTheJobArrayScriptOnly) {
    const std::string out = freshDir("sweep_dry");
    const CliResult r = runCli({"sweep", QString::fromStdString(kFour), "--out", QString::fromStdString(out), "--backend", "slurm",
                                "--dry-run", "--jobs", "3", "--partition", "short", "--time", "00:10:00", "--setup", "module load protoplan"});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    expectContains(r.out, "dry run: 4 variants valid, 4 to run");
    const std::string script = readFile(out + "/slurm/array_1.sh");
    for (const char* line : {"#SBATCH --array=0-3%3\n", "#SBATCH --partition=short\n", "#SBATCH --time=00:10:00\n", "module load protoplan\n"})
        expectContains(script, line);
    expectContains(script, "'" + std::string(PROTOPLAN_EXECUTABLE) + "' run \"$dir/study.json\"");
    expectContains(r.out, "submit it with: sbatch " + out + "/slurm/array_1.sh");
    for (const char* id : {"v0000", "v0003"}) {
        EXPECT_TRUE(fs::exists(out + "/" + id + "/study.json"));
        EXPECT_FALSE(fs::exists(out + "/" + id + "/metrics.json"));
    }
    EXPECT_EQ(readJson(out + "/sweep.json")["variants"].size(), 4u);
}

// The short peg reaches its goal in a known number of steps: the smallest max_steps that
// succeeds is exactly that number.
TEST(Margin, FindsTheSmallestStepLimitThatStillSucceeds) {
    const std::string out = freshDir("margin_steps");
    const std::string study = kSweeps + "/peg_short.json";
    const CliResult full = runCli({"run", QString::fromStdString(study), "--out", QString::fromStdString(out + "_full"), "--quiet"});
    ASSERT_EQ(full.exitCode, 0) << full.err;
    const int steps = readJson(out + "_full/metrics.json")["steps"];
    const CliResult r = runCli({"margin", QString::fromStdString(study), "--param", "/simulation/max_steps", "--range", "360", "400",
                                "--tolerance", "1", "--out", QString::fromStdString(out), "--jobs", "2"});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    expectContains(r.out, "smallest value of /simulation/max_steps that succeeds and verifies: " + std::to_string(steps) + " (fails at " +
                              std::to_string(steps - 1) + ";");
    expectContains(r.err, "margin: /simulation/max_steps = 360: fails (failed: step limit: 360 steps done");
    const auto m = readJson(out + "/margin.json");
    EXPECT_EQ(m["direction"], "smallest");
    EXPECT_EQ(m["last_success"]["value"], steps);
    const std::string best = out + "/" + m["last_success"]["run_dir"].get<std::string>();
    expectContains(r.out, "verified plan at " + std::to_string(steps) + ": " + best + " (reached_goal in " + std::to_string(steps) +
                              " steps, verified");
    EXPECT_EQ(readFile(best + "/trajectory.json").empty(), false);
    EXPECT_EQ(readJson(best + "/metrics.json")["verification"]["valid"], true);
    // Both ends succeed: no boundary in the range (exit 3).
    const CliResult none = runCli({"margin", QString::fromStdString(study), "--param", "/simulation/max_steps", "--range", "1000", "1001",
                                   "--out", QString::fromStdString(out + "_none")});
    EXPECT_EQ(none.exitCode, 3) << none.err;
    expectContains(none.out, "no boundary in [1000, 1001]: the study succeeds at both ends");
}

TEST(Margin, BadParametersAreRefusedBeforeAnyRun) {
    const std::string study = kSweeps + "/peg_short.json";
    const std::string out = freshDir("margin_bad");
    CliResult r = runCli({"margin", QString::fromStdString(study), "--param", "/scene/robots/2/mesh/scale", "--range", "1", "2", "--out",
                          QString::fromStdString(out)});
    EXPECT_EQ(r.exitCode, 2);
    expectContains(r.err, "protoplan margin: --param: \"/scene/robots/2/mesh/scale\" names nothing in " + study +
                              ": /scene/robots is an array of 1 entry (0); \"2\" is not one of its indices");
    r = runCli({"margin", QString::fromStdString(study), "--param", "/name", "--range", "1", "2", "--out", QString::fromStdString(out)});
    EXPECT_EQ(r.exitCode, 2);
    expectContains(r.err, "/name in the study is a string (\"Peg lifted 15 mm (short study for the sweep tests)\"); --param needs a number");
    r = runCli({"margin", QString::fromStdString(study), "--param", "/seed", "--range", "2", "1"});
    EXPECT_EQ(r.exitCode, 2);
    expectContains(r.err, "--range LO HI is required: two numbers, LO < HI");
    EXPECT_FALSE(fs::exists(out + "/p00"));
}

}  // namespace
