#include "report/report_sections.h"

#include "report/html_report.h"
#include "report/svg_chart.h"
#include "protoplan/util/io.h"
#include "protoplan/util/json_text.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <algorithm>
#include <optional>
#include <set>

namespace protoplan::app::report {
namespace {

namespace fs = std::filesystem;

std::string fmt(const nlohmann::json& v, const char* unit = "") {
    if (v.is_null()) return "—";
    char b[64];
    if (v.is_number_integer()) std::snprintf(b, sizeof b, "%lld", (long long)v.get<std::int64_t>());
    else if (v.is_number()) std::snprintf(b, sizeof b, "%.4g", v.get<double>());
    else return escapeHtml(v.is_string() ? v.get<std::string>() : v.dump());
    return std::string(b) + (*unit ? std::string(" ") + unit : "");
}

std::vector<double> column(const nlohmann::json& series, const char* name) {
    std::vector<double> out;
    if (!series.contains("series") || !series["series"].contains(name)) return out;
    for (const auto& v : series["series"][name]) out.push_back(v.is_number() ? v.get<double>() : std::nan(""));
    return out;
}

}  // namespace

bool insideRunFolder(const std::string& runDir, const std::string& rel, std::string& why) {
    // Plain names below the folder, and after resolving every link still inside it.
    const fs::path p(rel);
    if (rel.empty() || p.is_absolute()) {
        why = "not a path inside the run folder; the report embeds only the run's own files";
        return false;
    }
    for (const auto& part : p)
        if (part == ".." || part == "." || part.empty()) {
            why = "not a path inside the run folder (\"..\"); the report embeds only the run's own files";
            return false;
        }
    std::error_code ec;
    const fs::path root = fs::canonical(runDir, ec);
    if (ec) {
        why = "the run folder cannot be resolved: " + ec.message();
        return false;
    }
    const fs::path full = fs::weakly_canonical(root / p, ec);
    const auto [r, f] = std::mismatch(root.begin(), root.end(), full.begin(), full.end());
    if (ec || r != root.end()) {
        why = "resolves to " + full.string() + ", outside the run folder; the report embeds only the run's own files";
        return false;
    }
    return true;
}

std::optional<std::string> readRunFile(const std::string& runDir, const std::string& rel, std::string& why) {
    if (!insideRunFolder(runDir, rel, why)) return std::nullopt;
    auto bytes = sdk::readRegularFile((fs::path(runDir) / rel).string(), std::size_t(64) << 20, why);
    if (!bytes) {
        why = why == "does not exist" ? "key frame missing" : "key frame " + why;
        return std::nullopt;
    }
    if (bytes->compare(0, 8, "\x89PNG\r\n\x1a\n") != 0) {
        why = "not a PNG image; the report embeds only the run's frames";
        return std::nullopt;
    }
    return bytes;
}

void addHeader(std::string& h, const nlohmann::json& m) {
    const std::string status = m.value("status", "unknown");
    h += "<h1 id=\"study\">" + escapeHtml(m.value("study", "")) + "</h1>\n";
    h += "<div id=\"outcome\" class=\"" + escapeHtml(status) + "\" data-status=\"" + escapeHtml(status) + "\">" + escapeHtml(status) +
         ": " + escapeHtml(m.value("reason", "")) + "</div>\n";
    const auto& p = m.value("provenance", nlohmann::json::object());
    h += "<p class=\"muted\">" + escapeHtml(p.value("study_file", "")) + " · seed " + fmt(p.value("seed", nlohmann::json())) + " · " +
         escapeHtml(p.value("date", "")) + " · protoplan " + escapeHtml(p.value("program_version", "")) + " (git " +
         escapeHtml(p.value("git_revision", "")) + ")</p>\n";

}

void addNumbers(std::string& h, const nlohmann::json& m) {
    const auto& sm = m.value("step_ms", nlohmann::json::object());
    const auto& su = m.value("startup_ms", nlohmann::json::object());
    const auto& out = m.value("outputs", nlohmann::json::object());
    std::vector<std::pair<std::string, std::string>> rows = {
        {"steps", fmt(m.value("steps", nlohmann::json()))},
        {"simulated time", fmt(m.value("sim_time_s", nlohmann::json()), "s")},
        {"wall time (planning loop)", fmt(m.value("wall_time_s", nlohmann::json()), "s")},
        {"start-up (plugins, study, prepare)", fmt(su.value("total", nlohmann::json()), "ms")},
        {"step time median / p95 / max", fmt(sm.value("median", nlohmann::json()), "ms") + " / " + fmt(sm.value("p95", nlohmann::json()), "ms") +
                                             " / " + fmt(sm.value("max", nlohmann::json()), "ms")},
        {"minimum clearance", fmt(m.value("min_clearance_m", nlohmann::json()), "m")},
        {"maximum penetration", fmt(m.value("max_penetration_m", nlohmann::json()), "m")},
        {"largest hard-constraint residual", fmt(m.value("max_hard_residual", nlohmann::json()))},
        {"steps at the solver's iteration cap", fmt(m.value("iteration_capped_steps", nlohmann::json()))},
        {"steps with contact", fmt(m.value("contact_steps", nlohmann::json()))},
        {"joint-limit violations (largest)", m.contains("max_joint_limit_violation_rad") ? fmt(m["max_joint_limit_violation_rad"], "rad") : "none in this study"},
        {"polygons / bodies / constraints", fmt(m.value("polygons", nlohmann::json())) + " / " + fmt(m.value("bodies", nlohmann::json())) +
                                                " / " + fmt(m.value("constraints", nlohmann::json()))},
        {"rendering (frames, video)", out.contains("render_ms") ? fmt(out.value("setup_ms", nlohmann::json()), "ms") + " set-up, " + fmt(out["render_ms"], "ms") + " render, " + fmt(out.value("encode_ms", nlohmann::json()), "ms") + " encode" : "—"}};
    h += "<h2>Numbers</h2><table id=\"numbers\">";
    for (const auto& [k, v] : rows) h += "<tr><th>" + escapeHtml(k) + "</th><td>" + v + "</td></tr>";
    h += "</table>\n";
    h += "<h2>Robots</h2><table id=\"robots\"><tr><th>robot</th><th>reached</th><th>final distance to goal</th><th>path length</th></tr>";
    for (const auto& r : m.value("robots", nlohmann::json::array()))
        h += "<tr><td>" + escapeHtml(r.value("name", "")) + "</td><td>" + (r.value("reached", false) ? "yes" : "no") + "</td><td>" +
             fmt(r.value("final_distance_to_goal_m", nlohmann::json()), "m") + "</td><td>" + fmt(r.value("path_length_m", nlohmann::json()), "m") +
             "</td></tr>";
    h += "</table>\n";
}

void addVerification(std::string& h, const nlohmann::json& m) {
    if (!m.contains("verification")) return;
    const auto& v = m["verification"];
    h += "<h2>Verification</h2><table id=\"verification\">";
    h += "<tr><th>verdict</th><td>" + std::string(v.value("valid", false) ? "valid: no collision, limit or exemption violated"
                                                                        : v.value("complete", false) ? "does not verify" : "not checked to the end") +
         "</td></tr>";
    h += "<tr><th>checked</th><td>" + fmt(v.value("states", nlohmann::json())) + " states, " + fmt(v.value("motions", nlohmann::json())) +
         " motions, " + fmt(v.value("collision_checks", nlohmann::json())) + " collision checks</td></tr>";
    h += "<tr><th>resolution</th><td>" + fmt(v.value("resolution_m", nlohmann::json()), "m") + ": " + escapeHtml(v.value("resolution_rule", "")) +
         "</td></tr>";
    h += "<tr><th>time</th><td>" + fmt(v.value("check_s", nlohmann::json()), "s") + " beside the loop, " +
         fmt(v.value("wait_s", nlohmann::json()), "s") + " waited after it</td></tr>";
    if (v.contains("first_violation"))
        h += "<tr><th>first violation</th><td id=\"first-violation\">" + escapeHtml(v["first_violation"].value("text", "")) + "</td></tr>";
    for (const auto& e : v.value("exemptions", nlohmann::json::array()))
        h += "<tr><th>allowed initial contact</th><td>" + escapeHtml(e["bodies"][0].get<std::string>()) + " with " +
             escapeHtml(e["bodies"][1].get<std::string>()) + ": " + fmt(e.value("initial_depth_m", nlohmann::json()), "m") +
             " deep at the start, released at step " + fmt(e.value("released_at_step", nlohmann::json())) + ", grew at most " +
             fmt(e.value("largest_growth_m", nlohmann::json()), "m") + "</td></tr>";
    h += "</table>\n";
}

void addRoutes(std::string& h, const nlohmann::json& m) {
    // How each chain (cable) lies at the end of the run (outputs.route).
    std::string routes;
    for (const auto& r : m.value("robots", nlohmann::json::array())) {
        if (!r.contains("route")) continue;
        const auto& q = r["route"];
        routes += "<tr><td>" + escapeHtml(r.value("name", "")) + "</td><td>" + fmt(q.value("length_m", nlohmann::json()), "m") +
                  "</td><td>" + fmt(q.value("supported_fraction", nlohmann::json())) + " within " +
                  fmt(q.value("support_distance_m", nlohmann::json()), "m") + "</td><td>" +
                  fmt(q.value("mean_gap_m", nlohmann::json()), "m") + "</td><td>" +
                  fmt(q.value("long_unsupported_spans", nlohmann::json())) + " over " +
                  fmt(q.value("span_threshold_m", nlohmann::json()), "m") + " (longest " +
                  fmt(q.value("longest_unsupported_span_m", nlohmann::json()), "m") + ")</td><td>" +
                  fmt(q.value("bend_limit_violations", nlohmann::json())) + " (largest bend " +
                  fmt(q.value("largest_bend_rad", nlohmann::json()), "rad") + ")</td></tr>";
    }
    if (!routes.empty())
        h += "<h2>Route quality</h2><table id=\"routes\"><tr><th>robot</th><th>length</th><th>supported</th><th>mean gap to "
             "the nearest surface</th><th>unsupported spans</th><th>bend-limit violations</th></tr>" +
             routes + "</table>\n";
}

void addSamplerComparison(std::string& h, const nlohmann::json& m) {
    // SPEC 2's comparison of samplers (outputs.sampler_comparison): a table and bar charts.
    const nlohmann::json cmp = m.value("sampler_comparison", nlohmann::json::array());
    if (!cmp.empty()) {
        h += "<h2>Sampler comparison</h2><table id=\"sampler-comparison\"><tr><th>sampler</th><th>robot</th><th>roadmap "
             "milestones</th><th>edges</th><th>planning time</th><th>guiding path</th><th>path along a surface</th><th>run</th>"
             "<th>cable supported</th><th>mean gap</th><th>unsupported spans</th></tr>";
        BarChart plan{"plot-sampler-time", "Planning time by sampler", "s", {}, {}};
        BarChart size{"plot-sampler-roadmap", "Roadmap milestones by sampler", "", {}, {}};
        BarChart along{"plot-sampler-support", "Fraction of the cable supported at the end, by sampler", "", {}, {}};
        for (const auto& c : cmp) {
            const std::string name = c.value("sampler", "");
            if (c.contains("error")) {
                h += "<tr><td>" + escapeHtml(name) + "</td><td colspan=\"10\">" + escapeHtml(c["error"].get<std::string>()) + "</td></tr>";
                continue;
            }
            const nlohmann::json routes = c.value("routes", nlohmann::json::array());
            for (const auto& rb : c.value("robots", nlohmann::json::array())) {
                const nlohmann::json f = rb.value("figures", nlohmann::json::object());
                const nlohmann::json g = rb.value("guide", nlohmann::json::object());
                nlohmann::json q = nlohmann::json::object();
                for (const auto& r : routes)
                    if (r.value("robot", "") == rb.value("robot", "")) q = r;
                const std::string run = c.contains("run") ? c["run"].value("status", "") + " in " + fmt(c["run"].value("steps", nlohmann::json())) +
                                                                " steps (" + fmt(c["run"].value("wall_time_s", nlohmann::json()), "s") + ")"
                                                          : "not run";
                h += "<tr><td>" + escapeHtml(name) + "</td><td>" + escapeHtml(rb.value("robot", "")) + "</td><td>" +
                     fmt(f.value("milestones", nlohmann::json())) + "</td><td>" + fmt(f.value("edges", nlohmann::json())) + "</td><td>" +
                     fmt(rb.value("plan_seconds", nlohmann::json()), "s") + "</td><td>" +
                     (rb.value("found", false) ? fmt(rb.value("path_milestones", nlohmann::json())) + " milestones, " +
                                                     fmt(g.value("length_m", nlohmann::json()), "m")
                                               : std::string("none found")) +
                     "</td><td>" + fmt(g.value("along_fraction", nlohmann::json())) + " within " +
                     fmt(g.value("support_distance_m", nlohmann::json()), "m") + " (mean " + fmt(g.value("mean_distance_m", nlohmann::json()), "m") +
                     ")</td><td>" + escapeHtml(run) + "</td><td>" + fmt(q.value("supported_fraction", nlohmann::json())) + "</td><td>" +
                     fmt(q.value("mean_gap_m", nlohmann::json()), "m") + "</td><td>" + fmt(q.value("long_unsupported_spans", nlohmann::json())) +
                     "</td></tr>";
                const std::string label = name + (cmp.size() > 1 && c.value("robots", nlohmann::json::array()).size() > 1 ? " / " + rb.value("robot", "") : "");
                plan.labels.push_back(label), plan.values.push_back(rb.value("plan_seconds", 0.0));
                if (f.contains("milestones")) size.labels.push_back(label), size.values.push_back(f["milestones"].get<double>());
                if (q.contains("supported_fraction")) along.labels.push_back(label), along.values.push_back(q["supported_fraction"].get<double>());
            }
        }
        h += "</table>\n" + svgBarChart(plan) + "\n";
        if (!size.values.empty()) h += svgBarChart(size) + "\n";
        if (!along.values.empty()) h += svgBarChart(along) + "\n";
    }
}

void addTiming(std::string& h, const nlohmann::json& m) {
    BarChart phases{"plot-phases", "Mean time per step by phase", "ms", {}, {}};
    const nlohmann::json phaseMs = m.value("phase_ms", nlohmann::json::object());
    for (auto it = phaseMs.begin(); it != phaseMs.end(); ++it) {
        phases.labels.push_back(it.key());
        phases.values.push_back(it.value().get<double>());
    }
    h += "<h2>Where a step goes</h2>" + svgBarChart(phases) + "\n";
    // The components' own split (SDK PhaseTiming): the seed's per-step breakdown.
    const nlohmann::json sub = m.value("subphase_ms_per_step", nlohmann::json::object());
    if (!sub.empty()) {
        h += "<table id=\"subphases\"><tr><th>component phase</th><th>ms per step</th></tr>";
        for (auto it = sub.begin(); it != sub.end(); ++it)
            h += "<tr><td>" + escapeHtml(it.key()) + "</td><td>" + fmt(it.value(), "ms") + "</td></tr>";
        h += "</table>\n";
    }
}

void addBacktracks(std::string& h, const nlohmann::json& m) {
    const nlohmann::json backtracks = m.value("backtracks", nlohmann::json::array());
    if (!backtracks.empty()) {
        h += "<h2>Backtracks</h2><table id=\"backtracks\"><tr><th>step</th><th>robot</th><th>why</th><th>new path</th></tr>";
        for (const auto& b : backtracks)
            h += "<tr><td>" + fmt(b.value("step", nlohmann::json()), "") + "</td><td>" + escapeHtml(b.value("robot", "")) + "</td><td>" +
                 escapeHtml(b.value("reason", "")) + "</td><td>" + std::to_string(b.value("new_path", nlohmann::json::array()).size()) +
                 " milestones</td></tr>";
        h += "</table>\n";
    }

}

std::string addPictures(std::string& h, const nlohmann::json& m, const std::string& runDir) {
    const auto& out = m.value("outputs", nlohmann::json::object());
    h += "<h2>Key frames</h2>";
    const auto keyframes = out.value("keyframes", nlohmann::json::array());
    if (keyframes.empty()) h += "<p class=\"muted\" id=\"no-frames\">" + escapeHtml(out.value("render_error", std::string("this study asks for no frames"))) + "</p>";
    h += "<div class=\"frames\" id=\"keyframes\">";
    for (const auto& k : keyframes) {
        const std::string rel = k.get<std::string>();
        std::string why;
        const auto png = readRunFile(runDir, rel, why);
        if (!png) return (fs::path(runDir) / rel).string() + ": " + why;
        h += "<figure><img alt=\"" + escapeHtml(rel) + "\" src=\"data:image/png;base64," + base64(*png) + "\"><figcaption>" + escapeHtml(rel) +
             "</figcaption></figure>";
    }
    h += "</div>\n";
    if (out.contains("video") && out["video"].is_string()) {
        const std::string v = out["video"].get<std::string>();
        std::string why;
        if (!insideRunFolder(runDir, v, why)) return (fs::path(runDir) / v).string() + ": " + why;
        h += "<h2>Video</h2><video id=\"video\" src=\"" + escapeHtml(v) + "\" controls width=\"720\"></video><p class=\"muted\">" + escapeHtml(v) +
             " beside this report · " + escapeHtml(out.value("codec", "")) + " · " + fmt(out.value("video_frames", nlohmann::json())) +
             " frames</p>\n";
    }

    return {};
}

void addPlots(std::string& h, const nlohmann::json& series) {
    const auto t = column(series, "time");
    h += "<h2>Over time</h2>";
    auto chart = [&](const char* id, const char* title, const char* col, const char* ylabel, bool logY, const char* color) {
        LineChart c{id, title, "simulated time (s)", ylabel, logY, {ChartLine{col, t, column(series, col), color}}};
        h += svgLineChart(c) + "\n";
    };
    chart("plot-distance", "Distance to goal (farthest robot not yet there)", "distance_to_goal", "distance (m)", false, "#1f5fbf");
    chart("plot-clearance", "Minimum clearance so far", "min_clearance", "clearance (m)", false, "#2a8a3e");
    chart("plot-residual", "Hard-constraint residual after relaxation", "hard_residual", "residual (sum, m or 1 per colliding pair)", false, "#b5461b");
    chart("plot-step-time", "Wall time per step", "step_ms", "step time (ms)", false, "#6b3fa0");
    chart("plot-contacts", "Contacts resolved per step", "contacts", "contacts", false, "#8a6d00");
    // The study's own series, each on a chart of its own.
    const std::set<std::string> common = {"step", "time", "step_ms", "distance_to_goal", "min_clearance", "hard_residual", "contacts"};
    const auto& all = series.value("series", nlohmann::json::object());
    for (auto it = all.begin(); it != all.end(); ++it) {
        if (common.count(it.key())) continue;
        const std::string unit = series.value("units", nlohmann::json::object()).value(it.key(), "");
        const std::string title = series.value("titles", nlohmann::json::object()).value(it.key(), it.key());
        const std::string id = "plot-" + it.key(), label = it.key() + (unit.empty() ? "" : " (" + unit + ")");
        chart(id.c_str(), title.c_str(), it.key().c_str(), label.c_str(), false, "#0f7c7c");
    }

}

void addProvenance(std::string& h, const nlohmann::json& m) {
    const auto& p = m.value("provenance", nlohmann::json::object());
    h += "<h2>Provenance and parameters</h2><table id=\"components\"><tr><th>kind</th><th>name</th><th>version</th><th>parameters</th></tr>";
    for (const auto& c : p.value("components", nlohmann::json::array()))
        h += "<tr><td>" + escapeHtml(c.value("kind", "")) + "</td><td>" + escapeHtml(c.value("name", "")) + "</td><td>" +
             escapeHtml(c.value("version", "")) + "</td><td><code>" + escapeHtml(c.value("parameters", nlohmann::json::object()).dump()) +
             "</code></td></tr>";
    h += "</table><pre id=\"provenance\">" + escapeHtml(p.dump(2)) + "</pre>\n</body></html>\n";
}

}  // namespace protoplan::app::report

namespace protoplan::app::report {

void addGuides(std::string& h, const nlohmann::json& m) {
    const auto& plans = m.value("plans", nlohmann::json::array());
    if (plans.empty()) return;
    h += "<h2>Guiding paths</h2>\n";
    for (const auto& p : plans) {
        h += "<h3 class=\"guide\">" + escapeHtml(p.value("robot", "")) + ": sampler " + escapeHtml(p.value("sampler", "")) + ", " +
             (p.value("found", false) ? std::string("found") : std::string("not found")) + " in " + fmt(p.value("seconds", nlohmann::json()), "s") +
             "</h3>\n";
        const auto& f = p.value("figures", nlohmann::json::object());
        if (!f.empty()) {
            h += "<table class=\"plan-figures\"><tr>";
            for (const auto& [k, v] : f.items()) h += "<th>" + escapeHtml(k) + "</th>";
            h += "</tr><tr>";
            for (const auto& [k, v] : f.items()) h += "<td>" + fmt(v) + "</td>";
            h += "</tr></table>\n";
        }
        for (const char* key : {"start_configuration", "goal_configuration"}) {
            if (!p.contains(key) || p[key].empty()) continue;
            h += "<p>" + std::string(key[0] == 's' ? "start" : "goal") + " configuration: ";
            bool first = true;
            for (const auto& [joint, value] : p[key].items()) {
                h += (first ? "" : ", ") + escapeHtml(joint) + " " + fmt(value);
                first = false;
            }
            h += "</p>\n";
        }
        const auto& ms = p.value("milestones", nlohmann::json::array());
        h += "<table class=\"milestones\"><tr><th>milestone</th><th>x (m)</th><th>y (m)</th><th>z (m)</th></tr>";
        if (p.contains("start_position")) {
            const auto& s = p["start_position"];
            h += "<tr><td>start</td><td>" + fmt(s[0]) + "</td><td>" + fmt(s[1]) + "</td><td>" + fmt(s[2]) + "</td></tr>";
        }
        for (std::size_t i = 0; i < ms.size(); ++i) {
            if (ms.size() > 60 && i == 30) {
                h += "<tr><td colspan=\"4\" class=\"muted\">" + std::to_string(ms.size() - 40) + " more in metrics.json</td></tr>";
                i = ms.size() - 10;
            }
            h += "<tr><td>" + (i + 1 == ms.size() ? std::string("goal (") + std::to_string(i + 1) + ")" : std::to_string(i + 1)) + "</td><td>" +
                 fmt(ms[i][0]) + "</td><td>" + fmt(ms[i][1]) + "</td><td>" + fmt(ms[i][2]) + "</td></tr>";
        }
        h += "</table>\n";
    }
}

}  // namespace protoplan::app::report
