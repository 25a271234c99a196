#pragma once

// The `protoplan` command line (docs/cli.md): subcommands and their exit codes.
//   0  success (run: every robot reached its goal; validate/verify: valid)
//   1  internal error
//   2  bad input (command line, study file, meshes, trajectory)
//   3  run: planning ran but failed (reason in metrics.json); verify: violations found

#include "protoplan/diagnostics.h"

#include <QStringList>

#include <string>
#include <vector>

namespace protoplan::app::cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitInternal = 1;
inline constexpr int kExitBadInput = 2;
inline constexpr int kExitFailed = 3;

/// Entry point after QCoreApplication exists.
int run(const QStringList& args);

int cmdPlugins(const QStringList& args);
int cmdValidate(const QStringList& args);
int cmdRun(const QStringList& args);
int cmdVerify(const QStringList& args);
int cmdRender(const QStringList& args);
int cmdReport(const QStringList& args);
int cmdSweep(const QStringList& args);
int cmdCollect(const QStringList& args);
int cmdMargin(const QStringList& args);

int cmdInspect(const QStringList& args);

std::string versionLine();

/// The diagnostics as printed (stderr, run.log): every one up to kMaxShownDiagnostics, then one
/// line saying how many more there are, so that a study with 80,000 unknown keys gives a
/// readable answer at once.
inline constexpr std::size_t kMaxShownDiagnostics = 100;
std::string formatDiagnostics(const sdk::Diagnostics& diag);

}  // namespace protoplan::app::cli
