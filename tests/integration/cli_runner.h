#pragma once

// Runs the `protoplan` executable as a user would, for the CLI contract tests.

#include <QProcess>
#include <QStringList>

#include <nlohmann/json.hpp>

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace protoplan::tests {

struct CliResult {
    int exitCode = -1;
    std::string out, err;
};

/// Runs protoplan with `args`; `whileRunning` (if set) is called once the process started.
CliResult runCli(const QStringList& args, const std::function<void(QProcess&)>& whileRunning = {},
                 int timeoutMs = 240000);

/// Environment changes for runCliWith(): set (value) or removed (nullopt).
using EnvChanges = std::vector<std::pair<QString, std::optional<QString>>>;
/// Runs `program` (protoplan, or a wrapper such as setpriv given protoplan as its first
/// argument) with `args` and the test's environment changed by `env`.
CliResult runCliWith(const QString& program, const QStringList& args, const EnvChanges& env,
                     const std::function<void(QProcess&)>& whileRunning = {}, int timeoutMs = 240000);
inline const QString kProtoplan = PROTOPLAN_EXECUTABLE;
/// Opens `page` (a file) in headless Chromium with `extra` switches (--dump-dom,
/// --screenshot=...), a fresh profile in freshDir(`profile`); at most 2 minutes.
CliResult runChromium(const QStringList& extra, const std::string& page, const std::string& profile = "chromium_profile");

/// A fresh, empty directory under the system temp directory.
std::string freshDir(const std::string& name);
std::string readFile(const std::string& path);
nlohmann::json readJson(const std::string& path);
/// File names in `dir`, sorted (hidden files included).
std::vector<std::string> listDir(const std::string& dir);

inline const std::string kSource = PROTOPLAN_SOURCE_DIR;
inline const std::string kPegStudy = kSource + "/scenes/peg_removal/study.json";

}  // namespace protoplan::tests
