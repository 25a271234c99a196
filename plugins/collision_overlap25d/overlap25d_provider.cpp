#include "overlap25d_provider.h"

#include <cmath>
#include <limits>

namespace protoplan::plugins::collision_overlap25d {
namespace {

constexpr int kMinResolution = 4, kMaxResolution = 4096;

}  // namespace

sdk::ProviderInfo Overlap25dCollisionProvider::info() const {
    sdk::ProviderInfo i;
    i.name = "overlap25d";
    i.version = PROTOPLAN_PLUGIN_VERSION;
    i.summary = "conservative collision for deforming meshes: 2.5D overlap tests with OpenGL occlusion queries "
                "(OSMesa, or EGL on a GPU's driver), set-based culling, exact triangle tests";
    i.parameters = {
        sdk::param("resolution", sdk::ParamType::Int,
                   "pixels across the square view of each 2.5D overlap test (pixel size p = extent of the "
                   "common region / resolution; volumes are grown by sqrt(3) p / 2)")
            .withDefault(64)
            .range(kMinResolution, kMaxResolution),
        sdk::param("cull_min_pairs", sdk::ParamType::Int,
                   "candidate triangle pairs of a body pair (after box culling) above which the GPU culling "
                   "runs; at or below, the exact stage alone decides (0: cull every pair, as the seed does; "
                   "on llvmpipe the exact stage is faster up to far beyond the default)")
            .withDefault(1000000)
            .atLeast(0),
        sdk::param("leaf_pairs", sdk::ParamType::Int,
                   "the recursive culling hands a pair of sets to the exact stage once it has at most this "
                   "many triangle pairs")
            .withDefault(256)
            .atLeast(1),
        sdk::param("containment", sdk::ParamType::Bool,
                   "also report a body wholly inside a closed mesh (surfaces alone do not meet then)")
            .withDefault(true),
        sdk::param("context", sdk::ParamType::Enum,
                   "OpenGL context of the occlusion queries: \"osmesa\" (Mesa's llvmpipe off screen), \"egl\" "
                   "(EGL without a window: a GPU's driver, libEGL.so.1 loaded at run time), \"auto\" (EGL when its "
                   "GL_RENDERER is not a software rasteriser, else OSMesa); the world's statistics report the "
                   "context, GL_RENDERER and GL_VERSION")
            .withDefault("osmesa")
            .oneOf({"osmesa", "egl", "auto"})};
    i.capabilities = {"conservative", "deformable", "containment", "gpu_osmesa", "gpu_egl"};
    return i;
}

std::optional<Overlap25dOptions> readOverlap25dOptions(const sdk::ParamValues& params, sdk::Diagnostics& diag) {
    Overlap25dOptions o;
    const auto& j = params.json();
    bool ok = true;
    auto intParam = [&](const char* name, long long lo, long long hi, long long& out) {
        if (!j.is_object() || !j.contains(name)) return;
        const auto& v = j.at(name);
        const bool isInt = v.is_number_integer() || (v.is_number_float() && std::floor(v.get<double>()) == v.get<double>());
        if (!isInt || v.get<double>() < double(lo) || v.get<double>() > double(hi)) {
            diag.error(sdk::childPointer("", name),
                       std::string("overlap25d: parameter \"") + name + "\" must be an integer in [" +
                           std::to_string(lo) + ", " + std::to_string(hi) +
                           "], got " + v.dump());
            ok = false;
            return;
        }
        out = v.is_number_integer() ? v.get<long long>() : (long long)v.get<double>();
    };
    long long res = o.resolution, cull = o.cullMinPairs, leaf = o.leafPairs;
    intParam("resolution", kMinResolution, kMaxResolution, res);
    constexpr long long kHuge = 1000000000000000000LL;  // 1e18: no set of triangle pairs is larger
    intParam("cull_min_pairs", 0, kHuge, cull);
    intParam("leaf_pairs", 1, kHuge, leaf);
    if (j.is_object() && j.contains("containment")) {
        if (!j.at("containment").is_boolean()) {
            diag.error("/containment", "overlap25d: parameter \"containment\" must be true or false, got " + j.at("containment").dump());
            ok = false;
        } else {
            o.containment = j.at("containment").get<bool>();
        }
    }
    if (j.is_object() && j.contains("context")) {
        const auto& v = j.at("context");
        const auto kind = v.is_string() ? contextKindFromName(v.get<std::string>()) : std::nullopt;
        if (!kind) {
            diag.error("/context", "overlap25d: parameter \"context\" must be \"osmesa\", \"egl\" or \"auto\", got " +
                                       v.dump());
            ok = false;
        } else {
            o.context = *kind;
        }
    }
    if (j.is_object())
        for (const auto& [key, value] : j.items())
            if (key != "resolution" && key != "cull_min_pairs" && key != "leaf_pairs" && key != "containment" &&
                key != "context") {
                diag.error(sdk::childPointer("", key),
                           "overlap25d: unknown parameter \"" + key +
                               "\" (valid: resolution, cull_min_pairs, leaf_pairs, containment, context)");
                ok = false;
            }
    if (!ok) return std::nullopt;
    o.resolution = int(res);
    o.cullMinPairs = cull;
    o.leafPairs = leaf;
    return o;
}

sdk::CollisionCapabilities Overlap25dCollisionProvider::capabilities(const sdk::ParamValues& params) const {
    sdk::Diagnostics d;
    const auto o = readOverlap25dOptions(params, d);
    return {sdk::CollisionAccuracy::Conservative, false, o ? o->containment : true, true};
}

std::unique_ptr<sdk::CollisionWorld> createOverlap25dWorld(const sdk::SceneModel& model, const sdk::ParamValues& params,
                                                           const TesterFactory& factory, sdk::Diagnostics& diag) {
    const auto options = readOverlap25dOptions(params, diag);
    if (!options) return nullptr;
    for (std::size_t i = 0; i < model.bodies.size(); ++i)
        if ((!model.bodies[i].mesh || model.bodies[i].mesh->empty()) && !model.pairsOf(int(i)).empty()) {
            diag.error("", "overlap25d: body \"" + model.bodies[i].name + "\" has no triangles but is in a collision pair");
            return nullptr;
        }
    return makeOverlap25dWorld(model, *options, factory, diag);
}

std::unique_ptr<sdk::CollisionWorld> Overlap25dCollisionProvider::createWorld(const sdk::SceneModel& model,
                                                                              const sdk::ParamValues& params,
                                                                              sdk::Diagnostics& diag) const {
    return createOverlap25dWorld(model, params, nullptr, diag);
}

}  // namespace protoplan::plugins::collision_overlap25d
