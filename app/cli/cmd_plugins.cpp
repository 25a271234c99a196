#include "cli/cli.h"
#include "cli/options.h"

#include "plugins/plugin_registry.h"

#include <nlohmann/json.hpp>

#include <cstdio>

namespace protoplan::app::cli {

nlohmann::json pluginsJson(const PluginRegistry& registry) {
    nlohmann::json providers = nlohmann::json::array();
    for (const auto& e : registry.providers())
        providers.push_back({{"kind", sdk::kindName(e.kind)},
                             {"name", e.name},
                             {"version", e.version},
                             {"library", e.library},
                             {"summary", e.info.summary},
                             {"capabilities", e.info.capabilities},
                             {"parameters", sdk::describeParams(e.info.parameters)}});
    nlohmann::json rejected = nlohmann::json::array();
    for (const auto& r : registry.rejections()) rejected.push_back({{"path", r.path}, {"reason", r.reason}});
    return {{"sdk", {{"major", PROTOPLAN_SDK_VERSION_MAJOR}, {"minor", PROTOPLAN_SDK_VERSION_MINOR}}},
            {"search_path", registry.searchedDirectories()},
            {"providers", providers},
            {"rejected", rejected}};
}

int cmdPlugins(const QStringList& args) {
    Options o("plugins [--json] [--plugin-dir DIR]", {});
    o.add({"json", "Print JSON for tools."});
    if (!o.parse(args)) return o.helped() ? kExitOk : kExitBadInput;
    PluginRegistry registry;
    registry.loadDirectories(PluginRegistry::searchPath(o.pluginDirs()));
    if (o.isSet("json")) {
        std::printf("%s\n", pluginsJson(registry).dump(2).c_str());
        return kExitOk;
    }
    std::printf("SDK %s; searched:", PROTOPLAN_SDK_VERSION_STRING);
    for (const auto& d : registry.searchedDirectories()) std::printf(" %s", d.c_str());
    std::printf("\n\nproviders:\n");
    for (const auto& e : registry.providers()) {
        std::printf("  %-10s %-18s %-8s %s\n", sdk::kindName(e.kind), e.name.c_str(), e.version.c_str(),
                    e.library.c_str());
        std::printf("      %s\n", e.info.summary.c_str());
        for (const auto& p : e.info.parameters) {
            std::string dflt = p.hasDefault() ? p.defaultValue.dump() : p.required() ? "required" : "optional";
            std::printf("      - %s (%s%s%s, %s): %s\n", p.name.c_str(), sdk::typeName(p.type).c_str(),
                        p.unit.empty() ? "" : ", ", p.unit.c_str(), dflt.c_str(), p.doc.c_str());
        }
    }
    std::printf("\nrejected:%s\n", registry.rejections().empty() ? " none" : "");
    for (const auto& r : registry.rejections()) std::printf("  %s\n      %s\n", r.path.c_str(), r.reason.c_str());
    return kExitOk;
}

}  // namespace protoplan::app::cli
