#include "report/html_report.h"

#include "report/replay_section.h"
#include "report/report_sections.h"
#include "report/svg_chart.h"
#include "protoplan/util/io.h"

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

std::string writeReport(const std::string& runDir) {
    namespace fs = std::filesystem;
    const std::string metricsPath = (fs::path(runDir) / "metrics.json").string();
    const auto mtext = sdk::readFile(metricsPath);
    if (!mtext) return metricsPath + ": cannot read (is this a run directory?)";
    nlohmann::json m, series;
    try {
        m = nlohmann::json::parse(*mtext);
    } catch (const nlohmann::json::exception& e) {
        return metricsPath + ": not valid JSON: " + e.what();
    }
    const std::string seriesPath = (fs::path(runDir) / "series.json").string();
    if (auto stext = sdk::readFile(seriesPath)) {
        try {
            series = nlohmann::json::parse(*stext);
        } catch (const nlohmann::json::exception& e) {
            return seriesPath + ": not valid JSON: " + e.what();
        }
    }
    std::string h = "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>" + escapeHtml(m.value("study", "study")) +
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
    return sdk::writeFileAtomically((fs::path(runDir) / "report.html").string(), h);
}

}  // namespace protoplan::app
