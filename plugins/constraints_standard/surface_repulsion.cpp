#include "surface_repulsion.h"

#include <cmath>
#include <sstream>

namespace protoplan::plugins::constraints_standard {
namespace {

// Closest approach we resolve: below it the force saturates rather than overflow.
constexpr double kMinDistance = 1e-7;

}  // namespace

double SurfaceRepulsion::magnitude(double k, double area, double d, double r) {
    if (d >= r) return 0;
    return k * area * (1.0 / std::max(d, kMinDistance) - 1.0 / r);
}

SurfaceRepulsion::SurfaceRepulsion(const sdk::SceneModel& model, double priority, const RepulsionOptions& o)
    : sdk::SoftConstraint(priority), model_(model), o_(o) {
    for (int b : model.robots[o.robot].bodies) {
        if (!model.bodies[b].mesh || model.bodies[b].mesh->empty()) continue;
        Part part;
        part.body = b;
        part.samples = sampleSurface(*model.bodies[b].mesh, o.spacing);
        part.clusters = clusterSamples(part.samples, o.threshold);
        parts_.push_back(std::move(part));
    }
    if (parts_.empty()) parts_.push_back({model.robots[o.robot].referenceBody, {}, {}});
    for (int b : o.obstacles) {
        Obstacle ob;
        ob.body = b;
        const auto& body = model.bodies[b];
        if (!o.exact) {
            // Cells of r/4, coarsened so that the grid holds at most about 8 million nodes.
            const sdk::Vec3 e = body.localBounds.extents().array() + 2 * o.threshold;
            double cell = o.fieldCell > 0 ? o.fieldCell : o.threshold / 4;
            while (o.fieldCell <= 0 && (e / cell).prod() > 8e6) cell *= 1.25;
            // The field holds distances up to 2r + 2 cells, so that clusters (radius <= r) can be
            // culled with one lookup; the interpolation is off by less than a cell.
            ob.field = std::make_unique<DistanceField>(
                DistanceField::cached(*body.mesh, body.meshHash, cell, 2 * o.threshold + 2 * cell, &ob.fromCache));
        }
        obstacles_.push_back(std::move(ob));
    }
}

std::string SurfaceRepulsion::describe() const {
    std::ostringstream os;
    os << "surface_repulsion(" << model_.robots[o_.robot].name << ", r " << o_.threshold << " m, " << sampleCount()
       << " samples";
    if (parts_.size() > 1) os << " on " << parts_.size() << " bodies";
    for (const auto& ob : obstacles_) {
        os << "; " << model_.bodies[ob.body].name;
        if (ob.field)
            os << ": field " << ob.field->dims()[0] << "x" << ob.field->dims()[1] << "x" << ob.field->dims()[2] << " cell "
               << ob.field->cell() << " m" << (ob.fromCache ? " from cache" : " built");
        else
            os << ": exact";
    }
    os << ")";
    return os.str();
}

std::size_t SurfaceRepulsion::sampleCount() const {
    std::size_t n = 0;
    for (const auto& p : parts_) n += p.samples.points.size();
    return n;
}

void SurfaceRepulsion::computeForces(const sdk::ForceContext& ctx, std::span<sdk::Wrench> wrenches) {
    for (const auto& part : parts_) repel(part, ctx, wrenches);
}

void SurfaceRepulsion::repel(const Part& part, const sdk::ForceContext& ctx, std::span<sdk::Wrench> wrenches) const {
    const int body = part.body;
    const auto& samples = part.samples;
    const sdk::Body& robot = model_.bodies[body];
    const sdk::Pose& rp = ctx.state.bodies[body].pose;
    const sdk::Aabb rbox = robot.localBounds.transformed(rp);
    const sdk::Vec3 com = rp.transformPoint(robot.centerOfMass);
    for (const auto& ob : obstacles_) {
        const sdk::Pose& op = ctx.state.bodies[ob.body].pose;
        const sdk::Aabb obox = model_.bodies[ob.body].localBounds.transformed(op).grown(o_.threshold);
        if (!obox.overlaps(rbox)) continue;  // quick reject
        // The overlap of the boxes, grown a hair: samples on a face that bounds the robot's box
        // must not fall out of it by rounding.
        const sdk::Aabb region = sdk::Aabb{obox.min.cwiseMax(rbox.min), obox.max.cwiseMin(rbox.max)}.grown(1e-9);
        const sdk::Pose inv = op.inverse();
        for (const auto& cl : part.clusters) {
            const sdk::Vec3 cw = rp.transformPoint(cl.center);
            if (!region.grown(cl.radius).overlaps({cw, cw})) continue;
            // The distance function is 1-Lipschitz: if the centre is at least r + radius away
            // (as far as the field knows; the field is exact at its nodes and clamped to r),
            // no sample of the cluster is nearer than r.
            if (ob.field) {
                const auto s = ob.field->sample(inv.transformPoint(cw));
                if (!s || s->distance >= o_.threshold + cl.radius + 2 * ob.field->cell()) continue;
            }
            for (int i = cl.first; i < cl.first + cl.count; ++i) {
                const sdk::Vec3 p = rp.transformPoint(samples.points[i]);
                if (!region.overlaps({p, p})) continue;
                const sdk::Vec3 q = inv.transformPoint(p);
                double d;
                sdk::Vec3 dir;
                if (ob.field) {
                    const auto s = ob.field->sample(q);
                    if (!s || s->distance >= o_.threshold || s->gradient.squaredNorm() < 1e-20) continue;
                    d = s->distance;
                    dir = s->gradient.normalized();
                } else {
                    // In the obstacle's own frame (identity pose): the same numbers as the field's.
                    sdk::PointResult c;
                    ctx.collision.closestPoint({ob.body, sdk::Pose{}, q, o_.threshold}, c);
                    if (!c.found() || c.distance <= 0) continue;
                    d = c.distance;
                    dir = (q - c.point) / c.distance;
                }
                const sdk::Vec3 f = magnitude(o_.coefficient, samples.areas[i], d, o_.threshold) * (op.orientation * dir);
                wrenches[body].force += f;
                wrenches[body].torque += (p - com).cross(f);
            }
        }
    }
}

sdk::ProviderInfo SurfaceRepulsionProvider::info() const {
    sdk::ProviderInfo i;
    i.name = "surface_repulsion";
    i.version = PROTOPLAN_PLUGIN_VERSION;
    i.summary = "soft: pushes a robot's surface away from obstacles closer than r, k a (1/d - 1/r) per sample";
    using sdk::ParamType;
    i.parameters = {
        sdk::param("robot", ParamType::RobotName, "the robot it pushes"),
        sdk::param("obstacles", ParamType::StringList, "bodies it is repelled from; empty = every obstacle")
            .withDefault(nlohmann::json::array()),
        sdk::param("priority", ParamType::Double, "scales the force").withDefault(1.0).range(0, 1),
        sdk::param("threshold", ParamType::Double, "r: no force at or beyond this distance").above(0).inUnit("m"),
        sdk::param("coefficient", ParamType::Double, "k, per unit of the robot's surface area").withDefault(1.0).atLeast(0).inUnit("N/m"),
        sdk::param("resolution", ParamType::Double, "spacing of the robot's surface samples").withDefault(0.002).above(0).inUnit("m"),
        sdk::param("method", ParamType::Enum, "distance field (cached) or exact point-mesh distances")
            .withDefault("field").oneOf({"field", "exact"}),
        sdk::param("field_cell", ParamType::Double, "grid spacing of the field; 0 = r/4, coarsened to at most ~8M nodes")
            .withDefault(0.0).atLeast(0).inUnit("m")};
    i.capabilities = {"soft"};
    return i;
}

std::unique_ptr<sdk::Constraint> SurfaceRepulsionProvider::create(const sdk::SceneModel& model, const sdk::ParamValues& params,
                                                                  sdk::Diagnostics& diag) const {
    RepulsionOptions o;
    o.robot = model.findRobot(params.getString("robot"));
    o.threshold = params.getDouble("threshold");
    o.coefficient = params.getDouble("coefficient");
    o.spacing = params.getDouble("resolution");
    o.exact = params.getString("method") == "exact";
    o.fieldCell = params.getDouble("field_cell");
    const auto names = params.getStringList("obstacles");
    if (names.empty()) {
        for (std::size_t b = 0; b < model.bodies.size(); ++b)
            if (model.bodies[b].role == sdk::BodyRole::Obstacle && model.bodies[b].solid) o.obstacles.push_back(int(b));
    }
    for (std::size_t k = 0; k < names.size(); ++k) {
        const int b = model.findBody(names[k]);
        if (b < 0 || model.bodies[b].robot == o.robot) {
            std::vector<std::string> valid;
            for (const auto& body : model.bodies)
                if (body.name != params.getString("robot")) valid.push_back(body.name);
            diag.error("/obstacles/" + std::to_string(k), "surface_repulsion: \"" + names[k] +
                                                              "\" is not a body it can be repelled from; valid: " + sdk::joinNames(valid));
            return nullptr;
        }
        o.obstacles.push_back(b);
    }
    return std::make_unique<SurfaceRepulsion>(model, params.getDouble("priority"), o);
}

}  // namespace protoplan::plugins::constraints_standard
