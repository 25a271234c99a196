#include "sweep/sweep_page.h"

#include "sweep/batch.h"
#include "sweep/sweep_file.h"

#include "report/svg_chart.h"

#include <cmath>
#include <cstdio>

namespace protoplan::app::sweep {
namespace {

const char* kStyle = R"(
body{font-family:system-ui,-apple-system,"Segoe UI",Roboto,sans-serif;margin:24px auto;max-width:1100px;color:#222;padding:0 16px}
h1{font-size:1.5em;margin-bottom:4px} h2{font-size:1.15em;margin-top:28px;border-bottom:1px solid #ddd;padding-bottom:4px}
h3{font-size:1em;margin:18px 0 6px}
#overview{display:inline-block;padding:6px 12px;border-radius:4px;font-weight:600;margin:8px 0;background:#eef3fb}
table{border-collapse:collapse;font-size:0.9em} td,th{border:1px solid #ddd;padding:3px 7px;text-align:left;vertical-align:top}
th{background:#f4f4f4} td.num{text-align:right;font-variant-numeric:tabular-nums}
tr.success td.status{color:#17621f} tr.fail td.status{color:#8a1c12;font-weight:600}
.chart{background:#fafafa;margin:6px 0;max-width:100%;height:auto} .chart-title{font-weight:600;font-size:13px}
.tick{font-size:11px;fill:#444} .axis-label{font-size:12px;fill:#222} .legend{font-size:11px} .muted{color:#666}
)";

std::string esc(const std::string& s) { return escapeHtml(s); }

std::string fmt(const nlohmann::json& v, double scale = 1, const char* f = "%.4g") {
    if (!v.is_number()) return v.is_null() ? "—" : esc(v.is_string() ? v.get<std::string>() : v.dump());
    char b[48];
    std::snprintf(b, sizeof b, f, v.get<double>() * scale);
    return b;
}

void perAxisSection(std::string& h, const nlohmann::json& s) {
    h += "<h2>Success rate per axis value</h2>\n<p class=\"muted\">Success: the goal reached along a path the run's own check "
         "verified.</p>\n";
    for (std::size_t i = 0; i < s["per_axis"].size(); ++i) {
        const auto& a = s["per_axis"][i];
        h += "<h3>" + esc(a.value("axis", "")) + (a.value("binned", false) ? " (in 8 equal bins)" : "") + "</h3>\n";
        BarChart bars;
        bars.id = "success-" + std::to_string(i);
        bars.title = "Success rate by " + a.value("axis", "");
        bars.unit = "%";
        h += "<table id=\"success-table-" + std::to_string(i) + "\"><tr><th>value</th><th>variants</th><th>with a result</th>"
             "<th>succeeded</th><th>rate</th></tr>\n";
        for (const auto& v : a["values"]) {
            bars.labels.push_back(v.value("label", ""));
            bars.values.push_back(100.0 * v.value("success_rate", 0.0));
            h += "<tr><td>" + esc(v.value("label", "")) + "</td><td class=\"num\">" + fmt(v["variants"]) + "</td><td class=\"num\">" +
                 fmt(v["complete"]) + "</td><td class=\"num\">" + fmt(v["succeeded"]) + "</td><td class=\"num\">" +
                 fmt(v["success_rate"], 100, "%.0f %%") + "</td></tr>\n";
        }
        h += "</table>\n" + svgBarChart(bars) + "\n";
    }
}

void plotSection(std::string& h, const nlohmann::json& s) {
    h += "<h2>Planning time and clearance against each axis</h2>\n";
    for (std::size_t i = 0; i < s["per_axis"].size(); ++i) {
        const auto& a = s["per_axis"][i];
        const std::string name = a.value("axis", "");
        if (!a.value("numeric", false)) {
            h += "<p class=\"muted\">" + esc(name) + ": not numeric; see the table of variants.</p>\n";
            continue;
        }
        LineChart time{"plot-time-" + std::to_string(i), "Planning wall time against " + name, name, "planning wall time (s)", false, {}};
        LineChart gap{"plot-clearance-" + std::to_string(i), "Minimum clearance against " + name, name, "minimum clearance (mm)", false, {}};
        ChartLine tOk{"succeeded", {}, {}, "#2a8a3a", true}, tNo{"not successful", {}, {}, "#c0392b", true};
        ChartLine cOk = tOk, cNo = tNo;
        for (const auto& r : s["rows"]) {
            const auto& x = r["values"][name];
            if (!x.is_number()) continue;
            const bool ok = r["success"].get<bool>();
            const auto& t = r["plan_s"];
            const auto& c = r["min_clearance_m"];
            (ok ? tOk : tNo).x.push_back(x.get<double>());
            (ok ? tOk : tNo).y.push_back(t.is_number() ? t.get<double>() : NAN);
            (ok ? cOk : cNo).x.push_back(x.get<double>());
            (ok ? cOk : cNo).y.push_back(c.is_number() ? c.get<double>() * 1e3 : NAN);
        }
        time.lines = {tOk, tNo};
        gap.lines = {cOk, cNo};
        h += svgLineChart(time) + "\n" + svgLineChart(gap) + "\n";
    }
}

void sessionSection(std::string& h, const nlohmann::json& s) {
    h += "<h2>Sessions</h2>\n<table id=\"sessions\"><tr><th>started</th><th>backend</th><th>slots</th><th>runs</th>"
         "<th>skipped</th><th>wall</th><th>sum of run times</th><th>wall ÷ sum</th><th>overhead per run</th></tr>\n";
    for (const auto& e : s["sessions"])
        h += "<tr><td>" + esc(e.value("started", "")) + "</td><td>" + esc(e.value("backend", "")) + "</td><td class=\"num\">" +
             fmt(e["slots"]) + "</td><td class=\"num\">" + fmt(e["attempts"]) + "</td><td class=\"num\">" + fmt(e["skipped"]) +
             "</td><td class=\"num\">" + esc(durationText(e.value("wall_s", 0.0))) + "</td><td class=\"num\">" +
             esc(durationText(e.value("task_s", 0.0))) + "</td><td class=\"num\">" + fmt(e["wall_over_task"], 1, "%.3f") +
             "</td><td class=\"num\">" + fmt(e["overhead_per_run_s"], 1, "%.2f s") + "</td></tr>\n";
    h += "</table>\n<p class=\"muted\">Overhead per run: (wall × slots − sum of run times) ÷ runs — what each run cost beyond "
         "its own process time.</p>\n";
}

void variantTable(std::string& h, const nlohmann::json& s) {
    h += "<h2>Variants</h2>\n<table id=\"variants\"><tr><th>variant</th>";
    for (const auto& a : s["axes"]) h += "<th>" + esc(a.value("name", "")) + "</th>";
    h += "<th>status</th><th>reason</th><th>steps</th><th>planning (s)</th><th>run (s)</th><th>clearance (mm)</th>"
         "<th>penetration (mm)</th><th>verified</th></tr>\n";
    for (const auto& r : s["rows"]) {
        const std::string id = r.value("id", "");
        const std::string link = r["report"].is_string() ? r["report"].get<std::string>() : id + "/";
        h += std::string("<tr class=\"") + (r["success"].get<bool>() ? "success" : "fail") + "\" data-variant=\"" + esc(id) +
             "\"><td><a href=\"" + esc(link) + "\">" + esc(id) + "</a></td>";
        for (const auto& a : s["axes"]) h += "<td class=\"num\">" + esc(valueText(r["values"][a.value("name", "")])) + "</td>";
        h += "<td class=\"status\">" + esc(r.value("status", "")) + "</td><td>" + esc(r.value("reason", "")) + "</td><td class=\"num\">" +
             fmt(r["steps"]) + "</td><td class=\"num\">" + fmt(r["plan_s"], 1, "%.2f") + "</td><td class=\"num\">" +
             fmt(r["wall_s"], 1, "%.2f") + "</td><td class=\"num\">" + fmt(r["min_clearance_m"], 1e3) + "</td><td class=\"num\">" +
             fmt(r["max_penetration_m"], 1e3) + "</td><td>" + fmt(r["verified"]) + "</td></tr>\n";
    }
    h += "</table>\n";
}

}  // namespace

std::string sweepPage(const nlohmann::json& s) {
    const std::string name = s.value("name", "sweep");
    std::string h = "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>" + esc(name) +
                    " — Protoplan sweep</title><style>" + kStyle + "</style></head><body>\n";
    h += "<h1>" + esc(name) + "</h1>\n";
    if (!s.value("description", "").empty()) h += "<p>" + esc(s.value("description", "")) + "</p>\n";
    const std::size_t n = s.value("variants", 0), complete = s.value("complete", 0), ok = s.value("succeeded", 0);
    char b[256];
    std::snprintf(b, sizeof b, "%zu of %zu variants succeeded (%.0f %%); %zu ran without success, %zu have no result", ok, n,
                  n ? 100.0 * double(ok) / double(n) : 0.0, complete - ok, n - complete);
    h += "<div id=\"overview\" data-variants=\"" + std::to_string(n) + "\" data-succeeded=\"" + std::to_string(ok) + "\">" + b + "</div>\n";
    h += "<p class=\"muted\">Sweep file " + esc(s.value("sweep_file", "")) + " over " + esc(s.value("study", "")) + ", axes combined as " +
         esc(s.value("combine", "grid")) + ".</p>\n";
    perAxisSection(h, s);
    plotSection(h, s);
    sessionSection(h, s);
    variantTable(h, s);
    h += "</body></html>\n";
    return h;
}

}  // namespace protoplan::app::sweep
