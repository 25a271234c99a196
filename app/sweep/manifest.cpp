#include "sweep/manifest.h"

#include "protoplan/util/io.h"

#include <filesystem>

namespace protoplan::app::sweep {

nlohmann::json manifestJson(const SweepFile& f, const std::vector<Variant>& variants) {
    nlohmann::json axes = nlohmann::json::array();
    for (const auto& a : f.axes) {
        const char* mode = a.mode == AxisMode::Add ? "add" : a.mode == AxisMode::Multiply ? "multiply" : "set";
        axes.push_back({{"name", a.name}, {"pointers", a.pointers}, {"mode", mode}, {"values", a.values}});
    }
    nlohmann::json vs = nlohmann::json::array();
    for (const auto& v : variants) {
        nlohmann::json values = nlohmann::json::array();
        for (std::size_t a = 0; a < f.axes.size(); ++a) values.push_back(f.axes[a].values[v.valueIndex[a]]);
        vs.push_back({{"id", v.id}, {"values", values}, {"study_sha256", v.studySha256}, {"wants_report", v.wantsReport}});
    }
    return {{"format", kManifestFormat},
            {"version", 1},
            {"name", f.name},
            {"description", f.description},
            {"sweep_file", f.path},
            {"sweep_sha256", f.sha256},
            {"study", f.studyPath},
            {"combine", f.zip ? "zip" : "grid"},
            {"axes", axes},
            {"variants", vs}};
}

std::string recordSession(const std::string& outDir, const std::string& backend, int slots, std::size_t variants,
                          const BatchSummary& s, const std::vector<BatchResult>& results, const std::string& started) {
    const std::string path = (std::filesystem::path(outDir) / "sessions.json").string();
    nlohmann::json all = nlohmann::json::array();
    if (const auto t = sdk::readFile(path)) try {
            all = nlohmann::json::parse(*t);
            if (!all.is_array()) all = nlohmann::json::array();
        } catch (const nlohmann::json::exception&) {
        }
    std::size_t skipped = 0, complete = 0;
    for (const auto& r : results) {
        skipped += r.skipped;
        complete += r.folder.complete;
    }
    all.push_back({{"started", started},
                   {"backend", backend},
                   {"slots", slots},
                   {"variants", variants},
                   {"skipped", skipped},
                   {"attempts", s.ran},
                   {"complete", complete},
                   {"wall_s", s.wallSeconds},
                   {"task_s", s.taskSeconds},
                   {"stopped", s.stopped},
                   {"error", s.error}});
    return sdk::writeFileAtomically(path, all.dump(2) + "\n");
}

}  // namespace protoplan::app::sweep
