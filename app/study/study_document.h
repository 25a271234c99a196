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
    std::string dir;   ///< absolute directory the study's relative paths are resolved against (base_dir)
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

/// The same for a study's text already in memory (a sweep's variants before they are written);
/// `path` is where the text is (or will be): relative paths resolve against its directory, or
/// against the study's `base_dir`.
std::optional<StudyDocument> parseStudyDocument(const std::string& path, std::string text, sdk::Diagnostics& diag);

/// For problems found after loading (a provider refusing the model, a robot starting in
/// collision): the study's file name and the line:column of each problem's pointer.
void locateInStudy(const std::string& path, sdk::Diagnostics& diag);

}  // namespace protoplan::app
