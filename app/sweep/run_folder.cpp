#include "sweep/run_folder.h"

#include "protoplan/util/io.h"
#include "report/provenance.h"

#include <filesystem>

namespace protoplan::app::sweep {
namespace {

namespace fs = std::filesystem;

std::optional<nlohmann::json> readJson(const fs::path& p) {
    const auto t = sdk::readFile(p.string());
    if (!t) return std::nullopt;
    try {
        return nlohmann::json::parse(*t);
    } catch (const nlohmann::json::exception&) {
        return std::nullopt;
    }
}

}  // namespace

RunFolder readRunFolder(const std::string& runDir, const std::string& studySha256, bool wantsReport) {
    RunFolder f;
    const fs::path dir(runDir);
    std::error_code ec;
    if (!fs::exists(dir / "metrics.json", ec)) {
        f.why = fs::exists(dir / "run.log", ec) ? "no metrics.json (the run stopped early; see its run.log)" : "never ran";
        return f;
    }
    const auto m = readJson(dir / "metrics.json");
    if (!m || !m->is_object() || !(*m)["status"].is_string()) {
        f.why = "metrics.json is not readable";
        return f;
    }
    f.metrics = *m;
    const std::string status = (*m)["status"];
    const std::string reason = m->value("reason", "");
    const std::string sha = m->contains("provenance") ? (*m)["provenance"].value("study_sha256", "") : "";
    if (sha != studySha256) f.why = "its study changed since it ran";
    else if (status == "interrupted") f.why = "interrupted (" + reason + ")";
    else if (reason.rfind("internal error", 0) == 0) f.why = reason;
    else if (!fs::exists(dir / "trajectory.json", ec)) f.why = "no trajectory.json";
    else if (wantsReport && !fs::exists(dir / "report.html", ec)) f.why = "no report.html";
    else f.complete = true;
    return f;
}

bool succeeded(const nlohmann::json& m) {
    if (!m.is_object() || m.value("status", "") != "reached_goal") return false;
    const nlohmann::json v = verified(m);
    return v.is_null() || v.get<bool>();
}

nlohmann::json verified(const nlohmann::json& m) {
    if (!m.is_object() || !m.contains("verification") || !m["verification"].is_object()) return nullptr;
    return m["verification"].value("valid", false);
}

nlohmann::json readAttempts(const std::string& runDir) {
    const auto j = readJson(fs::path(runDir) / "attempts.json");
    return j && j->is_array() ? *j : nlohmann::json::array();
}

std::string recordAttempt(const std::string& runDir, const std::string& backend, const TaskEnd& end, const std::string& result) {
    nlohmann::json all = readAttempts(runDir);
    nlohmann::json a = {{"ended", utcNow()}, {"backend", backend}, {"how", end.how}, {"seconds", end.seconds},
                        {"host", end.host}, {"result", result}, {"log", end.log}};
    if (end.exited) a["exit_code"] = end.exitCode;
    if (!end.job.empty()) a["job"] = end.job;
    all.push_back(std::move(a));
    return sdk::writeFileAtomically((fs::path(runDir) / "attempts.json").string(), all.dump(2) + "\n");
}

}  // namespace protoplan::app::sweep
