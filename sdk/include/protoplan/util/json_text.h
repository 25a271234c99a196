#pragma once

/// @file
/// A JSON text read under limits, parsed, and mapped back to line:column (SDK 3.1). Untrusted
/// JSON — a study, a trajectory, metrics, a shape file — is checked here before any other code
/// sees it: its size, how deeply arrays and objects nest, numbers that do not fit a double
/// (`1e999`) and keys that appear twice in one object (which nlohmann-json would resolve
/// silently, the last one winning) are problems with a place, like a syntax error. The scan
/// that finds them keeps one small node per value, so the cost of the check and of every
/// position lookup afterwards is linear in the text and the depth of the pointer, never in the
/// number of diagnostics. Supersedes JsonLocator (json_locator.h), which is kept for plugins
/// built against SDK 3.0.

#include "protoplan/util/json_locator.h"

#include <nlohmann/json.hpp>

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace protoplan::sdk {

/// What a reader accepts. The defaults suit a study file.
struct JsonLimits {
    /// Largest text in bytes (16 MiB).
    std::size_t maxBytes = std::size_t(16) << 20;
    /// Deepest nesting of arrays and objects (the root object is level 1).
    int maxDepth = 64;
    /// The kind of document, for messages: "a study".
    std::string what = "a JSON document";
    /// Keep the map from pointers to line:column (value(), key()); off for large data files
    /// (trajectories), whose problems are reported by pointer: then value() and key() know
    /// return {0, 0}.
    bool positions = true;
};

/// One problem found in a JSON text: where (byte offset, line:column, the JSON pointer of the
/// value or key when known) and what.
struct JsonProblem {
    std::size_t offset = 0;  ///< byte offset in the text
    SourcePos pos;           ///< line:column of `offset`
    std::string pointer;     ///< JSON pointer of the value concerned; empty when not known
    std::string message;     ///< what was wrong and what is accepted
};

/// A checked, parsed JSON text. Thread-safe for const use; movable, not copyable.
class JsonText {
public:
    /// Checks and parses `text` under `limits`. Problems, in the order they are found: a text
    /// over the size limit (nothing else is looked at); nesting beyond the depth limit (the
    /// text is not parsed); a syntax error or a number beyond a double (as the parser stops
    /// there, only that one); otherwise every duplicated key.
    explicit JsonText(std::string text, const JsonLimits& limits = {});
    ~JsonText();
    /// Moves the text, the document and the position map.
    JsonText(JsonText&&) noexcept;
    /// Moves the text, the document and the position map.
    JsonText& operator=(JsonText&&) noexcept;

    /// True when there was no problem: json() is the document.
    bool ok() const;
    /// Every problem found (empty when ok()).
    const std::vector<JsonProblem>& problems() const;
    /// The parsed document (null unless ok()).
    const nlohmann::json& json() const;
    /// The parsed document, for a caller that moves it out.
    nlohmann::json& json();
    /// The text as given.
    const std::string& text() const;

    /// Position of the value at `pointer` (RFC 6901); for a pointer that names nothing, that of
    /// its nearest ancestor that exists ({0, 0} for an empty text). Keys are matched as
    /// written: a key written with escapes is found at its parent.
    SourcePos value(std::string_view pointer) const;
    /// Position of the key naming the value at `pointer` (falls back to value()).
    SourcePos key(std::string_view pointer) const;
    /// Line and column of a byte offset (an offset past the end gives the end); O(log lines).
    SourcePos position(std::size_t offset) const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

/// Reads a whole regular file of at most `maxBytes` bytes. On failure returns nothing and sets
/// `error` to why, without the path: "does not exist", "is a directory, not a file", "is not a
/// regular file (a FIFO)", "cannot be read: Permission denied", "is N bytes, more than the
/// limit of M bytes". Never blocks on a FIFO or a device. Thread-safe.
std::optional<std::string> readRegularFile(const std::string& path, std::size_t maxBytes, std::string& error);

}  // namespace protoplan::sdk
