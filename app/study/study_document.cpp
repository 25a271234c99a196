#include "study/study_document.h"

#include "protoplan/util/hash.h"

#include <filesystem>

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
    std::string why;
    auto text = sdk::readRegularFile(path, kStudyMaxBytes, why);
    if (!text) {
        if (why == "does not exist") return fail(0, 0, "study file does not exist");
        if (why.rfind("is a directory", 0) == 0) return fail(0, 0, "is a directory; a study is a JSON file (scenes/<name>/study.json)");
        return fail(0, 0, "study file " + why + (why.rfind("is ", 0) == 0 && why.find("bytes") != std::string::npos
                                                      ? " (a study is at most 16 MiB)"
                                                      : ""));
    }
    return parseStudyDocument(path, std::move(*text), diag);
}

std::optional<StudyDocument> parseStudyDocument(const std::string& path, std::string text, sdk::Diagnostics& diag) {
    auto fail = [&](int line, int col, std::string msg) {
        diag.add({sdk::Severity::Error, path, line, col, "", std::move(msg)});
        return std::nullopt;
    };
    StudyDocument doc;
    doc.path = path;
    doc.dir = std::filesystem::absolute(std::filesystem::path(path)).parent_path().string();
    doc.text = text;
    doc.sha256 = sdk::sha256Hex(doc.text);
    if (doc.text.find_first_not_of(" \t\r\n") == std::string::npos)
        return fail(1, 1, "the study file is empty; a study is a JSON object such as "
                          "{\"protoplan\": 1, \"name\": ..., \"scene\": ..., \"components\": ...}");
    sdk::JsonLimits limits;
    limits.maxBytes = kStudyMaxBytes;
    limits.maxDepth = kStudyMaxDepth;
    limits.what = "a study";
    auto source = std::make_unique<sdk::JsonText>(std::move(text), limits);
    if (!source->ok()) {
        for (const auto& p : source->problems())
            diag.add({sdk::Severity::Error, path, p.pos.line, p.pos.column, p.pointer, p.message});
        return std::nullopt;
    }
    doc.json = std::move(source->json());
    if (!doc.json.is_object())
        return fail(1, 1, std::string("a study must be a JSON object, got ") + doc.json.type_name());
    doc.locator = std::move(source);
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
