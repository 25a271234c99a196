#pragma once

/// @file
/// File helpers for plugins and the host: atomic writes (temporary file in the same
/// directory, flushed, renamed: readers see the old file or the new one, never half of one)
/// and the cache directory for expensive derived data (distance fields, roadmaps), keyed by
/// content hashes.

#include <optional>
#include <string>
#include <string_view>

namespace protoplan::sdk {

/// Writes `content` to `path` atomically; creates missing parent directories. Returns an
/// empty string on success, else what went wrong (naming the path). Thread-safe.
std::string writeFileAtomically(const std::string& path, std::string_view content);

/// Reads a whole file; nothing if it cannot be read.
std::optional<std::string> readFile(const std::string& path);

/// The cache directory: $PROTOPLAN_CACHE_DIR, else $XDG_CACHE_HOME/protoplan, else
/// $HOME/.cache/protoplan, else a protoplan folder in the system temporary directory. The
/// directory may not exist yet; writeFileAtomically() creates it.
std::string cacheDirectory();

}  // namespace protoplan::sdk
