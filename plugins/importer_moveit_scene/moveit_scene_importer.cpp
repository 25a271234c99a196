#include "moveit_scene_importer.h"

#include "protoplan/util/io.h"

#include <algorithm>
#include <cctype>
#include <filesystem>

namespace protoplan::plugins::importer_moveit_scene {
namespace {

namespace fs = std::filesystem;

constexpr int kMaxSegments = 4096;
constexpr int kMaxSubdivisions = 6;

// Values the study set (already checked against the declaration when the study names this
// importer; the host passes none for obstacle meshes, so the defaults are the usual case).
ReadOptions withOptions(ReadOptions o, const sdk::ParamValues& v) {
    const auto& j = v.json();
    auto integer = [&](const char* key, int lo, int hi, int& out) {
        if (j.contains(key) && j[key].is_number_integer() && j[key].get<long long>() >= lo && j[key].get<long long>() <= hi)
            out = int(j[key].get<long long>());
    };
    integer("segments", 3, kMaxSegments, o.tessellation.segments);
    integer("sphere_subdivisions", 0, kMaxSubdivisions, o.tessellation.sphereSubdivisions);
    if (j.contains("root_frame") && j["root_frame"].is_string()) o.rootFrame = j["root_frame"].get<std::string>();
    return o;
}

}  // namespace

bool MoveitSceneImporter::canImport(const sdk::ImportRequest& request) const {
    std::string ext = fs::path(request.file).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return ext == ".yaml" || ext == ".yml";
}

sdk::ImportResult MoveitSceneImporter::import(const sdk::ImportRequest& request) const {
    sdk::ImportResult result;
    if (!canImport(request)) return result;
    const std::string file = request.file.string();
    const auto text = sdk::readFile(file);
    if (!text) {
        std::error_code ec;
        result.status = fs::exists(request.file, ec) ? sdk::ImportStatus::Error : sdk::ImportStatus::NotFound;
        result.diagnostics.error("", "planning scene \"" + file + "\" " +
                                         (result.status == sdk::ImportStatus::NotFound ? "does not exist" : "cannot be read"));
        return result;
    }
    const ReadOptions options = withOptions(defaults_, request.options);
    sdk::Diagnostics diag;
    const ReadOutcome outcome = readPlanningScene(*text, file, options, result.scene, diag);
    if (outcome == ReadOutcome::NotAScene) return result;  // other YAML: not ours
    result.diagnostics = std::move(diag);
    if (request.scale != 1.0 || request.upAxis != sdk::UpAxis::Z)
        result.diagnostics.error("", "a MoveIt planning scene is in metres with +z up by definition; \"scale\" and "
                                     "\"up_axis\" do not apply to it");
    if (result.scene.name.empty()) result.scene.name = request.file.stem().string();
    result.status = outcome == ReadOutcome::Loaded && !result.diagnostics.hasErrors() ? sdk::ImportStatus::Loaded
                                                                                       : sdk::ImportStatus::Error;
    if (result.status != sdk::ImportStatus::Loaded) result.scene.bodies.clear();
    return result;
}

sdk::ProviderInfo MoveitSceneImporterProvider::info() const {
    sdk::ProviderInfo i;
    i.name = "moveit_scene";
    i.version = PROTOPLAN_PLUGIN_VERSION;
    i.summary = "MoveIt planning scenes (moveit_msgs/PlanningScene as YAML, *.yaml/*.yml): one closed body per collision "
                "object from its box, sphere, cylinder and cone primitives and meshes, placed by object pose and "
                "fixed_frame_transforms";
    i.parameters = {
        sdk::param("segments", sdk::ParamType::Int, "sides of the polygon that approximates cylinders and cones")
            .withDefault(32)
            .range(3, kMaxSegments),
        sdk::param("sphere_subdivisions", sdk::ParamType::Int,
                   "icosahedron subdivisions of spheres (20 * 4^n triangles; 3 gives 1280)")
            .withDefault(3)
            .range(0, kMaxSubdivisions),
        sdk::param("root_frame", sdk::ParamType::String,
                   "the planning frame: objects in it are placed as given unless fixed_frame_transforms places it")
            .withDefault("world")};
    i.capabilities = {"scene"};
    return i;
}

std::unique_ptr<sdk::Importer> MoveitSceneImporterProvider::create(const sdk::ParamValues& params) const {
    return std::make_unique<MoveitSceneImporter>(withOptions({}, params));
}

}  // namespace protoplan::plugins::importer_moveit_scene
