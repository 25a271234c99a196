#pragma once

// The report's 3D replay: the run's replay.glb embedded (base64) with the viewer script the
// build bundles from three.js (share/protoplan/report_viewer.js), so report.html stays one
// file that opens offline. Play/pause, a time slider, speed, orbit, obstacle opacity and a
// section plane (resources/viewer/viewer.js).

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace protoplan::app::report {

/// Where the viewer script is looked for, in order: $PROTOPLAN_REPORT_VIEWER, then beside the
/// executable (../share/protoplan/report_viewer.js, the build tree and an installation).
std::vector<std::string> viewerScriptCandidates();

/// Appends the section; without replay.glb or the viewer script it says what is missing.
void addReplay(std::string& html, const nlohmann::json& metrics, const std::string& runDir);

}  // namespace protoplan::app::report
