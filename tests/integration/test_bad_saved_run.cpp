// Bad saved runs: trajectories `verify` and `render` must check or refuse (never "valid"
// without checking), and run folders `report` must refuse (never embedding a file that is not
// the run's). The rows of docs/bad_inputs.md, "Trajectories" and "Run folders".
#include "cli_runner.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sys/stat.h>

namespace {

using namespace protoplan::tests;
namespace fs = std::filesystem;

const std::string kPlain = kSource + "/tests/data/bad_inputs/peg_plain.json";

// One valid run of the plain peg study, made once for every test here.
class SavedRun : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        dir_ = new std::string(freshDir("saved_run"));
        const CliResult r = runCli({"run", QString::fromStdString(kPlain), "--out", QString::fromStdString(*dir_), "--quiet"});
        ok_ = r.exitCode == 0;
        if (!ok_) std::fprintf(stderr, "%s\n", r.err.c_str());
    }
    static nlohmann::json trajectory() { return readJson(*dir_ + "/trajectory.json"); }
    // Writes `t` (or `text`) as a trajectory file and verifies it against `study`.
    static CliResult verify(const std::string& name, const std::string& text, const QStringList& extra = {},
                            const std::string& study = kPlain) {
        const std::string file = *dir_ + "/" + name + ".json";
        std::ofstream(file, std::ios::binary) << text;
        QStringList args{"verify", QString::fromStdString(study), QString::fromStdString(file)};
        return runCli(args + extra);
    }
    static CliResult verify(const std::string& name, const nlohmann::json& t, const QStringList& extra = {}) {
        return verify(name, t.dump(), extra);
    }
    static std::string file(const std::string& name) { return *dir_ + "/" + name + ".json"; }
    static inline std::string* dir_ = nullptr;
    static inline bool ok_ = false;
};

TEST_F(SavedRun, TheValidTrajectoryVerifiesAndRecordsItsStudy) {
    ASSERT_TRUE(ok_);
    const auto t = trajectory();
    ASSERT_TRUE(t.contains("study_sha256"));
    EXPECT_EQ(t["study_sha256"], readJson(*dir_ + "/metrics.json")["provenance"]["study_sha256"]);
    const CliResult r = verify("same", t);
    EXPECT_EQ(r.exitCode, 0) << r.err << r.out;
}

struct Mutation {
    const char* name;
    std::function<void(nlohmann::json&)> change;
    const char* message;  ///< on stderr, after "FILE: error: POINTER: " or "FILE: error: "
};

TEST_F(SavedRun, TrajectoriesThatCannotBeCheckedCompletelyAreRefused) {
    ASSERT_TRUE(ok_);
    const std::vector<Mutation> cases = {
        {"empty", [](auto& t) { t["states"] = nlohmann::json::array(); }, "/states: holds no state; a trajectory has at least one (the start)"},
        {"zero_quaternion", [](auto& t) { t["states"][3]["poses"][0] = {0, 0, 0, 0, 0, 0, 0}; },
         "/states/3/poses/0: the orientation (qw qx qy qz) of body \"peg\" has norm 0.0; poses hold unit quaternions"},
        {"half_quaternion", [](auto& t) { t["states"][3]["poses"][1] = {0, 0, 0, 0.5, 0, 0, 0}; },
         "/states/3/poses/1: the orientation (qw qx qy qz) of body \"hole_block\" has norm 0.5"},
        {"overflowing_quaternion", [](auto& t) { t["states"][2]["poses"][1] = {0, 0, 0, 1e200, 1e200, 0, 0}; },
         "/states/2/poses/1/3: must be a finite number of at most 1e9 in magnitude, got 1e+200"},
        {"state_at_1e300", [](auto& t) { t["states"][5]["poses"][1][2] = 1e300; },
         "/states/5/poses/1/2: must be a finite number of at most 1e9 in magnitude, got 1e+300"},
        {"reversed_time", [](auto& t) { t["states"][4]["time"] = t["states"][3]["time"].template get<double>() - 0.001; },
         "/states/4/time: time "},
        {"repeated_step", [](auto& t) { t["states"][4]["step"] = t["states"][3]["step"]; }, "/states/4/step: step 3 does not follow step 3; steps must increase"},
        {"pose_count", [](auto& t) { t["states"][1]["poses"].erase(1); }, "/states/1/poses: has 1 poses for 2 bodies"},
        {"short_pose", [](auto& t) { t["states"][1]["poses"][1] = {0, 0, 0}; }, "/states/1/poses/1: a pose has 7 numbers: px py pz qw qx qy qz"},
        {"string_time", [](auto& t) { t["states"][1]["time"] = "soon"; }, "/states/1/time: must be a number, got string"},
        {"twice_named", [](auto& t) { t["bodies"][1] = "peg"; }, "/bodies/1: \"peg\" is listed twice"},
        {"not_a_trajectory", [](auto& t) { t["format"] = "csv"; }, "/format: not a Protoplan trajectory"},
        {"other_version", [](auto& t) { t["version"] = 2; }, "/version: unsupported trajectory version; this program reads version 1"},
        {"bad_sha", [](auto& t) { t["study_sha256"] = "xyz"; }, "/study_sha256: must be a SHA-256 in hex (64 digits 0-9a-f)"},
        {"no_time_step", [](auto& t) { t.erase("time_step"); }, "/time_step: must be a positive number of seconds"},
        // against the study
        {"far_state", [](auto& t) { t["states"][5]["poses"][0][2] = 1e4; },
         "error: step 5: body \"peg\" is 1e+04 m from the origin, beyond the study's position bound of 52.79 m"},
        {"wrong_bodies", [](auto& t) { t["bodies"][0] = "bolt"; },
         "error: body 0 is \"bolt\" in the trajectory but \"peg\" in the study (the same bodies in the same order are needed)"},
        {"swapped_bodies", [](auto& t) { std::swap(t["bodies"][0], t["bodies"][1]); },
         "error: body 0 is \"hole_block\" in the trajectory but \"peg\" in the study"},
        {"fewer_bodies", [](auto& t) { t["bodies"].erase(1); for (auto& s : t["states"]) s["poses"].erase(1); },
         "error: the trajectory has 1 bodies, the study 2; it was not made from this study"},
        {"no_sha", [](auto& t) { t.erase("study_sha256"); },
         "error: /study_sha256: the trajectory records no study SHA-256 (written by an older protoplan), so it cannot be matched"},
    };
    for (const auto& c : cases) {
        auto t = trajectory();
        c.change(t);
        const CliResult r = verify(c.name, t);
        EXPECT_EQ(r.exitCode, 2) << c.name << "\n" << r.err << r.out;
        EXPECT_NE(r.err.find(c.message), std::string::npos) << c.name << "\n" << r.err;
        EXPECT_EQ(r.out.find("valid"), std::string::npos) << c.name << "\n" << r.out;
    }
}

TEST_F(SavedRun, TrajectoryFilesThatAreNotJsonOrOverLimitsAreRefusedAtTheirPlace) {
    ASSERT_TRUE(ok_);
    std::string text = trajectory().dump(1);
    {
        std::string t = text;
        t.replace(t.find("\"seed\""), 6, "\"seed\": 1, \"seed\"");
        const CliResult r = verify("duplicate", t);
        EXPECT_EQ(r.exitCode, 2) << r.err;
        EXPECT_NE(r.err.find(file("duplicate") + ":"), std::string::npos) << r.err;
        EXPECT_NE(r.err.find("error: /seed: duplicate key \"seed\""), std::string::npos) << r.err;
    }
    {
        std::string t = text;
        t.replace(t.find("\"time_step\": "), 13, "\"time_step\": 1e999, \"x\": ");
        const CliResult r = verify("overflow", t);
        EXPECT_EQ(r.exitCode, 2) << r.err;
        EXPECT_NE(r.err.find("number 1e999 is beyond the range of a double"), std::string::npos) << r.err;
    }
    {
        const CliResult r = verify("deep", "{\"x\": " + std::string(100000, '[') + std::string(100000, ']') + "}");
        EXPECT_EQ(r.exitCode, 2) << r.err;
        EXPECT_NE(r.err.find("arrays and objects nested deeper than 16 levels, the limit for a trajectory"), std::string::npos) << r.err;
    }
    {
        const CliResult r = verify("syntax", text.substr(0, text.size() / 2));
        EXPECT_EQ(r.exitCode, 2) << r.err;
        EXPECT_NE(r.err.find("not valid JSON: syntax error"), std::string::npos) << r.err;
    }
    {
        // A FIFO: once it blocked the reader for ever.
        const std::string fifo = *dir_ + "/fifo.json";
        fs::remove(fifo);
        ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
        const CliResult r = runCli({"verify", QString::fromStdString(kPlain), QString::fromStdString(fifo)});
        EXPECT_EQ(r.exitCode, 2) << r.err;
        EXPECT_NE(r.err.find(fifo + ": error: the trajectory file is not a regular file (a FIFO)"), std::string::npos) << r.err;
        const CliResult s = runCli({"validate", QString::fromStdString(fifo)});
        EXPECT_EQ(s.exitCode, 2) << s.err;
        EXPECT_NE(s.err.find(fifo + ": error: study file is not a regular file (a FIFO)"), std::string::npos) << s.err;
    }
}

TEST_F(SavedRun, ATrajectoryOfAnotherStudyFileIsRefusedUnlessForced) {
    ASSERT_TRUE(ok_);
    // The same bodies, another study file (one more waypoint).
    const std::string other = *dir_ + "/other_study.json";
    std::string text = readFile(kPlain);
    text.replace(text.find("[[0, 0, 0.012]]"), 15, "[[0, 0, 0.012], [0, 0, 0.02]]");
    for (std::string::size_type k; (k = text.find("../../../")) != std::string::npos;) text.replace(k, 9, kSource + "/");
    std::ofstream(other) << text;
    const CliResult r = runCli({"verify", QString::fromStdString(other), QString::fromStdString(*dir_ + "/trajectory.json")});
    EXPECT_EQ(r.exitCode, 2) << r.err;
    EXPECT_NE(r.err.find("error: /study_sha256: the trajectory was made from another study file (SHA-256 "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("give --force to check it against this study anyway"), std::string::npos) << r.err;
    const CliResult f = runCli({"verify", QString::fromStdString(other), QString::fromStdString(*dir_ + "/trajectory.json"), "--force"});
    EXPECT_EQ(f.exitCode, 0) << f.err << f.out;
    EXPECT_NE(f.err.find("warning: /study_sha256: the trajectory was made from another study file"), std::string::npos) << f.err;
    EXPECT_NE(f.out.find("valid: no collisions"), std::string::npos) << f.out;
}

TEST_F(SavedRun, AMotionTooLongToSampleIsAViolationNotASkip) {
    ASSERT_TRUE(ok_);
    // Two states 1 cm apart, checked at 1 nm: 10 million samples, more than a motion gets.
    auto t = trajectory();
    auto second = t["states"][0];
    second["step"] = 1;
    second["time"] = 0.002;
    second["poses"][0][2] = 0.01;
    t["states"] = {t["states"][0], second};
    const CliResult r = verify("jump", t, {"--resolution", "1e-9"});
    EXPECT_EQ(r.exitCode, 3) << r.err << r.out;
    EXPECT_NE(r.out.find("between steps 0 and 1: a vertex moves 0.01 m, more than 1000000 samples at the resolution 1e-09 m; the motion "
                         "cannot be checked"),
              std::string::npos)
        << r.out;
    for (const char* bad : {"-1", "nan", "inf"}) {
        const CliResult b = runCli({"verify", QString::fromStdString(kPlain), QString::fromStdString(*dir_ + "/trajectory.json"), "--resolution", bad});
        EXPECT_EQ(b.exitCode, 2) << bad << b.err;
        EXPECT_NE(b.err.find("--resolution must be a positive length in metres"), std::string::npos) << b.err;
    }
}

TEST_F(SavedRun, RenderRefusesWrongOrSwappedBodiesAndPathLikeViews) {
    ASSERT_TRUE(ok_);
    const std::string pictures = kSource + "/tests/data/bad_inputs/peg_pictures.json";
    auto t = trajectory();
    std::swap(t["bodies"][0], t["bodies"][1]);
    std::ofstream(file("swapped")) << t.dump();
    const std::string out = freshDir("render_swapped");
    const CliResult r = runCli({"render", QString::fromStdString(pictures), QString::fromStdString(file("swapped")), "--out", QString::fromStdString(out)});
    EXPECT_EQ(r.exitCode, 2) << r.err;
    EXPECT_NE(r.err.find("error: body 0 is \"hole_block\" in the trajectory but \"peg\" in the study"), std::string::npos) << r.err;
    const CliResult v = runCli({"render", QString::fromStdString(pictures), QString::fromStdString(*dir_ + "/trajectory.json"), "--out",
                                QString::fromStdString(out), "--view", "../up"});
    EXPECT_EQ(v.exitCode, 2) << v.err;
    EXPECT_NE(v.err.find("--view \"../up\" is not a view name"), std::string::npos) << v.err;
    const CliResult o = runCli({"render", QString::fromStdString(pictures), QString::fromStdString(*dir_ + "/trajectory.json"), "--out", "/dev/null"});
    EXPECT_EQ(o.exitCode, 2) << o.err;
    EXPECT_NE(o.err.find("protoplan render: --out \"/dev/null\" exists and is not a folder (a device)"), std::string::npos) << o.err;
}

// A run folder with `metrics` as its metrics.json (and what `setup` adds).
CliResult report(const std::string& name, const std::string& metrics, const std::function<void(const std::string&)>& setup = {}) {
    const std::string dir = freshDir("report_" + name);
    fs::create_directories(dir);
    std::ofstream(dir + "/metrics.json") << metrics;
    if (setup) setup(dir);
    return runCli({"report", QString::fromStdString(dir)});
}

TEST(BadRunFolder, ReportRefusesMalformedMetricsAndForeignFiles) {
    const std::string png = std::string("\x89PNG\r\n\x1a\n", 8) + "not really an image";
    struct Case {
        const char* name;
        std::string metrics;
        std::function<void(const std::string&)> setup;
        const char* message;
    };
    const std::vector<Case> cases = {
        {"status_number", R"({"status": 5})", {}, "metrics.json: /status: must be a string, got number"},
        {"no_status", R"({"steps": 5})", {}, "metrics.json: /status: missing; not the metrics.json of a protoplan run"},
        {"robots_object", R"({"status": "failed", "robots": {}})", {}, "metrics.json: /robots: must be an array, got object"},
        {"phase_string", R"({"status": "failed", "phase_ms": {"forces": "fast"}})", {}, "metrics.json: /phase_ms/forces: must be a number, got string"},
        {"deep_type", R"({"status": "failed", "robots": [{"name": 7}]})", {}, "metrics.json: malformed (a value of the wrong type: "},
        {"overflow", R"({"status": "failed", "steps": 1e999})", {}, "metrics.json:1:31: number 1e999 is beyond the range of a double"},
        {"duplicate", R"({"status": "failed", "status": "reached_goal"})", {}, "metrics.json:1:22: /status: duplicate key \"status\""},
        {"not_json", "{\"status\": ", {}, "metrics.json:1:12: not valid JSON"},
        {"absolute_keyframe", R"({"status": "failed", "outputs": {"keyframes": ["/etc/passwd"]}})", {},
         "/etc/passwd: not a path inside the run folder; the report embeds only the run's own files"},
        {"dotdot_keyframe", R"({"status": "failed", "outputs": {"keyframes": ["frames/../../x.png"]}})", {},
         "not a path inside the run folder (\"..\"); the report embeds only the run's own files"},
        {"linked_keyframe", R"({"status": "failed", "outputs": {"keyframes": ["frames/main/step_000000.png"]}})",
         [&](const std::string& d) {
             fs::create_directories(d + "/frames/main");
             fs::create_symlink("/etc/hostname", d + "/frames/main/step_000000.png");
         },
         ", outside the run folder; the report embeds only the run's own files"},
        {"linked_folder", R"({"status": "failed", "outputs": {"keyframes": ["frames/main/step_000000.png"]}})",
         [&](const std::string& d) {
             fs::create_directories(d + "/elsewhere/main");
             fs::create_directories(d + "/frames");
             fs::create_symlink("/etc", d + "/frames/main");
         },
         ", outside the run folder; the report embeds only the run's own files"},
        {"not_png", R"({"status": "failed", "outputs": {"keyframes": ["frames/main/step_000000.png"]}})",
         [&](const std::string& d) {
             fs::create_directories(d + "/frames/main");
             std::ofstream(d + "/frames/main/step_000000.png") << "secret";
         },
         "not a PNG image; the report embeds only the run's frames"},
        {"video_outside", R"({"status": "failed", "outputs": {"video": "../../video.mp4"}})", {}, "not a path inside the run folder"},
        {"missing", "", [](const std::string& d) { fs::remove(d + "/metrics.json"); }, "metrics.json: cannot read (is this a run directory?)"},
        {"series_broken", R"({"status": "failed"})", [](const std::string& d) { std::ofstream(d + "/series.json") << "[1,"; },
         "series.json:1:4: not valid JSON"},
    };
    for (const auto& c : cases) {
        const CliResult r = report(c.name, c.metrics, c.setup);
        EXPECT_EQ(r.exitCode, 2) << c.name << "\n" << r.err;
        EXPECT_NE(r.err.find(c.message), std::string::npos) << c.name << "\n" << r.err;
    }
    // A frame of the run itself is embedded, and a "running" metrics.json is a report too.
    const CliResult ok = report("running", R"({"status": "running", "reason": "planning", "outputs": {"keyframes": ["frames/main/step_000000.png"]}})",
                                [&](const std::string& d) {
                                    fs::create_directories(d + "/frames/main");
                                    std::ofstream(d + "/frames/main/step_000000.png", std::ios::binary) << png;
                                });
    EXPECT_EQ(ok.exitCode, 0) << ok.err;
}

// The report's 3D replay embeds the run's own replay.glb only: one that is a link out of the
// folder, or no glTF binary, is left out with the reason (and the rest of the report written).
TEST(BadRunFolder, ReportEmbedsOnlyTheRunsOwnReplay) {
    const std::string outside = freshDir("replay_outside") + "/secret.glb";
    fs::create_directories(fs::path(outside).parent_path());
    std::ofstream(outside, std::ios::binary) << "glTF" << std::string(12, '\0') << "SECRET-OUTSIDE-THE-RUN";
    const auto base64Secret = QByteArray::fromStdString(readFile(outside)).toBase64().toStdString();
    struct Case {
        const char* name;
        std::function<void(const std::string&)> setup;
        const char* why;
    };
    const std::vector<Case> cases = {
        {"replay_link", [&](const std::string& d) { fs::create_symlink(outside, d + "/replay.glb"); }, "outside the run folder"},
        {"replay_not_gltf", [](const std::string& d) { std::ofstream(d + "/replay.glb") << "#!/bin/sh\n"; }, "not a glTF binary"},
        {"replay_folder", [](const std::string& d) { fs::create_directories(d + "/replay.glb"); }, "is a directory"},
    };
    for (const auto& c : cases) {
        const std::string d = freshDir(c.name);
        fs::create_directories(d);
        std::ofstream(d + "/metrics.json") << R"({"status": "failed"})";
        c.setup(d);
        const CliResult r = runCli({"report", QString::fromStdString(d)});
        EXPECT_EQ(r.exitCode, 0) << c.name << "\n" << r.err;
        const std::string html = readFile(d + "/report.html");
        EXPECT_NE(html.find("id=\"replay-missing\""), std::string::npos) << c.name;
        EXPECT_NE(html.find(c.why), std::string::npos) << c.name;
        EXPECT_EQ(html.find(base64Secret), std::string::npos) << c.name;
        EXPECT_EQ(html.find("SECRET-OUTSIDE"), std::string::npos) << c.name;
    }
}

}  // namespace
