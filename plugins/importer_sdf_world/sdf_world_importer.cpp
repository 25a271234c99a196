#include "sdf_world_importer.h"

#include <algorithm>
#include <cctype>
#include <filesystem>

namespace protoplan::plugins::importer_sdf_world {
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
    integer("segments", 3, kMaxSegments, o.segments);
    integer("sphere_subdivisions", 0, kMaxSubdivisions, o.sphereSubdivisions);
    if (j.contains("plane_thickness") && j["plane_thickness"].is_number() && j["plane_thickness"].get<double>() > 0)
        o.planeThickness = j["plane_thickness"].get<double>();
    return o;
}

}  // namespace

bool SdfWorldImporter::canImport(const sdk::ImportRequest& request) const {
    std::string ext = fs::path(request.file).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return ext == ".world" || ext == ".sdf";
}

sdk::ImportResult SdfWorldImporter::import(const sdk::ImportRequest& request) const {
    sdk::ImportResult result;
    if (!canImport(request)) return result;
    std::error_code ec;
    if (!fs::is_regular_file(request.file, ec)) {
        result.status = fs::exists(request.file, ec) ? sdk::ImportStatus::Error : sdk::ImportStatus::NotFound;
        result.diagnostics.error("", "SDF file \"" + request.file.string() + "\" " +
                                         (result.status == sdk::ImportStatus::NotFound ? "does not exist" : "is not a file"));
        return result;
    }
    if (request.scale != 1.0 || request.upAxis != sdk::UpAxis::Z)
        result.diagnostics.error("", "an SDF world is in metres with +z up by definition; \"scale\" and \"up_axis\" do not "
                                     "apply to it");
    else
        readSdf(request, withOptions(defaults_, request.options), result.scene, result.diagnostics);
    if (result.scene.name.empty()) result.scene.name = request.file.stem().string();
    result.status = result.diagnostics.hasErrors() ? sdk::ImportStatus::Error : sdk::ImportStatus::Loaded;
    if (result.status != sdk::ImportStatus::Loaded) result.scene.bodies.clear();
    return result;
}

sdk::ProviderInfo SdfWorldImporterProvider::info() const {
    sdk::ProviderInfo i;
    i.name = "sdf_world";
    i.version = PROTOPLAN_PLUGIN_VERSION;
    i.summary = "Gazebo SDF worlds and models (*.world, *.sdf): one body per top-level model, inline or included "
                "(model:// against search roots and the world's ../models), from its links' collision boxes, "
                "cylinders, spheres, ellipsoids, planes and meshes, placed by the composed model, link and "
                "collision poses";
    i.parameters = {
        sdk::param("segments", sdk::ParamType::Int, "sides of the polygon that approximates cylinders")
            .withDefault(32)
            .range(3, kMaxSegments),
        sdk::param("sphere_subdivisions", sdk::ParamType::Int,
                   "icosahedron subdivisions of spheres and ellipsoids (20 * 4^n triangles; 3 gives 1280)")
            .withDefault(3)
            .range(0, kMaxSubdivisions),
        sdk::param("plane_thickness", sdk::ParamType::Double, "depth of the box a <plane> becomes, behind its surface")
            .inUnit("m")
            .withDefault(0.01)
            .above(0)};
    i.capabilities = {"scene"};
    return i;
}

std::unique_ptr<sdk::Importer> SdfWorldImporterProvider::create(const sdk::ParamValues& params) const {
    return std::make_unique<SdfWorldImporter>(withOptions({}, params));
}

}  // namespace protoplan::plugins::importer_sdf_world
