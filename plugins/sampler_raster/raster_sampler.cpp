#include "raster_sampler.h"

#include "protoplan/diagnostics.h"

namespace protoplan::plugins::sampler_raster {
namespace {

const char* const kOwner = "sampler \"raster_strokes\"";

RegionSurface surfaceOf(const sdk::Body& body, const sdk::SurfaceRegion& region) {
    return placeRegion(*body.mesh, sdk::regionTriangles(*body.mesh, region), body.initialPose);
}

}  // namespace

std::string RasterSampler::where() const {
    return "region \"" + region_.name + "\" of \"" + model_.bodies[std::size_t(target_)].name + "\"";
}

RasterLayout RasterSampler::layout(const sdk::Termination& stop) const {
    return layRasterStrokes(surfaceOf(model_.bodies[std::size_t(target_)], region_), options_, stop);
}

sdk::SamplerResult RasterSampler::doPlan(sdk::SamplerQuery& query) {
    sdk::SamplerResult result;
    const sdk::Body& body = model_.bodies[std::size_t(target_)];
    if (!body.motion.isStatic()) {
        result.message = "target \"" + body.name + "\" moves (its motion script is not static); raster strokes are laid once, on "
                         "a static body at its initial pose";
        return result;
    }
    const RegionSurface surface = surfaceOf(body, region_);
    if (surface.triangles.empty()) {
        result.message = where() + " has no triangles: none of the body's " + std::to_string(body.mesh->triangleCount()) +
                         " has its centroid in the region's box and its normal within max_angle of facing";
        return result;
    }
    const RasterLayout l = layRasterStrokes(surface, options_, query.termination);
    if (l.status != RasterLayout::Status::Laid) {
        result.status = l.status == RasterLayout::Status::Interrupted ? sdk::SamplerStatus::Interrupted : sdk::SamplerStatus::NotFound;
        result.message = where() + ": " + l.message;
        return result;
    }
    result.status = sdk::SamplerStatus::Found;
    result.path.milestones = l.milestones;
    result.message = where() + ": " + l.message;
    return result;
}

sdk::ProviderInfo RasterSamplerProvider::info() const {
    sdk::ProviderInfo i;
    i.name = "raster_strokes";
    i.version = PROTOPLAN_PLUGIN_VERSION;
    i.summary = "paint-spray raster strokes over a named surface region of a static body, at a stand-off along the normal";
    using sdk::ParamType;
    i.parameters = {
        sdk::param("target", ParamType::BodyName, "the static obstacle whose surface is painted"),
        sdk::param("region", ParamType::String, "the name of one of the target's surface regions"),
        sdk::param("standoff", ParamType::Double, "tool point from the surface along its normal").above(0).inUnit("m"),
        sdk::param("spray_width", ParamType::Double, "width of the spray footprint on the surface").above(0).inUnit("m"),
        sdk::param("overlap", ParamType::Double, "share of the spray width neighbouring strokes overlap; spacing = spray_width (1 - overlap)")
            .withDefault(0.25).range(0, 0.9),
        sdk::param("direction", ParamType::Vec3,
                   "stroke direction (world), projected onto the plane perpendicular to the region's mean normal; default: the "
                   "region's long axis in that plane")
            .optional(),
        sdk::param("step", ParamType::Double, "largest milestone spacing along a stroke and between strokes; default: spacing / 2")
            .optional().above(0).inUnit("m"),
        sdk::param("normal_radius", ParamType::Double,
                   "the normal is the area-weighted mean over the region triangles with their centroid this close to the hit "
                   "point (and the hit one); default: spray_width / 2")
            .optional().atLeast(0).inUnit("m")};
    i.capabilities = {"deterministic", "surface-region"};
    return i;
}

std::unique_ptr<sdk::Sampler> RasterSamplerProvider::create(const sdk::SceneModel& model, const sdk::ParamValues& params,
                                                            sdk::Diagnostics& diag) const {
    const std::string targetName = params.getString("target");
    const int target = model.findBody(targetName);
    std::vector<std::string> obstacles;
    for (const auto& b : model.bodies)
        if (b.role == sdk::BodyRole::Obstacle) obstacles.push_back(b.name);
    if (target < 0) {
        std::vector<std::string> bodies;
        for (const auto& b : model.bodies) bodies.push_back(b.name);
        diag.error("/target", std::string(kOwner) + ": no body named \"" + targetName + "\"; bodies in this study: " + sdk::joinNames(bodies));
        return nullptr;
    }
    const sdk::Body& body = model.bodies[std::size_t(target)];
    if (body.role == sdk::BodyRole::Robot) {
        diag.error("/target", std::string(kOwner) + ": \"" + targetName + "\" is a robot body; the target must be an obstacle: " +
                                  sdk::joinNames(obstacles));
        return nullptr;
    }
    if (!body.mesh) {
        diag.error("/target", std::string(kOwner) + ": \"" + targetName + "\" has no mesh");
        return nullptr;
    }
    const std::string regionName = params.getString("region");
    const sdk::SurfaceRegion* region = body.findRegion(regionName);
    if (!region) {
        std::vector<std::string> names;
        for (const auto& r : body.regions) names.push_back(r.name);
        diag.error("/region", std::string(kOwner) + ": body \"" + targetName + "\" has no region named \"" + regionName +
                                  "\"; its regions: " + sdk::joinNames(names));
        return nullptr;
    }
    RasterOptions o;
    o.standoff = params.getDouble("standoff");
    const double spray = params.getDouble("spray_width");
    o.spacing = spray * (1 - params.getDouble("overlap"));
    o.step = params.has("step") ? params.getDouble("step") : o.spacing / 2;
    o.normalRadius = params.has("normal_radius") ? params.getDouble("normal_radius") : spray / 2;
    if (params.has("direction")) {
        const sdk::Vec3 d = params.getVec3("direction");
        if (!(d.norm() > 0)) {
            diag.error("/direction", std::string(kOwner) + ": direction must not be [0, 0, 0]");
            return nullptr;
        }
        // Checked here too when the region has a normal, so the error points into the study.
        const RegionSurface s = surfaceOf(body, *region);
        if (const auto n = s.meanNormal(); n && !strokeDirection(s, *n, d)) {
            diag.error("/direction", std::string(kOwner) + ": direction is parallel to the mean normal of region \"" + regionName +
                                         "\" of \"" + targetName + "\"; give one along the surface");
            return nullptr;
        }
        o.direction = d;
    }
    return std::make_unique<RasterSampler>(model, target, *region, o);
}

}  // namespace protoplan::plugins::sampler_raster
