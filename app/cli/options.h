#pragma once

// Command-line parsing shared by the subcommands (QCommandLineParser without its exit()
// behaviour: bad usage exits with 2, as every bad input does).

#include <QCommandLineParser>

#include <string>
#include <vector>

namespace protoplan::app::cli {

class Options {
public:
    /// `usage` is the line after "usage: protoplan"; `positional` names the required
    /// positional arguments in order.
    Options(std::string usage, std::vector<std::string> positional);
    void add(const QCommandLineOption& option) { parser_.addOption(option); }
    /// False (after printing why) when the arguments are wrong or --help was asked for
    /// (then `helped()` is true).
    bool parse(const QStringList& args);
    bool helped() const { return helped_; }
    bool isSet(const QString& name) const { return parser_.isSet(name); }
    QString value(const QString& name) const { return parser_.value(name); }
    /// Every value of a repeatable option, in order.
    QStringList values(const QString& name) const { return parser_.values(name); }
    std::string positional(std::size_t i) const;
    std::vector<std::string> pluginDirs() const;

private:
    QCommandLineParser parser_;
    std::string usage_;
    std::vector<std::string> positional_;
    bool helped_ = false;
};

}  // namespace protoplan::app::cli
