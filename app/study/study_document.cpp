#include "study/study_document.h"

#include "protoplan/util/hash.h"

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

namespace protoplan::app {

void StudyDocument::locate(sdk::Diagnostics& diag, bool useKeyPositions) const {
    for (auto& d : diag.items()) {
        if (d.file.empty()) d.file = path;
        if (d.line > 0 || !locator) continue;
        // Unknown keys are reported at the key, everything else at its value.
        const bool atKey = useKeyPositions && d.message.rfind("unknown key", 0) == 0;
        const sdk::SourcePos pos = atKey ? locator->key(d.pointer) : locator->value(d.pointer);
        d.line = pos.line;
        d.column = pos.column;
    }
}

void locateInStudy(const std::string& path, sdk::Diagnostics& diag) {
    sdk::Diagnostics ignored;
    if (const auto doc = readStudyDocument(path, ignored)) doc->locate(diag, false);
    for (auto& d : diag.items()) d.file = path;
}

std::optional<StudyDocument> readStudyDocument(const std::string& path, sdk::Diagnostics& diag) {
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) {
        diag.add({sdk::Severity::Error, path, 0, 0, "", "study file does not exist"});
        return std::nullopt;
    }
    if (std::filesystem::is_directory(path, ec)) {
        diag.add({sdk::Severity::Error, path, 0, 0, "", "is a directory; a study is a JSON file (scenes/<name>/study.json)"});
        return std::nullopt;
    }
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        diag.add({sdk::Severity::Error, path, 0, 0, "", "cannot open the study file for reading"});
        return std::nullopt;
    }
    std::ostringstream ss;
    ss << in.rdbuf();
    return parseStudyDocument(path, ss.str(), diag);
}

std::optional<StudyDocument> parseStudyDocument(const std::string& path, std::string text, sdk::Diagnostics& diag) {
    auto fail = [&](int line, int col, std::string msg) {
        diag.add({sdk::Severity::Error, path, line, col, "", std::move(msg)});
        return std::nullopt;
    };
    StudyDocument doc;
    doc.path = path;
    doc.dir = std::filesystem::absolute(std::filesystem::path(path)).parent_path().string();
    doc.text = std::move(text);
    doc.sha256 = sdk::sha256Hex(doc.text);
    if (doc.text.find_first_not_of(" \t\r\n") == std::string::npos)
        return fail(1, 1, "the study file is empty; a study is a JSON object such as "
                          "{\"protoplan\": 1, \"name\": ..., \"scene\": ..., \"components\": ...}");
    try {
        doc.json = nlohmann::json::parse(doc.text);
    } catch (const nlohmann::json::parse_error& e) {
        const sdk::SourcePos pos = sdk::JsonLocator::position(doc.text, e.byte > 0 ? e.byte - 1 : 0);
        // nlohmann's message carries its own prefix and position; keep only the reason.
        std::string what = e.what();
        const std::regex prefix(R"(^\[json\.exception\.[a-z_]+\.\d+\] (parse error( at line \d+, column \d+)?: )?)");
        what = std::regex_replace(what, prefix, "");
        return fail(pos.line, pos.column, "not valid JSON: " + what);
    }
    if (!doc.json.is_object())
        return fail(1, 1, std::string("a study must be a JSON object, got ") + doc.json.type_name());
    doc.locator = std::make_unique<sdk::JsonLocator>(doc.text);
    // base_dir: where relative paths resolve (written into the variant studies of a sweep);
    // its type is checked with the other root keys.
    if (const auto it = doc.json.find("base_dir"); it != doc.json.end() && it->is_string()) {
        // Lexically: the study may not be written yet (a sweep checks its variants first).
        const std::filesystem::path base = (std::filesystem::path(doc.dir) / it->get<std::string>()).lexically_normal();
        std::error_code ec;
        if (!std::filesystem::is_directory(base, ec)) {
            const sdk::SourcePos pos = doc.locator->value("/base_dir");
            diag.add({sdk::Severity::Error, path, pos.line, pos.column, "/base_dir",
                      "\"" + it->get<std::string>() + "\" is not a directory (from the study file's folder: " + base.string() + ")"});
            return std::nullopt;
        }
        doc.dir = base.string();
        if (doc.dir.size() > 1 && doc.dir.back() == '/') doc.dir.pop_back();
    }
    return doc;
}

}  // namespace protoplan::app
