#pragma once

/// @file
/// Diagnostics: problems found in user input (study files, meshes, parameters), each with
/// the file and place it concerns. Bad input is reported through these, never by throwing or
/// by printing; the host prints them as `FILE:LINE:COL: error: MESSAGE`.
///
/// Who fills what: a plugin adds errors at JSON pointers (Diagnostics::error()); the host
/// places them in the study (a component's pointers, written within its own parameters, go
/// under the component's place in the study: docs/plugin_guide.md), sets the study file on
/// those without a file and looks up line and column from the pointer
/// (protoplan/util/json_locator.h). An importer that reads a file of its own (a URDF) sets
/// `file`, `line` and `column` itself.

#include <string>
#include <vector>

namespace protoplan::sdk {

/// How serious a diagnostic is. Only errors stop a study from running; notes and warnings
/// are printed and the study goes on.
enum class Severity { Note, Warning, Error };

/// One problem in user input. A plain value.
struct Diagnostic {
    Severity severity = Severity::Error;  ///< errors stop the study; see Severity
    /// File the problem is in (as the user named it); may be empty.
    std::string file;
    /// 1-based line and column (column in bytes); 0 when unknown. The host fills them in from
    /// `pointer` for diagnostics about the study file:
    int line = 0;
    int column = 0;
    /// RFC 6901 JSON pointer into the study file ("/components/collision"); may be empty.
    std::string pointer;
    /// What was wrong and, where there is a closed set, the valid choices.
    std::string message;

    /// "FILE:LINE:COL: error: POINTER: MESSAGE" ("warning" / "note" for the other severities),
    /// omitting the parts that are unknown (no file: no location at all; line 0: no line or
    /// column; column 0: no column; empty pointer: no pointer).
    std::string format() const;
};

/// An ordered collection of diagnostics, in the order they were added. Not thread-safe: one
/// per compilation or per component creation, filled from one thread.
class Diagnostics {
public:
    /// Adds an error at a JSON pointer (the file is filled in by whoever owns the file).
    void error(std::string pointer, std::string message);
    /// Adds a warning at a JSON pointer.
    void warning(std::string pointer, std::string message);
    /// Adds a fully formed diagnostic.
    void add(Diagnostic d);
    /// Appends all of `other`, prefixing each pointer with `pointerPrefix` (plain string
    /// concatenation: an empty pointer becomes the prefix itself).
    void append(const Diagnostics& other, const std::string& pointerPrefix = {});

    /// True when at least one diagnostic is an error.
    bool hasErrors() const;
    /// Number of errors (notes and warnings not counted). Callers compare it before and after a
    /// call to learn whether that call reported an error.
    int errorCount() const;
    /// True when there are no diagnostics at all (of any severity).
    bool empty() const { return items_.empty(); }
    /// Every diagnostic, in order.
    const std::vector<Diagnostic>& items() const { return items_; }
    /// Every diagnostic, in order, for the host to locate (file, line, column) in place.
    std::vector<Diagnostic>& items() { return items_; }

    /// Sets the file of every diagnostic that has none.
    void setFile(const std::string& file);
    /// All diagnostics formatted (Diagnostic::format()), each followed by a newline.
    std::string format() const;

private:
    std::vector<Diagnostic> items_;
};

/// Joins names as `a, b, c` (used for "valid choices" lists); "(none)" when empty.
std::string joinNames(const std::vector<std::string>& names);

}  // namespace protoplan::sdk
