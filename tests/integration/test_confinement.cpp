// Nothing written outside the run folder or disclosed from outside it, signals that leave
// truthful outputs, and plugin discovery that accounts for every entry: the rows of
// docs/bad_inputs.md, "Run folders and outputs", "Signals" and "Plugin folders".
#include "cli_runner.h"

#include <gtest/gtest.h>

#include <QProcess>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <sys/stat.h>
#include <thread>
#include <unistd.h>

namespace {

using namespace protoplan::tests;
namespace fs = std::filesystem;

const std::string kPictures = kSource + "/tests/data/bad_inputs/peg_pictures.json";
const std::string kSlow = kSource + "/tests/data/studies/peg_slow.json";

void expectNoTemporaries(const std::string& dir) {
    for (const auto& e : fs::recursive_directory_iterator(dir)) EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
}

TEST(Confinement, PlantedLinksInTheRunFolderAreNeverWrittenThrough) {
    const std::string dir = freshDir("planted");
    const std::string out = dir + "/out", outside = dir + "/outside";
    fs::create_directories(out);
    fs::create_directories(outside + "/frames");
    std::ofstream(outside + "/victim") << "keep me";
    // Links at the outputs' names (and at the video's old temporary name) are replaced by the
    // outputs, never written through.
    fs::create_symlink(outside + "/victim", out + "/.video.mp4.tmp.mp4");
    fs::create_symlink(outside + "/victim", out + "/video.mp4");
    fs::create_symlink(outside + "/victim", out + "/metrics.json");
    fs::create_symlink(outside + "/victim", out + "/report.html");
    const CliResult r = runCli({"run", QString::fromStdString(kPictures), "--out", QString::fromStdString(out), "--quiet"});
    EXPECT_EQ(r.exitCode, 0) << r.err;
    EXPECT_EQ(readFile(outside + "/victim"), "keep me");
    for (const char* name : {"video.mp4", "metrics.json", "report.html"}) {
        EXPECT_FALSE(fs::is_symlink(out + "/" + name)) << name;
        EXPECT_GT(fs::file_size(out + "/" + name), 100u) << name;
    }
    EXPECT_TRUE(readJson(out + "/metrics.json")["outputs"].value("render_error", "").empty());
    // A link on the way (the frames folder) makes the pictures fail instead of following it.
    const std::string out2 = dir + "/out2";
    fs::create_directories(out2);
    fs::create_symlink(outside + "/frames", out2 + "/frames");
    const CliResult r2 = runCli({"run", QString::fromStdString(kPictures), "--out", QString::fromStdString(out2), "--quiet"});
    EXPECT_EQ(r2.exitCode, 0) << r2.err;
    EXPECT_TRUE(fs::is_empty(outside + "/frames"));
    const auto m = readJson(out2 + "/metrics.json");
    EXPECT_NE(m["outputs"]["render_error"].get<std::string>().find("frames is a symbolic link or not a folder (outputs are never written through links)"),
              std::string::npos)
        << m["outputs"];
}

TEST(Confinement, TemporariesOfAKilledRunAreRemovedByTheNextOne) {
    const std::string out = freshDir("stale");
    fs::create_directories(out);
    std::ofstream(out + "/.trajectory.json.tmp-ab12cd") << "half";
    std::ofstream(out + "/.unrelated.tmp-ab12cd") << "not ours";
    const CliResult r = runCli({"run", QString::fromStdString(kSource + "/tests/data/bad_inputs/peg_plain.json"), "--out",
                                QString::fromStdString(out), "--quiet"});
    EXPECT_EQ(r.exitCode, 0) << r.err;
    EXPECT_FALSE(fs::exists(out + "/.trajectory.json.tmp-ab12cd"));
    EXPECT_TRUE(fs::exists(out + "/.unrelated.tmp-ab12cd"));
}

TEST(Confinement, NoCacheLeavesTheCacheFolderEmptyAndNoHomeMeansNoSharedFolder) {
    const std::string cache = freshDir("no_cache_dir");
    fs::create_directories(cache);
    const std::string out = freshDir("no_cache_run");
    const std::string prm = kSource + "/scenes/maze_prm/study.json";
    const CliResult r = runCliWith(kProtoplan, {"run", QString::fromStdString(prm), "--out", QString::fromStdString(out), "--quiet",
                                                "--max-steps", "5", "--no-cache"},
                                   {{"PROTOPLAN_CACHE_DIR", QString::fromStdString(cache)}});
    EXPECT_TRUE(r.exitCode == 0 || r.exitCode == 3) << r.err;
    EXPECT_TRUE(fs::is_empty(cache));
    // Without HOME, XDG_CACHE_HOME or PROTOPLAN_CACHE_DIR: never the system's temporary folder.
    const std::string tmpCache = (fs::temp_directory_path() / "protoplan-cache").string();
    const bool existed = fs::exists(tmpCache);
    const CliResult h = runCliWith(kProtoplan, {"run", QString::fromStdString(prm), "--out", QString::fromStdString(out), "--quiet",
                                                "--max-steps", "5"},
                                   {{"PROTOPLAN_CACHE_DIR", std::nullopt}, {"XDG_CACHE_HOME", std::nullopt}, {"HOME", std::nullopt},
                                    {"PROTOPLAN_NO_CACHE", QString("1")}});
    EXPECT_TRUE(h.exitCode == 0 || h.exitCode == 3) << h.err;
    if (!existed) EXPECT_FALSE(fs::exists(tmpCache));
}

// Waits until stderr shows `text` (or ~30 s pass).
bool waitFor(QProcess& p, const char* text) {
    p.setReadChannel(QProcess::StandardError);
    QByteArray seen;
    for (int i = 0; i < 300; ++i) {
        if (p.waitForReadyRead(100)) seen += p.readAllStandardError();
        if (seen.contains(text)) return true;
    }
    return false;
}

TEST(Signals, ACtrlCAtTheVeryStartEndsTheRunTruthfully) {
    const std::string out = freshDir("sigint_start");
    // As soon as main() can have started: the handlers are the first thing it installs (a signal
    // during the dynamic loader's work before main is the system's). That work takes a few ms in
    // a release build and far longer under the sanitizers, so wait as long as a whole
    // `protoplan --version` takes (the loader's work and a main that prints one line), at
    // least 30 ms: still before the study is read.
    const auto t0 = std::chrono::steady_clock::now();
    ASSERT_EQ(runCli({"--version"}).exitCode, 0);
    const auto startup = std::max<std::chrono::steady_clock::duration>(std::chrono::steady_clock::now() - t0, std::chrono::milliseconds(30));
    const CliResult r = runCli({"run", QString::fromStdString(kSlow), "--out", QString::fromStdString(out), "--quiet"}, [&](QProcess& p) {
        std::this_thread::sleep_for(startup);
        ::kill(pid_t(p.processId()), SIGINT);
    });
    EXPECT_EQ(r.exitCode, 3) << r.err;
    const auto m = readJson(out + "/metrics.json");
    EXPECT_EQ(m["status"], "interrupted");
    EXPECT_EQ(readJson(out + "/trajectory.json")["states"].back()["step"], m["steps"]);
    expectNoTemporaries(out);
}

TEST(Signals, ASecondCtrlCStopsAtOnceAndLeavesAReadableFolder) {
    const std::string out = freshDir("sigint_twice");
    bool progress = false;
    const CliResult r = runCli({"run", QString::fromStdString(kSlow), "--out", QString::fromStdString(out)}, [&](QProcess& p) {
        progress = waitFor(p, "step ");
        ::kill(pid_t(p.processId()), SIGINT);
        ::kill(pid_t(p.processId()), SIGINT);
    });
    ASSERT_TRUE(progress);
    EXPECT_EQ(r.exitCode, 3) << r.err;
    const auto m = readJson(out + "/metrics.json");
    EXPECT_EQ(m["status"], "interrupted") << m.dump();
    expectNoTemporaries(out);
    const CliResult rep = runCli({"report", QString::fromStdString(out)});
    EXPECT_EQ(rep.exitCode, 0) << rep.err;
}

TEST(Signals, ACtrlCWhileRenderingStopsItWithTheFramesSoFar) {
    const std::string out = freshDir("sigint_render");
    // Many frames of a larger size, so that rendering lasts.
    const std::string study = freshDir("sigint_render_study") + ".json";
    std::string text = readFile(kPictures);
    text.replace(text.find("\"every\": 20"), 11, "\"every\": 1");
    text.replace(text.find("[64, 48]"), 8, "[640, 480]");
    for (std::string::size_type k; (k = text.find("../../../")) != std::string::npos;) text.replace(k, 9, kSource + "/");
    std::ofstream(study) << text;
    bool rendering = false;
    const CliResult r = runCli({"run", QString::fromStdString(study), "--out", QString::fromStdString(out)}, [&](QProcess& p) {
        rendering = waitFor(p, "finishing frames");
        std::this_thread::sleep_for(std::chrono::milliseconds(300));
        ::kill(pid_t(p.processId()), SIGINT);
    });
    ASSERT_TRUE(rendering);
    EXPECT_EQ(r.exitCode, 3) << r.err;
    const auto m = readJson(out + "/metrics.json");
    EXPECT_EQ(m["status"], "interrupted");
    EXPECT_EQ(m["reason"].get<std::string>().rfind("interrupted by a signal while rendering (", 0), 0u) << m["reason"];
    for (const auto& f : m["outputs"]["frames"]) EXPECT_TRUE(fs::exists(out + "/" + f.get<std::string>())) << f;
    EXPECT_LT(m["outputs"]["frames"].size(), readJson(out + "/trajectory.json")["states"].size());
    EXPECT_FALSE(fs::exists(out + "/video.mp4"));
    expectNoTemporaries(out);
    EXPECT_EQ(runCli({"report", QString::fromStdString(out)}).exitCode, 0);
}

TEST(Signals, SigkillLeavesARunningMetricsFileAndNoTemporaries) {
    const std::string out = freshDir("sigkill");
    bool progress = false;
    runCli({"run", QString::fromStdString(kSlow), "--out", QString::fromStdString(out)}, [&](QProcess& p) {
        progress = waitFor(p, "step ");
        ::kill(pid_t(p.processId()), SIGKILL);
    });
    ASSERT_TRUE(progress);
    const auto m = readJson(out + "/metrics.json");
    EXPECT_EQ(m["status"], "running");
    expectNoTemporaries(out);
    const CliResult rep = runCli({"report", QString::fromStdString(out)});
    EXPECT_EQ(rep.exitCode, 0) << rep.err;
    EXPECT_NE(readFile(out + "/report.html").find("data-status=\"running\""), std::string::npos);
}

TEST(PluginFolders, EveryEntryThatIsSkippedIsReportedWithItsReason) {
    const std::string dir = freshDir("plugin_entries");
    fs::create_directories(dir + "/a_directory.so");
    ASSERT_EQ(::mkfifo((dir + "/b_fifo.so").c_str(), 0644), 0);
    fs::create_symlink(dir + "/nowhere", dir + "/c_dangling.so");
    fs::create_symlink(dir + "/d_loop.so", dir + "/d_loop.so");
    std::ofstream(dir + "/e_unreadable.so") << "x";
    fs::permissions(dir + "/e_unreadable.so", fs::perms::none);
    fs::permissions(fs::path(dir).parent_path(), fs::perms::others_exec | fs::perms::others_read, fs::perm_options::add);
    fs::permissions(dir, fs::perms::others_exec | fs::perms::others_read, fs::perm_options::add);
    const QStringList args{"plugins", "--json", "--plugin-dir", QString::fromStdString(dir)};
    // As root every file is readable: run as nobody to see the permission refused.
    const bool root = ::geteuid() == 0 && fs::exists("/usr/bin/setpriv");
    const CliResult r = root ? runCliWith("/usr/bin/setpriv", QStringList{"--reuid=65534", "--regid=65534", "--clear-groups", kProtoplan} + args,
                                          {{"PROTOPLAN_CACHE_DIR", std::nullopt}, {"HOME", QString("/nonexistent")}})
                             : runCli(args);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    std::map<std::string, std::string> reasons;
    const auto listed = nlohmann::json::parse(r.out);
    for (const auto& e : listed["rejected"])
        reasons[fs::path(e["path"].get<std::string>()).filename().string()] = e["reason"].get<std::string>();
    EXPECT_EQ(reasons["a_directory.so"], "skipped: not a regular file (a directory)") << r.out;
    EXPECT_EQ(reasons["b_fifo.so"], "skipped: not a regular file (a FIFO)");
    EXPECT_EQ(reasons["c_dangling.so"], "skipped: a dangling symbolic link (its target does not exist)");
    EXPECT_EQ(reasons["d_loop.so"], "skipped: a loop of symbolic links");
    if (root || ::geteuid() != 0) EXPECT_EQ(reasons["e_unreadable.so"], "skipped: cannot be read: Permission denied");
}

}  // namespace
