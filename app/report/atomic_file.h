#pragma once

// Output files are written atomically: to a temporary file in the same directory, flushed
// to disk, then renamed over the target. An interrupted run leaves either the old file or
// the new one, never half of one.

#include <string>
#include <string_view>

namespace protoplan::app {

/// Writes `content` to `path` atomically; creates missing parent directories. Returns an
/// empty string on success, else what went wrong (naming the path).
std::string writeFileAtomically(const std::string& path, std::string_view content);

}  // namespace protoplan::app
