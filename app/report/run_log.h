#pragma once

// run.log: what a run did, line by line, each line starting with the component that speaks
// ("study: ...", "engine: ..."). Kept in memory and written atomically with the other outputs,
// and also when the run stops early on bad input or an internal error.

#include <string>
#include <vector>

namespace protoplan::app {

class RunLog {
public:
    void line(const std::string& text);
    void lines(const std::vector<std::string>& texts);
    const std::string& text() const { return text_; }
    /// Writes the log to `path` atomically; returns an error text or empty.
    std::string write(const std::string& path) const;

private:
    std::string text_;
};

}  // namespace protoplan::app
