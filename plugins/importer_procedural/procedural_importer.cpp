#include "procedural_importer.h"

#include "shapes.h"
#include "thread.h"

#include "protoplan/util/io.h"
#include "protoplan/util/json_text.h"
#include "protoplan/util/pose_params.h"

#include <cmath>
#include <filesystem>
#include <map>

namespace protoplan::plugins::importer_procedural {
namespace {

/// The most triangles one shape file makes.
constexpr std::size_t kMaxShapeTriangles = 1'000'000;

using sdk::ParamType;
using sdk::param;

const std::map<std::string, std::vector<sdk::ParamSpec>>& kinds() {
    static const std::map<std::string, std::vector<sdk::ParamSpec>> k = {
        {"box", {param("size", ParamType::Vec3, "edge lengths, m")}},
        {"cylinder",
         {param("radius", ParamType::Double, "m").above(0), param("height", ParamType::Double, "m").above(0),
          param("segments", ParamType::Int, "sides").withDefault(32).range(3, 4096),
          param("rings", ParamType::Int, "bands the side is split into along the axis").withDefault(1).range(1, 100000)}},
        {"tube",
         {param("inner_radius", ParamType::Double, "m").above(0), param("outer_radius", ParamType::Double, "m").above(0),
          param("height", ParamType::Double, "m").above(0), param("segments", ParamType::Int, "sides").withDefault(32).range(3, 4096)}},
        {"hex_prism",
         {param("across_flats", ParamType::Double, "width across flats, m").above(0),
          param("height", ParamType::Double, "m").above(0)}},
        {"plate_with_hole",
         {param("size", ParamType::Array, "[x, y], m"), param("thickness", ParamType::Double, "m").above(0),
          param("hole_radius", ParamType::Double, "m").above(0),
          param("hole_center", ParamType::Array, "[x, y] in the plate, m").withDefault({0, 0}),
          param("segments", ParamType::Int, "sides of the hole").withDefault(32).range(3, 4096)}},
        {"threaded_rod",
         {param("diameter", ParamType::Double, "nominal (major) diameter d, ISO 68-1 basic profile").above(0).inUnit("m"),
          param("pitch", ParamType::Double, "P").above(0).inUnit("m"), param("length", ParamType::Double, "from z = 0 along +z").above(0).inUnit("m"),
          param("play", ParamType::Double, "radial clearance to the matching nut (the rod takes half); negative: an interference fit")
              .withDefault(1e-4).range(-1e-3, 1e-2).inUnit("m"),
          param("segments", ParamType::Int, "meridians per turn").withDefault(32).range(6, 1024)}},
        {"threaded_nut",
         {param("diameter", ParamType::Double, "nominal (major) diameter d of the thread").above(0).inUnit("m"),
          param("pitch", ParamType::Double, "P").above(0).inUnit("m"), param("length", ParamType::Double, "from z = 0 along +z").above(0).inUnit("m"),
          param("play", ParamType::Double, "radial clearance to the matching rod (the nut takes half); negative: an interference fit")
              .withDefault(1e-4).range(-1e-3, 1e-2).inUnit("m"),
          param("outer_radius", ParamType::Double, "of the nut's round outside").above(0).inUnit("m"),
          param("segments", ParamType::Int, "meridians per turn").withDefault(32).range(6, 1024)}},
        {"sphere",
         {param("radius", ParamType::Double, "m").above(0),
          param("subdivisions", ParamType::Int, "icosahedron subdivisions").withDefault(2).range(0, 6)}}};
    return k;
}

std::vector<std::string> kindNames() {
    std::vector<std::string> out;
    for (const auto& [k, v] : kinds()) out.push_back(k);
    return out;
}

std::optional<Eigen::Vector2d> vec2(const nlohmann::json& j) {
    if (!j.is_array() || j.size() != 2 || !j[0].is_number() || !j[1].is_number()) return std::nullopt;
    return Eigen::Vector2d(j[0].get<double>(), j[1].get<double>());
}

std::optional<sdk::Mesh> part(const std::string& kind, const sdk::ParamValues& v, const std::string& ptr,
                              sdk::Diagnostics& diag) {
    if (kind == "box") return box(v.getVec3("size"));
    if (kind == "cylinder")
        return cylinder(v.getDouble("radius"), v.getDouble("height"), int(v.getInt("segments")), int(v.getInt("rings")));
    if (kind == "hex_prism") return hexPrism(v.getDouble("across_flats"), v.getDouble("height"));
    if (kind == "sphere") return sphere(v.getDouble("radius"), int(v.getInt("subdivisions")));
    if (kind == "threaded_rod" || kind == "threaded_nut") {
        ThreadSpec t{v.getDouble("diameter"), v.getDouble("pitch"), v.getDouble("length"), v.getDouble("play"), int(v.getInt("segments"))};
        const double depth = 5.0 / 8.0 * std::sqrt(3.0) / 2 * t.pitch;
        if (t.diameter / 2 - depth - t.play <= 0) {
            diag.error(ptr + "/pitch", kind + ": the thread is deeper than the rod's radius (the minor diameter d - 1.0825 P must be positive)");
            return std::nullopt;
        }
        if (kind == "threaded_rod") return threadedRod(t);
        if (v.getDouble("outer_radius") <= t.diameter / 2 + t.play) {
            diag.error(ptr + "/outer_radius", "threaded_nut: outer_radius must exceed the thread's major radius d / 2 + play");
            return std::nullopt;
        }
        return threadedNut(t, v.getDouble("outer_radius"));
    }
    if (kind == "tube") {
        if (v.getDouble("inner_radius") >= v.getDouble("outer_radius")) {
            diag.error(ptr + "/inner_radius", "tube: inner_radius must be smaller than outer_radius");
            return std::nullopt;
        }
        return tube(v.getDouble("inner_radius"), v.getDouble("outer_radius"), v.getDouble("height"), int(v.getInt("segments")));
    }
    const auto size = vec2(v.get("size")), center = vec2(v.get("hole_center"));
    if (!size || (size->array() <= 0).any()) {
        diag.error(ptr + "/size", "plate_with_hole: size must be [x, y] with positive lengths, got " + v.get("size").dump());
        return std::nullopt;
    }
    if (!center) {
        diag.error(ptr + "/hole_center", "plate_with_hole: hole_center must be [x, y], got " + v.get("hole_center").dump());
        return std::nullopt;
    }
    const double r = v.getDouble("hole_radius");
    if ((center->array().abs() + r >= 0.5 * size->array()).any()) {
        diag.error(ptr + "/hole_radius", "plate_with_hole: the hole must lie inside the plate (with its radius)");
        return std::nullopt;
    }
    return plateWithHole(*size, v.getDouble("thickness"), r, *center, int(v.getInt("segments")));
}

// About how many triangles a part makes (an upper estimate, from its dimensions alone).
double estimateTriangles(const std::string& kind, const sdk::ParamValues& v) {
    auto i = [&](const char* k) { return double(v.getInt(k)); };
    if (kind == "box") return 12;
    if (kind == "hex_prism") return 24;
    if (kind == "cylinder") return i("segments") * (2 * i("rings") + 2);
    if (kind == "tube") return i("segments") * 8;
    if (kind == "plate_with_hole") return i("segments") * 8 + 16;
    if (kind == "sphere") return 20 * std::pow(4.0, i("subdivisions"));
    // threads: per turn and meridian a few profile points, each two triangles on each surface
    return (v.getDouble("length") / v.getDouble("pitch") + 2) * i("segments") * 48;
}

}  // namespace

bool ProceduralImporter::canImport(const sdk::ImportRequest& request) const {
    const std::string name = request.file.filename().string();
    return name.size() > 11 && name.compare(name.size() - 11, 11, ".shape.json") == 0;
}

std::optional<sdk::Mesh> ProceduralImporter::build(const nlohmann::json& j, sdk::Diagnostics& diag) {
    const int before = diag.errorCount();
    const std::vector<sdk::ParamSpec> rootSpecs = {param("protoplan_shape", ParamType::Int, "format version (1)").range(1, 1),
                                                   param("description", ParamType::String, "what it is").withDefault(""),
                                                   param("parts", ParamType::Array, "the parts")};
    const sdk::ParamValues root = sdk::resolveParams(rootSpecs, j, "", {}, nullptr, "shape", diag);
    if (diag.errorCount() != before) return std::nullopt;
    const auto& parts = root.get("parts");
    if (parts.empty()) diag.error("/parts", "a shape needs at least one part; kinds: " + sdk::joinNames(kindNames()));
    sdk::Mesh mesh;
    double estimated = 0;
    for (std::size_t i = 0; i < parts.size(); ++i) {
        const std::string ptr = sdk::childPointer("/parts", i);
        const auto& p = parts[i];
        std::vector<std::string> found;
        if (p.is_object())
            for (const auto& [k, v] : kinds())
                if (p.contains(k)) found.push_back(k);
        if (found.size() != 1) {
            diag.error(ptr, "a part names exactly one kind (" + sdk::joinNames(kindNames()) + ") besides its pose keys");
            continue;
        }
        const std::string kind = found.front();
        sdk::ParamValues pv;
        const int pb = diag.errorCount();
        const sdk::Pose pose = sdk::parsePose(p, ptr, "part", {param(kind, ParamType::Object, "dimensions")}, diag, &pv);
        if (diag.errorCount() != pb) continue;
        const sdk::ParamValues dims = sdk::resolveParams(kinds().at(kind), p[kind], ptr + "/" + kind, {}, nullptr, kind, diag);
        if (diag.errorCount() != pb) continue;
        // The cost before it is paid: a thread of a nanometre pitch, a cylinder of 100,000 rings
        // of 4,096 sides, are refused rather than built.
        estimated += estimateTriangles(kind, dims);
        if (!(estimated <= double(kMaxShapeTriangles))) {
            diag.error(ptr + "/" + kind, kind + ": the shape would have about " + std::to_string(std::llround(std::min(estimated, 1e18))) +
                                             " triangles with this part; a shape file makes at most " +
                                             std::to_string(kMaxShapeTriangles) + " (fewer segments or rings, a coarser pitch)");
            return std::nullopt;
        }
        if (auto m = part(kind, dims, ptr + "/" + kind, diag)) sdk::append(mesh, sdk::transformed(*m, pose));
    }
    if (diag.errorCount() != before) return std::nullopt;
    return mesh;
}

sdk::ImportResult ProceduralImporter::import(const sdk::ImportRequest& request) const {
    sdk::ImportResult result;
    const std::string file = request.file.string();
    if (!canImport(request)) return result;
    const auto text = sdk::readFile(file);
    if (!text) {
        result.status = std::filesystem::exists(request.file) ? sdk::ImportStatus::Error : sdk::ImportStatus::NotFound;
        result.diagnostics.error("", "shape file \"" + file + "\" " +
                                         (result.status == sdk::ImportStatus::NotFound ? "does not exist" : "cannot be read"));
        return result;
    }
    sdk::JsonLimits limits;
    limits.maxBytes = std::size_t(4) << 20;
    limits.maxDepth = 16;
    limits.what = "a shape file";
    const sdk::JsonText source(*text, limits);
    if (!source.ok()) {
        result.status = sdk::ImportStatus::Error;
        for (const auto& p : source.problems()) result.diagnostics.add({sdk::Severity::Error, file, p.pos.line, p.pos.column, p.pointer, p.message});
        return result;
    }
    sdk::Diagnostics diag;
    auto mesh = build(source.json(), diag);
    if (!mesh) {
        // Place the problems in the shape file itself.
        for (auto d : diag.items()) {
            const auto pos = source.value(d.pointer);
            d.file = file;
            d.line = pos.line;
            d.column = pos.column;
            result.diagnostics.add(std::move(d));
        }
        result.status = sdk::ImportStatus::Error;
        return result;
    }
    sdk::Pose up;
    if (request.upAxis == sdk::UpAxis::Y) up.orientation = sdk::Quat(Eigen::AngleAxisd(M_PI / 2, sdk::Vec3::UnitX()));
    sdk::ImportedBody body;
    body.name = request.file.stem().stem().string();
    body.mesh = sdk::transformed(*mesh, up, request.scale);
    result.scene.bodies.push_back(std::move(body));
    result.status = sdk::ImportStatus::Loaded;
    return result;
}

sdk::ProviderInfo ProceduralImporterProvider::info() const {
    sdk::ProviderInfo i;
    i.name = "procedural";
    i.version = PROTOPLAN_PLUGIN_VERSION;
    i.summary = "closed meshes from *.shape.json part lists: box, cylinder, tube, hex_prism, plate_with_hole, sphere, threaded_rod, threaded_nut";
    i.capabilities = {"shape.json"};
    return i;
}

std::unique_ptr<sdk::Importer> ProceduralImporterProvider::create(const sdk::ParamValues&) const {
    return std::make_unique<ProceduralImporter>();
}

}  // namespace protoplan::plugins::importer_procedural
