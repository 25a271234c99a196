#pragma once

// A study file as text and parsed JSON, with the locator that turns JSON pointers into
// line:column. Reading never throws for bad input: problems become diagnostics.

#include "protoplan/diagnostics.h"
#include "protoplan/util/json_text.h"

#include <nlohmann/json.hpp>

#include <memory>
#include <optional>
#include <string>

namespace protoplan::app {

struct StudyDocument {
    std::string path;  ///< as given by the user
    std::string dir;   ///< absolute directory the study's relative paths are resolved against
    std::string text;
    std::string sha256;
    nlohmann::json json;
    std::unique_ptr<sdk::JsonText> locator;  ///< the checked text: line:column of every pointer

    /// Fills in file, line and column of every diagnostic from its JSON pointer.
    void locate(sdk::Diagnostics& diag, bool useKeyPositionsForUnknownKeys = true) const;
};

/// The limits a study file is read under (docs/study_format.md, "Limits").
inline constexpr std::size_t kStudyMaxBytes = std::size_t(16) << 20;
inline constexpr int kStudyMaxDepth = 32;

/// Reads and parses `path`. On failure returns nothing and adds a diagnostic with the file
/// and place (syntax errors at their line:column; a file over kStudyMaxBytes, nesting deeper
/// than kStudyMaxDepth, a number beyond a double, a key twice in one object).
std::optional<StudyDocument> readStudyDocument(const std::string& path, sdk::Diagnostics& diag);

/// The same for a text already read; `path` names it in diagnostics and its folder is where
/// the study's relative paths lead (the file need not exist: the fuzz target's entry).
std::optional<StudyDocument> parseStudyDocument(std::string text, const std::string& path, sdk::Diagnostics& diag);

/// For problems found after loading (a provider refusing the model, a robot starting in
/// collision): the study's file name and the line:column of each problem's pointer.
void locateInStudy(const std::string& path, sdk::Diagnostics& diag);

}  // namespace protoplan::app
