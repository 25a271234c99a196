// The study's obstacles: a mesh at a pose, solid or permeable, static or moving on a script
// (keyframes or a constant velocity), with named regions of its surface.

#include "study/compilation.h"

#include "protoplan/mesh.h"
#include "protoplan/util/appearance.h"
#include "protoplan/util/pose_params.h"

#include <sstream>

namespace protoplan::app {
namespace {

using sdk::childPointer;
using sdk::param;
using sdk::ParamType;

std::string vecText(const sdk::Vec3& v) {
    std::ostringstream os;
    os.precision(4);
    os << "[" << v.x() << ", " << v.y() << ", " << v.z() << "]";
    return os.str();
}

sdk::MotionScript readMotion(StudyCompilation& c, const nlohmann::json& j, const std::string& ptr) {
    const std::vector<sdk::ParamSpec> specs = {
        param("type", ParamType::Enum, "how the obstacle moves").oneOf({"static", "keyframes", "velocity"}),
        param("keyframes", ParamType::Array, "[{time, position, rpy...}], times increasing").optional(),
        param("interpolation", ParamType::Enum, "between keyframes").withDefault("linear").oneOf({"linear", "step", "smooth"}),
        param("linear_velocity", ParamType::Vec3, "m/s, world").optional(),
        param("angular_velocity", ParamType::Vec3, "rad/s about the mesh-frame origin, world axes").optional(),
        param("loop", ParamType::Bool, "repeat (keyframes: with the last keyframe's time)").withDefault(false),
        param("period", ParamType::Double, "velocity: restart every period seconds (0 = never)").withDefault(0.0).atLeast(0).inUnit("s")};
    sdk::MotionScript m;
    const int before = c.diag.errorCount();
    sdk::ParamValues v = sdk::resolveParams(specs, j, ptr, {}, nullptr, "motion", c.diag);
    if (c.diag.errorCount() != before) return m;
    const std::string type = v.getString("type");
    m.loop = v.getBool("loop");
    m.period = v.getDouble("period");
    const std::string interp = v.getString("interpolation");
    m.interpolation = interp == "step" ? sdk::MotionScript::Interpolation::Step
                    : interp == "smooth" ? sdk::MotionScript::Interpolation::Smooth
                                         : sdk::MotionScript::Interpolation::Linear;
    auto onlyFor = [&](const char* key, const char* t) {
        if (v.has(key) && type != t)
            c.diag.error(childPointer(ptr, key), std::string("\"") + key + "\" is only used by motion type " + t);
    };
    onlyFor("keyframes", "keyframes");
    onlyFor("linear_velocity", "velocity");
    onlyFor("angular_velocity", "velocity");
    if (type == "velocity") {
        m.type = sdk::MotionScript::Type::Velocity;
        if (v.has("linear_velocity")) m.linearVelocity = v.getVec3("linear_velocity");
        if (v.has("angular_velocity")) m.angularVelocity = v.getVec3("angular_velocity");
        m.loop = m.period > 0;
    } else if (type == "keyframes") {
        m.type = sdk::MotionScript::Type::Keyframes;
        if (!v.has("keyframes") || v.get("keyframes").empty()) {
            c.diag.error(ptr, "motion type keyframes needs a non-empty \"keyframes\" list");
            return m;
        }
        const auto& kf = v.get("keyframes");
        const std::vector<sdk::ParamSpec> extra = {param("time", ParamType::Double, "s from the start").atLeast(0).inUnit("s")};
        for (std::size_t i = 0; i < kf.size(); ++i) {
            sdk::ParamValues kv;
            const std::string kptr = childPointer(childPointer(ptr, "keyframes"), i);
            const int kb = c.diag.errorCount();
            const sdk::Pose pose = sdk::parsePose(kf[i], kptr, "keyframe", extra, c.diag, &kv);
            if (c.diag.errorCount() != kb) continue;
            const double t = kv.getDouble("time");
            if (!m.keyframes.empty() && t <= m.keyframes.back().time)
                c.diag.error(childPointer(kptr, "time"), "keyframe times must increase strictly; " +
                                                            std::to_string(t) + " follows " +
                                                            std::to_string(m.keyframes.back().time));
            m.keyframes.push_back({t, pose});
        }
    }
    return m;
}

std::vector<sdk::SurfaceRegion> readRegions(StudyCompilation& c, const nlohmann::json& j, const std::string& ptr, const sdk::Body& body) {
    std::vector<sdk::SurfaceRegion> out;
    const std::string owner = "obstacle \"" + body.name + "\"";
    for (const auto& [name, r] : j.items()) {
        const std::string rp = childPointer(ptr, name);
        const int before = c.diag.errorCount();
        const sdk::ParamValues v = sdk::resolveParams(
            {param("box_min", ParamType::Vec3, "lower corner of the box the triangles' centroids lie in, mesh frame")
                 .withDefault({-1e30, -1e30, -1e30}).inUnit("m"),
             param("box_max", ParamType::Vec3, "upper corner, mesh frame").withDefault({1e30, 1e30, 1e30}).inUnit("m"),
             param("facing", ParamType::Vec3, "the direction its outward normals face, mesh frame").withDefault({0, 0, 1}),
             param("max_angle_deg", ParamType::Double, "largest angle between a triangle's normal and facing")
                 .withDefault(180.0).range(0, 180).inUnit("deg")},
            r, rp, {}, nullptr, owner + " region \"" + name + "\"", c.diag);
        if (c.diag.errorCount() != before) continue;
        sdk::SurfaceRegion region;
        region.name = name;
        region.box.min = v.getVec3("box_min");
        region.box.max = v.getVec3("box_max");
        const sdk::Vec3 f = v.getVec3("facing");
        if (f.norm() < 1e-12) {
            c.diag.error(childPointer(rp, "facing"), owner + " region \"" + name + "\": \"facing\" must be a non-zero direction");
            continue;
        }
        region.facing = f.normalized();
        region.maxAngle = v.getDouble("max_angle_deg") * M_PI / 180;
        if ((region.box.min.array() > region.box.max.array()).any()) {
            c.diag.error(rp, owner + " region \"" + name + "\": box_min exceeds box_max");
            continue;
        }
        if (body.mesh && sdk::regionTriangles(*body.mesh, region).empty())
            c.diag.error(rp, owner + " region \"" + name + "\" holds no triangle of its mesh (mesh bounds " +
                                vecText(body.localBounds.min) + " to " + vecText(body.localBounds.max) +
                                "); widen the box or the angle");
        out.push_back(region);
    }
    return out;
}

}  // namespace

void readObstacle(StudyCompilation& c, const nlohmann::json& j, const std::string& ptr) {
    const std::vector<sdk::ParamSpec> specs = {
        param("name", ParamType::String, "unique name"),
        param("mesh", ParamType::Object, "mesh file or {file, scale, up_axis}"),
        param("pose", ParamType::Object, "pose at t = 0").withDefault(nlohmann::json::object()),
        param("solid", ParamType::Bool, "false: permeable, never collides").withDefault(true),
        param("hollow", ParamType::Bool, "a closed mesh whose inside is free space (a vessel, a room): only its surface counts, "
                                         "a body wholly inside it is not in collision with it").withDefault(false),
        param("motion", ParamType::Object, "motion script").optional(),
        param("color", ParamType::Vec3, "linear RGB in [0, 1]").optional(),
        param("material", ParamType::Object, "{specular, shininess, opacity} for pictures").optional(),
        param("regions", ParamType::Object, "named parts of its surface {name: {box_min, box_max, facing, max_angle_deg}}")
            .withDefault(nlohmann::json::object())};
    std::string name = "obstacle";
    if (j.is_object() && j.contains("name") && j["name"].is_string()) name = j["name"].get<std::string>();
    const std::string owner = "obstacle \"" + name + "\"";
    nlohmann::json copy = j;
    if (j.is_object() && j.contains("mesh") && j["mesh"].is_string()) copy["mesh"] = nlohmann::json::object();
    const int before = c.diag.errorCount();
    sdk::ParamValues v = sdk::resolveParams(specs, copy, ptr, {}, nullptr, owner, c.diag);
    if (j.is_object() && j.contains("name") && j["name"].is_string()) c.addName(name, childPointer(ptr, "name"));
    if (!j.is_object() || c.diag.errorCount() != before) return;
    sdk::Body body;
    body.name = name;
    body.role = sdk::BodyRole::Obstacle;
    body.mesh = c.imports.importMesh(j["mesh"], childPointer(ptr, "mesh"), owner, body.meshFile);
    body.initialPose = sdk::parsePose(v.get("pose"), childPointer(ptr, "pose"), owner + " pose", {}, c.diag);
    body.solid = v.getBool("solid");
    body.hollow = v.getBool("hollow");
    if (v.has("motion")) body.motion = readMotion(c, v.get("motion"), childPointer(ptr, "motion"));
    body.color = sdk::colorFrom(v, ptr, body.motion.isStatic() ? sdk::kObstacleColor : sdk::kMovingObstacleColor, c.diag);
    sdk::applyMaterial(v, ptr, body, c.diag);
    if (!body.mesh) return;
    body.meshHash = sdk::contentHash(*body.mesh);
    body.closed = sdk::isClosed(*body.mesh);
    if (auto mp = body.closed ? sdk::massProperties(*body.mesh, 1.0) : std::nullopt)
        body.centerOfMass = mp->centerOfMass;
    else
        body.centerOfMass = sdk::bounds(*body.mesh).center();
    body.mass = 0;  // kinematic
    body.localBounds = sdk::bounds(*body.mesh);
    body.featureSize = sdk::smallestExtent(*body.mesh);
    body.boundingRadius = sdk::radiusAbout(*body.mesh, body.centerOfMass);
    body.regions = readRegions(c, v.get("regions"), childPointer(ptr, "regions"), body);
    c.model->bodies.push_back(std::move(body));
}

}  // namespace protoplan::app
