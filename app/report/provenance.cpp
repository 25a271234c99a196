#include "report/provenance.h"

#include "build_info.h"

#include <QString>
#include <QSysInfo>

#include <ctime>
#include <fstream>
#include <thread>

namespace protoplan::app {

std::string cpuModel() {
    std::ifstream in("/proc/cpuinfo");
    std::string line;
    while (std::getline(in, line))
        if (line.rfind("model name", 0) == 0) {
            const auto colon = line.find(':');
            if (colon != std::string::npos) return line.substr(line.find_first_not_of(" \t", colon + 1));
        }
    return "unknown";
}

std::string utcNow() {
    const std::time_t t = std::time(nullptr);
    std::tm tm{};
    gmtime_r(&t, &tm);
    char buf[32];
    std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
    return buf;
}

nlohmann::json provenance(const sdk::SceneModel& model, const PluginRegistry& registry,
                          const nlohmann::json& components, std::uint64_t seed,
                          const std::string& commandLine) {
    nlohmann::json rejected = nlohmann::json::array();
    for (const auto& r : registry.rejections()) rejected.push_back({{"path", r.path}, {"reason", r.reason}});
    return {{"program", "protoplan"},
            {"program_version", PROTOPLAN_PROGRAM_VERSION_STRING},
            {"sdk_version", PROTOPLAN_SDK_VERSION_STRING},
            {"abi", PROTOPLAN_ABI_TAG},
            {"git_revision", kGitRevision},
            {"build_type", kBuildType},
            {"components", components},
            {"seed", seed},
            {"host", QSysInfo::machineHostName().toStdString()},
            {"os", QSysInfo::prettyProductName().toStdString()},
            {"cpu", cpuModel()},
            {"hardware_threads", std::thread::hardware_concurrency()},
            {"date", utcNow()},
            {"study_file", model.studyFile},
            {"study_sha256", model.studySha256},
            {"command_line", commandLine},
            {"plugin_search_path", registry.searchedDirectories()},
            {"rejected_plugins", rejected}};
}

}  // namespace protoplan::app
