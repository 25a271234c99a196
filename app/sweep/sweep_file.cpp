#include "sweep/sweep_file.h"

#include "sweep/axis_values.h"
#include "sweep/study_pointer.h"

#include "protoplan/params.h"
#include "protoplan/util/hash.h"
#include "protoplan/util/io.h"
#include "protoplan/util/json_text.h"
#include "study/study_document.h"

#include <filesystem>
#include <map>

namespace protoplan::app::sweep {
namespace {

namespace fs = std::filesystem;
using sdk::param;
using sdk::ParamType;

constexpr std::size_t kMaxVariants = 100000;

bool parseText(SweepFile& f, sdk::Diagnostics& diag) {
    auto fail = [&](int line, int col, std::string msg) {
        diag.add({sdk::Severity::Error, f.path, line, col, "", std::move(msg)});
        return false;
    };
    std::string why;
    const auto text = sdk::readRegularFile(f.path, kStudyMaxBytes, why);
    if (!text) {
        if (why == "does not exist") return fail(0, 0, "sweep file does not exist");
        if (why.rfind("is a directory", 0) == 0) return fail(0, 0, "is a directory; a sweep is a JSON file (scenes/<name>/sweep_<what>.json)");
        return fail(0, 0, "sweep file " + why + (why.find("bytes") != std::string::npos ? " (a sweep file is at most 16 MiB)" : ""));
    }
    f.text = *text;
    f.sha256 = sdk::sha256Hex(f.text);
    // The same limits as a study: size, depth, numbers beyond a double, duplicate keys.
    sdk::JsonLimits limits;
    limits.maxBytes = kStudyMaxBytes;
    limits.maxDepth = kStudyMaxDepth;
    limits.what = "a sweep file";
    auto source = std::make_unique<sdk::JsonText>(f.text, limits);
    if (!source->ok()) {
        for (const auto& p : source->problems())
            diag.add({sdk::Severity::Error, f.path, p.pos.line, p.pos.column, p.pointer, p.message});
        return false;
    }
    const nlohmann::json& j = source->json();
    if (!j.is_object()) return fail(1, 1, std::string("a sweep must be a JSON object, got ") + j.type_name());
    f.locator = std::move(source);
    if (!j.contains("protoplan_sweep") && j.contains("scene"))
        return fail(1, 1, "this is a study, not a sweep file: a sweep names its study (\"study\": \"study.json\") and the axes to "
                          "vary (docs/sweeps.md)");
    return true;
}

// The root keys; the base study read and "set" applied.
bool readRoot(SweepFile& f, const nlohmann::json& j, sdk::Diagnostics& diag) {
    const std::vector<sdk::ParamSpec> specs = {
        param("protoplan_sweep", ParamType::Int, "sweep format version (1)"),
        param("name", ParamType::String, "what the sweep asks"),
        param("description", ParamType::String, "longer text for the report").withDefault(""),
        param("study", ParamType::String, "the base study, relative to the sweep file"),
        param("set", ParamType::Object, "JSON pointer -> value set in every variant").withDefault(nlohmann::json::object()),
        param("combine", ParamType::Enum, "how the axes combine").oneOf({"grid", "zip"}).withDefault("grid"),
        param("axes", ParamType::Array, "what varies")};
    const int before = diag.errorCount();
    const sdk::ParamValues v = sdk::resolveParams(specs, j, "", {}, nullptr, "sweep", diag);
    if (diag.errorCount() > before) return false;
    if (v.getInt("protoplan_sweep") != kSweepFormatVersion) {
        diag.error("/protoplan_sweep", "unsupported sweep format version " + j["protoplan_sweep"].dump() +
                                           "; this program reads version " + std::to_string(kSweepFormatVersion));
        return false;
    }
    f.name = v.getString("name");
    f.description = v.getString("description");
    f.zip = v.getString("combine") == "zip";
    const fs::path rel = v.getString("study");
    f.studyPath = rel.is_absolute() ? rel.string() : (fs::path(f.path).parent_path() / rel).lexically_normal().string();
    sdk::Diagnostics studyDiag;
    const auto doc = readStudyDocument(f.studyPath, studyDiag);
    if (!doc) {
        // A missing study is the sweep's error; a broken one is the study's, at its own place.
        if (!fs::exists(f.studyPath)) diag.error("/study", "the base study " + f.studyPath + " does not exist");
        else diag.append(studyDiag);
        return false;
    }
    f.studyText = doc->text;
    f.study = nlohmann::ordered_json::parse(doc->text);
    for (const auto& [key, value] : v.get("set").items()) {
        const std::string where = sdk::childPointer("/set", key);
        const PointerTarget t = resolvePointer(f.study, key);
        if (!t.problem.empty()) {
            diag.error(where, "\"" + key + "\" names nothing in " + f.studyPath + ": " + t.problem);
            continue;
        }
        applyValue(f.study, key, value, AxisMode::Set);
        f.set.push_back({key, value, where});
    }
    return diag.errorCount() == before;
}

// One axis: its keys, pointers, values, and whether each value may go where it points.
bool readAxis(SweepFile& f, const nlohmann::json& j, std::size_t index, sdk::Diagnostics& diag) {
    Axis a;
    a.where = sdk::childPointer("/axes", index);
    const std::vector<sdk::ParamSpec> specs = {
        param("name", ParamType::String, "column name in the summary").optional(),
        param("mode", ParamType::Enum, "how a value meets the study's").oneOf({"set", "add", "multiply"}).withDefault("set"),
        param("group", ParamType::String, "axes of one group are zipped together").optional(),
        param("values", ParamType::Array, "the values, as listed").optional(),
        param("grid", ParamType::Object, "{from, to, steps}: evenly spaced values").optional(),
        param("random", ParamType::Object, "{distribution, count, seed, ...}: random draws").optional()};
    const int before = diag.errorCount();
    const sdk::ParamValues v = sdk::resolveParams(specs, j, a.where, {"pointer"}, nullptr, "sweep axis", diag);
    if (diag.errorCount() > before) return false;
    const auto p = j.find("pointer");
    if (p == j.end()) return diag.error(a.where, "the axis has no \"pointer\": the JSON pointer of the study value it varies"), false;
    if (p->is_string()) a.pointers.push_back(p->get<std::string>());
    else if (p->is_array() && !p->empty())
        for (const auto& e : *p) {
            if (!e.is_string()) return diag.error(a.where + "/pointer", "a list of pointers must hold strings only"), false;
            a.pointers.push_back(e.get<std::string>());
        }
    else
        return diag.error(a.where + "/pointer", "must be a JSON pointer (\"/seed\") or a non-empty list of them"), false;
    a.name = v.has("name") ? v.getString("name") : a.pointers.front();
    a.group = v.has("group") ? v.getString("group") : "";
    const std::string mode = v.getString("mode");
    a.mode = mode == "add" ? AxisMode::Add : mode == "multiply" ? AxisMode::Multiply : AxisMode::Set;
    const int sources = int(v.has("values")) + int(v.has("grid")) + int(v.has("random"));
    if (sources != 1)
        return diag.error(a.where, sources == 0 ? "the axis has no values: give one of \"values\" (a list), \"grid\" {from, to, steps} or "
                                                  "\"random\" {distribution, count, seed, ...}"
                                                : "give only one of \"values\", \"grid\" and \"random\""),
               false;
    if (!axisValues(j, a, diag)) return false;
    for (const std::string& ptr : a.pointers) {
        const PointerTarget t = resolvePointer(f.study, ptr);
        if (!t.problem.empty()) {
            diag.error(a.where + "/pointer", "\"" + ptr + "\" names nothing in " + f.studyPath + ": " + t.problem);
            continue;
        }
        for (std::size_t k = 0; k < a.values.size(); ++k)
            if (const std::string why = modeProblem(t.base, a.values[k], ptr, a.mode); !why.empty()) {
                diag.error(a.valueWhere[k], why);
                break;
            }
        if (a.mode == AxisMode::Set) integralValues(t.base, a.values);
    }
    if (diag.errorCount() > before) return false;
    f.axes.push_back(std::move(a));
    return true;
}

// Zipped axes need as many values each; the variant count has a ceiling; no pointer twice.
bool checkCombination(SweepFile& f, sdk::Diagnostics& diag) {
    const int before = diag.errorCount();
    std::map<std::string, std::size_t> firstOfGroup;
    std::map<std::string, std::size_t> owner;
    for (std::size_t i = 0; i < f.axes.size(); ++i) {
        const Axis& a = f.axes[i];
        for (const std::string& p : a.pointers) {
            if (const auto it = owner.find(p); it != owner.end())
                diag.error(a.where + "/pointer", "\"" + p + "\" is varied by axis " + std::to_string(it->second) +
                                                     " too; an axis may share no pointer with another");
            owner.emplace(p, i);
        }
        const std::string g = f.zip ? "\x01zip" : a.group;
        if (g.empty()) continue;
        const auto [it, fresh] = firstOfGroup.emplace(g, i);
        const Axis& first = f.axes[it->second];
        if (!fresh && first.values.size() != a.values.size())
            diag.error(a.where, "has " + std::to_string(a.values.size()) + " values, but axis " + std::to_string(it->second) + " (\"" +
                                    first.name + "\"), zipped with it" + (f.zip ? " (\"combine\": \"zip\")" : " (group \"" + g + "\")") +
                                    ", has " + std::to_string(first.values.size()) + "; zipped axes need as many values each");
    }
    if (diag.errorCount() > before) return false;
    const std::size_t n = variantCount(f);
    if (n > kMaxVariants) {
        diag.error("/axes", "the axes make " + std::to_string(n) + " variants; a sweep is limited to " + std::to_string(kMaxVariants));
        return false;
    }
    return true;
}

}  // namespace

void SweepFile::locate(sdk::Diagnostic& d) const {
    if (d.file.empty()) d.file = path;
    if (d.line > 0 || !locator || d.file != path) return;
    const bool atKey = d.message.rfind("unknown key", 0) == 0;
    const sdk::SourcePos pos = atKey ? locator->key(d.pointer) : locator->value(d.pointer);
    d.line = pos.line;
    d.column = pos.column;
}

std::optional<SweepFile> readSweepFile(const std::string& path, sdk::Diagnostics& diag) {
    SweepFile f;
    f.path = path;
    sdk::Diagnostics local;
    bool ok = parseText(f, local);
    if (ok) {
        const nlohmann::json& j = f.locator->json();
        ok = readRoot(f, j, local);
        if (ok) {
            const auto& axes = j["axes"];
            if (axes.empty()) ok = (local.error("/axes", "a sweep needs at least one axis"), false);
            for (std::size_t i = 0; i < axes.size(); ++i) ok = readAxis(f, axes[i], i, local) && ok;
            ok = ok && checkCombination(f, local);
            if (ok) warnSharedStreams(f, j["axes"], local);
        }
    }
    for (auto& d : local.items()) f.locate(d);
    diag.append(local);
    if (!ok) return std::nullopt;
    return f;
}

std::string valueText(const nlohmann::json& v) {
    if (v.is_string()) return v.get<std::string>();
    return v.dump();
}

}  // namespace protoplan::app::sweep
