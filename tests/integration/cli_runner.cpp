#include "cli_runner.h"

#include <QCoreApplication>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

namespace protoplan::tests {

CliResult runCli(const QStringList& args, const std::function<void(QProcess&)>& whileRunning, int timeoutMs) {
    return runCliWith(kProtoplan, args, {}, whileRunning, timeoutMs);
}

CliResult runCliWith(const QString& program, const QStringList& args, const EnvChanges& changes,
                     const std::function<void(QProcess&)>& whileRunning, int timeoutMs) {
    QProcess p;
    // A cache of this test process's own, so results never depend on an earlier run's.
    static const std::string cache = freshDir("cache");
    auto env = QProcessEnvironment::systemEnvironment();
    env.insert("PROTOPLAN_CACHE_DIR", QString::fromStdString(cache));
    for (const auto& [k, v] : changes) {
        if (v) env.insert(k, *v);
        else env.remove(k);
    }
    p.setProcessEnvironment(env);
    p.start(program, args);
    CliResult r;
    if (!p.waitForStarted(20000)) {
        r.err = "could not start " + program.toStdString();
        return r;
    }
    if (whileRunning) whileRunning(p);
    if (!p.waitForFinished(timeoutMs)) {
        p.kill();
        p.waitForFinished();
        r.err = "timed out";
        return r;
    }
    r.exitCode = p.exitStatus() == QProcess::NormalExit ? p.exitCode() : -1;
    r.out = p.readAllStandardOutput().toStdString();
    r.err += p.readAllStandardError().toStdString();
    return r;
}

std::string freshDir(const std::string& name) {
    namespace fs = std::filesystem;
    const fs::path d = fs::temp_directory_path() / ("protoplan_it_" + std::to_string(::getpid())) / name;
    fs::remove_all(d);
    fs::create_directories(d.parent_path());
    return d.string();
}

std::string readFile(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

nlohmann::json readJson(const std::string& path) { return nlohmann::json::parse(readFile(path)); }

std::vector<std::string> listDir(const std::string& dir) {
    std::vector<std::string> out;
    std::error_code ec;
    for (const auto& e : std::filesystem::directory_iterator(dir, ec)) out.push_back(e.path().filename().string());
    std::sort(out.begin(), out.end());
    return out;
}

CliResult runChromium(const QStringList& extra, const std::string& page, const std::string& profile) {
    QProcess p;
    const std::string dir = freshDir(profile);
    QStringList args{"--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                     "--disable-background-networking", "--disable-component-update", "--disable-sync",
                     "--user-data-dir=" + QString::fromStdString(dir)};
    args << extra << QString::fromStdString("file://" + page);
    p.start(PROTOPLAN_CHROMIUM, args);
    CliResult r;
    if (!p.waitForFinished(120000)) {
        p.kill();
        r.err = "chromium timed out";
        return r;
    }
    r.exitCode = p.exitCode();
    r.out = p.readAllStandardOutput().toStdString();
    r.err = p.readAllStandardError().toStdString();
    return r;
}

}  // namespace protoplan::tests
