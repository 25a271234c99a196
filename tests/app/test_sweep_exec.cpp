// What sweeps and margins decide without running anything: the margin search against known
// boundaries, the Slurm job-array script and the parsing of squeue / sacct / scontrol answers,
// and whether a run folder is complete for its study.
#include "sweep/margin_search.h"
#include "sweep/run_folder.h"
#include "sweep/slurm_backend.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

namespace {

using namespace protoplan::app::sweep;
namespace fs = std::filesystem;

// Succeeds below `threshold` (or above it when `above`), counting the probes.
MarginEvaluate threshold(double t, bool above, int& calls) {
    return [=, &calls](const std::vector<double>& xs, std::vector<bool>& ok, std::string&) {
        ++calls;
        ok.clear();
        for (double x : xs) ok.push_back(above ? x >= t : x <= t);
        return true;
    };
}

TEST(MarginSearch, BisectionBracketsTheBoundaryWithinTheTolerance) {
    for (int k : {1, 2, 3}) {
        int calls = 0;
        const MarginResult r = searchMargin({0.0, 1.0, 1e-3, false, k}, threshold(0.3719, false, calls));
        ASSERT_TRUE(r.found) << k;
        EXPECT_TRUE(r.largest);
        EXPECT_LE(r.lastSuccess, 0.3719);
        EXPECT_GT(r.firstFailure, 0.3719);
        EXPECT_LE(r.firstFailure - r.lastSuccess, 1e-3);
        // Each round shrinks the bracket k + 1 times: ceil(log(1000) / log(k + 1)) rounds after the ends.
        EXPECT_EQ(calls, 1 + int(std::ceil(std::log(1000.0) / std::log(k + 1.0)))) << k;
        EXPECT_TRUE(r.notes.empty());
        EXPECT_EQ(r.probes[0].round, 0);
        EXPECT_EQ(r.probes.size(), std::size_t(2 + (calls - 1) * k));
    }
}

TEST(MarginSearch, TheFailingLowEndAsksForTheSmallestValue) {
    int calls = 0;
    const MarginResult r = searchMargin({100, 1000, 0, true, 2}, threshold(385, true, calls));
    ASSERT_TRUE(r.found);
    EXPECT_FALSE(r.largest);
    EXPECT_EQ(r.lastSuccess, 385);  // integers: down to adjacent values
    EXPECT_EQ(r.firstFailure, 384);
    for (const auto& p : r.probes) EXPECT_EQ(p.value, std::round(p.value));
}

TEST(MarginSearch, NoBoundaryWhenBothEndsAgree) {
    int calls = 0;
    MarginResult r = searchMargin({0, 1, 0.01, false, 1}, threshold(2, false, calls));
    EXPECT_FALSE(r.found);
    EXPECT_EQ(calls, 1);
    ASSERT_EQ(r.probes.size(), 2u);
    EXPECT_TRUE(r.probes[0].success && r.probes[1].success);
    r = searchMargin({0, 1, 0.01, false, 1}, threshold(-1, false, calls));
    EXPECT_FALSE(r.found);
    EXPECT_FALSE(r.probes[0].success || r.probes[1].success);
}

TEST(MarginSearch, ASuccessBeyondAFailureIsReported) {
    // Fails only in (0.4, 0.6): not monotone.
    const MarginEvaluate gap = [](const std::vector<double>& xs, std::vector<bool>& ok, std::string&) {
        ok.clear();
        for (double x : xs) ok.push_back(x <= 0.4 || (x >= 0.6 && x < 0.99));
        return true;
    };
    const MarginResult r = searchMargin({0, 1, 0.01, false, 3}, gap);
    ASSERT_TRUE(r.found);
    EXPECT_LE(r.lastSuccess, 0.4);
    EXPECT_GT(r.firstFailure, 0.4);
    ASSERT_FALSE(r.notes.empty());
    EXPECT_EQ(r.notes[0].rfind("not monotone: succeeds at 0.75 beyond a failure at 0.5", 0), 0u) << r.notes[0];
}

TEST(MarginSearch, AProbeWithoutAResultStopsTheSearch) {
    int calls = 0;
    const MarginEvaluate dies = [&](const std::vector<double>& xs, std::vector<bool>& ok, std::string& why) {
        ok.assign(xs.size(), xs.size() == 2 ? false : true);
        if (++calls == 1) ok[0] = true;
        if (calls == 3) return why = "p04 has no result", false;
        return true;
    };
    const MarginResult r = searchMargin({0, 1, 1e-6, false, 1}, dies);
    EXPECT_TRUE(r.found);
    EXPECT_EQ(r.stopped, "p04 has no result");
    EXPECT_EQ(calls, 3);
}

TEST(Slurm, TheScriptIsOneThrottledArrayWithTheGivenResources) {
    SlurmOptions o;
    o.outDir = "/shared/out";
    o.jobName = "protoplan-clearance";
    o.executable = "/opt/protoplan/bin/protoplan";
    o.pluginDirs = {"/opt/my plugins"};
    o.partition = "short";
    o.time = "00:20:00";
    o.mem = "2G";
    o.maxRunning = 8;
    o.setup = {"module load protoplan"};
    o.sbatchArgs = {"--qos=low"};
    const SlurmBackend b(o);
    const std::string s = b.script({{"v0000", "/shared/out/v0000/study.json", "/shared/out/v0000"},
                                    {"v0007", "/shared/out/v0007/study.json", "/shared/out/v0007"},
                                    {"v0009", "/shared/out/v0009/study.json", "/it's/v0009"}});
    for (const char* line : {"#!/bin/bash\n", "#SBATCH --job-name=protoplan-clearance\n", "#SBATCH --array=0-2%8\n",
                             "#SBATCH --output=/shared/out/slurm/%A_%a.out\n", "#SBATCH --cpus-per-task=1\n",
                             "#SBATCH --partition=short\n", "#SBATCH --time=00:20:00\n", "#SBATCH --mem=2G\n", "#SBATCH --qos=low\n",
                             "module load protoplan\n", "  '/shared/out/v0007'\n", "  '/it'\\''s/v0009'\n",
                             "dir=${dirs[$SLURM_ARRAY_TASK_ID]}\n",
                             "'/opt/protoplan/bin/protoplan' run \"$dir/study.json\" --out \"$dir\" --quiet --plugin-dir '/opt/my plugins'",
                             "mv -f \"$dir/.slurm_task.json.tmp\" \"$dir/slurm_task.json\"\n", "case $rc in 0|3) exit 0 ;;"})
        EXPECT_NE(s.find(line), std::string::npos) << line << "\n" << s;
    EXPECT_EQ(s.find("--account"), std::string::npos);
    // Every #SBATCH line comes before the first command (sbatch stops reading them there).
    EXPECT_LT(s.rfind("#SBATCH"), s.find("set -u"));
}

TEST(Slurm, LargeBatchesAreSplitIntoSeveralArrays) {
    const fs::path d = fs::temp_directory_path() / ("protoplan_slurm_split_" + std::to_string(::getpid()));
    fs::remove_all(d);
    SlurmOptions o;
    o.outDir = d.string();
    o.executable = "protoplan";
    o.maxArrayTasks = 2;
    o.maxRunning = 1;
    o.dryRun = true;
    SlurmBackend b(o);
    struct None : TaskObserver {
        void started(const Task&) override {}
        void ended(const Task&, const TaskEnd&) override {}
        bool stopRequested() const override { return false; }
    } none;
    ASSERT_EQ(b.run({{"a", "", "/x/a"}, {"b", "", "/x/b"}, {"c", "", "/x/c"}}, none), "");
    ASSERT_EQ(b.scripts().size(), 2u);
    std::ifstream one(b.scripts()[0]), two(b.scripts()[1]);
    const std::string s1((std::istreambuf_iterator<char>(one)), {}), s2((std::istreambuf_iterator<char>(two)), {});
    EXPECT_NE(s1.find("#SBATCH --array=0-1%1\n"), std::string::npos) << s1;
    EXPECT_NE(s2.find("#SBATCH --array=0-0%1\n"), std::string::npos) << s2;
    EXPECT_NE(s2.find("  '/x/c'\n"), std::string::npos) << s2;
    EXPECT_EQ(b.scripts()[1], (d / "slurm" / "array_2.sh").string());
    fs::remove_all(d);
}

TEST(Slurm, QueueAndFinalStatesAreParsed) {
    std::string job, state, code;
    std::size_t index = 0;
    ASSERT_TRUE(parseSqueueLine("1234_17|RUNNING", job, index, state));
    EXPECT_EQ(job, "1234");
    EXPECT_EQ(index, 17u);
    EXPECT_EQ(state, "RUNNING");
    EXPECT_FALSE(parseSqueueLine("1234_[3-9%2]|PENDING", job, index, state));
    EXPECT_FALSE(parseSqueueLine("squeue: error: Invalid job id specified", job, index, state));
    // scontrol -o show job (accounting off) and sacct -n -P -X -o State,ExitCode.
    ASSERT_TRUE(parseFinalState("JobId=4 ArrayJobId=1 ArrayTaskId=2 JobName=x UserId=root(0) JobState=FAILED Reason=NonZeroExitCode "
                                "Dependency=(null) Requeue=1 Restarts=0 BatchFlag=1 Reboot=0 ExitCode=0:9 RunTime=00:00:01",
                                state, code));
    EXPECT_EQ(state, "FAILED");
    EXPECT_EQ(code, "0:9");
    ASSERT_TRUE(parseFinalState("CANCELLED by 1000|0:15\n", state, code));
    EXPECT_EQ(state, "CANCELLED");
    EXPECT_EQ(code, "0:15");
    ASSERT_TRUE(parseFinalState("TIMEOUT|0:0\n", state, code));
    EXPECT_EQ(state, "TIMEOUT");
    EXPECT_FALSE(parseFinalState("Slurm accounting storage is disabled\n", state, code));
    EXPECT_EQ(shellQuote("a'b c"), "'a'\\''b c'");
}

TEST(RunFolders, OnlyAFinishedRunOfTheSameStudyIsComplete) {
    const fs::path d = fs::temp_directory_path() / ("protoplan_run_folder_" + std::to_string(::getpid()));
    fs::remove_all(d);
    fs::create_directories(d);
    auto metrics = [&](const std::string& status, const std::string& reason, const std::string& sha) {
        std::ofstream(d / "metrics.json") << nlohmann::json{{"status", status}, {"reason", reason},
                                                            {"provenance", {{"study_sha256", sha}}},
                                                            {"verification", {{"valid", true}}}}.dump();
    };
    EXPECT_EQ(readRunFolder(d.string(), "abc", false).why, "never ran");
    std::ofstream(d / "run.log") << "protoplan: ...\n";
    EXPECT_EQ(readRunFolder(d.string(), "abc", false).why, "no metrics.json (the run stopped early; see its run.log)");
    metrics("interrupted", "interrupted by a signal at step 40", "abc");
    EXPECT_EQ(readRunFolder(d.string(), "abc", false).why, "interrupted (interrupted by a signal at step 40)");
    metrics("failed", "internal error: Dynamics::step: ...", "abc");
    EXPECT_EQ(readRunFolder(d.string(), "abc", false).why, "internal error: Dynamics::step: ...");
    metrics("failed", "step limit: 50 steps done", "abc");
    EXPECT_EQ(readRunFolder(d.string(), "abc", false).why, "no trajectory.json");
    std::ofstream(d / "trajectory.json") << "{}";
    EXPECT_TRUE(readRunFolder(d.string(), "abc", false).complete);  // a failure is an outcome
    EXPECT_EQ(readRunFolder(d.string(), "abc", true).why, "no report.html");
    EXPECT_EQ(readRunFolder(d.string(), "other", false).why, "its study changed since it ran");
    metrics("reached_goal", "every robot reached its goal", "abc");
    const RunFolder f = readRunFolder(d.string(), "abc", false);
    ASSERT_TRUE(f.complete);
    EXPECT_TRUE(succeeded(f.metrics));
    EXPECT_FALSE(succeeded(nlohmann::json{{"status", "invalid_path"}}));
    EXPECT_FALSE(succeeded(nlohmann::json{{"status", "reached_goal"}, {"verification", {{"valid", false}}}}));
    TaskEnd e;
    e.exited = true;
    e.exitCode = 0;
    e.how = "exit 0";
    e.seconds = 1.5;
    ASSERT_EQ(recordAttempt(d.string(), "local pool of 2", e, "reached_goal"), "");
    ASSERT_EQ(recordAttempt(d.string(), "local pool of 2", e, "reached_goal"), "");
    const auto a = readAttempts(d.string());
    ASSERT_EQ(a.size(), 2u);
    EXPECT_EQ(a[1]["exit_code"], 0);
    EXPECT_EQ(a[1]["seconds"], 1.5);
    fs::remove_all(d);
}

}  // namespace
