#include "sweep/axis_values.h"

#include "sweep/study_pointer.h"

#include "protoplan/params.h"
#include "protoplan/rng.h"

#include <cmath>
#include <map>

namespace protoplan::app::sweep {
namespace {

using sdk::param;
using sdk::ParamType;

bool grid(const nlohmann::json& g, Axis& a, sdk::Diagnostics& diag) {
    const std::string where = a.where + "/grid";
    const std::vector<sdk::ParamSpec> specs = {param("from", ParamType::Double, "first value"),
                                               param("to", ParamType::Double, "last value"),
                                               param("steps", ParamType::Int, "number of values, from and to included").atLeast(2)};
    const int before = diag.errorCount();
    const sdk::ParamValues v = sdk::resolveParams(specs, g, where, {}, nullptr, "grid", diag);
    if (diag.errorCount() > before) return false;
    const double from = v.getDouble("from"), to = v.getDouble("to");
    const std::int64_t n = v.getInt("steps");
    if (n > 100000) return diag.error(where + "/steps", "at most 100000 steps"), false;
    for (std::int64_t i = 0; i < n; ++i) {
        // The ends exactly as written; between them from + (to - from) i / (n - 1).
        const double x = i == n - 1 ? to : from + (to - from) * double(i) / double(n - 1);
        a.values.push_back(x);
        a.valueWhere.push_back(where);
    }
    return true;
}

bool random(const nlohmann::json& r, Axis& a, sdk::Diagnostics& diag) {
    const std::string where = a.where + "/random";
    const std::vector<sdk::ParamSpec> specs = {
        param("distribution", ParamType::Enum, "uniform in [low, high) or normal(mean, stddev)").oneOf({"uniform", "normal"}),
        param("count", ParamType::Int, "number of draws").range(1, 100000),
        param("seed", ParamType::Int, "seed of the draws (same seed, same values)").atLeast(0),
        param("low", ParamType::Double, "uniform: lower bound").optional(),
        param("high", ParamType::Double, "uniform: upper bound").optional(),
        param("mean", ParamType::Double, "normal: mean").optional(),
        param("stddev", ParamType::Double, "normal: standard deviation").atLeast(0).optional()};
    const int before = diag.errorCount();
    const sdk::ParamValues v = sdk::resolveParams(specs, r, where, {}, nullptr, "random draws", diag);
    if (diag.errorCount() > before) return false;
    const bool uniform = v.getString("distribution") == "uniform";
    const std::vector<std::string> needs = uniform ? std::vector<std::string>{"low", "high"} : std::vector<std::string>{"mean", "stddev"};
    const std::vector<std::string> others = uniform ? std::vector<std::string>{"mean", "stddev"} : std::vector<std::string>{"low", "high"};
    if (!v.has(needs[0]) || !v.has(needs[1]))
        diag.error(where, v.getString("distribution") + " draws need \"" + needs[0] + "\" and \"" + needs[1] + "\"");
    for (const auto& k : others)
        if (v.has(k)) diag.error(sdk::childPointer(where, k), "\"" + k + "\" is not a parameter of " + v.getString("distribution") +
                                                                " draws; they take " + sdk::joinNames(needs));
    if (diag.errorCount() > before) return false;
    if (uniform && !(v.getDouble("low") <= v.getDouble("high")))
        return diag.error(where + "/high", "must be at least \"low\""), false;
    sdk::Rng rng(v.get("seed").get<std::uint64_t>());
    for (std::int64_t i = 0; i < v.getInt("count"); ++i) {
        const double x = uniform ? rng.uniform(v.getDouble("low"), v.getDouble("high"))
                                 : v.getDouble("mean") + v.getDouble("stddev") * rng.normal();
        a.values.push_back(x);
        a.valueWhere.push_back(where);
    }
    return true;
}

bool numbers(const nlohmann::ordered_json& b) {
    if (b.is_number()) return true;
    if (!b.is_array() || b.empty()) return false;
    for (const auto& e : b)
        if (!e.is_number()) return false;
    return true;
}

}  // namespace

bool axisValues(const nlohmann::json& j, Axis& a, sdk::Diagnostics& diag) {
    if (j.contains("grid")) return grid(j["grid"], a, diag);
    if (j.contains("random")) return random(j["random"], a, diag);
    const auto& list = j["values"];
    if (list.empty()) return diag.error(a.where + "/values", "the list of values is empty"), false;
    for (std::size_t i = 0; i < list.size(); ++i) {
        a.values.push_back(list[i]);
        a.valueWhere.push_back(sdk::childPointer(a.where + "/values", i));
    }
    return true;
}

std::string modeProblem(const nlohmann::ordered_json* base, const nlohmann::json& value, const std::string& pointer, AxisMode mode) {
    if (mode == AxisMode::Set) return {};  // the study's validator checks each variant's value
    const char* name = mode == AxisMode::Add ? "add" : "multiply";
    if (!base) return std::string("\"mode\": \"") + name + "\" needs a value to act on, but the study has no " + pointer;
    if (!numbers(*base))
        return std::string("\"mode\": \"") + name + "\" acts on numbers, but " + pointer + " in the study is " + kindOf(*base) + " (" +
               base->dump() + ")";
    if (value.is_number()) return {};
    if (value.is_array() && base->is_array() && value.size() == base->size()) {
        for (const auto& e : value)
            if (!e.is_number()) return "an array value must hold numbers only";
        return {};
    }
    return "this value is " + kindOf(value) + " (" + value.dump() + "); \"mode\": \"" + name + "\" takes a number" +
           (base->is_array() ? " or an array of " + std::to_string(base->size()) + " numbers" : "");
}

void integralValues(const nlohmann::ordered_json* base, std::vector<nlohmann::json>& values) {
    if (!base || !base->is_number_integer()) return;
    for (auto& v : values)
        if (v.is_number_float()) v = std::int64_t(v.get<double>());
}

void warnSharedStreams(const SweepFile& f, const nlohmann::json& axes, sdk::Diagnostics& diag) {
    std::map<std::string, std::size_t> seen;
    for (std::size_t i = 0; i < axes.size(); ++i) {
        if (!axes[i].contains("random")) continue;
        nlohmann::json r = axes[i]["random"];
        r.erase("count");
        const auto [it, fresh] = seen.emplace(r.dump(), i);
        if (!fresh)
            diag.warning(f.axes[i].where + "/random/seed", "axes " + std::to_string(it->second) + " and " + std::to_string(i) +
                                                               " draw the same values (same distribution and seed); give each its own "
                                                               "seed unless they are meant to move together");
    }
}

std::vector<std::vector<std::size_t>> axisGroups(const SweepFile& f) {
    std::vector<std::vector<std::size_t>> groups;
    std::map<std::string, std::size_t> named;
    for (std::size_t i = 0; i < f.axes.size(); ++i) {
        const std::string g = f.zip ? "\x01zip" : f.axes[i].group;
        if (g.empty()) {
            groups.push_back({i});
            continue;
        }
        const auto [it, fresh] = named.emplace(g, groups.size());
        if (fresh) groups.emplace_back();
        groups[it->second].push_back(i);
    }
    return groups;
}

std::size_t variantCount(const SweepFile& f) {
    std::size_t n = 1;
    for (const auto& g : axisGroups(f)) {
        n *= f.axes[g.front()].values.size();
        if (n > (std::size_t(1) << 40)) break;  // far past the limit: stop before it overflows
    }
    return n;
}

std::vector<std::vector<std::size_t>> combinations(const SweepFile& f) {
    const auto groups = axisGroups(f);
    const std::size_t n = variantCount(f);
    std::vector<std::vector<std::size_t>> out(n, std::vector<std::size_t>(f.axes.size(), 0));
    for (std::size_t v = 0; v < n; ++v) {
        std::size_t rest = v;
        for (std::size_t g = groups.size(); g-- > 0;) {
            const std::size_t len = f.axes[groups[g].front()].values.size();
            for (std::size_t axis : groups[g]) out[v][axis] = rest % len;
            rest /= len;
        }
    }
    return out;
}

}  // namespace protoplan::app::sweep
