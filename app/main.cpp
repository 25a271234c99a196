// protoplan: the headless host. See docs/cli.md.
#include "cli/cli.h"

#include <QCoreApplication>

#include <cstdio>
#include <exception>

int main(int argc, char** argv) {
    QCoreApplication app(argc, argv);
    QCoreApplication::setApplicationName("protoplan");
    try {
        return protoplan::app::cli::run(QCoreApplication::arguments());
    } catch (const std::exception& e) {
        std::fprintf(stderr, "protoplan: internal error: %s\n", e.what());
        return protoplan::app::cli::kExitInternal;
    }
}
