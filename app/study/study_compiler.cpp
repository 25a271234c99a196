// Compiling a study: the root object's keys, then its sections in the order they depend on
// each other — importers' parameters before anything is imported, the scene before the
// components and constraints (whose parameters may name its bodies), the outputs — and last the
// attachments and collision pairs, which need every body. Every section is read even when
// another is broken, so that one run reports every problem.

#include "study/compilation.h"

#include <algorithm>

namespace protoplan::app {
namespace {

using sdk::param;
using sdk::ParamType;

void readRoot(StudyCompilation& c) {
    const std::vector<sdk::ParamSpec> specs = {
        param("protoplan", ParamType::Int, "study format version (1)"),
        param("name", ParamType::String, "what the study is"),
        param("description", ParamType::String, "longer text for the report").withDefault(""),
        param("seed", ParamType::Int, "seed of the run's random number generator").withDefault(0).atLeast(0),
        param("scene", ParamType::Object, "robots and obstacles"),
        param("constraints", ParamType::Array, "soft and hard constraints").withDefault(nlohmann::json::array()),
        param("components", ParamType::Object, "dynamics, collision, solver and sampler providers"),
        param("simulation", ParamType::Object, "time step and limits").withDefault(nlohmann::json::object()),
        param("outputs", ParamType::Object, "what the run writes").withDefault(nlohmann::json::object()),
        param("base_dir", ParamType::String, "directory relative paths resolve against, relative to the study file").optional()};
    const auto& j = c.doc.json;
    sdk::ParamValues v = sdk::resolveParams(specs, j, "", {}, nullptr, "study", c.diag);
    if (j.contains("protoplan") && j["protoplan"].is_number_integer() && j["protoplan"].get<int>() != kStudyFormatVersion)
        c.diag.error("/protoplan", "unsupported study format version " + j["protoplan"].dump() + "; this program reads version " +
                                       std::to_string(kStudyFormatVersion));
    if (v.has("name") && v.get("name").is_string()) c.model->name = v.getString("name");
    if (v.has("seed") && v.get("seed").is_number_integer() && v.get("seed").get<std::int64_t>() >= 0)
        c.model->seed = v.get("seed").get<std::uint64_t>();
    const bool components = j.contains("components") && j["components"].is_object();
    if (components && j["components"].contains("importers")) readImporterSettings(c, j["components"]["importers"]);
    if (j.contains("scene") && j["scene"].is_object()) readScene(c, j["scene"]);
    if (components) readComponents(c, j["components"]);
    if (j.contains("constraints") && j["constraints"].is_array()) readConstraints(c, j["constraints"]);
    readSimulation(c, j.contains("simulation") ? j["simulation"] : nlohmann::json::object());
    readOutputs(c, j.contains("outputs") ? j["outputs"] : nlohmann::json::object());
    resolveAttachments(c);
    checkSceneLimits(c);
    assemblePairs(c);
}

}  // namespace

void StudyCompilation::addName(const std::string& name, const std::string& ptr) {
    if (std::find(names.bodies.begin(), names.bodies.end(), name) != names.bodies.end())
        diag.error(ptr, "duplicate name \"" + name + "\"; robots and obstacles need unique names");
    names.bodies.push_back(name);
}

namespace {

LoadedStudy compile(std::optional<StudyDocument> doc, const PluginRegistry& registry, LoadedStudy out) {
    if (!doc) return out;
    StudyCompilation c(*doc, registry, out.diagnostics);
    c.model->studyFile = doc->path;
    c.model->studyDir = doc->dir;
    c.model->studySha256 = doc->sha256;
    readRoot(c);
    if (!out.diagnostics.hasErrors()) {
        out.model = std::move(c.model);
        out.engine = std::move(c.engine);
        out.outputs = std::move(c.outputs);
    }
    out.filesRead = c.imports.filesRead();
    doc->locate(out.diagnostics);
    if (out.diagnostics.hasErrors()) out.model.reset();
    return out;
}

}  // namespace

LoadedStudy loadStudy(const std::string& path, const PluginRegistry& registry) {
    LoadedStudy out;
    auto doc = readStudyDocument(path, out.diagnostics);
    return compile(std::move(doc), registry, std::move(out));
}

LoadedStudy loadStudyText(const std::string& path, std::string text, const PluginRegistry& registry) {
    LoadedStudy out;
    auto doc = parseStudyDocument(path, std::move(text), out.diagnostics);
    return compile(std::move(doc), registry, std::move(out));
}

}  // namespace protoplan::app
