#include "cli/cli.h"
#include "cli/options.h"

#include "sweep/collect.h"

#include <cstdio>

namespace protoplan::app::cli {

// protoplan collect DIR: a sweep folder's summary.csv, summary.json and sweep.html.
int cmdCollect(const QStringList& args) {
    Options o("collect DIR", {"DIR"});
    if (!o.parse(args)) return o.helped() ? kExitOk : kExitBadInput;
    sweep::CollectResult c;
    if (const std::string e = sweep::collect(o.positional(0), c); !e.empty()) {
        std::fprintf(stderr, "protoplan collect: %s\n", e.c_str());
        return kExitBadInput;
    }
    std::printf("%zu variants: %zu succeeded, %zu ran without success, %zu without a result\n%s\n%s\n%s\n", c.variants, c.succeeded,
                c.complete - c.succeeded, c.variants - c.complete, c.csv.c_str(), c.json.c_str(), c.html.c_str());
    return kExitOk;
}

}  // namespace protoplan::app::cli
