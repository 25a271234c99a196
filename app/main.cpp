// protoplan: the headless host. See docs/cli.md.
#include "cli/cli.h"
#include "cli/signals.h"

#include <QCoreApplication>

#include <cstdio>
#include <cstring>
#include <exception>
#include <new>

int main(int argc, char** argv) {
    // First of all, so that a signal in the first moments is handled like any other.
    protoplan::app::cli::installSignalHandlers();
    // The commands that stop cleanly do so from their first moment (a Ctrl-C while Qt starts).
    if (argc > 1 && (std::strcmp(argv[1], "run") == 0 || std::strcmp(argv[1], "render") == 0)) protoplan::app::cli::setGraceful();
    try {
        QCoreApplication app(argc, argv);
        QCoreApplication::setApplicationName("protoplan");
        return protoplan::app::cli::run(QCoreApplication::arguments());
    } catch (const std::bad_alloc&) {
        std::fprintf(stderr, "protoplan: out of memory\n");
        return protoplan::app::cli::kExitInternal;
    } catch (const std::exception& e) {
        // Bad input never reaches here (it is a located diagnostic, exit 2): this is a bug.
        std::fprintf(stderr, "protoplan: internal error: %s\n", e.what());
        return protoplan::app::cli::kExitInternal;
    }
}
