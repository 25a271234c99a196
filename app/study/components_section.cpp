// The study's components (dynamics, collision backend, solver, sampler, importers' parameters)
// and constraints, each checked against its provider's declared parameters.

#include "study/compilation.h"

namespace protoplan::app {
namespace {

using sdk::childPointer;
using sdk::param;
using sdk::ParamType;

bool looksLikeLibraryPath(const std::string& s) {
    return s.find('/') != std::string::npos || s.find(".so") != std::string::npos ||
           s.find(".dll") != std::string::npos || s.find(".dylib") != std::string::npos;
}

}  // namespace

sdk::ComponentSpec readComponent(StudyCompilation& c, const nlohmann::json& j, const std::string& ptr, sdk::ProviderKind kind,
                                 const std::string& what) {
    sdk::ComponentSpec spec;
    spec.pointer = ptr;
    const std::vector<std::string> available = c.registry.names(kind);
    std::string name;
    nlohmann::json params = nlohmann::json::object();
    if (j.is_string()) {
        name = j.get<std::string>();
    } else if (j.is_object()) {
        for (const char* k : {"library", "path", "plugin", "file"})
            if (j.contains(k))
                c.diag.error(childPointer(ptr, k), "a study names components by kind and name, never by a "
                                                  "library path (plugins are found in the plugin search "
                                                  "path); available " + what + ": " + sdk::joinNames(available));
        if (!j.contains("name") || !j["name"].is_string()) {
            c.diag.error(ptr, what + " component needs a \"name\" (string); available: " + sdk::joinNames(available));
            return spec;
        }
        name = j["name"].get<std::string>();
        params = j;
        for (const char* k : {"library", "path", "plugin", "file"}) params.erase(k);
    } else {
        c.diag.error(ptr, what + " component must be a provider name or {\"name\": ..., parameters}, got " +
                             std::string(j.type_name()) + "; available: " + sdk::joinNames(available));
        return spec;
    }
    spec.name = name;
    const ProviderEntry* e = c.registry.find(kind, name);
    if (!e) {
        const std::string p = j.is_object() ? childPointer(ptr, "name") : ptr;
        if (looksLikeLibraryPath(name))
            c.diag.error(p, "\"" + name + "\" looks like a library path; a study names components by kind "
                           "and name only (plugins are found in the plugin search path); available " +
                           what + ": " + sdk::joinNames(available));
        else
            c.diag.error(p, "unknown " + what + " \"" + name + "\"; available: " + sdk::joinNames(available));
        return spec;
    }
    spec.params = sdk::resolveParams(e->info.parameters, params, ptr, {"name"}, &c.names,
                                     what + " \"" + name + "\"", c.diag);
    return spec;
}

void readComponents(StudyCompilation& c, const nlohmann::json& j) {
    const std::vector<sdk::ParamSpec> specs = {
        param("dynamics", ParamType::Object, "dynamics provider"),
        param("collision", ParamType::Object, "collision backend"),
        param("solver", ParamType::Object, "hard-constraint solver"),
        param("sampler", ParamType::Object, "guiding-path sampler").withDefault("waypoints"),
        param("importers", ParamType::Object, "parameters of importers by name, {\"sdf_world\": {\"segments\": 64}}")
            .withDefault(nlohmann::json::object())};
    nlohmann::json shape = j;
    for (auto& [k, val] : shape.items())
        if (val.is_string()) val = nlohmann::json::object();
    sdk::resolveParams(specs, shape, "/components", {}, nullptr, "components", c.diag);
    if (j.contains("dynamics")) c.model->dynamics = readComponent(c, j["dynamics"], "/components/dynamics", sdk::ProviderKind::Dynamics, "dynamics");
    if (j.contains("collision")) c.model->collision = readComponent(c, j["collision"], "/components/collision", sdk::ProviderKind::Collision, "collision backend");
    if (j.contains("solver")) c.model->solver = readComponent(c, j["solver"], "/components/solver", sdk::ProviderKind::Solver, "solver");
    c.model->sampler = readComponent(c, j.contains("sampler") ? j["sampler"] : nlohmann::json("waypoints"),
                                "/components/sampler", sdk::ProviderKind::Sampler, "sampler");
}


void readImporterSettings(StudyCompilation& c, const nlohmann::json& j) {
    const std::string ptr = "/components/importers";
    if (!j.is_object()) return;  // the components reader reports the type
    const std::vector<std::string> available = c.registry.names(sdk::ProviderKind::Importer);
    for (const auto& [name, params] : j.items()) {
        const ProviderEntry* e = c.registry.find(sdk::ProviderKind::Importer, name);
        if (!e) {
            c.diag.error(childPointer(ptr, name), "unknown importer \"" + name + "\"; available: " + sdk::joinNames(available));
            continue;
        }
        const int before = c.diag.errorCount();
        sdk::ParamValues v = sdk::resolveParams(e->info.parameters, params, childPointer(ptr, name), {}, nullptr,
                                                "importer \"" + name + "\"", c.diag);
        if (c.diag.errorCount() == before) c.imports.parameters[name] = std::move(v);
    }
}

void readConstraints(StudyCompilation& c, const nlohmann::json& j) {
    const std::vector<std::string> available = c.registry.names(sdk::ProviderKind::Constraint);
    for (std::size_t i = 0; i < j.size(); ++i) {
        const auto& entry = j[i];
        const std::string ptr = childPointer("/constraints", i);
        if (!entry.is_object() || !entry.contains("type") || !entry["type"].is_string()) {
            c.diag.error(ptr, "a constraint is an object with a \"type\"; available types: " + sdk::joinNames(available));
            continue;
        }
        const std::string type = entry["type"].get<std::string>();
        const ProviderEntry* e = c.registry.find(sdk::ProviderKind::Constraint, type);
        if (!e) {
            c.diag.error(childPointer(ptr, "type"), "unknown constraint type \"" + type + "\"; available: " + sdk::joinNames(available));
            continue;
        }
        sdk::ConstraintSpec spec;
        spec.type = type;
        spec.pointer = ptr;
        spec.params = sdk::resolveParams(e->info.parameters, entry, ptr, {"type"}, &c.names,
                                         "constraint \"" + type + "\"", c.diag);
        c.model->constraints.push_back(std::move(spec));
    }
}


}  // namespace protoplan::app
