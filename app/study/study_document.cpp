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
    auto fail = [&](int line, int col, std::string msg) {
        diag.add({sdk::Severity::Error, path, line, col, "", std::move(msg)});
        return std::nullopt;
    };
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) return fail(0, 0, "study file does not exist");
    if (std::filesystem::is_directory(path, ec))
        return fail(0, 0, "is a directory; a study is a JSON file (scenes/<name>/study.json)");
    std::ifstream in(path, std::ios::binary);
    if (!in) return fail(0, 0, "cannot open the study file for reading");
    std::ostringstream ss;
    ss << in.rdbuf();
    StudyDocument doc;
    doc.path = path;
    doc.dir = std::filesystem::absolute(std::filesystem::path(path)).parent_path().string();
    doc.text = ss.str();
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
    return doc;
}

}  // namespace protoplan::app
