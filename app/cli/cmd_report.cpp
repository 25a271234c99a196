#include "cli/cli.h"
#include "cli/options.h"

#include "report/html_report.h"

#include <cstdio>

namespace protoplan::app::cli {

// protoplan report RUN_DIR: rebuilds RUN_DIR/report.html from the run's files.
int cmdReport(const QStringList& args) {
    Options o("report RUN_DIR", {"RUN_DIR"});
    if (!o.parse(args)) return o.helped() ? kExitOk : kExitBadInput;
    const std::string dir = o.positional(0);
    if (const std::string e = writeReport(dir); !e.empty()) {
        std::fprintf(stderr, "protoplan report: %s\n", e.c_str());
        return kExitBadInput;
    }
    std::printf("%s/report.html\n", dir.c_str());
    return kExitOk;
}

}  // namespace protoplan::app::cli
