#include "sweep/collect.h"

#include "sweep/manifest.h"
#include "sweep/run_folder.h"
#include "sweep/sweep_file.h"
#include "sweep/sweep_page.h"

#include "protoplan/util/io.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>

namespace protoplan::app::sweep {
namespace {

namespace fs = std::filesystem;

constexpr std::size_t kMaxDistinct = 12;  // more numeric values than this are binned

nlohmann::json row(const fs::path& dir, const nlohmann::json& v, const nlohmann::json& axes) {
    const std::string id = v.value("id", "");
    const fs::path runDir = dir / id;
    const RunFolder f = readRunFolder(runDir.string(), v.value("study_sha256", ""), v.value("wants_report", false));
    const nlohmann::json attempts = readAttempts(runDir.string());
    const nlohmann::json& m = f.metrics;
    nlohmann::json values = nlohmann::json::object();
    for (std::size_t a = 0; a < axes.size() && a < v["values"].size(); ++a) values[axes[a].value("name", "")] = v["values"][a];
    std::error_code ec;
    nlohmann::json r = {{"id", id},
                        {"values", values},
                        {"status", f.complete ? m.value("status", "?") : "no_result"},
                        {"reason", f.complete ? m.value("reason", "") : f.why},
                        {"steps", f.complete ? m.value("steps", nlohmann::json(nullptr)) : nlohmann::json(nullptr)},
                        {"plan_s", f.complete ? m.value("wall_time_s", nlohmann::json(nullptr)) : nlohmann::json(nullptr)},
                        {"wall_s", attempts.empty() ? nlohmann::json(nullptr) : attempts.back().value("seconds", nlohmann::json(nullptr))},
                        {"min_clearance_m", f.complete ? m.value("min_clearance_m", nlohmann::json(nullptr)) : nlohmann::json(nullptr)},
                        {"max_penetration_m", f.complete ? m.value("max_penetration_m", nlohmann::json(nullptr)) : nlohmann::json(nullptr)},
                        {"verified", f.complete ? verified(m) : nlohmann::json(nullptr)},
                        {"success", f.complete && succeeded(m)},
                        {"attempts", attempts.size()},
                        {"report", fs::exists(runDir / "report.html", ec) ? nlohmann::json(id + "/report.html") : nlohmann::json(nullptr)}};
    if (!f.complete && !attempts.empty()) r["reason"] = f.why + "; last attempt: " + attempts.back().value("how", "?");
    return r;
}

std::string label(double x) {
    char b[32];
    std::snprintf(b, sizeof b, "%.4g", x);
    return b;
}

// Success rate per value of axis `a` (numeric axes of many values in 8 equal bins).
nlohmann::json perAxis(const nlohmann::json& rows, const nlohmann::json& axis) {
    const std::string name = axis.value("name", "");
    struct Tally {
        std::string label;
        nlohmann::json value;
        std::size_t n = 0, ok = 0, complete = 0;
    };
    std::vector<Tally> t;
    std::map<std::string, std::size_t> at;
    bool numeric = !rows.empty();
    double lo = INFINITY, hi = -INFINITY;
    for (const auto& r : rows) {
        const auto& v = r["values"][name];
        numeric = numeric && v.is_number();
        if (v.is_number()) lo = std::min(lo, v.get<double>()), hi = std::max(hi, v.get<double>());
        if (at.emplace(v.dump(), at.size()).second) t.push_back({valueText(v), v});
    }
    const bool binned = numeric && t.size() > kMaxDistinct && hi > lo;
    if (binned) {
        t.assign(8, {});
        for (std::size_t b = 0; b < 8; ++b) {
            const double a = lo + (hi - lo) * double(b) / 8, z = lo + (hi - lo) * double(b + 1) / 8;
            t[b].label = std::string(1, '[').append(label(a)).append(", ").append(label(z)).append(b == 7 ? "]" : ")");
            t[b].value = {a, z};
        }
    }
    for (const auto& r : rows) {
        const auto& v = r["values"][name];
        const std::size_t k = binned ? std::min<std::size_t>(7, std::size_t((v.get<double>() - lo) / (hi - lo) * 8)) : at[v.dump()];
        ++t[k].n;
        t[k].ok += r["success"].get<bool>();
        t[k].complete += r["status"] != "no_result";
    }
    nlohmann::json out = nlohmann::json::array();
    for (const auto& e : t)
        if (e.n > 0)
            out.push_back({{"label", e.label}, {binned ? "bin" : "value", e.value}, {"variants", e.n}, {"complete", e.complete},
                           {"succeeded", e.ok}, {"success_rate", double(e.ok) / double(e.n)}});
    return {{"axis", name}, {"binned", binned}, {"numeric", numeric}, {"values", out}};
}

nlohmann::json sessions(const fs::path& dir) {
    nlohmann::json out = nlohmann::json::array();
    const auto t = sdk::readFile((dir / "sessions.json").string());
    if (!t) return out;
    nlohmann::json all;
    try {
        all = nlohmann::json::parse(*t);
    } catch (const nlohmann::json::exception&) {
        return out;
    }
    for (auto s : all) {
        if (!s.is_object()) continue;
        const double wall = s.value("wall_s", 0.0), task = s.value("task_s", 0.0);
        const int slots = s.value("slots", 1), attempts = s.value("attempts", 0);
        // wall / sum of runs, and what each run cost beyond its own time with `slots` at once.
        s["wall_over_task"] = task > 0 ? nlohmann::json(wall / task) : nlohmann::json(nullptr);
        s["overhead_per_run_s"] = attempts > 0 ? nlohmann::json((wall * slots - task) / attempts) : nlohmann::json(nullptr);
        out.push_back(std::move(s));
    }
    return out;
}

std::string csvField(const nlohmann::json& v) {
    if (v.is_null()) return "";
    std::string s = v.is_string() ? v.get<std::string>() : v.dump();
    if (s.find_first_of(",\"\n") == std::string::npos) return s;
    std::string q = "\"";
    for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
}

}  // namespace

nlohmann::json summarize(const std::string& dirName, std::string& error) {
    const fs::path dir(dirName);
    const std::string path = (dir / "sweep.json").string();
    const auto text = sdk::readFile(path);
    if (!text) {
        error = path + ": cannot read (is " + dirName + " the --out folder of a protoplan sweep?)";
        return nullptr;
    }
    nlohmann::json manifest;
    try {
        manifest = nlohmann::json::parse(*text);
    } catch (const nlohmann::json::exception& e) {
        error = path + ": not valid JSON: " + e.what();
        return nullptr;
    }
    if (!manifest.is_object() || manifest.value("format", "") != kManifestFormat || !manifest["variants"].is_array() ||
        !manifest["axes"].is_array()) {
        error = path + ": not a sweep manifest (format \"" + std::string(kManifestFormat) + "\" with axes and variants)";
        return nullptr;
    }
    nlohmann::json rows = nlohmann::json::array();
    std::size_t complete = 0, ok = 0;
    for (const auto& v : manifest["variants"]) {
        rows.push_back(row(dir, v, manifest["axes"]));
        complete += rows.back()["status"] != "no_result";
        ok += rows.back()["success"].get<bool>();
    }
    nlohmann::json axes = nlohmann::json::array();
    for (const auto& a : manifest["axes"]) axes.push_back(perAxis(rows, a));
    const std::size_t n = rows.size();
    return {{"format", "protoplan-sweep-summary"},
            {"version", 1},
            {"name", manifest.value("name", "")},
            {"description", manifest.value("description", "")},
            {"sweep_file", manifest.value("sweep_file", "")},
            {"study", manifest.value("study", "")},
            {"combine", manifest.value("combine", "grid")},
            {"axes", manifest["axes"]},
            {"variants", n},
            {"complete", complete},
            {"succeeded", ok},
            {"success_rate", n ? double(ok) / double(n) : 0.0},
            {"rows", rows},
            {"per_axis", axes},
            {"sessions", sessions(dir)}};
}

std::string summaryCsv(const nlohmann::json& s) {
    std::vector<std::string> head = {"variant"};
    for (const auto& a : s["axes"]) head.push_back(csvField(a.value("name", "")));
    const std::vector<std::string> cols = {"status", "reason", "steps", "plan_s", "wall_s", "min_clearance_m", "max_penetration_m",
                                           "verified", "success", "attempts", "report"};
    head.insert(head.end(), cols.begin(), cols.end());
    std::string out;
    auto line = [&out](const std::vector<std::string>& fields) {
        for (std::size_t i = 0; i < fields.size(); ++i) {
            if (i) out.push_back(',');
            out.append(fields[i]);
        }
        out.push_back('\n');
    };
    line(head);
    for (const auto& r : s["rows"]) {
        std::vector<std::string> f = {csvField(r["id"])};
        for (const auto& a : s["axes"]) f.push_back(csvField(r["values"][a.value("name", "")]));
        for (const auto& c : cols) f.push_back(csvField(r[c]));
        line(f);
    }
    return out;
}

std::string collect(const std::string& dir, CollectResult& out) {
    std::string error;
    const nlohmann::json s = summarize(dir, error);
    if (!error.empty()) return error;
    out.variants = s["variants"];
    out.complete = s["complete"];
    out.succeeded = s["succeeded"];
    out.csv = (fs::path(dir) / "summary.csv").string();
    out.json = (fs::path(dir) / "summary.json").string();
    out.html = (fs::path(dir) / "sweep.html").string();
    if (std::string e = sdk::writeFileAtomically(out.csv, summaryCsv(s)); !e.empty()) return e;
    if (std::string e = sdk::writeFileAtomically(out.json, s.dump(2) + "\n"); !e.empty()) return e;
    return sdk::writeFileAtomically(out.html, sweepPage(s));
}

}  // namespace protoplan::app::sweep
