#include "report/replay_section.h"

#include "report/html_report.h"
#include "report/report_sections.h"
#include "report/svg_chart.h"
#include "protoplan/util/io.h"
#include "protoplan/util/json_text.h"

#include <QCoreApplication>
#include <QFileInfo>

#include <cstdio>
#include <filesystem>

namespace protoplan::app::report {
namespace {

std::string kib(std::size_t bytes) {
    char b[32];
    std::snprintf(b, sizeof b, "%.0f kB", double(bytes) / 1024.0);
    return b;
}

// A script's text inside <script>: "</script" would end the element early.
std::string scriptSafe(std::string js) {
    for (std::size_t at = js.find("</script"); at != std::string::npos; at = js.find("</script", at + 2)) js.replace(at, 2, "<\\/");
    return js;
}

}  // namespace

std::vector<std::string> viewerScriptCandidates() {
    const QString env = qEnvironmentVariable("PROTOPLAN_REPORT_VIEWER");
    if (!env.isEmpty()) return {env.toStdString()};
    std::vector<std::string> out;
    if (QCoreApplication::instance()) {
        const QString bin = QCoreApplication::applicationDirPath();
        out.push_back((bin + "/../share/protoplan/report_viewer.js").toStdString());
    }
    return out;
}

void addReplay(std::string& h, const nlohmann::json& m, const std::string& runDir) {
    namespace fs = std::filesystem;
    h += "<h2>3D replay</h2>\n";
    // Only the run's own replay: a link out of the folder, or anything but a regular glTF
    // binary of at most 64 MiB, is not embedded (docs/security.md).
    std::string why;
    std::optional<std::string> glb;
    if (insideRunFolder(runDir, "replay.glb", why)) glb = sdk::readRegularFile((fs::path(runDir) / "replay.glb").string(), std::size_t(64) << 20, why);
    if (glb && glb->compare(0, 4, "glTF") != 0) {
        glb.reset();
        why = "not a glTF binary";
    }
    if (!glb) {
        h += "<p class=\"muted\" id=\"replay-missing\">No replay.glb in the run directory (" + escapeHtml(why) + ").</p>\n";
        return;
    }
    std::optional<std::string> script;
    std::string tried;
    for (const auto& path : viewerScriptCandidates()) {
        if ((script = sdk::readFile(path))) break;
        tried += (tried.empty() ? "" : ", ") + path;
    }
    const auto& r = m.value("replay", nlohmann::json::object());
    std::string note = "replay.glb: " + kib(glb->size()) + " (" + std::to_string(r.value("triangles", 0)) + " triangles in " +
                       std::to_string(r.value("meshes", 0)) + " meshes, " + std::to_string(r.value("samples", 0)) + " states" +
                       (r.value("stride", 1) > 1 ? ", every " + std::to_string(r.value("stride", 1)) + "th recorded" : std::string()) +
                       "); open it in any glTF viewer too.";
    if (!script) {
        h += "<p class=\"muted\" id=\"replay-missing\">The 3D viewer is not part of this report: its script was not found (" + escapeHtml(tried) +
             "; the build makes it with the target protoplan_viewer). " + escapeHtml(note) + "</p>\n";
        return;
    }
    h += R"(<div id="replay">
<div id="replay-controls"><button id="replay-play" type="button">Play</button>
<input id="replay-time" type="range" min="0" max="1000" value="0" aria-label="time"> <span id="replay-clock">0.000 s</span>
<label>speed <select id="replay-speed"><option value="0.25">0.25x</option><option value="0.5">0.5x</option><option value="1" selected>1x</option><option value="2">2x</option><option value="4">4x</option></select></label>
<label>obstacles <input id="replay-opacity" type="range" min="5" max="100" value="100" aria-label="obstacle opacity"></label>
<label>section <select id="replay-section-axis"><option value="off">off</option><option value="x">x</option><option value="y">y</option><option value="z">z</option></select></label>
<input id="replay-section" type="range" min="0" max="1000" value="500" aria-label="section position"> <label><input id="replay-section-flip" type="checkbox"> flip</label></div>
<canvas id="replay-canvas" width="960" height="540" style="width:960px;max-width:100%;height:auto;border:1px solid #ccc;background:#f7f7f5"></canvas>
<div id="replay-status" class="muted">Loading the 3D replay (needs JavaScript and WebGL)...</div>
)";
    h += "<p class=\"muted\">Drag to orbit, right-drag to pan, wheel to zoom. " + escapeHtml(note) + " Viewer: three.js, " + kib(script->size()) +
         ".</p></div>\n";
    h += "<script type=\"application/octet-stream\" id=\"replay-glb\">" + base64(*glb) + "</script>\n";
    h += "<script>" + scriptSafe(*script) + "</script>\n";
}

}  // namespace protoplan::app::report
