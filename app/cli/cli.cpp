#include "cli/cli.h"

#include "build_info.h"
#include "protoplan/abi.h"
#include "protoplan/version.h"

#include <algorithm>
#include <cstdio>

namespace protoplan::app::cli {

std::string versionLine() {
    return std::string("protoplan ") + PROTOPLAN_PROGRAM_VERSION_STRING + " (SDK " PROTOPLAN_SDK_VERSION_STRING
           ", ABI " PROTOPLAN_ABI_TAG ", git " + kGitRevision + ", " + kBuildType + ")";
}

std::string formatDiagnostics(const sdk::Diagnostics& diag) {
    std::string out;
    const auto& items = diag.items();
    const std::size_t shown = std::min(items.size(), kMaxShownDiagnostics);
    for (std::size_t i = 0; i < shown; ++i) out += items[i].format() + "\n";
    if (shown < items.size()) {
        std::size_t errors = 0;
        for (const auto& d : items) errors += d.severity == sdk::Severity::Error;
        out += "protoplan: " + std::to_string(items.size() - shown) + " more problem(s) not shown (" + std::to_string(errors) +
               " error(s) in all; the first " + std::to_string(shown) + " are above)\n";
    }
    return out;
}

namespace {

void usage(std::FILE* out) {
    std::fprintf(out,
                 "usage: protoplan <command> [options]\n\n"
                 "commands:\n"
                 "  run STUDY --out DIR [--quiet] [--seed N] [--max-steps N]\n"
                 "                         plan a study; write metrics, trajectory and log to DIR\n"
                 "  validate STUDY         check a study file; print every problem found\n"
                 "  verify STUDY TRAJECTORY\n"
                 "                         re-check a saved trajectory for collisions and limits\n"
                 "  render STUDY TRAJECTORY --out DIR [--view NAME] [--every N]\n"
                 "                         re-render a saved trajectory into frames and video\n"
                 "  report RUN_DIR         rebuild RUN_DIR/report.html from the run's files\n"
                 "  sweep SWEEP --out DIR [--backend local|slurm] [--jobs N] [--retries N] [--dry-run]\n"
                 "                         run every variant of a sweep file (locally or as a Slurm job array)\n"
                 "  collect DIR            summarise a sweep folder: summary.csv, summary.json, sweep.html\n"
                 "  margin STUDY --param POINTER --range LO HI [--tolerance T]\n"
                 "                         the largest (or smallest) value that still succeeds and verifies\n"

                 "  inspect MESH|STUDY [--json] [--scale S]\n"
                 "                         a mesh's units, bounds, defects, volume, thin parts and free space;\n"
                 "                         a study's bodies and start clearances\n"
                 "  plugins [--json]       list accepted providers and rejected libraries\n"
                 "  --version              print program and SDK versions\n\n"
                 "every command takes --plugin-dir DIR (repeatable) and --help.\n"
                 "exit codes: 0 ok, 1 internal error, 2 bad input, 3 planning failed / violations / runs without a result.\n");
}

}  // namespace

int run(const QStringList& args) {
    if (args.size() < 2) {
        usage(stderr);
        return kExitBadInput;
    }
    const QString cmd = args.at(1);
    const QStringList rest = args.mid(1);
    if (cmd == "--version" || cmd == "version") {
        std::printf("%s\n", versionLine().c_str());
        return kExitOk;
    }
    if (cmd == "--help" || cmd == "-h" || cmd == "help") {
        usage(stdout);
        return kExitOk;
    }
    if (cmd == "plugins") return cmdPlugins(rest);
    if (cmd == "validate") return cmdValidate(rest);
    if (cmd == "run") return cmdRun(rest);
    if (cmd == "verify") return cmdVerify(rest);
    if (cmd == "render") return cmdRender(rest);
    if (cmd == "report") return cmdReport(rest);
    if (cmd == "sweep") return cmdSweep(rest);
    if (cmd == "collect") return cmdCollect(rest);
    if (cmd == "margin") return cmdMargin(rest);
    if (cmd == "inspect") return cmdInspect(rest);
    std::fprintf(stderr,
                 "protoplan: unknown command \"%s\"; commands: run, validate, verify, render, report, sweep, collect, margin, inspect, plugins, "
                 "--version\n",
                 qPrintable(cmd));
    return kExitBadInput;
}

}  // namespace protoplan::app::cli
