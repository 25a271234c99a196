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
/// empty string on success, else what went wrong (naming the path). Thread-safe. The temporary
/// file is ".<name>.tmp-XXXXXX" beside `path`, flushed to disk (fsync) and renamed over it, so
/// an existing file is replaced; the new file's mode is 0644. Never throws.
std::string writeFileAtomically(const std::string& path, std::string_view content);

/// Reads a whole file, as bytes; nothing if it cannot be opened or read (a directory, say).
/// Thread-safe.
std::optional<std::string> readFile(const std::string& path);

/// The cache directory: $PROTOPLAN_CACHE_DIR, else $XDG_CACHE_HOME/protoplan, else
/// $HOME/.cache/protoplan, else a protoplan-cache folder in the system temporary directory
/// (empty variables count as unset). The directory may not exist yet; writeFileAtomically()
/// creates it. Read from the environment at every call.
std::string cacheDirectory();

}  // namespace protoplan::sdk
