#include "replay/replay_gltf.h"

#include "render/framing.h"
#include "replay/glb_builder.h"

#include <algorithm>
#include <cmath>
#include <map>

namespace protoplan::app {
namespace {

using Json = nlohmann::json;

// The study's z-up frame seen in glTF's y-up one: (x, y, z) -> (x, z, -y).
Json yUp(const sdk::Vec3& v) { return Json::array({v.x(), v.z(), -v.y()}); }

bool finite(const sdk::Pose& p) { return p.position.allFinite() && p.orientation.coeffs().allFinite(); }

class Writer {
public:
    Writer(const sdk::SceneModel& model, const Trajectory& t) : model_(model), t_(t) {
        auto& j = g_.json();
        j["scene"] = 0;
        j["nodes"] = Json::array();
        j["meshes"] = Json::array();
        j["materials"] = Json::array();
        const double s = std::sqrt(0.5);
        j["nodes"].push_back({{"name", "world (z up)"}, {"rotation", {-s, 0, 0, s}}, {"children", Json::array()}});
    }

    std::string write(ReplaySummary& sum) {
        usableStates();
        sum.unusable = t_.states.size() - usable_.size();
        bodies();
        lines();
        animation(sum);
        extras(sum);
        auto& j = g_.json();
        if (j["materials"].empty()) j.erase("materials");
        if (j["meshes"].empty()) j.erase("meshes");
        sum.meshes = meshIds_.size();
        std::string out = g_.finish();
        sum.bytes = out.size();
        return out;
    }

private:
    // States every body of which has a finite pose (a diverging run's last ones may not).
    void usableStates() {
        for (std::size_t k = 0; k < t_.states.size(); ++k) {
            const auto& s = t_.states[k];
            if (s.poses.size() == model_.bodies.size() && std::all_of(s.poses.begin(), s.poses.end(), finite)) usable_.push_back(k);
        }
    }

    sdk::Pose firstPose(std::size_t i) const {
        return usable_.empty() ? model_.bodies[i].initialPose : t_.states[usable_.front()].poses[i];
    }

    int material(const std::array<float, 4>& c) {
        const auto key = std::make_tuple(c[0], c[1], c[2], c[3]);
        if (auto it = materials_.find(key); it != materials_.end()) return it->second;
        Json m = {{"pbrMetallicRoughness", {{"baseColorFactor", {c[0], c[1], c[2], c[3]}}, {"metallicFactor", 0.0}, {"roughnessFactor", 0.7}}},
                  {"doubleSided", true}};
        if (c[3] < 1) m["alphaMode"] = "BLEND";
        auto& all = g_.json()["materials"];
        all.push_back(m);
        return materials_[key] = int(all.size()) - 1;
    }

    int indices(const sdk::Mesh& mesh) {
        if (mesh.vertices.size() <= 65535) {
            std::vector<std::uint16_t> idx;
            idx.reserve(mesh.triangles.size() * 3);
            for (const auto& tri : mesh.triangles)
                for (int v : tri) idx.push_back(std::uint16_t(v));
            const int view = g_.addView(idx.data(), idx.size() * 2, GlbBuilder::kElementArrayBuffer);
            return g_.addAccessor(view, GlbBuilder::kUnsignedShort, idx.size(), "SCALAR");
        }
        std::vector<std::uint32_t> idx;
        idx.reserve(mesh.triangles.size() * 3);
        for (const auto& tri : mesh.triangles)
            for (int v : tri) idx.push_back(std::uint32_t(v));
        const int view = g_.addView(idx.data(), idx.size() * 4, GlbBuilder::kElementArrayBuffer);
        return g_.addAccessor(view, GlbBuilder::kUnsignedInt, idx.size(), "SCALAR");
    }

    static std::vector<float> floats(const std::vector<sdk::Vec3>& points) {
        std::vector<float> out;
        out.reserve(points.size() * 3);
        for (const auto& p : points)
            for (double x : {p.x(), p.y(), p.z()}) out.push_back(float(x));
        return out;
    }

    // A triangle mesh (without triangles that repeat a corner: glTF viewers need none); its index.
    int triangleMesh(const sdk::Mesh& in, int mat, const std::string& name, Json targets = nullptr) {
        sdk::Mesh mesh;
        mesh.vertices = in.vertices;
        for (const auto& tri : in.triangles)
            if (tri[0] != tri[1] && tri[1] != tri[2] && tri[0] != tri[2]) mesh.triangles.push_back(tri);
        Json prim = {{"attributes", {{"POSITION", g_.addFloats(floats(mesh.vertices), "VEC3", 3, GlbBuilder::kArrayBuffer, true)}}},
                     {"indices", indices(mesh)},
                     {"material", mat}};
        if (!targets.is_null()) prim["targets"] = targets;
        auto& all = g_.json()["meshes"];
        Json m = {{"name", name}, {"primitives", {prim}}};
        if (!targets.is_null()) m["weights"] = std::vector<double>(targets.size(), 0.0);
        all.push_back(m);
        triangles_ += mesh.triangles.size();
        return int(all.size()) - 1;
    }

    int addNode(Json node) {
        auto& nodes = g_.json()["nodes"];
        nodes.push_back(std::move(node));
        const int id = int(nodes.size()) - 1;
        nodes[0]["children"].push_back(id);
        return id;
    }

    void bodies() {
        bodyNode_.assign(model_.bodies.size(), -1);
        for (std::size_t i = 0; i < model_.bodies.size(); ++i) {
            const auto& b = model_.bodies[i];
            const sdk::Pose p = firstPose(i);
            Json node = {{"name", b.name},
                         {"translation", {p.position.x(), p.position.y(), p.position.z()}},
                         {"rotation", {p.orientation.x(), p.orientation.y(), p.orientation.z(), p.orientation.w()}},
                         {"extras", {{"role", b.role == sdk::BodyRole::Robot ? "robot" : "obstacle"}}}};
            if (b.robot >= 0) node["extras"]["robot"] = model_.robots[b.robot].name;
            const auto& drawn = b.visualMesh ? b.visualMesh : b.mesh;
            if (drawn && !drawn->empty() && b.color[3] > 0) {
                const auto d = std::find(t_.deformable.begin(), t_.deformable.end(), b.name);
                if (d != t_.deformable.end() && b.mesh && drawn == b.mesh) {
                    node["mesh"] = deformableMesh(i, std::size_t(d - t_.deformable.begin()));
                } else {
                    const auto key = std::make_pair(drawn.get(), material(b.color));
                    auto it = meshIds_.find(key);
                    if (it == meshIds_.end()) it = meshIds_.emplace(key, triangleMesh(*drawn, key.second, b.name)).first;
                    node["mesh"] = it->second;
                }
            }
            bodyNode_[i] = addNode(std::move(node));
        }
    }

    // The recorded states a deformable body's shapes are taken at (at most kReplayShapesMax).
    std::vector<std::size_t> shapeStates() const {
        std::vector<std::size_t> out;
        const std::size_t n = usable_.size();
        const std::size_t k = std::min(n, kReplayShapesMax);
        for (std::size_t i = 0; i < k; ++i) out.push_back(usable_[k <= 1 ? 0 : std::size_t(std::llround(double(i) * double(n - 1) / double(k - 1)))]);
        out.erase(std::unique(out.begin(), out.end()), out.end());
        return out;
    }

    int deformableMesh(std::size_t body, std::size_t which) {
        const auto& b = model_.bodies[body];
        Json targets = Json::array();
        for (std::size_t k : shapeStates()) {
            const auto& s = t_.states[k];
            std::vector<sdk::Vec3> delta(b.mesh->vertices.size(), sdk::Vec3::Zero());
            if (which < s.vertices.size() && s.vertices[which].size() == delta.size())
                for (std::size_t v = 0; v < delta.size(); ++v) {
                    const sdk::Vec3 local = s.poses[body].inverseTransformPoint(s.vertices[which][v]);
                    if (local.allFinite()) delta[v] = local - b.mesh->vertices[v];
                }
            targets.push_back({{"POSITION", g_.addFloats(floats(delta), "VEC3", 3, GlbBuilder::kArrayBuffer, true)}});
        }
        deformed_.push_back(body);
        ++meshCountExtra_;
        return triangleMesh(*b.mesh, material(b.color), b.name, targets);
    }

    void line(const std::vector<sdk::Vec3>& points, const std::array<float, 4>& color, const std::string& name) {
        if (points.size() < 2) return;
        const int acc = g_.addFloats(floats(points), "VEC3", 3, GlbBuilder::kArrayBuffer, true);
        auto& all = g_.json()["meshes"];
        all.push_back({{"name", name}, {"primitives", {{{"attributes", {{"POSITION", acc}}}, {"mode", 3}, {"material", material(color)}}}}});
        addNode({{"name", name}, {"mesh", int(all.size()) - 1}, {"extras", {{"role", "line"}}}});
    }

    void lines() {
        for (std::size_t r = 0; r < model_.robots.size(); ++r) {
            const auto& robot = model_.robots[r];
            if (r < t_.guides.size() && !t_.guides[r].empty()) {
                std::vector<sdk::Vec3> path{robot.start.position};
                path.insert(path.end(), t_.guides[r].begin(), t_.guides[r].end());
                line(path, {0.15f, 0.45f, 0.85f, 1}, "guide: " + robot.name);
            }
            // The trace of the reference point, at most 5,000 points.
            std::vector<sdk::Vec3> trace;
            const std::size_t step = std::max<std::size_t>(1, usable_.size() / 5000);
            for (std::size_t k = 0; k < usable_.size(); k += step) trace.push_back(robot.reference(t_.states[usable_[k]].poses[robot.referenceBody]).position);
            if (!usable_.empty() && (usable_.size() - 1) % step) trace.push_back(robot.reference(t_.states[usable_.back()].poses[robot.referenceBody]).position);
            line(trace, {0.85f, 0.15f, 0.1f, 1}, "trace: " + robot.name);
        }
    }

    void animation(ReplaySummary& sum) {
        std::vector<std::size_t> moving;
        for (std::size_t i = 0; i < model_.bodies.size(); ++i)
            if (model_.bodies[i].role == sdk::BodyRole::Robot || !model_.bodies[i].motion.isStatic()) moving.push_back(i);
        sum.animatedBodies = moving.size();
        if (usable_.size() < 2 || moving.empty()) return;
        const std::size_t stride = std::max<std::size_t>(1, (moving.size() * usable_.size() + kReplaySamplesMax - 1) / kReplaySamplesMax);
        std::vector<std::size_t> keys;
        for (std::size_t k = 0; k < usable_.size(); k += stride) keys.push_back(usable_[k]);
        if (keys.back() != usable_.back()) keys.push_back(usable_.back());
        // Times from the first state, strictly increasing as floats.
        const double t0 = t_.states[keys.front()].time;
        std::vector<float> times;
        std::vector<std::size_t> kept;
        for (std::size_t k : keys) {
            const float tt = float(t_.states[k].time - t0);
            if (!times.empty() && !(tt > times.back())) continue;
            times.push_back(tt);
            kept.push_back(k);
        }
        sum.samples = kept.size();
        sum.stride = std::int64_t(stride);
        if (kept.size() < 2) return;
        const int input = g_.addFloats(times, "SCALAR", 1, GlbBuilder::kNoTarget, true);
        Json samplers = Json::array(), channels = Json::array();
        for (std::size_t i : moving) {
            std::vector<float> tr;
            std::vector<std::int16_t> rot;  // unit quaternions as normalised 16-bit integers (glTF allows it for rotations)
            Eigen::Vector4d prev(0, 0, 0, 1);
            for (std::size_t k : kept) {
                const sdk::Pose& p = t_.states[k].poses[i];
                for (double x : {p.position.x(), p.position.y(), p.position.z()}) tr.push_back(float(x));
                Eigen::Vector4d q(p.orientation.x(), p.orientation.y(), p.orientation.z(), p.orientation.w());
                q.normalize();
                if (q.dot(prev) < 0) q = -q;  // the shorter way between keys
                prev = q;
                for (int c = 0; c < 4; ++c) rot.push_back(std::int16_t(std::lround(std::clamp(q[c], -1.0, 1.0) * 32767.0)));
            }
            samplers.push_back({{"input", input}, {"output", g_.addFloats(tr, "VEC3", 3, GlbBuilder::kNoTarget, false)}});
            channels.push_back({{"sampler", samplers.size() - 1}, {"target", {{"node", bodyNode_[i]}, {"path", "translation"}}}});
            const int rotView = g_.addView(rot.data(), rot.size() * sizeof(std::int16_t), GlbBuilder::kNoTarget);
            samplers.push_back({{"input", input}, {"output", g_.addAccessor(rotView, GlbBuilder::kShort, rot.size() / 4, "VEC4", nullptr, nullptr, true)}});
            channels.push_back({{"sampler", samplers.size() - 1}, {"target", {{"node", bodyNode_[i]}, {"path", "rotation"}}}});
        }
        // Deformable bodies: one shape after the other, blended between their states' times.
        for (std::size_t body : deformed_) {
            const auto shapes = shapeStates();
            if (shapes.size() < 2) continue;
            std::vector<float> st, w;
            for (std::size_t a = 0; a < shapes.size(); ++a) {
                const float tt = float(t_.states[shapes[a]].time - t0);
                if (!st.empty() && !(tt > st.back())) continue;
                st.push_back(tt);
                for (std::size_t b = 0; b < shapes.size(); ++b) w.push_back(a == b ? 1.0f : 0.0f);
            }
            if (st.size() != shapes.size()) continue;
            const int in = g_.addFloats(st, "SCALAR", 1, GlbBuilder::kNoTarget, true);
            samplers.push_back({{"input", in}, {"output", g_.addFloats(w, "SCALAR", 1, GlbBuilder::kNoTarget, false)}});
            channels.push_back({{"sampler", samplers.size() - 1}, {"target", {{"node", bodyNode_[body]}, {"path", "weights"}}}});
        }
        g_.json()["animations"] = Json::array({{{"name", "trajectory"}, {"samplers", samplers}, {"channels", channels}}});
        startTime_ = t0;
    }

    void extras(ReplaySummary& sum) {
        const Framing f = autoFraming(model_, framingRegion(model_, t_), 16.0 / 9.0);
        sum.viewpoint = f.viewpoint + (f.seeThrough.empty() ? "" : ", see-through");
        Json info = {{"units", "m"},
                     {"start_time", startTime_},
                     {"view", {{"eye", yUp(f.camera.eye)}, {"target", yUp(f.camera.target)}, {"fov_deg", f.camera.fovDeg}}},
                     {"viewpoint", sum.viewpoint},
                     {"stride", sum.stride}};
        if (!f.seeThrough.empty()) info["see_through"] = kSeeThroughAlpha;
        g_.json()["scenes"] = Json::array({{{"name", model_.name}, {"nodes", {0}}, {"extras", {{"protoplan", info}}}}});
        sum.triangles = triangles_;
    }

    const sdk::SceneModel& model_;
    const Trajectory& t_;
    GlbBuilder g_;
    std::vector<std::size_t> usable_;
    std::vector<int> bodyNode_;
    std::vector<std::size_t> deformed_;
    std::map<std::tuple<float, float, float, float>, int> materials_;
    std::map<std::pair<const sdk::Mesh*, int>, int> meshIds_;
    std::size_t triangles_ = 0, meshCountExtra_ = 0;
    double startTime_ = 0;
};

}  // namespace

std::string replayGlb(const sdk::SceneModel& model, const Trajectory& t, ReplaySummary& summary) {
    summary = {};
    return Writer(model, t).write(summary);
}

}  // namespace protoplan::app
