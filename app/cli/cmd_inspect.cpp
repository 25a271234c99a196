// `protoplan inspect MESH|STUDY [--json]`: what a mesh is (mesh_inspection.h), or for a study
// every body's summary and how far each collision pair is apart at the start.
#include "cli/cli.h"
#include "cli/options.h"

#include "engine/components.h"
#include "inspect/mesh_inspection.h"
#include "plugins/plugin_registry.h"
#include "protoplan/importer.h"
#include "study/study_loader.h"

#include <cstdio>
#include <filesystem>
#include <map>

namespace protoplan::app::cli {
namespace {

namespace fs = std::filesystem;

std::string num(double x) {
    char b[32];
    std::snprintf(b, sizeof b, "%.4g", x);
    return b;
}

// The file through the first importer that reads it; nothing, with the reason in `error`.
std::optional<sdk::Mesh> importMesh(const PluginRegistry& registry, const std::string& path, double scale, std::string& error) {
    std::error_code ec;
    if (!fs::exists(path, ec)) {
        error = path + ": no such file";
        return std::nullopt;
    }
    if (fs::is_directory(path, ec)) {
        error = path + ": is a directory; give a mesh file (OBJ, STL, PLY, glTF, DAE, ...) or a study (.json)";
        return std::nullopt;
    }
    sdk::ImportRequest req;
    req.file = path;
    req.scale = scale;
    req.searchRoots = {fs::path(path).parent_path()};
    std::vector<std::string> tried;
    for (const ProviderEntry* e : registry.all(sdk::ProviderKind::Importer)) {
        auto* provider = dynamic_cast<const sdk::ImporterProvider*>(e->provider);
        if (!provider) continue;
        auto importer = provider->create(sdk::ParamValues());
        tried.push_back(e->name);
        if (!importer->canImport(req)) continue;
        sdk::ImportResult r = importer->import(req);
        if (r.status == sdk::ImportStatus::NotHandled) continue;
        if (r.status != sdk::ImportStatus::Loaded) {
            error = path + ": importer " + e->name + " could not read it: " + (r.diagnostics.hasErrors() ? r.diagnostics.format() : "no reason given");
            while (!error.empty() && error.back() == '\n') error.pop_back();
            return std::nullopt;
        }
        sdk::Mesh merged;
        for (const auto& b : r.scene.bodies) sdk::append(merged, sdk::transformed(b.mesh, b.pose));
        return merged;
    }
    std::string names;
    for (const auto& t : tried) names += (names.empty() ? "" : ", ") + t;
    error = path + ": no importer reads this file (importers: " + (names.empty() ? "none loaded" : names) + ")";
    return std::nullopt;
}

int inspectOneMesh(const PluginRegistry& registry, const std::string& path, double scale, bool json) {
    std::string error;
    const auto mesh = importMesh(registry, path, scale, error);
    if (!mesh) {
        std::fprintf(stderr, "protoplan inspect: %s\n", error.c_str());
        return kExitBadInput;
    }
    const MeshInspection i = inspectMesh(*mesh);
    if (json) {
        nlohmann::json j = inspectionJson(i);
        j["file"] = path;
        j["scale"] = scale;
        std::printf("%s\n", j.dump(2).c_str());
    } else {
        std::printf("%s (scale %s):\n%s", path.c_str(), num(scale).c_str(), describeInspection(i).c_str());
    }
    return kExitOk;
}

int inspectStudy(const PluginRegistry& registry, const std::string& path, bool json) {
    LoadedStudy study = loadStudy(path, registry);
    if (!study.ok()) {
        std::fputs(formatDiagnostics(study.diagnostics).c_str(), stderr);
        std::fprintf(stderr, "%s: %d error(s); fix them (protoplan validate) to inspect the study\n", path.c_str(), study.diagnostics.errorCount());
        return kExitBadInput;
    }
    const sdk::SceneModel& model = *study.model;
    nlohmann::json out = {{"study", path}, {"name", model.name}, {"bodies", nlohmann::json::array()}};
    std::string text = path + ": \"" + model.name + "\", " + std::to_string(model.bodies.size()) + " bodies\n";
    // Bodies sharing a mesh (a chain's links) are inspected once.
    std::map<const sdk::Mesh*, nlohmann::json> seen;
    for (const auto& b : model.bodies) {
        nlohmann::json j;
        auto it = seen.find(b.mesh.get());
        if (it == seen.end()) {
            const MeshInspection i = inspectMesh(*b.mesh, 32);
            nlohmann::json s = inspectionJson(i);
            it = seen.emplace(b.mesh.get(), s).first;
        }
        j = it->second;
        j["name"] = b.name;
        j["role"] = b.role == sdk::BodyRole::Robot ? "robot" : "obstacle";
        if (b.robot >= 0) j["robot"] = model.robots[b.robot].name;
        if (!b.meshFile.empty()) j["mesh_file"] = b.meshFile;
        const sdk::Aabb world = b.localBounds.transformed(b.initialPose);
        if (!world.empty()) j["start_bounds"] = {{"min", {world.min.x(), world.min.y(), world.min.z()}}, {"max", {world.max.x(), world.max.y(), world.max.z()}}};
        out["bodies"].push_back(j);
        if (model.bodies.size() <= 60 || &b == &model.bodies.front() || &b == &model.bodies.back()) {
            text += "  " + std::string(b.role == sdk::BodyRole::Robot ? "robot" : "obstacle") + " " + b.name + ": " +
                    std::to_string(j.value("triangles", 0)) + " triangles, " + (j.value("closed", false) ? "closed" : "open") +
                    (j["volume_m3"].is_number() ? ", volume " + num(j["volume_m3"].get<double>()) + " m^3" : std::string()) +
                    ", " + std::to_string(j.value("boundary_edges", 0)) + " boundary / " + std::to_string(j.value("non_manifold_edges", 0)) +
                    " non-manifold edges, " + std::to_string(j.value("degenerate_triangles", 0)) + " degenerate";
            if (j.contains("free_space") && j["free_space"].contains("narrowest_passage"))
                text += "; narrowest passage radius " + num(j["free_space"]["narrowest_passage"]["radius"].get<double>());
            text += "\n";
        } else if (&b == &model.bodies[60]) {
            text += "  ... (" + std::to_string(model.bodies.size() - 61) + " more bodies; --json lists them all)\n";
        }
    }
    // Start clearances through the study's own collision backend.
    sdk::Diagnostics diag;
    auto components = createComponents(model, registry, diag);
    nlohmann::json clearances = nlohmann::json::array();
    if (components && components->collision && components->collision->capabilities().distance && !model.collisionPairs.empty()) {
        std::vector<sdk::Pose> poses;
        for (const auto& b : model.bodies) poses.push_back(b.initialPose);
        components->collision->update(poses);
        sdk::DistanceRequest req;
        sdk::DistanceResult res;
        components->collision->distance(req, res);
        std::vector<const sdk::PairDistance*> order;
        for (const auto& p : res.pairs) order.push_back(&p);
        std::stable_sort(order.begin(), order.end(), [](auto* a, auto* b) { return a->distance < b->distance; });
        text += "start clearances (" + std::to_string(order.size()) + " collision pairs, nearest first):\n";
        for (std::size_t k = 0; k < order.size(); ++k) {
            const auto& p = *order[k];
            const std::string a = model.bodies[p.pair.first].name, b = model.bodies[p.pair.second].name;
            clearances.push_back({{"a", a}, {"b", b}, {"distance_m", p.distance}, {"in_contact", p.penetrating}});
            if (k < 20) text += "  " + a + " - " + b + ": " + (p.penetrating ? std::string("in contact") : num(p.distance) + " m") + "\n";
        }
    } else {
        text += "start clearances: not measured (" +
                std::string(!components ? "the study's components could not be created: " + diag.format()
                                        : model.collisionPairs.empty() ? "no collision pairs" : "the collision backend does not measure distance") + ")\n";
    }
    out["start_clearances"] = clearances;
    if (json) std::printf("%s\n", out.dump(2).c_str());
    else std::fputs(text.c_str(), stdout);
    return kExitOk;
}

}  // namespace

int cmdInspect(const QStringList& args) {
    Options o("inspect MESH|STUDY [--json] [--scale S] [--plugin-dir DIR]", {"MESH|STUDY"});
    o.add({"json", "Print JSON."});
    o.add({"scale", "Multiplies a mesh file's units to get metres (0.001 for millimetres); default 1.", "S"});
    if (!o.parse(args)) return o.helped() ? kExitOk : kExitBadInput;
    const std::string path = o.positional(0);
    double scale = 1;
    if (o.isSet("scale")) {
        bool ok = false;
        scale = o.value("scale").toDouble(&ok);
        if (!ok || !(scale > 0)) {
            std::fprintf(stderr, "protoplan inspect: --scale must be a positive number, got \"%s\"\n", qPrintable(o.value("scale")));
            return kExitBadInput;
        }
    }
    PluginRegistry registry;
    registry.loadDirectories(PluginRegistry::searchPath(o.pluginDirs()));
    if (fs::path(path).extension() == ".json") return inspectStudy(registry, path, o.isSet("json"));
    return inspectOneMesh(registry, path, scale, o.isSet("json"));
}

}  // namespace protoplan::app::cli
