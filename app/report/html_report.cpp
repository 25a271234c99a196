#include "report/html_report.h"

#include "report/replay_section.h"
#include "report/report_sections.h"
#include "report/svg_chart.h"
#include "protoplan/util/io.h"
#include "protoplan/util/json_text.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>

namespace protoplan::app {
namespace {

const char* kStyle = R"(
body{font-family:system-ui,-apple-system,"Segoe UI",Roboto,sans-serif;margin:24px auto;max-width:1100px;color:#222;padding:0 16px}
h1{font-size:1.5em;margin-bottom:4px} h2{font-size:1.15em;margin-top:28px;border-bottom:1px solid #ddd;padding-bottom:4px}
#outcome{display:inline-block;padding:6px 12px;border-radius:4px;font-weight:600;margin:8px 0}
#outcome.reached_goal{background:#dff3e1;color:#17621f} #outcome.failed,#outcome.diverged,#outcome.invalid_path{background:#fde2e0;color:#8a1c12}
#outcome.interrupted{background:#fff2cc;color:#7a5b00}
table{border-collapse:collapse;font-size:0.92em} td,th{border:1px solid #ddd;padding:4px 8px;text-align:left;vertical-align:top}
th{background:#f4f4f4} .frames{display:flex;flex-wrap:wrap;gap:10px} .frames figure{margin:0}
.frames img{width:340px;border:1px solid #ccc} figcaption{font-size:0.85em;color:#555}
.chart{background:#fafafa;margin:6px 0;max-width:100%;height:auto} .chart-title{font-weight:600;font-size:13px}
.tick{font-size:11px;fill:#444} .axis-label{font-size:12px;fill:#222} .legend{font-size:11px}
pre{background:#f6f6f6;padding:10px;overflow:auto;font-size:0.8em;max-height:420px} .muted{color:#666}
)";

}  // namespace

std::string base64(const std::string& in) {
    static const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    out.reserve((in.size() + 2) / 3 * 4);
    std::size_t i = 0;
    for (; i + 2 < in.size(); i += 3) {
        const unsigned v = (unsigned(std::uint8_t(in[i])) << 16) | (unsigned(std::uint8_t(in[i + 1])) << 8) | std::uint8_t(in[i + 2]);
        out += t[v >> 18];
        out += t[(v >> 12) & 63];
        out += t[(v >> 6) & 63];
        out += t[v & 63];
    }
    if (i < in.size()) {
        unsigned v = unsigned(std::uint8_t(in[i])) << 16;
        if (i + 1 < in.size()) v |= unsigned(std::uint8_t(in[i + 1])) << 8;
        out += t[v >> 18];
        out += t[(v >> 12) & 63];
        out += i + 1 < in.size() ? t[(v >> 6) & 63] : '=';
        out += '=';
    }
    return out;
}

namespace {

// A JSON file of the run folder, read under limits; "" or why not.
std::string readRunJson(const std::string& path, bool required, nlohmann::json& out) {
    std::string why;
    auto text = sdk::readRegularFile(path, std::size_t(256) << 20, why);
    if (!text) {
        if (!required && why == "does not exist") return {};
        return path + ": " + (why == "does not exist" ? "cannot read (is this a run directory?)" : why);
    }
    sdk::JsonLimits limits;
    limits.maxBytes = std::size_t(256) << 20;
    limits.what = "a run's JSON file";
    limits.positions = false;
    sdk::JsonText source(std::move(*text), limits);
    if (!source.ok()) {
        const auto& p = source.problems().front();
        return path + ":" + std::to_string(p.pos.line) + ":" + std::to_string(p.pos.column) + ": " +
               (p.pointer.empty() ? "" : p.pointer + ": ") + p.message;
    }
    out = std::move(source.json());
    if (!out.is_object()) return path + ": must be a JSON object, got " + std::string(out.type_name());
    return {};
}

// The keys the report reads, with the type each must have; a metrics.json that breaks them is
// refused at the key (the report never guesses).
std::string checkMetricsShape(const nlohmann::json& m, const std::string& path) {
    using T = nlohmann::json::value_t;
    auto kind = [](const nlohmann::json& v) -> std::string {
        if (v.is_number()) return "number";
        return v.type_name();
    };
    const std::vector<std::pair<const char*, const char*>> want = {
        {"status", "string"}, {"reason", "string"}, {"study", "string"}, {"steps", "number"}, {"sim_time_s", "number"},
        {"wall_time_s", "number"}, {"step_ms", "object"}, {"startup_ms", "object"}, {"phase_ms", "object"},
        {"subphase_ms_per_step", "object"}, {"robots", "array"}, {"outputs", "object"}, {"provenance", "object"},
        {"verification", "object"}, {"backtracks", "array"}, {"sampler_comparison", "array"}};
    if (!m.contains("status")) return path + ": /status: missing; not the metrics.json of a protoplan run";
    for (const auto& [key, type] : want) {
        if (!m.contains(key) || m[key].is_null()) continue;
        const std::string k = kind(m[key]);
        if (k != type) return path + ": /" + key + ": must be a" + (type[0] == 'a' || type[0] == 'o' ? "n " : " ") + type + ", got " + k;
    }
    for (const char* obj : {"phase_ms", "subphase_ms_per_step"})
        if (m.contains(obj) && m[obj].is_object())
            for (auto it = m[obj].begin(); it != m[obj].end(); ++it)
                if (!it.value().is_number() && !it.value().is_null())
                    return path + ": /" + obj + "/" + it.key() + ": must be a number, got " + kind(it.value());
    if (m.contains("outputs") && m["outputs"].is_object()) {
        const auto& o = m["outputs"];
        if (o.contains("keyframes")) {
            if (!o["keyframes"].is_array()) return path + ": /outputs/keyframes: must be an array of file names";
            for (std::size_t i = 0; i < o["keyframes"].size(); ++i)
                if (!o["keyframes"][i].is_string())
                    return path + ": /outputs/keyframes/" + std::to_string(i) + ": must be a file name (a string)";
        }
        if (o.contains("video") && !o["video"].is_string() && !o["video"].is_null()) return path + ": /outputs/video: must be a file name";
    }
    for (const char* arr : {"robots", "backtracks", "sampler_comparison"})
        if (m.contains(arr) && m[arr].is_array())
            for (std::size_t i = 0; i < m[arr].size(); ++i)
                if (!m[arr][i].is_object()) return path + ": /" + arr + "/" + std::to_string(i) + ": must be an object";
    (void)T::null;
    return {};
}

}  // namespace

std::string writeReport(const std::string& runDir) {
    namespace fs = std::filesystem;
    const std::string metricsPath = (fs::path(runDir) / "metrics.json").string();
    nlohmann::json m, series = nlohmann::json::object();
    if (std::string e = readRunJson(metricsPath, true, m); !e.empty()) return e;
    if (std::string e = checkMetricsShape(m, metricsPath); !e.empty()) return e;
    const std::string seriesPath = (fs::path(runDir) / "series.json").string();
    if (std::string e = readRunJson(seriesPath, false, series); !e.empty()) return e;
    if (series.contains("series") && !series["series"].is_object())
        return seriesPath + ": /series: must be an object of named columns";
    std::string h;
    try {
        h = "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>" + escapeHtml(m.value("study", "study")) +
            " — Protoplan report</title><style>" + kStyle + "</style></head><body>\n";
        report::addHeader(h, m);
        report::addNumbers(h, m);
        report::addVerification(h, m);
        report::addRoutes(h, m);
        report::addSamplerComparison(h, m);
        report::addTiming(h, m);
        report::addBacktracks(h, m);
        report::addGuides(h, m);
        report::addReplay(h, m, runDir);
        if (std::string e = report::addPictures(h, m, runDir); !e.empty()) return e;
        report::addPlots(h, series);
        report::addProvenance(h, m);
    } catch (const nlohmann::json::exception& e) {
        // A deeper value of the wrong type: still bad input, never a crash or a guess.
        std::string what = e.what();
        if (const auto k = what.find("] "); k != std::string::npos) what = what.substr(k + 2);
        return metricsPath + ": malformed (a value of the wrong type: " + what + ")";
    }
    return sdk::writeFileAtomically((fs::path(runDir) / "report.html").string(), h);
}

}  // namespace protoplan::app
