#include "sweep/variants.h"

#include "sweep/axis_values.h"

#include "engine/study_check.h"
#include "protoplan/util/hash.h"
#include "protoplan/util/io.h"

#include <filesystem>
#include <map>

namespace protoplan::app::sweep {
namespace {

namespace fs = std::filesystem;


bool related(const std::string& a, const std::string& b) {
    auto under = [](const std::string& x, const std::string& y) { return x.size() > y.size() && x.compare(0, y.size(), y) == 0 && x[y.size()] == '/'; };
    return a == b || under(a, b) || under(b, a);
}

// Where in the sweep (or the base study) a variant's problem at `pointer` comes from.
struct Origin {
    std::string file, where, prefix;  ///< prefix: what to say before the study's own message
};

Origin originOf(const SweepFile& f, const Variant& v, const std::string& pointer) {
    for (std::size_t a = 0; a < f.axes.size(); ++a)
        for (const auto& p : f.axes[a].pointers)
            if (!pointer.empty() && related(pointer, p)) {
                const std::size_t k = v.valueIndex[a];
                return {f.path, f.axes[a].valueWhere[k], f.axes[a].name + " = " + valueText(f.axes[a].values[k]) + ": "};
            }
    for (const auto& s : f.set)
        if (!pointer.empty() && related(pointer, s.pointer)) return {f.path, s.where, "set " + s.pointer + ": "};
    return {f.studyPath, pointer, ""};
}

}  // namespace

std::string derivedStudyText(nlohmann::ordered_json study, const std::string& baseStudyPath, const std::string& runDir,
                             const std::string& tag) {
    // Where the base study's relative paths resolve, as a path relative to the run folder.
    fs::path base = fs::absolute(fs::path(baseStudyPath)).parent_path();
    if (const auto it = study.find("base_dir"); it != study.end() && it->is_string()) base /= it->get<std::string>();
    const fs::path rel = base.lexically_normal().lexically_relative(fs::absolute(fs::path(runDir)).lexically_normal());
    if (study.contains("name") && study["name"].is_string()) study["name"] = study["name"].get<std::string>() + " [" + tag + "]";
    study["base_dir"] = rel.empty() ? base.lexically_normal().string() : rel.string();
    return study.dump(2) + "\n";
}

std::vector<Variant> buildVariants(const SweepFile& f, const std::string& outDir) {
    const auto combos = combinations(f);
    std::size_t width = 4;
    for (std::size_t n = combos.size(); n >= 10000; n /= 10) ++width;
    std::vector<Variant> out;
    out.reserve(combos.size());
    for (std::size_t i = 0; i < combos.size(); ++i) {
        Variant v;
        v.index = i;
        const std::string num = std::to_string(i);
        v.id = std::string(1, 'v').append(width - std::min(width, num.size()), '0').append(num);
        v.valueIndex = combos[i];
        v.dir = (fs::path(outDir) / v.id).string();
        v.studyPath = (fs::path(v.dir) / "study.json").string();
        nlohmann::ordered_json study = f.study;
        for (std::size_t a = 0; a < f.axes.size(); ++a)
            for (const auto& p : f.axes[a].pointers) applyValue(study, p, f.axes[a].values[combos[i][a]], f.axes[a].mode);
        v.studyText = derivedStudyText(std::move(study), f.studyPath, v.dir, f.name + ": " + v.id);
        v.studySha256 = sdk::sha256Hex(v.studyText);
        v.wantsReport = study.contains("outputs") && study["outputs"].is_object() && study["outputs"].value("report", false);
        out.push_back(std::move(v));
    }
    return out;
}

std::string describe(const SweepFile& f, const Variant& v) {
    std::string s;
    for (std::size_t a = 0; a < f.axes.size(); ++a)
        s += (a ? ", " : "") + f.axes[a].name + " = " + valueText(f.axes[a].values[v.valueIndex[a]]);
    return s;
}

bool validateVariants(const SweepFile& f, const std::vector<Variant>& variants, const PluginRegistry& registry, sdk::Diagnostics& diag) {
    // One entry per distinct problem, with the variants that have it.
    struct Found {
        sdk::Diagnostic d;
        std::vector<std::string> ids;
    };
    std::vector<Found> found;
    std::map<std::string, std::size_t> byKey;
    const sdk::JsonLocator studyLocator(f.studyText);
    bool ok = true;
    for (const Variant& v : variants) {
        const LoadedStudy s = checkStudyText(v.studyPath, v.studyText, registry);
        ok = ok && !s.diagnostics.hasErrors();
        for (sdk::Diagnostic d : s.diagnostics.items()) {
            if (d.file == v.studyPath || d.file.empty()) {
                const Origin o = originOf(f, v, d.pointer);
                const sdk::SourcePos pos = o.file == f.path ? f.locator->value(o.where) : studyLocator.value(o.where);
                d.message = o.prefix + (o.prefix.empty() || d.pointer.empty() ? "" : d.pointer + ": ") + d.message;
                if (!o.prefix.empty()) d.pointer = o.where;
                d.file = o.file;
                d.line = pos.line;
                d.column = pos.column;
            }
            const std::string key = d.format();
            const auto [it, fresh] = byKey.emplace(key, found.size());
            if (fresh) found.push_back({d, {}});
            found[it->second].ids.push_back(v.id);
        }
    }
    for (auto& e : found) {
        const std::size_t n = e.ids.size();
        std::string which = n == variants.size() && n > 1 ? "all " + std::to_string(n) + " variants" : n == 1 ? "variant " + e.ids[0] : "variants ";
        if (n > 1 && n < variants.size())
            for (std::size_t i = 0; i < n && i < 8; ++i) which += (i ? ", " : "") + e.ids[i] + (i == 7 && n > 8 ? ", ..." : "");
        e.d.message += " (" + which + ")";
        diag.add(e.d);
    }
    return ok;
}

std::string writeVariantStudies(const std::vector<Variant>& variants) {
    for (const Variant& v : variants) {
        // Unchanged files stay as they are (and keep their times).
        if (const auto old = sdk::readFile(v.studyPath); old && *old == v.studyText) continue;
        if (std::string e = sdk::writeFileAtomically(v.studyPath, v.studyText); !e.empty()) return e;
    }
    return {};
}

}  // namespace protoplan::app::sweep
