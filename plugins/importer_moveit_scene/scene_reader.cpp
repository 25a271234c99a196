#include "scene_reader.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <vector>

namespace protoplan::plugins::importer_moveit_scene {
namespace {

// A quaternion whose norm is this close to 1 is normalised; further off it is an error.
constexpr double kUnitTolerance = 1e-3;

// Careful with yaml-cpp: assigning one YAML::Node to another assigns into the document, and
// Type() throws on the "zombie" node a missing key gives. So nodes are only ever constructed,
// and every lookup goes through child().

YAML::Node undefined() { return YAML::Node(YAML::NodeType::Undefined); }

bool present(const YAML::Node& n) { return n.IsDefined() && !n.IsNull(); }

// The value of `key`; undefined when `map` is not a map or lacks the key.
YAML::Node child(const YAML::Node& map, const char* key) {
    if (!map.IsDefined() || !map.IsMap()) return undefined();
    const YAML::Node v = map[key];
    return v.IsDefined() ? v : undefined();
}

std::string num(double v) {
    std::ostringstream s;
    s.precision(6);
    s << v;
    return s.str();
}

std::string lower(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return s;
}

std::string describe(const YAML::Node& n) {
    if (!present(n)) return "nothing";
    if (n.IsScalar()) return "\"" + n.Scalar() + "\"";
    if (n.IsSequence()) return "a list of " + std::to_string(n.size());
    return "a map";
}

std::string listOf(const std::vector<double>& v) {
    std::string s = "[";
    for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + num(v[i]);
    return s + "]";
}

struct PrimitiveKind {
    const char* name;
    int code;  // shape_msgs/SolidPrimitive type
    std::vector<const char*> dimensions;
};

const std::vector<PrimitiveKind>& primitiveKinds() {
    static const std::vector<PrimitiveKind> k = {{"box", 1, {"x", "y", "z"}},
                                                 {"sphere", 2, {"radius"}},
                                                 {"cylinder", 3, {"height", "radius"}},
                                                 {"cone", 4, {"height", "radius"}}};
    return k;
}

std::string validPrimitiveTypes() {
    std::string s;
    for (const auto& k : primitiveKinds()) s += std::string(s.empty() ? "" : ", ") + k.name + " (" + std::to_string(k.code) + ")";
    return s;
}

enum class Operation { Add, Remove, Append, Move };

struct Frame {
    std::string parent;
    sdk::Pose transform;  // the child frame in the parent frame
};

std::string frameName(std::string s) {
    if (!s.empty() && s.front() == '/') s.erase(0, 1);  // ROS 1 tf names may start with '/'
    return s;
}

class Reader {
public:
    Reader(const std::string& file, const ReadOptions& options, sdk::Diagnostics& diag)
        : file_(file), options_(options), diag_(diag) {}

    ReadOutcome read(const YAML::Node& root, sdk::SceneDescription& scene) {
        if (!root.IsDefined() || !root.IsMap()) return ReadOutcome::NotAScene;
        const YAML::Node world = child(root, "world");
        if (!world.IsDefined()) return ReadOutcome::NotAScene;
        if (const YAML::Node name = child(root, "name"); name.IsDefined() && name.IsScalar()) scene.name = name.Scalar();
        readFrames(child(root, "fixed_frame_transforms"));
        if (!world.IsMap()) {
            error(world, "\"world\" must be a map with \"collision_objects\" (moveit_msgs/PlanningSceneWorld), got " +
                             describe(world));
            return ReadOutcome::Error;
        }
        const YAML::Node objects = child(world, "collision_objects");
        if (present(objects) && !objects.IsSequence()) {
            error(objects, "\"collision_objects\" must be a list of moveit_msgs/CollisionObject, got " + describe(objects));
            return ReadOutcome::Error;
        }
        if (present(objects))
            for (std::size_t i = 0; i < objects.size(); ++i) readObject(objects[i], i);
        unsupportedExtras(root, world);
        if (diag_.hasErrors()) return ReadOutcome::Error;
        if (bodies_.empty()) {
            error(present(objects) ? objects : world,
                  "the planning scene has no collision objects with primitives or meshes, so there is nothing to import");
            return ReadOutcome::Error;
        }
        scene.bodies = std::move(bodies_);
        return ReadOutcome::Loaded;
    }

    void error(const YAML::Node& at, const std::string& message) { add(sdk::Severity::Error, at, message); }
    void warning(const YAML::Node& at, const std::string& message) { add(sdk::Severity::Warning, at, message); }
    void note(const YAML::Node& at, const std::string& message) { add(sdk::Severity::Note, at, message); }

private:
    void add(sdk::Severity severity, const YAML::Node& at, const std::string& message) {
        sdk::Diagnostic d;
        d.severity = severity;
        d.file = file_;
        if (at.IsDefined()) {
            const YAML::Mark m = at.Mark();
            if (!m.is_null()) {
                d.line = m.line + 1;
                d.column = m.column + 1;
            }
        }
        d.message = message;
        diag_.add(std::move(d));
    }

    std::optional<double> number(const YAML::Node& n, const std::string& what) {
        double v = 0;
        if (!n.IsDefined() || !n.IsScalar() || !YAML::convert<double>::decode(n, v)) {
            error(n, what + " must be a number, got " + describe(n));
            return std::nullopt;
        }
        if (!std::isfinite(v)) {
            error(n, what + " must be finite, got " + n.Scalar());
            return std::nullopt;
        }
        return v;
    }

    std::optional<long long> integer(const YAML::Node& n, const std::string& what) {
        long long v = 0;
        if (!n.IsDefined() || !n.IsScalar() || !YAML::convert<long long>::decode(n, v)) {
            error(n, what + " must be a whole number, got " + describe(n));
            return std::nullopt;
        }
        return v;
    }

    // `[a, b, ...]` or `{a: .., b: ..}` with the given keys, in that order.
    std::optional<std::vector<double>> components(const YAML::Node& n, const std::vector<const char*>& keys,
                                                  const std::string& what, const std::string& form) {
        std::vector<double> out;
        if (n.IsDefined() && n.IsSequence() && n.size() == keys.size()) {
            for (std::size_t i = 0; i < keys.size(); ++i) {
                const auto v = number(n[i], what + " " + keys[i]);
                if (!v) return std::nullopt;
                out.push_back(*v);
            }
            return out;
        }
        if (n.IsDefined() && n.IsMap()) {
            for (const char* k : keys) {
                const YAML::Node c = child(n, k);
                if (!c.IsDefined()) {
                    error(n, what + " has no \"" + k + "\"; it must be " + form);
                    return std::nullopt;
                }
                const auto v = number(c, what + " " + k);
                if (!v) return std::nullopt;
                out.push_back(*v);
            }
            return out;
        }
        error(n, what + " must be " + form + ", got " + describe(n));
        return std::nullopt;
    }

    std::optional<sdk::Vec3> vec3(const YAML::Node& n, const std::string& what) {
        const auto c = components(n, {"x", "y", "z"}, what, "[x, y, z] or {x, y, z}");
        if (!c) return std::nullopt;
        return sdk::Vec3((*c)[0], (*c)[1], (*c)[2]);
    }

    // geometry_msgs/Quaternion: x, y, z, w — w last, unlike Eigen's constructor.
    std::optional<sdk::Quat> quat(const YAML::Node& n, const std::string& what) {
        const auto c = components(n, {"x", "y", "z", "w"}, what, "[x, y, z, w] or {x, y, z, w} (w last)");
        if (!c) return std::nullopt;
        const sdk::Quat q((*c)[3], (*c)[0], (*c)[1], (*c)[2]);
        const double norm = q.norm();
        if (norm == 0) {
            error(n, what + " " + listOf(*c) + " is the zero quaternion, which is no rotation; give a unit quaternion " +
                         "[x, y, z, w] (the identity is [0, 0, 0, 1])");
            return std::nullopt;
        }
        if (std::abs(norm - 1) > kUnitTolerance) {
            error(n, what + " " + listOf(*c) + " has norm " + num(norm) + "; it must be a unit quaternion [x, y, z, w] " +
                         "(w last; a norm within " + num(kUnitTolerance) + " of 1 is normalised)");
            return std::nullopt;
        }
        return q.normalized();
    }

    // geometry_msgs/Pose; a missing position is the origin, a missing orientation the identity.
    std::optional<sdk::Pose> pose(const YAML::Node& n, const std::string& what) {
        if (!n.IsDefined() || !n.IsMap()) {
            error(n, what + " must be a map with \"position\" [x, y, z] and \"orientation\" [x, y, z, w], got " + describe(n));
            return std::nullopt;
        }
        sdk::Pose p;
        if (const YAML::Node pos = child(n, "position"); present(pos)) {
            const auto v = vec3(pos, what + " position");
            if (!v) return std::nullopt;
            p.position = *v;
        }
        if (const YAML::Node rot = child(n, "orientation"); present(rot)) {
            const auto q = quat(rot, what + " orientation");
            if (!q) return std::nullopt;
            p.orientation = *q;
        }
        return p;
    }

    // geometry_msgs/Transform: translation and rotation.
    std::optional<sdk::Pose> transform(const YAML::Node& n, const std::string& what) {
        if (!n.IsDefined() || !n.IsMap()) {
            error(n, what + " must be a map with \"translation\" [x, y, z] and \"rotation\" [x, y, z, w], got " + describe(n));
            return std::nullopt;
        }
        sdk::Pose p;
        if (const YAML::Node t = child(n, "translation"); present(t)) {
            const auto v = vec3(t, what + " translation");
            if (!v) return std::nullopt;
            p.position = *v;
        }
        if (const YAML::Node r = child(n, "rotation"); present(r)) {
            const auto q = quat(r, what + " rotation");
            if (!q) return std::nullopt;
            p.orientation = *q;
        }
        return p;
    }

    // A list under `key` (absent or null: empty); nullopt after an error.
    std::optional<std::size_t> listSize(const YAML::Node& obj, const char* key, const std::string& what) {
        const YAML::Node n = child(obj, key);
        if (!present(n)) return 0;
        if (!n.IsSequence()) {
            error(n, what + ": \"" + key + "\" must be a list, got " + describe(n));
            return std::nullopt;
        }
        return n.size();
    }

    void readFrames(const YAML::Node& list) {
        if (!present(list)) return;
        if (!list.IsSequence()) {
            error(list, "\"fixed_frame_transforms\" must be a list of geometry_msgs/TransformStamped, got " + describe(list));
            return;
        }
        for (std::size_t i = 0; i < list.size(); ++i) {
            const YAML::Node t = list[i];
            const std::string what = "fixed_frame_transforms[" + std::to_string(i) + "]";
            const YAML::Node id = child(t, "child_frame_id");
            if (!id.IsDefined() || !id.IsScalar() || id.Scalar().empty()) {
                error(t, what + " needs a \"child_frame_id\" (the frame it places)");
                continue;
            }
            Frame f;
            const YAML::Node parent = child(child(t, "header"), "frame_id");
            if (parent.IsDefined() && parent.IsScalar()) f.parent = frameName(parent.Scalar());
            const YAML::Node tf = child(t, "transform");
            if (present(tf)) {
                const auto p = transform(tf, what + " transform");
                if (!p) continue;
                f.transform = *p;
            }
            const std::string name = frameName(id.Scalar());
            if (!f.parent.empty()) parents_.insert(f.parent);
            frames_[name] = f;
        }
    }

    std::vector<std::string> knownFrames() const {
        std::set<std::string> s(parents_.begin(), parents_.end());
        s.insert(options_.rootFrame);
        for (const auto& [k, v] : frames_) s.insert(k);
        s.erase("");
        return {s.begin(), s.end()};
    }

    // The pose of frame `name` in the planning frame; nullopt after an error at `at`.
    std::optional<sdk::Pose> lookupFrame(std::string name, const YAML::Node& at, const std::string& what) {
        const std::string asked = name;
        sdk::Pose p;
        for (std::size_t hops = 0; hops <= frames_.size(); ++hops) {
            if (name.empty()) return p;
            if (auto it = frames_.find(name); it != frames_.end()) {
                p = it->second.transform * p;
                name = it->second.parent;
                continue;
            }
            if (name == options_.rootFrame || parents_.count(name)) return p;
            error(at, what + ": header.frame_id \"" + asked + "\" is not a known frame" +
                          (name == asked ? "" : " (its chain reaches \"" + name + "\", which is not)") +
                          "; known frames: " + sdk::joinNames(knownFrames()) + " (the planning frame \"" +
                          options_.rootFrame + "\" and the frames of fixed_frame_transforms)");
            return std::nullopt;
        }
        error(at, what + ": fixed_frame_transforms place frame \"" + asked + "\" in a cycle");
        return std::nullopt;
    }

    std::optional<Operation> operation(const YAML::Node& n, const std::string& what) {
        if (!present(n)) return Operation::Add;
        static const std::vector<std::pair<const char*, Operation>> ops = {
            {"add", Operation::Add}, {"remove", Operation::Remove}, {"append", Operation::Append}, {"move", Operation::Move}};
        long long code = -1;
        if (n.IsScalar() && YAML::convert<long long>::decode(n, code)) {
            if (code >= 0 && code < 4) return ops[std::size_t(code)].second;
        } else if (n.IsScalar()) {
            for (const auto& [name, op] : ops)
                if (lower(n.Scalar()) == name) return op;
        }
        error(n, what + ": unknown operation " + describe(n) + "; valid: ADD (0), REMOVE (1), APPEND (2), MOVE (3)");
        return std::nullopt;
    }

    std::optional<sdk::Mesh> primitive(const YAML::Node& p, const std::string& what) {
        if (!p.IsDefined() || !p.IsMap()) {
            error(p, what + " must be a map with \"type\" and \"dimensions\" (shape_msgs/SolidPrimitive), got " + describe(p));
            return std::nullopt;
        }
        const YAML::Node type = child(p, "type");
        const PrimitiveKind* kind = nullptr;
        long long code = 0;
        if (type.IsDefined() && type.IsScalar()) {
            const bool numeric = YAML::convert<long long>::decode(type, code);
            for (const auto& k : primitiveKinds())
                if (numeric ? code == k.code : lower(type.Scalar()) == k.name) kind = &k;
            if (!kind && (numeric ? code == 5 : lower(type.Scalar()) == "prism")) {
                error(type, what + ": prism (5) primitives are not supported; valid types: " + validPrimitiveTypes());
                return std::nullopt;
            }
        }
        if (!kind) {
            error(type.IsDefined() ? type : p,
                  what + ": " + (type.IsDefined() ? "unknown type " + describe(type) : std::string("no \"type\"")) +
                      "; valid types: " + validPrimitiveTypes());
            return std::nullopt;
        }
        const std::string label = what + " (" + kind->name + ")";
        std::string form = "[";
        for (std::size_t i = 0; i < kind->dimensions.size(); ++i) form += std::string(i ? ", " : "") + kind->dimensions[i];
        form += "]";
        const YAML::Node dims = child(p, "dimensions");
        if (!dims.IsDefined() || !dims.IsSequence() || dims.size() != kind->dimensions.size()) {
            error(dims.IsDefined() ? dims : p,
                  label + " needs " + std::to_string(kind->dimensions.size()) + " dimension" +
                      (kind->dimensions.size() > 1 ? "s " : " ") + form + ", got " +
                      (dims.IsDefined() && dims.IsSequence() ? std::to_string(dims.size()) : describe(dims)));
            return std::nullopt;
        }
        std::vector<double> d;
        for (std::size_t i = 0; i < dims.size(); ++i) {
            const auto v = number(dims[i], label + " " + kind->dimensions[i]);
            if (!v) return std::nullopt;
            if (*v <= 0) {
                error(dims[i], label + " " + kind->dimensions[i] + " must be positive, got " + num(*v) + "; dimensions are " +
                                   form + " in metres");
                return std::nullopt;
            }
            d.push_back(*v);
        }
        const Tessellation& t = options_.tessellation;
        switch (kind->code) {
            case 1: return box(sdk::Vec3(d[0], d[1], d[2]));
            case 2: return sphere(d[0], t);
            case 3: return cylinder(d[0], d[1], t);
            default: return cone(d[0], d[1], t);
        }
    }

    // shape_msgs/Mesh: vertices [[x, y, z] | {x, y, z}, ...], triangles
    // [{vertex_indices: [a, b, c]} | [a, b, c], ...].
    std::optional<sdk::Mesh> mesh(const YAML::Node& m, const std::string& what) {
        const YAML::Node vertices = child(m, "vertices"), triangles = child(m, "triangles");
        if (!vertices.IsDefined() || !vertices.IsSequence() || !triangles.IsDefined() || !triangles.IsSequence()) {
            error(m, what + " must be a map with \"vertices\" (a list of [x, y, z]) and \"triangles\" (a list of "
                            "{vertex_indices: [a, b, c]}) (shape_msgs/Mesh)");
            return std::nullopt;
        }
        sdk::Mesh out;
        for (std::size_t i = 0; i < vertices.size(); ++i) {
            const auto v = vec3(vertices[i], what + " vertex " + std::to_string(i));
            if (!v) return std::nullopt;
            out.vertices.push_back(*v);
        }
        for (std::size_t i = 0; i < triangles.size(); ++i) {
            const YAML::Node tri = triangles[i];
            const YAML::Node idx = tri.IsDefined() && tri.IsMap() ? child(tri, "vertex_indices") : tri;
            const std::string tw = what + " triangle " + std::to_string(i);
            if (!idx.IsDefined() || !idx.IsSequence() || idx.size() != 3) {
                error(idx.IsDefined() ? idx : tri, tw + " must be {vertex_indices: [a, b, c]} or [a, b, c], got " + describe(idx));
                return std::nullopt;
            }
            std::array<std::int32_t, 3> t{};
            for (std::size_t k = 0; k < 3; ++k) {
                const auto v = integer(idx[k], tw + " vertex index");
                if (!v) return std::nullopt;
                if (*v < 0 || *v >= static_cast<long long>(out.vertices.size())) {
                    error(idx[k], tw + " has vertex index " + std::to_string(*v) + ", but the mesh has " +
                                      std::to_string(out.vertices.size()) + " vertices (valid: 0 to " +
                                      std::to_string(static_cast<long long>(out.vertices.size()) - 1) + ")");
                    return std::nullopt;
                }
                t[k] = std::int32_t(*v);
            }
            out.triangles.push_back(t);
        }
        if (out.triangles.empty()) {
            error(triangles, what + " has no triangles");
            return std::nullopt;
        }
        // Files split vertices at seams; closedness needs them shared.
        return sdk::weldVertices(out);
    }

    // Shapes under `shapesKey`, each placed by its pose under `posesKey`, into `into`.
    bool shapes(const YAML::Node& obj, const char* shapesKey, const char* posesKey, const std::string& what, bool isMesh,
                sdk::Mesh& into) {
        const auto n = listSize(obj, shapesKey, what), np = listSize(obj, posesKey, what);
        if (!n || !np) return false;
        if (*n != *np) {
            const YAML::Node poses = child(obj, posesKey);
            error(present(poses) ? poses : child(obj, shapesKey),
                  what + ": " + std::to_string(*n) + " " + shapesKey + " but " + std::to_string(*np) + " " + posesKey +
                      "; each entry of \"" + shapesKey + "\" needs the pose at the same place in \"" + posesKey + "\"");
            return false;
        }
        const YAML::Node list = child(obj, shapesKey), poses = child(obj, posesKey);
        bool ok = true;
        for (std::size_t i = 0; i < *n; ++i) {
            const std::string sw = what + ": " + shapesKey + "[" + std::to_string(i) + "]";
            auto m = isMesh ? mesh(list[i], sw) : primitive(list[i], sw);
            const auto p = pose(poses[i], what + ": " + posesKey + "[" + std::to_string(i) + "]");
            if (!m || !p) {
                ok = false;
                continue;
            }
            sdk::append(into, sdk::transformed(*m, *p));
        }
        return ok;
    }

    void readObject(const YAML::Node& obj, std::size_t index) {
        const std::string at = "collision_objects[" + std::to_string(index) + "]";
        if (!obj.IsDefined() || !obj.IsMap()) {
            error(obj, at + " must be a map (moveit_msgs/CollisionObject), got " + describe(obj));
            return;
        }
        const YAML::Node idNode = child(obj, "id");
        if (!idNode.IsDefined() || !idNode.IsScalar() || idNode.Scalar().empty()) {
            error(idNode.IsDefined() ? idNode : obj, at + " needs an \"id\" (the object's name)");
            return;
        }
        const std::string id = idNode.Scalar();
        const std::string what = "collision object \"" + id + "\"";
        const auto op = operation(child(obj, "operation"), what);
        if (!op) return;
        auto existing = std::find_if(bodies_.begin(), bodies_.end(), [&](const auto& b) { return b.name == id; });
        if (*op == Operation::Remove) {
            note(child(obj, "operation"), what + " has operation REMOVE; it is not imported" +
                          std::string(existing != bodies_.end() ? " and the earlier object with this id is dropped" : ""));
            if (existing != bodies_.end()) bodies_.erase(existing);
            return;
        }
        if (*op == Operation::Move) {
            error(child(obj, "operation"), what + ": operation MOVE (3) changes an object of a scene already loaded, which a "
                                                  "scene file has not; valid here: ADD (0), REMOVE (1), APPEND (2)");
            return;
        }
        sdk::Pose frame;
        const YAML::Node frameId = child(child(obj, "header"), "frame_id");
        if (frameId.IsDefined() && frameId.IsScalar()) {
            const auto f = lookupFrame(frameName(frameId.Scalar()), frameId, what);
            if (!f) return;
            frame = *f;
        }
        sdk::Pose objectPose;
        if (const YAML::Node p = child(obj, "pose"); present(p)) {
            const auto op2 = pose(p, what + ": pose");
            if (!op2) return;
            objectPose = *op2;
        }
        sdk::ImportedBody body;
        body.name = id;
        body.pose = frame * objectPose;
        const bool prims = shapes(obj, "primitives", "primitive_poses", what, false, body.mesh);
        const bool meshes = shapes(obj, "meshes", "mesh_poses", what, true, body.mesh);
        if (!prims || !meshes) return;
        if (const YAML::Node planes = child(obj, "planes"); present(planes) && planes.IsSequence() && planes.size() > 0)
            warning(planes, what + ": " + std::to_string(planes.size()) + " plane" + (planes.size() > 1 ? "s" : "") +
                                " skipped: an infinite plane (shape_msgs/Plane) bounds no volume and has no mesh; use a "
                                "thin box instead");
        if (body.mesh.empty()) {
            warning(obj, what + " has no primitives or meshes; it is not imported");
            return;
        }
        if (*op == Operation::Append && existing != bodies_.end()) {
            // Shapes added to the earlier object: into its frame.
            sdk::append(existing->mesh, sdk::transformed(body.mesh, existing->pose.inverse() * body.pose));
            return;
        }
        if (existing != bodies_.end()) {
            warning(obj, what + " is added again; it replaces the earlier object with this id, as MoveIt does");
            *existing = std::move(body);
            return;
        }
        bodies_.push_back(std::move(body));
    }

    void unsupportedExtras(const YAML::Node& root, const YAML::Node& world) {
        const YAML::Node attached = child(child(root, "robot_state"), "attached_collision_objects");
        if (present(attached) && attached.IsSequence() && attached.size() > 0)
            warning(attached, std::to_string(attached.size()) + " attached collision object" + (attached.size() > 1 ? "s" : "") +
                                  " (carried by robot links) not imported; only world.collision_objects are");
        const YAML::Node data = child(child(child(world, "octomap"), "octomap"), "data");
        if (present(data) && data.IsSequence() && data.size() > 0)
            warning(data, "the octomap is not imported; only world.collision_objects are");
    }

    std::string file_;
    const ReadOptions& options_;
    sdk::Diagnostics& diag_;
    std::map<std::string, Frame> frames_;
    std::set<std::string> parents_;
    std::vector<sdk::ImportedBody> bodies_;
};

}  // namespace

ReadOutcome readPlanningScene(const std::string& text, const std::string& file, const ReadOptions& options,
                              sdk::SceneDescription& scene, sdk::Diagnostics& diag) {
    std::optional<YAML::Node> root;
    try {
        root.emplace(YAML::Load(text));
    } catch (const YAML::ParserException& e) {
        diag.add({sdk::Severity::Error, file, e.mark.is_null() ? 0 : e.mark.line + 1, e.mark.is_null() ? 0 : e.mark.column + 1,
                  "", "not valid YAML: " + e.msg});
        return ReadOutcome::Error;
    } catch (const YAML::Exception& e) {
        diag.add({sdk::Severity::Error, file, 0, 0, "", std::string("not valid YAML: ") + e.what()});
        return ReadOutcome::Error;
    }
    Reader reader(file, options, diag);
    try {
        return reader.read(*root, scene);
    } catch (const YAML::Exception& e) {
        // Only a yaml-cpp surprise gets here: every lookup is guarded.
        diag.add({sdk::Severity::Error, file, e.mark.is_null() ? 0 : e.mark.line + 1, e.mark.is_null() ? 0 : e.mark.column + 1,
                  "", std::string("cannot read the planning scene: ") + e.msg});
        return ReadOutcome::Error;
    }
}

}  // namespace protoplan::plugins::importer_moveit_scene
