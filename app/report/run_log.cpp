#include "report/run_log.h"

#include "protoplan/util/io.h"

namespace protoplan::app {

void RunLog::line(const std::string& t) {
    text_ += t;
    if (t.empty() || t.back() != '\n') text_ += '\n';
}

void RunLog::lines(const std::vector<std::string>& ts) {
    for (const auto& t : ts) line(t);
}

std::string RunLog::write(const std::string& path) const { return sdk::writeFileAtomically(path, text_); }

}  // namespace protoplan::app
