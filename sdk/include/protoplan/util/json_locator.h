#pragma once

/// @file
/// Maps JSON pointers of a parsed document back to line and column in its text, so that
/// diagnostics can say `study.json:14:9`. nlohmann-json keeps no source positions, so the
/// text is scanned once more here (after it has been parsed successfully). Used by the host
/// for study files and by plugins that read JSON resources of their own.

#include <map>
#include <string>
#include <string_view>

namespace protoplan::sdk {

/// A place in a text file.
struct SourcePos {
    int line = 0;    ///< 1-based, 0 = unknown
    int column = 0;  ///< 1-based, in bytes
};

/// Built once from the text; const methods are thread-safe.
class JsonLocator {
public:
    /// Scans `text` (JSON that has parsed successfully; on other text the positions are a best
    /// effort). Keeps a view of `text`, which must outlive the locator.
    explicit JsonLocator(std::string_view text);
    /// Position of the value at `pointer`; for an unknown pointer, that of its nearest
    /// ancestor that exists ({0, 0} when even the root is missing: an empty text). Keys are
    /// taken as written, escapes not decoded: a pointer through a key written with escapes
    /// finds the nearest ancestor.
    SourcePos value(const std::string& pointer) const;
    /// Position of the key naming the value at `pointer` (falls back to value()).
    SourcePos key(const std::string& pointer) const;

    /// Line and column (1-based, column in bytes) of a byte offset; an offset past the end
    /// gives the end.
    static SourcePos position(std::string_view text, std::size_t offset);

private:
    void scanValue(const std::string& pointer);
    void scanString();
    void skipSpace();
    SourcePos here() const { return position(text_, i_); }

    std::string_view text_;
    std::size_t i_ = 0;
    std::map<std::string, std::size_t> values_, keys_;
};

}  // namespace protoplan::sdk
