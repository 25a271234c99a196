#pragma once

/// @file
/// Diagnostics: problems found in user input (study files, meshes, parameters), each with
/// the file and place it concerns. Bad input is reported through these, never by throwing or
/// by printing; the host prints them as `FILE:LINE:COL: error: MESSAGE`.

#include <string>
#include <vector>

namespace protoplan::sdk {

/// How serious a diagnostic is. Only errors stop a study from running.
enum class Severity { Note, Warning, Error };

/// One problem in user input.
struct Diagnostic {
    Severity severity = Severity::Error;
    /// File the problem is in (as the user named it); may be empty.
    std::string file;
    /// 1-based line and column; 0 when unknown. The host fills them in from `pointer`.
    int line = 0;
    int column = 0;
    /// RFC 6901 JSON pointer into the study file ("/components/collision"); may be empty.
    std::string pointer;
    /// What was wrong and, where there is a closed set, the valid choices.
    std::string message;

    /// "FILE:LINE:COL: error: POINTER: MESSAGE", omitting the parts that are unknown.
    std::string format() const;
};

/// An ordered collection of diagnostics. Not thread-safe.
class Diagnostics {
public:
    /// Adds an error at a JSON pointer (the file is filled in by whoever owns the file).
    void error(std::string pointer, std::string message);
    /// Adds a warning at a JSON pointer.
    void warning(std::string pointer, std::string message);
    /// Adds a fully formed diagnostic.
    void add(Diagnostic d);
    /// Appends all of `other`, prefixing each pointer with `pointerPrefix`.
    void append(const Diagnostics& other, const std::string& pointerPrefix = {});

    bool hasErrors() const;
    int errorCount() const;
    bool empty() const { return items_.empty(); }
    const std::vector<Diagnostic>& items() const { return items_; }
    std::vector<Diagnostic>& items() { return items_; }

    /// Sets the file of every diagnostic that has none.
    void setFile(const std::string& file);
    /// All diagnostics formatted, one per line.
    std::string format() const;

private:
    std::vector<Diagnostic> items_;
};

/// Joins names as `a, b, c` (used for "valid choices" lists); "(none)" when empty.
std::string joinNames(const std::vector<std::string>& names);

}  // namespace protoplan::sdk
