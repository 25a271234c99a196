#include "cli/options.h"

#include <cstdio>

namespace protoplan::app::cli {

Options::Options(std::string usage, std::vector<std::string> positional)
    : usage_(std::move(usage)), positional_(std::move(positional)) {
    parser_.setSingleDashWordOptionMode(QCommandLineParser::ParseAsLongOptions);
    parser_.addOption({"plugin-dir", "Also load plugins from DIR (repeatable).", "DIR"});
    parser_.addOption({{"h", "help"}, "Show this help."});
}

bool Options::parse(const QStringList& args) {
    if (!parser_.parse(args)) {
        std::fprintf(stderr, "protoplan: %s\nusage: protoplan %s\n", qPrintable(parser_.errorText()), usage_.c_str());
        return false;
    }
    if (parser_.isSet("help")) {
        helped_ = true;
        std::printf("usage: protoplan %s\n\n%s", usage_.c_str(),
                    qPrintable(parser_.helpText().section('\n', 2)));
        return false;
    }
    const QStringList pos = parser_.positionalArguments();
    // parse() skips the first element, which is the subcommand here.
    if (std::size_t(pos.size()) != positional_.size()) {
        std::fprintf(stderr, "protoplan: expected %zu argument(s) after the subcommand, got %d\nusage: protoplan %s\n",
                     positional_.size(), int(pos.size()), usage_.c_str());
        return false;
    }
    return true;
}

std::string Options::positional(std::size_t i) const {
    return parser_.positionalArguments().value(int(i)).toStdString();
}

std::vector<std::string> Options::pluginDirs() const {
    std::vector<std::string> out;
    for (const QString& d : parser_.values("plugin-dir")) out.push_back(d.toStdString());
    return out;
}

}  // namespace protoplan::app::cli
