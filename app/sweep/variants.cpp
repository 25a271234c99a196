#include "sweep/variants.h"

#include "sweep/axis_values.h"

#include "engine/study_check.h"
#include "protoplan/util/hash.h"
#include "protoplan/util/io.h"

#include <filesystem>
#include <atomic>
#include <map>
#include <optional>
#include <set>
#include <thread>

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

namespace {

// "variant v0003", "variants v0002, v0003", "all 16 variants".
std::string which(const std::vector<Variant>& variants, const std::vector<std::size_t>& vs) {
    if (vs.size() == 1) return "variant " + variants[vs[0]].id;
    if (vs.size() == variants.size()) return "all " + std::to_string(vs.size()) + " variants";
    std::string s = "variants ";
    for (std::size_t i = 0; i < vs.size() && i < 8; ++i) s += (i ? ", " : "") + variants[vs[i]].id;
    return s + (vs.size() > 8 ? ", ..." : "");
}

// The axis whose values alone tell the variants with a problem from those without it.
std::optional<std::size_t> explainingAxis(const SweepFile& f, const std::vector<Variant>& variants, const std::vector<std::size_t>& vs) {
    for (std::size_t a = 0; a < f.axes.size(); ++a) {
        std::set<std::size_t> values;
        for (std::size_t v : vs) values.insert(variants[v].valueIndex[a]);
        std::size_t n = 0;
        for (const auto& v : variants) n += values.count(v.valueIndex[a]);
        if (n == vs.size()) return a;
    }
    return std::nullopt;
}

}  // namespace

bool validateVariants(const SweepFile& f, const std::vector<Variant>& variants, const PluginRegistry& registry, sdk::Diagnostics& diag) {
    // The checks are independent (providers' const methods are thread-safe, every check has
    // its own compilation and components): one worker per core.
    std::vector<sdk::Diagnostics> each(variants.size());
    std::atomic<std::size_t> next{0};
    auto work = [&] {
        for (std::size_t i; (i = next++) < variants.size();)
            each[i] = checkStudyText(variants[i].studyPath, variants[i].studyText, registry).diagnostics;
    };
    std::vector<std::thread> workers;
    const std::size_t n = std::min<std::size_t>(variants.size(), std::max(1u, std::thread::hardware_concurrency()));
    for (std::size_t w = 1; w < n; ++w) workers.emplace_back(work);
    work();
    for (auto& t : workers) t.join();

    // Each distinct problem once, with the variants that have it. A problem at an axis's (or a
    // "set" entry's) pointer is placed at that value in the sweep file; one elsewhere that only
    // some variants have is placed at the values of the axis that sets them apart; the rest
    // (every variant has it) at its place in the base study.
    struct Found {
        sdk::Diagnostic d;
        std::vector<std::size_t> vs;
        bool placed = false;
    };
    std::vector<Found> found;
    std::map<std::string, std::size_t> byKey;
    bool ok = true;
    for (std::size_t i = 0; i < variants.size(); ++i) {
        ok = ok && !each[i].hasErrors();
        for (sdk::Diagnostic d : each[i].items()) {
            bool placed = d.file != variants[i].studyPath && !d.file.empty();  // a mesh's or URDF's own file
            if (!placed) {
                const Origin o = originOf(f, variants[i], d.pointer);
                if (o.file == f.path) {
                    const sdk::SourcePos pos = f.locator->value(o.where);
                    d = {d.severity, f.path, pos.line, pos.column, o.where, o.prefix + (d.pointer.empty() ? "" : d.pointer + ": ") + d.message};
                    placed = true;
                }
            }
            const std::string key = placed ? d.format() : std::to_string(int(d.severity)) + d.pointer + "\n" + d.message;
            const auto [it, fresh] = byKey.emplace(key, found.size());
            if (fresh) found.push_back({d, {}, placed});
            found[it->second].vs.push_back(i);
        }
    }
    const sdk::JsonLocator studyLocator(f.studyText);
    for (auto& e : found) {
        if (e.placed) {
            e.d.message += " (" + which(variants, e.vs) + ")";
            diag.add(e.d);
            continue;
        }
        const auto axis = e.vs.size() < variants.size() ? explainingAxis(f, variants, e.vs) : std::nullopt;
        if (!axis) {
            const sdk::SourcePos pos = studyLocator.value(e.d.pointer);
            sdk::Diagnostic d = e.d;
            d.file = f.studyPath;
            d.line = pos.line;
            d.column = pos.column;
            d.message += " (" + which(variants, e.vs) + (e.vs.size() < variants.size() ? ": " + describe(f, variants[e.vs[0]]) + ", ..." : "") + ")";
            diag.add(d);
            continue;
        }
        const Axis& a = f.axes[*axis];
        std::map<std::size_t, std::vector<std::size_t>> byValue;
        for (std::size_t v : e.vs) byValue[variants[v].valueIndex[*axis]].push_back(v);
        for (const auto& [k, vs] : byValue) {
            const sdk::SourcePos pos = f.locator->value(a.valueWhere[k]);
            diag.add({e.d.severity, f.path, pos.line, pos.column, a.valueWhere[k],
                      a.name + " = " + valueText(a.values[k]) + ": " + (e.d.pointer.empty() ? "" : e.d.pointer + ": ") + e.d.message + " (" +
                          which(variants, vs) + ")"});
        }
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
