#pragma once

// Names that become files or folders in a run folder (a view's frames/<name>/, every output's
// own name): plain names only, so that no study can make the host write outside the folder or
// over one of its other outputs (docs/security.md).

#include <string_view>

namespace protoplan::app {

/// 1 to 64 characters from [A-Za-z0-9_.-], not starting with '.' (so never "." or "..", and
/// never a hidden or temporary file's name).
inline bool isPlainOutputName(std::string_view n) {
    if (n.empty() || n.size() > 64 || n.front() == '.') return false;
    for (const char c : n)
        if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-' || c == '.'))
            return false;
    return true;
}

}  // namespace protoplan::app
