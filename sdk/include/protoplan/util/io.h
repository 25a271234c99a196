#pragma once

/// @file
/// File helpers for plugins and the host: atomic writes (the content goes to an unnamed or
/// temporary file in the same directory, flushed, then renamed: readers see the old file or the
/// new one, never half of one), confined writes below a root folder, and the cache of
/// expensive derived data (distance fields, roadmaps), keyed by content hashes and checked
/// before use (docs/security.md).

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace protoplan::sdk {

/// Writes `content` to `path` atomically; creates missing parent directories. Returns an
/// empty string on success, else what went wrong (naming the path). Thread-safe. The content
/// goes to an unnamed file in the target's directory (O_TMPFILE; where the file system has none,
/// a ".<name>.tmp-XXXXXX" file created with O_EXCL, which never follows a link), flushed to disk
/// (fsync), given a name and renamed over `path`: an existing file is replaced, a symbolic link
/// at `path` is replaced by the file (its target is never written). A process killed meanwhile
/// leaves no temporary behind (unless the fallback was used). The new file's mode is 0644.
/// Never throws.
std::string writeFileAtomically(const std::string& path, std::string_view content);

/// Like writeFileAtomically(), confined to `root` (SDK 3.1): `relative` is a path of plain
/// names below it (no "..", ".", empty or absolute parts; anything else is refused), its
/// folders are created (0755) and must be real folders — a symbolic link on the way, or at the
/// file's own name, is never followed (it is replaced by the file), so nothing is written
/// outside `root`. `root` itself is used as given (the user chose it). Returns "" or why.
std::string writeFileInside(const std::string& root, const std::string& relative, std::string_view content);

/// Reads a whole regular file, as bytes; nothing if it cannot be opened or read, is not a
/// regular file (a directory, a FIFO: never blocks) or is larger than 1 GiB. Thread-safe.
std::optional<std::string> readFile(const std::string& path);

/// The cache directory: $PROTOPLAN_CACHE_DIR, else $XDG_CACHE_HOME/protoplan (an absolute
/// XDG_CACHE_HOME), else ~/.cache/protoplan with the home folder from $HOME or, when that is
/// unset, the user database; empty (no cache) when none of these is known, or when caching is
/// off (setCacheEnabled(false), PROTOPLAN_NO_CACHE=1). Never a shared folder such as the
/// system's temporary directory. The directory may not exist yet. Read at every call.
std::string cacheDirectory();

/// Turns the cache off (or on again) for this process (`protoplan run --no-cache`); SDK 3.1.
void setCacheEnabled(bool enabled);

/// Largest total size of the cache in bytes: $PROTOPLAN_CACHE_MAX_MB megabytes, default 512 MB.
/// SDK 3.1.
std::uint64_t cacheSizeLimit();

/// A cache entry's payload, if present and intact (SDK 3.1): the file
/// `<cacheDirectory()>/<kind>/<key>` holds a header naming `key` and the payload's size and
/// SHA-256, all of which must match. `kind` is a plain name ("roadmaps"), `key` a SHA-256 of
/// every input the payload depends on (64 hex digits). The cache folder must be the user's own
/// (owned by this user, not writable by group or others, not a symbolic link) or nothing is
/// read. A hit refreshes the entry's time for the LRU eviction. The caller still checks that
/// the payload makes sense for its inputs (a cache is a hint, never trusted data). Thread-safe.
std::optional<std::string> cacheRead(std::string_view kind, std::string_view key);

/// Stores a payload under `kind`/`key` (as cacheRead() reads it): the folders are created
/// 0700, the file 0600; then least recently used entries are removed until the cache fits
/// cacheSizeLimit() (an entry larger than the limit is not stored). Returns "" or why it was
/// not stored (which costs only time). Thread-safe.
std::string cacheWrite(std::string_view kind, std::string_view key, std::string_view payload);

}  // namespace protoplan::sdk
