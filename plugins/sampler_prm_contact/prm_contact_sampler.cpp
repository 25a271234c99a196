#include "prm_contact_sampler.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

namespace protoplan::plugins::sampler_prm_contact {
namespace {

std::string num(double x) {
    char b[32];
    std::snprintf(b, sizeof b, "%.6g", x);
    return b;
}

std::vector<sdk::ParamSpec> localParams() {
    using sdk::ParamType;
    return {
        sdk::param("cable_radius", ParamType::Double, "radius of the sphere the segments must be free for; 0 = the reference body's bounding radius")
            .withDefault(0.0).atLeast(0).inUnit("m"),
        sdk::param("clearance", ParamType::Double, "d': the clearance a milestone needs; 0 = cable_radius").withDefault(0.0).atLeast(0).inUnit("m"),
        sdk::param("radius", ParamType::Double, "connection radius of the local planner; 0 = automatic (README)").withDefault(0.0).atLeast(0).inUnit("m"),
        sdk::param("resolution", ParamType::Double, "segment sample spacing; 0 = half the cable radius").withDefault(0.0).atLeast(0).inUnit("m"),
        sdk::param("bounds_min", ParamType::Vec3, "milestone box; default: the scene's box (obstacles, start, goal)").optional().inUnit("m"),
        sdk::param("bounds_max", ParamType::Vec3, "milestone box; default: the scene's box (obstacles, start, goal)").optional().inUnit("m")};
}

// Shared parameter reading and the checks create() can make; false (with an error) when refused.
bool readLocal(const sdk::ParamValues& params, const std::string& who, SamplerSettings& s, sdk::Diagnostics& diag) {
    s.cableRadius = params.getDouble("cable_radius");
    s.clearance = params.getDouble("clearance");
    s.radius = params.getDouble("radius");
    s.resolution = params.getDouble("resolution");
    if (params.has("bounds_min") != params.has("bounds_max")) {
        diag.error("", "sampler \"" + who + "\": give both bounds_min and bounds_max, or neither");
        return false;
    }
    if (params.has("bounds_min")) {
        s.bounds = {params.getVec3("bounds_min"), params.getVec3("bounds_max")};
        if ((s.bounds.min.array() >= s.bounds.max.array()).any()) {
            diag.error("", "sampler \"" + who + "\": bounds_min must be below bounds_max on every axis");
            return false;
        }
    }
    if (s.clearance > 0 && s.cableRadius > 0 && s.clearance < s.cableRadius) {
        diag.error("", "sampler \"" + who + "\": clearance (" + num(s.clearance) + " m) is below cable_radius (" + num(s.cableRadius) +
                           " m): milestones would be closer to the walls than the cable may come");
        return false;
    }
    return true;
}

}  // namespace

sdk::SamplerResult PrmContactSampler::doPlan(sdk::SamplerQuery& q) {
    figures_.clear();
    sdk::SamplerResult result;
    const std::string who = s_.contact ? "prm_contact" : "prm_random";
    const auto& robot = model_.robots[q.robot];
    const int body = robot.referenceBody;
    Obstacles obstacles;
    for (int i = 0; i < int(model_.bodies.size()); ++i) {
        const auto& b = model_.bodies[i];
        if (i == body || b.robot >= 0 || !b.solid || !b.mesh) continue;
        const std::pair pair{std::min(i, body), std::max(i, body)};
        if (std::find(model_.collisionPairs.begin(), model_.collisionPairs.end(), pair) == model_.collisionPairs.end()) continue;
        obstacles.add(sdk::transformed(*b.mesh, b.initialPose), b.closed);
    }
    const sdk::Vec3 start = q.start.position, goal = robot.goal.position;
    // Resolve the automatic values.
    LocalPlannerOptions lo;
    lo.cableRadius = s_.cableRadius > 0 ? s_.cableRadius : model_.bodies[body].boundingRadius;
    if (!(lo.cableRadius > 0)) {
        result.message = who + ": the cable radius is zero (give cable_radius)";
        return result;
    }
    lo.clearance = s_.clearance > 0 ? s_.clearance : lo.cableRadius;
    if (lo.clearance < lo.cableRadius) {
        result.message = who + ": clearance (" + num(lo.clearance) + " m) is below the cable radius (" + num(lo.cableRadius) + " m)";
        return result;
    }
    lo.bounds = s_.bounds;
    if (lo.bounds.empty()) {
        lo.bounds = obstacles.bounds();
        lo.bounds.extend(start);
        lo.bounds.extend(goal);
    }
    const double extent = lo.bounds.extents().maxCoeff();
    if (!(extent > 0)) {
        result.message = who + ": the milestone box is empty (no obstacles, start at the goal; give bounds_min/bounds_max)";
        return result;
    }
    lo.resolution = s_.resolution > 0 ? s_.resolution : 0.5 * lo.cableRadius;
    const double spacing = s_.edgeSpacing > 0 ? s_.edgeSpacing : extent / 16;
    lo.radius = s_.radius > 0 ? s_.radius : (s_.contact ? 2.5 * spacing : extent / 8);
    PlanReport r;
    if (s_.contact) {
        ContactOptions o;
        o.local = lo;
        o.offset = s_.offset > 0 ? s_.offset : 2 * lo.clearance;
        if (o.offset < lo.clearance) {
            result.message = who + ": offset d (" + num(o.offset) + " m) is below the clearance d' (" + num(lo.clearance) +
                             " m): every pushed-off candidate would be rejected";
            return result;
        }
        o.edgeSpacing = spacing;
        o.planes.angleTolerance = s_.angleToleranceDeg * M_PI / 180;
        o.planes.distanceTolerance = s_.distanceTolerance;
        o.planes.minArea = s_.minPlaneArea;
        o.patchTolerance = s_.patchTolerance > 0 ? s_.patchTolerance : s_.distanceTolerance;
        o.rayRounds = s_.rayRounds;
        o.rayCount = s_.rayCount;
        o.mergeDistance = 0.5 * spacing;
        if (obstacles.empty()) {
            result.message = who + ": no obstacles collide with the reference body, so there are no planes to sample near";
            return result;
        }
        r = planContact(obstacles, start, goal, o, q.rng, q.termination);
    } else {
        RandomOptions o;
        o.local = lo;
        o.samples = s_.samples;
        r = planRandom(obstacles, start, goal, o, q.rng, q.termination);
    }
    result.status = r.status == PlanStatus::Found ? sdk::SamplerStatus::Found
                    : r.status == PlanStatus::Interrupted ? sdk::SamplerStatus::Interrupted
                                                          : sdk::SamplerStatus::NotFound;
    result.message = who + ": " + r.message;
    if (r.status == PlanStatus::Found) result.path.milestones = r.path;
    const Roadmap& m = r.roadmap;
    figures_ = {{"milestones", "Roadmap milestones", "", double(m.nodes.size())},
                {"edges", "Roadmap edges", "", double(m.edgeCount())},
                {"corner_milestones", "Corner milestones", "", double(m.count(MilestoneKind::Corner))},
                {"edge_milestones", "Edge milestones", "", double(m.count(MilestoneKind::Edge))},
                {"ray_milestones", "Ray milestones", "", double(m.count(MilestoneKind::Ray))},
                {"random_milestones", "Random milestones", "", double(m.count(MilestoneKind::Random))},
                {"planes", "Planes", "", double(r.planes)},
                {"plane_seconds", "Plane clustering time", "s", r.planeSeconds},
                {"planes_from_cache", "Planes from the cache (1 yes, 0 no)", "", r.planesCached ? 1.0 : 0.0},
                {"path_milestones", "Path milestones", "", double(r.path.size())},
                {"roadmap_seconds", "Roadmap time", "s", r.seconds}};
    return result;
}

sdk::ProviderInfo PrmContactSamplerProvider::info() const {
    sdk::ProviderInfo i;
    i.name = "prm_contact";
    i.version = PROTOPLAN_PLUGIN_VERSION;
    i.summary = "roadmap for a cable head sampled near the contact space: corners and edges of planes extracted from the "
                "obstacle meshes, pushed off by d, ray shooting onto the walls; radius local planner; Dijkstra (SPEC §2)";
    using sdk::ParamType;
    i.parameters = localParams();
    i.parameters.push_back(sdk::param("offset", ParamType::Double, "d: how far candidates are pushed off the surfaces; 0 = twice the clearance")
                               .withDefault(0.0).atLeast(0).inUnit("m"));
    i.parameters.push_back(sdk::param("edge_spacing", ParamType::Double, "spacing of edge milestones; 0 = 1/16 of the box's largest extent")
                               .withDefault(0.0).atLeast(0).inUnit("m"));
    i.parameters.push_back(sdk::param("angle_tolerance", ParamType::Double, "triangle normals within this angle are coplanar")
                               .withDefault(1.0).range(1e-6, 45).inUnit("deg"));
    i.parameters.push_back(sdk::param("distance_tolerance", ParamType::Double, "plane offsets within this are coplanar")
                               .withDefault(1e-4).above(0).inUnit("m"));
    i.parameters.push_back(sdk::param("patch_tolerance", ParamType::Double, "how near a point must be to a plane's triangles to be on it; 0 = distance_tolerance")
                               .withDefault(0.0).atLeast(0).inUnit("m"));
    i.parameters.push_back(sdk::param("min_plane_area", ParamType::Double, "planes with less area are ignored; 0 = 1/1000 of the largest")
                               .withDefault(0.0).atLeast(0).inUnit("m^2"));
    i.parameters.push_back(sdk::param("ray_rounds", ParamType::Int, "rounds of ray shooting while start and goal are apart").withDefault(3).range(0, 100));
    i.parameters.push_back(sdk::param("ray_count", ParamType::Int, "random ray directions per milestone and round, besides the 26 lattice ones")
                               .withDefault(8).range(0, 1000));
    i.capabilities = {"roadmap", "seeded", "contact_space"};
    return i;
}

std::unique_ptr<sdk::Sampler> PrmContactSamplerProvider::create(const sdk::SceneModel& model, const sdk::ParamValues& params,
                                                                sdk::Diagnostics& diag) const {
    SamplerSettings s;
    s.contact = true;
    if (!readLocal(params, "prm_contact", s, diag)) return nullptr;
    s.offset = params.getDouble("offset");
    s.edgeSpacing = params.getDouble("edge_spacing");
    s.angleToleranceDeg = params.getDouble("angle_tolerance");
    s.distanceTolerance = params.getDouble("distance_tolerance");
    s.patchTolerance = params.getDouble("patch_tolerance");
    s.minPlaneArea = params.getDouble("min_plane_area");
    s.rayRounds = int(params.getInt("ray_rounds"));
    s.rayCount = int(params.getInt("ray_count"));
    const double dPrime = s.clearance > 0 ? s.clearance : s.cableRadius;
    if (s.offset > 0 && dPrime > 0 && s.offset < dPrime) {
        diag.error("", "sampler \"prm_contact\": offset (" + num(s.offset) + " m) is below the clearance (" + num(dPrime) +
                           " m): every pushed-off candidate would be rejected");
        return nullptr;
    }
    return std::make_unique<PrmContactSampler>(model, s);
}

sdk::ProviderInfo PrmRandomSamplerProvider::info() const {
    sdk::ProviderInfo i;
    i.name = "prm_random";
    i.version = PROTOPLAN_PLUGIN_VERSION;
    i.summary = "the prm_contact roadmap and local planner with uniform random milestones in the box (SPEC §2's baseline)";
    i.parameters = localParams();
    i.parameters.push_back(sdk::param("samples", sdk::ParamType::Int, "uniform samples attempted").withDefault(500).range(1, 1000000));
    i.capabilities = {"roadmap", "seeded"};
    return i;
}

std::unique_ptr<sdk::Sampler> PrmRandomSamplerProvider::create(const sdk::SceneModel& model, const sdk::ParamValues& params,
                                                               sdk::Diagnostics& diag) const {
    SamplerSettings s;
    s.contact = false;
    if (!readLocal(params, "prm_random", s, diag)) return nullptr;
    s.samples = int(params.getInt("samples"));
    return std::make_unique<PrmContactSampler>(model, s);
}

}  // namespace protoplan::plugins::sampler_prm_contact
