#include "prm_sampler.h"

#include "roadmap.h"

#include "protoplan/util/hash.h"
#include "protoplan/util/io.h"
#include "protoplan/util/json_text.h"
#include "protoplan/util/mesh_query.h"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <memory>

namespace protoplan::plugins::sampler_prm {
namespace {

std::string num(double x) {
    char b[32];
    std::snprintf(b, sizeof b, "%.17g", x);
    return b;
}

}  // namespace

sdk::SamplerResult PrmSampler::doPlan(sdk::SamplerQuery& q) {
    const auto& robot = model_.robots[q.robot];
    const int body = robot.referenceBody;
    const sdk::Body& rb = model_.bodies[body];
    // The reference point is the mesh-frame origin; the sphere is about the centre of mass.
    const sdk::Vec3 comOffset = q.start.orientation * rb.centerOfMass;
    const double radius = rb.boundingRadius;
    RoadmapOptions ro;
    ro.samples = o_.samples;
    ro.neighbours = o_.neighbours;
    ro.radius = o_.radius;
    ro.resolution = o_.resolution > 0 ? o_.resolution : 0.25 * radius;
    std::vector<int> obstacles;
    for (std::size_t i = 0; i < model_.bodies.size(); ++i)
        if (std::find(model_.collisionPairs.begin(), model_.collisionPairs.end(), std::pair{std::min(int(i), body), std::max(int(i), body)}) !=
                model_.collisionPairs.end() &&
            int(i) != body)
            obstacles.push_back(int(i));
    // Point validity: the sphere against each obstacle's mesh at its initial pose, or the body
    // itself at the start orientation in the collision world.
    std::vector<std::unique_ptr<sdk::MeshDistance>> meshes;
    std::vector<sdk::Pose> inverse;
    std::vector<sdk::Pose> poses = model_.initialPoses();
    PointValid valid;
    if (o_.sphere) {
        for (int i : obstacles) {
            meshes.push_back(std::make_unique<sdk::MeshDistance>(*model_.bodies[i].mesh));
            inverse.push_back(model_.bodies[i].initialPose.inverse());
        }
        valid = [&](const sdk::Vec3& p) {
            const sdk::Vec3 c = p + comOffset;
            for (std::size_t k = 0; k < meshes.size(); ++k) {
                const sdk::Vec3 local = inverse[k].transformPoint(c);
                if (meshes[k]->closest(local, radius).triangle >= 0) return false;
                if (model_.bodies[obstacles[k]].closed && sdk::containsPoint(*model_.bodies[obstacles[k]].mesh, local)) return false;
            }
            return true;
        };
    } else {
        valid = [&](const sdk::Vec3& p) {
            sdk::Pose pose = q.start;
            pose.position = p;
            poses[body] = pose;
            q.collision.update(poses);
            sdk::CollisionRequest req;
            for (int i : obstacles) req.pairs.emplace_back(std::min(i, body), std::max(i, body));
            req.computeContacts = false;
            req.stopAtFirst = true;
            sdk::CollisionResult res;
            q.collision.collide(req, res);
            return !res.colliding();
        };
    }
    sdk::Aabb box = o_.bounds;
    if (box.empty()) {
        for (int i : obstacles) box.extend(model_.bodies[i].localBounds.transformed(model_.bodies[i].initialPose));
        box.extend(q.start.position);
        box.extend(robot.goal.position);
    }
    // Everything the result depends on, for the cache key. The RNG is drawn from, so its next
    // value is part of it too.
    sdk::Rng peek = q.rng;
    std::string key = "prm-v1|" + std::to_string(peek.next()) + "|" + std::to_string(o_.samples) + "|" +
                      std::to_string(o_.neighbours) + "|" + num(o_.radius) + "|" + num(ro.resolution) + "|" +
                      (o_.sphere ? "sphere" : "geometry") + (o_.shortcut ? "|shortcut" : "") + "|" + rb.meshHash;
    for (double x : {q.start.position.x(), q.start.position.y(), q.start.position.z(), q.start.orientation.w(),
                     q.start.orientation.x(), q.start.orientation.y(), q.start.orientation.z(), robot.goal.position.x(),
                     robot.goal.position.y(), robot.goal.position.z(), box.min.x(), box.min.y(), box.min.z(), box.max.x(),
                     box.max.y(), box.max.z()})
        key += "|" + num(x);
    for (int i : obstacles) {
        const auto& p = model_.bodies[i].initialPose;
        key += "|" + model_.bodies[i].meshHash;
        for (double x : {p.position.x(), p.position.y(), p.position.z(), p.orientation.w(), p.orientation.x(),
                         p.orientation.y(), p.orientation.z()})
            key += "|" + num(x);
    }
    const std::string entry = sdk::sha256Hex(key);
    sdk::SamplerResult result;
    // The cache checks the entry's key and content hash; the path must also be one this query
    // could have: finite, free milestones inside the sampling box, ending at the goal.
    if (o_.cache)
        if (auto text = sdk::cacheRead("roadmaps", entry)) {
            sdk::JsonLimits limits;
            limits.maxBytes = text->size();
            limits.positions = false;
            const sdk::JsonText cached(std::move(*text), limits);
            const nlohmann::json& j = cached.json();
            std::vector<sdk::Vec3> path;
            bool ok = cached.ok() && j.is_object() && j.value("key", "") == entry && j.contains("path") && j["path"].is_array() &&
                      !j["path"].empty() && j.contains("rng_after") && j["rng_after"].is_number_unsigned();
            const sdk::Aabb slack = box.grown(ro.resolution + 1e-9);
            for (std::size_t k = 0; ok && k < j["path"].size(); ++k) {
                const auto& m = j["path"][k];
                ok = m.is_array() && m.size() == 3 && m[0].is_number() && m[1].is_number() && m[2].is_number();
                if (!ok) break;
                const sdk::Vec3 p(m[0].get<double>(), m[1].get<double>(), m[2].get<double>());
                ok = p.allFinite() && slack.contains(sdk::Aabb{p, p}) && valid(p);
                path.push_back(p);
            }
            if (ok && (path.back() - robot.goal.position).norm() > 1e-9) ok = false;
            if (ok) {
                result.path.milestones = std::move(path);
                q.rng = sdk::Rng(j["rng_after"].get<std::uint64_t>());
                result.status = sdk::SamplerStatus::Found;
                result.message = "roadmap from the cache (entry " + entry.substr(0, 12) + "...)";
                return result;
            }
        }
    if (!valid(q.start.position)) {
        result.message = "the start is not free for the " + std::string(o_.sphere ? "bounding sphere (radius " + num(radius) + " m)" : "robot");
        return result;
    }
    if (!valid(robot.goal.position)) {
        result.message = "the goal is not free for the " + std::string(o_.sphere ? "bounding sphere (radius " + num(radius) + " m)" : "robot");
        return result;
    }
    auto map = buildRoadmap(box, ro, q.rng, valid, q.termination);
    if (!map) {
        result.status = sdk::SamplerStatus::Interrupted;
        result.message = "interrupted while building the roadmap";
        return result;
    }
    const int s = connect(*map, q.start.position, ro, valid);
    const int g = connect(*map, robot.goal.position, ro, valid);
    std::vector<int> ids = shortestPath(*map, s, g);
    if (ids.empty()) {
        result.message = "no path in a roadmap of " + std::to_string(map->nodes.size()) + " milestones between start and goal (" +
                         std::to_string(o_.samples) + " samples; try more, or a larger connection radius)";
        return result;
    }
    std::vector<sdk::Vec3> path;
    for (int i : ids) path.push_back(map->nodes[i]);
    if (o_.shortcut) path = shortcut(path, ro.resolution, valid);
    path.erase(path.begin());  // the start is where the robot is
    result.path.milestones = path;
    result.status = sdk::SamplerStatus::Found;
    result.message = "roadmap of " + std::to_string(map->nodes.size()) + " milestones, path of " + std::to_string(path.size());
    // The RNG state after sampling is stored so that a cached run continues with the same draws.
    sdk::Rng after = q.rng;
    const std::uint64_t seedAfter = after.next();
    q.rng = sdk::Rng(seedAfter);
    if (o_.cache) {
        nlohmann::json j;
        j["key"] = sdk::sha256Hex(key);
        j["rng_after"] = seedAfter;
        auto& pj = j["path"] = nlohmann::json::array();
        for (const auto& m : path) pj.push_back({m.x(), m.y(), m.z()});
        j["roadmap"] = nlohmann::json::parse(map->serialize());
        sdk::cacheWrite("roadmaps", entry, j.dump() + "\n");
    }
    return result;
}

sdk::ProviderInfo PrmSamplerProvider::info() const {
    sdk::ProviderInfo i;
    i.name = "prm";
    i.version = PROTOPLAN_PLUGIN_VERSION;
    i.summary = "probabilistic roadmap of the free workspace (bounding sphere or actual geometry), Dijkstra, shortcut, cached";
    using sdk::ParamType;
    i.parameters = {
        sdk::param("samples", ParamType::Int, "milestones attempted").withDefault(500).range(2, 1000000),
        sdk::param("neighbours", ParamType::Int, "nearest milestones each is joined to").withDefault(10).range(1, 1000),
        sdk::param("radius", ParamType::Double, "connection radius; 0 = nearest neighbours only").withDefault(0.0).atLeast(0).inUnit("m"),
        sdk::param("resolution", ParamType::Double, "segment check spacing; 0 = a quarter of the robot's bounding radius")
            .withDefault(0.0).atLeast(0).inUnit("m"),
        sdk::param("check", ParamType::Enum, "what must be free at a milestone").withDefault("sphere").oneOf({"sphere", "geometry"}),
        sdk::param("shortcut", ParamType::Bool, "drop milestones a straight segment can skip").withDefault(true),
        sdk::param("cache", ParamType::Bool, "reuse the result for the same inputs").withDefault(true),
        sdk::param("bounds_min", ParamType::Vec3, "sampling box; default: the scene's box").optional().inUnit("m"),
        sdk::param("bounds_max", ParamType::Vec3, "sampling box; default: the scene's box").optional().inUnit("m")};
    i.capabilities = {"roadmap", "cached", "seeded"};
    return i;
}

std::unique_ptr<sdk::Sampler> PrmSamplerProvider::create(const sdk::SceneModel& model, const sdk::ParamValues& params,
                                                         sdk::Diagnostics& diag) const {
    PrmOptions o;
    o.samples = int(params.getInt("samples"));
    o.neighbours = int(params.getInt("neighbours"));
    o.radius = params.getDouble("radius");
    o.resolution = params.getDouble("resolution");
    o.sphere = params.getString("check") == "sphere";
    o.shortcut = params.getBool("shortcut");
    o.cache = params.getBool("cache");
    if (params.has("bounds_min") != params.has("bounds_max")) {
        diag.error("", "sampler \"prm\": give both bounds_min and bounds_max, or neither");
        return nullptr;
    }
    if (params.has("bounds_min")) {
        o.bounds = {params.getVec3("bounds_min"), params.getVec3("bounds_max")};
        if ((o.bounds.min.array() > o.bounds.max.array()).any()) {
            diag.error("", "sampler \"prm\": bounds_min exceeds bounds_max on some axis");
            return nullptr;
        }
    }
    return std::make_unique<PrmSampler>(model, o);
}

}  // namespace protoplan::plugins::sampler_prm
