#include "sdf_reader.h"

#include "protoplan/util/io.h"
#include "protoplan/util/pose_params.h"

#include <tinyxml2.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <memory>
#include <set>
#include <sstream>

namespace protoplan::plugins::importer_sdf_world {
namespace {

namespace fs = std::filesystem;
using tinyxml2::XMLElement;

constexpr int kMaxIncludeDepth = 32;
// Includes of one world in all: two per model, 24 deep, stays under the depth limit and would
// read 33 million files.
constexpr int kMaxIncludes = 2000;

// "XML_ERROR_PARSING_ELEMENT" -> "error parsing element".
std::string xmlError(const tinyxml2::XMLDocument& doc) {
    std::string n = doc.ErrorName();
    if (n.rfind("XML_", 0) == 0) n = n.substr(4);
    for (auto& c : n) c = c == '_' ? ' ' : char(std::tolower(static_cast<unsigned char>(c)));
    return n;
}

std::string trim(std::string s) {
    const auto b = s.find_first_not_of(" \t\r\n");
    if (b == std::string::npos) return {};
    return s.substr(b, s.find_last_not_of(" \t\r\n") - b + 1);
}

std::string text(const XMLElement* e) { return e && e->GetText() ? trim(e->GetText()) : std::string(); }

std::string attr(const XMLElement* e, const char* name) {
    const char* a = e->Attribute(name);
    return a ? trim(a) : std::string();
}

std::string joinPaths(const std::vector<fs::path>& tried, std::size_t shown = 6) {
    std::string out;
    for (std::size_t i = 0; i < tried.size() && i < shown; ++i) out += (i ? ", " : "") + tried[i].string();
    if (tried.size() > shown) out += ", ... (" + std::to_string(tried.size()) + " in all)";
    return out;
}

// One SDF file being read: its path (as given) and directory.
struct Source {
    std::string file;
    fs::path dir;
};

class Reader {
public:
    Reader(const sdk::ImportRequest& request, const ReadOptions& options, sdk::Diagnostics& diag)
        : request_(request), options_(options), diag_(diag) {
        const fs::path worldDir = fs::path(request.file).parent_path();
        for (const auto& r : request.searchRoots) addRoot(r);
        addRoot(worldDir.parent_path() / "models");
        addRoot(worldDir / "models");
        addRoot(worldDir);
    }

    void read(sdk::SceneDescription& scene) {
        Source src{request_.file.string(), fs::path(request_.file).parent_path()};
        auto doc = load(src, 0);
        if (!doc) return;
        const XMLElement* root = doc->RootElement();
        if (const XMLElement* world = root->FirstChildElement("world")) {
            scene.name = attr(world, "name");
            for (const XMLElement* e = world->FirstChildElement(); e; e = e->NextSiblingElement()) {
                const std::string tag = e->Name();
                if (tag == "model") topModel(e, src, scene);
                else if (tag == "include") topInclude(e, src, scene);
            }
        } else if (root->FirstChildElement("model")) {
            // A model file on its own: its models are the scene.
            for (const XMLElement* m = root->FirstChildElement("model"); m; m = m->NextSiblingElement("model")) {
                if (scene.name.empty()) scene.name = attr(m, "name");
                topModel(m, src, scene);
            }
        } else {
            error(src, root->GetLineNum(), "<sdf> has neither a <world> nor a <model>");
        }
        if (!diag_.hasErrors() && scene.bodies.empty())
            error(src, 0, "the SDF file has no collision geometry (no model with a <collision>)");
    }

private:
    // ---- diagnostics ------------------------------------------------------------------------
    void report(const Source& src, int line, const std::string& message, sdk::Severity severity) {
        sdk::Diagnostic d;
        d.severity = severity;
        d.file = src.file;
        d.line = line;
        d.message = message;
        diag_.add(std::move(d));
    }
    void error(const Source& src, int line, const std::string& m) { report(src, line, m, sdk::Severity::Error); }
    void warning(const Source& src, int line, const std::string& m) { report(src, line, m, sdk::Severity::Warning); }

    void addRoot(const fs::path& p) {
        if (p.empty()) return;
        const fs::path n = p.lexically_normal();
        if (std::find(roots_.begin(), roots_.end(), n) == roots_.end()) roots_.push_back(n);
    }

    // ---- files ------------------------------------------------------------------------------
    // Parses an SDF file whose root must be <sdf>; null (with an error) when it cannot be used.
    // `fromLine` is the line of `from` that asked for it (0: the request itself).
    std::unique_ptr<tinyxml2::XMLDocument> load(const Source& src, int fromLine, const Source* from = nullptr) {
        const auto content = sdk::readFile(src.file);
        if (!content) {
            if (from) error(*from, fromLine, "cannot read " + src.file);
            else error(src, 0, "cannot read " + src.file);
            return nullptr;
        }
        auto doc = std::make_unique<tinyxml2::XMLDocument>();
        if (doc->Parse(content->data(), content->size()) != tinyxml2::XML_SUCCESS) {
            const char* detail = doc->ErrorStr();
            error(src, doc->ErrorLineNum(), "malformed XML: " + xmlError(*doc) + (detail ? std::string(" (") + detail + ")" : ""));
            return nullptr;
        }
        const XMLElement* root = doc->RootElement();
        if (!root || std::string(root->Name()) != "sdf") {
            error(src, root ? root->GetLineNum() : 0,
                  std::string("not an SDF file: the root element is <") + (root ? root->Name() : "") + ">, not <sdf>");
            return nullptr;
        }
        return doc;
    }

    // ---- numbers and poses ------------------------------------------------------------------
    std::optional<std::vector<double>> numbers(const Source& src, const XMLElement* e, std::size_t n,
                                               std::size_t alt = 0) {
        std::istringstream in(text(e));
        std::vector<double> out;
        double x;
        while (in >> x) out.push_back(x);
        if (!in.eof() || (out.size() != n && (alt == 0 || out.size() != alt)) ||
            std::any_of(out.begin(), out.end(), [](double v) { return !std::isfinite(v); })) {
            error(src, e->GetLineNum(),
                  std::string("<") + e->Name() + ">" + text(e) + "</" + e->Name() + "> must be " + std::to_string(n) +
                      (alt ? " or " + std::to_string(alt) : "") + " finite number" + (n > 1 ? "s" : ""));
            return std::nullopt;
        }
        return out;
    }

    // A positive size: child `name` of `g` (an error when it is missing or not positive).
    std::optional<double> positive(const Source& src, const XMLElement* g, const char* name) {
        const XMLElement* e = g->FirstChildElement(name);
        if (!e) {
            error(src, g->GetLineNum(), std::string("<") + g->Name() + "> needs <" + name + ">");
            return std::nullopt;
        }
        auto v = numbers(src, e, 1);
        if (!v) return std::nullopt;
        if ((*v)[0] <= 0) {
            error(src, e->GetLineNum(), std::string("<") + name + "> must be positive");
            return std::nullopt;
        }
        return (*v)[0];
    }

    std::optional<sdk::Vec3> vec3(const Source& src, const XMLElement* e) {
        auto v = numbers(src, e, 3);
        if (!v) return std::nullopt;
        return sdk::Vec3((*v)[0], (*v)[1], (*v)[2]);
    }

    // The value of a <pose> element: "x y z roll pitch yaw" (radians, or degrees with
    // degrees="true"), or "x y z qx qy qz qw" with rotation_format="quat_xyzw" (SDF 1.9).
    sdk::Pose poseValue(const Source& src, const XMLElement* p) {
        sdk::Pose pose;
        if (text(p).empty()) return pose;
        const bool quat = attr(p, "rotation_format") == "quat_xyzw";
        auto v = numbers(src, p, quat ? 7 : 6);
        if (!v) return pose;
        const auto& a = *v;
        pose.position = sdk::Vec3(a[0], a[1], a[2]);
        if (quat) {
            sdk::Quat q(a[6], a[3], a[4], a[5]);
            if (q.norm() < 1e-9) {
                error(src, p->GetLineNum(), "<pose> has a zero quaternion");
                return pose;
            }
            pose.orientation = q.normalized();
        } else {
            const double k = attr(p, "degrees") == "true" || attr(p, "degrees") == "1" ? M_PI / 180 : 1.0;
            pose.orientation = sdk::quatFromRpy(sdk::Vec3(a[3] * k, a[4] * k, a[5] * k));
        }
        return pose;
    }

    // Frames of one model's scope: its links, nested models, includes and <frame>s by name,
    // each resolved to a pose in the model frame on demand.
    struct Scope {
        std::map<std::string, const XMLElement*> frames;
        std::map<std::string, sdk::Pose> resolved;
        std::set<std::string> resolving;
    };

    static std::string frameName(const XMLElement* e) {
        if (std::string(e->Name()) == "include") return text(e->FirstChildElement("name"));
        return attr(e, "name");
    }

    Scope scopeOf(const XMLElement* model) {
        Scope s;
        for (const XMLElement* e = model->FirstChildElement(); e; e = e->NextSiblingElement()) {
            const std::string tag = e->Name();
            if (tag == "link" || tag == "model" || tag == "frame" || tag == "include") {
                const std::string n = frameName(e);
                if (!n.empty()) s.frames.emplace(n, e);
            }
        }
        return s;
    }

    // Pose in the model frame of the frame called `name` in `scope` ("" / "__model__": the
    // model frame itself).
    sdk::Pose framePose(const Source& src, Scope& scope, const std::string& name, int line) {
        if (name.empty() || name == "__model__") return {};
        if (auto it = scope.resolved.find(name); it != scope.resolved.end()) return it->second;
        auto f = scope.frames.find(name);
        if (f == scope.frames.end()) {
            warning(src, line, "pose relative to \"" + name + "\", which is no frame of this model; taken relative to the model");
            return {};
        }
        if (!scope.resolving.insert(name).second) {
            error(src, line, "the poses of frame \"" + name + "\" are relative to each other in a cycle");
            return {};
        }
        const XMLElement* e = f->second;
        std::string defaultBase;
        if (std::string(e->Name()) == "frame") defaultBase = attr(e, "attached_to");
        sdk::Pose p = poseInScope(src, scope, e, defaultBase);
        scope.resolving.erase(name);
        scope.resolved[name] = p;
        return p;
    }

    // The <pose> child of `e` as a pose in the model frame: relative to its relative_to (or,
    // in SDF 1.5/1.6, frame) attribute, else to `defaultBase`.
    sdk::Pose poseInScope(const Source& src, Scope& scope, const XMLElement* e, const std::string& defaultBase) {
        const XMLElement* p = e->FirstChildElement("pose");
        if (!p) return framePose(src, scope, defaultBase, e->GetLineNum());
        std::string base = attr(p, "relative_to");
        if (base.empty()) base = attr(p, "frame");
        if (base.empty()) base = defaultBase;
        return framePose(src, scope, base, p->GetLineNum()) * poseValue(src, p);
    }

    // ---- models ------------------------------------------------------------------------------
    void topModel(const XMLElement* m, const Source& src, sdk::SceneDescription& scene) {
        if (const XMLElement* p = m->FirstChildElement("pose")) checkWorldFrame(src, p);
        sdk::ImportedBody b;
        b.name = attr(m, "name");
        b.pose = m->FirstChildElement("pose") ? poseValue(src, m->FirstChildElement("pose")) : sdk::Pose();
        modelContents(m, sdk::Pose(), src, b.mesh, 0);
        if (!b.mesh.triangles.empty()) scene.bodies.push_back(std::move(b));
        else if (!diag_.hasErrors())
            report(src, m->GetLineNum(), "model \"" + attr(m, "name") + "\" has no collision geometry; skipped", sdk::Severity::Note);
    }

    void topInclude(const XMLElement* inc, const Source& src, sdk::SceneDescription& scene) {
        sdk::ImportedBody b;
        if (const XMLElement* p = inc->FirstChildElement("pose")) checkWorldFrame(src, p);
        std::string name;
        if (!include(inc, src, sdk::Pose(), nullptr, b.mesh, 0, &name, &b.pose)) return;
        b.name = name;
        if (!b.mesh.triangles.empty()) scene.bodies.push_back(std::move(b));
        else if (!diag_.hasErrors())
            report(src, inc->GetLineNum(), "included model \"" + name + "\" has no collision geometry; skipped", sdk::Severity::Note);
    }

    void checkWorldFrame(const Source& src, const XMLElement* p) {
        std::string base = attr(p, "relative_to");
        if (base.empty()) base = attr(p, "frame");
        if (!base.empty() && base != "world")
            warning(src, p->GetLineNum(), "pose relative to \"" + base + "\": world-level frames are not supported; taken relative to the world");
    }

    // Appends the collision geometry of model `m` (its links, nested models and includes),
    // with `m`'s frame at `inTop` in the frame of the body being built.
    void modelContents(const XMLElement* m, const sdk::Pose& inTop, const Source& src, sdk::Mesh& out, int depth) {
        Scope scope = scopeOf(m);
        for (const XMLElement* e = m->FirstChildElement(); e; e = e->NextSiblingElement()) {
            const std::string tag = e->Name();
            if (tag == "link") {
                const std::string n = attr(e, "name");
                const sdk::Pose linkInModel = n.empty() ? poseInScope(src, scope, e, "") : framePose(src, scope, n, e->GetLineNum());
                for (const XMLElement* c = e->FirstChildElement("collision"); c; c = c->NextSiblingElement("collision")) {
                    sdk::Pose inLink;
                    if (const XMLElement* p = c->FirstChildElement("pose")) {
                        std::string base = attr(p, "relative_to");
                        if (base.empty()) base = attr(p, "frame");
                        if (base.empty() || base == attr(e, "name")) inLink = poseValue(src, p);
                        else inLink = linkInModel.inverse() * framePose(src, scope, base, p->GetLineNum()) * poseValue(src, p);
                    }
                    if (auto shape = geometry(c, src, attr(m, "name")))
                        sdk::append(out, sdk::transformed(*shape, inTop * linkInModel * inLink));
                }
            } else if (tag == "model") {
                const std::string n = attr(e, "name");
                const sdk::Pose nested = n.empty() ? poseInScope(src, scope, e, "") : framePose(src, scope, n, e->GetLineNum());
                modelContents(e, inTop * nested, src, out, depth + 1);
            } else if (tag == "include") {
                include(e, src, inTop, &scope, out, depth + 1, nullptr, nullptr);
            }
        }
    }

    // Where a model:// (or file://, or plain path) URI of a model points: its directory.
    std::optional<fs::path> modelDir(const std::string& uri, const Source& src, std::vector<fs::path>& tried) {
        auto tryDir = [&](const fs::path& p) {
            tried.push_back(p.lexically_normal());
            std::error_code ec;
            return fs::is_directory(p, ec) || fs::is_regular_file(p, ec);
        };
        const std::string model = "model://", file = "file://";
        if (uri.rfind(model, 0) == 0) {
            const fs::path rest(uri.substr(model.size()));
            for (const auto& r : roots_)
                if (tryDir(r / rest)) return (r / rest).lexically_normal();
            return std::nullopt;
        }
        fs::path p(uri.rfind(file, 0) == 0 ? uri.substr(file.size()) : uri);
        if (p.is_absolute()) return tryDir(p) ? std::optional<fs::path>(p.lexically_normal()) : std::nullopt;
        if (tryDir(src.dir / p)) return (src.dir / p).lexically_normal();
        for (const auto& r : roots_)
            if (tryDir(r / p)) return (r / p).lexically_normal();
        return std::nullopt;
    }

    // The SDF file of a model directory: model.config's <sdf> (the first), else model.sdf.
    std::optional<fs::path> modelFile(const fs::path& dir, std::vector<fs::path>& tried) {
        std::error_code ec;
        if (fs::is_regular_file(dir, ec)) return dir;
        if (auto cfg = sdk::readFile((dir / "model.config").string())) {
            tinyxml2::XMLDocument doc;
            if (doc.Parse(cfg->data(), cfg->size()) == tinyxml2::XML_SUCCESS && doc.RootElement())
                if (const XMLElement* s = doc.RootElement()->FirstChildElement("sdf"); s && !text(s).empty()) {
                    tried.push_back(dir / text(s));
                    if (fs::is_regular_file(dir / text(s), ec)) return dir / text(s);
                }
        }
        tried.push_back(dir / "model.sdf");
        if (fs::is_regular_file(dir / "model.sdf", ec)) return dir / "model.sdf";
        return std::nullopt;
    }

    // An <include>: reads the model it names and appends its geometry, placed by the include's
    // <pose> (in `scope`, the including model's frames; null at world level) or, without one, by
    // the model's own <pose>. For a world-level include, the model's geometry is kept in its
    // own frame and its pose returned through `topPose`.
    bool include(const XMLElement* inc, const Source& src, const sdk::Pose& parentInTop, Scope* scope, sdk::Mesh& out,
                 int depth, std::string* nameOut, sdk::Pose* topPose) {
        const XMLElement* u = inc->FirstChildElement("uri");
        const std::string uri = text(u);
        if (uri.empty()) {
            error(src, inc->GetLineNum(), "<include> needs a <uri>");
            return false;
        }
        if (depth > kMaxIncludeDepth) {
            error(src, u->GetLineNum(), "includes nested deeper than " + std::to_string(kMaxIncludeDepth) + " (a model including itself?)");
            return false;
        }
        if (++includes_ > kMaxIncludes) {
            if (includes_ == kMaxIncludes + 1)
                error(src, u->GetLineNum(), "more than " + std::to_string(kMaxIncludes) + " model includes in one world (includes that "
                                                                                          "fan out?); a world includes at most " +
                                                 std::to_string(kMaxIncludes));
            return false;
        }
        std::vector<fs::path> tried;
        auto dir = modelDir(uri, src, tried);
        std::optional<fs::path> file;
        if (dir) file = modelFile(*dir, tried);
        if (!file) {
            error(src, u->GetLineNum(),
                  "model \"" + uri + "\" not found" + (tried.empty() ? std::string(" (no places to look in)") : "; tried " + joinPaths(tried)));
            return false;
        }
        Source msrc{file->lexically_normal().string(), file->parent_path()};
        auto doc = load(msrc, u->GetLineNum(), &src);
        if (!doc) {
            error(src, u->GetLineNum(), "model \"" + uri + "\" (" + msrc.file + ") could not be read");
            return false;
        }
        const XMLElement* m = doc->RootElement()->FirstChildElement("model");
        if (!m) {
            error(msrc, doc->RootElement()->GetLineNum(), "<sdf> of included model \"" + uri + "\" has no <model>");
            error(src, u->GetLineNum(), "model \"" + uri + "\" could not be read");
            return false;
        }
        sdk::Pose pose;
        if (const XMLElement* p = inc->FirstChildElement("pose")) {
            if (scope) {
                std::string base = attr(p, "relative_to");
                if (base.empty()) base = attr(p, "frame");
                pose = framePose(src, *scope, base, p->GetLineNum()) * poseValue(src, p);
            } else {
                pose = poseValue(src, p);
            }
        } else if (const XMLElement* p = m->FirstChildElement("pose")) {
            pose = poseValue(msrc, p);
        }
        const std::string name = text(inc->FirstChildElement("name"));
        if (nameOut) *nameOut = name.empty() ? attr(m, "name") : name;
        if (topPose) {
            *topPose = pose;
            modelContents(m, sdk::Pose(), msrc, out, depth);
        } else {
            modelContents(m, parentInTop * pose, msrc, out, depth);
        }
        return true;
    }

    // ---- geometry ---------------------------------------------------------------------------
    // The shape of a <collision> in its own frame; nullopt when there is none (with an error,
    // or a warning for geometry this importer does not turn into triangles).
    std::optional<sdk::Mesh> geometry(const XMLElement* c, const Source& src, const std::string& model) {
        const XMLElement* g = c->FirstChildElement("geometry");
        const XMLElement* k = g ? g->FirstChildElement() : nullptr;
        const std::string what = "collision \"" + attr(c, "name") + "\" of model \"" + model + "\"";
        if (!g) {
            error(src, c->GetLineNum(), "<collision> needs a <geometry>");
            return std::nullopt;
        }
        if (!k) return std::nullopt;  // an empty <geometry/>: nothing to collide with
        const std::string kind = k->Name();
        if (kind == "box") {
            const XMLElement* s = k->FirstChildElement("size");
            if (!s) {
                error(src, k->GetLineNum(), "<box> needs <size>");
                return std::nullopt;
            }
            auto v = vec3(src, s);
            if (!v) return std::nullopt;
            if ((v->array() <= 0).any()) {
                error(src, s->GetLineNum(), "<box><size> must be positive");
                return std::nullopt;
            }
            return sdk::makeBox(*v);
        }
        if (kind == "sphere") {
            auto r = positive(src, k, "radius");
            if (!r) return std::nullopt;
            return sdk::makeIcosphere(*r, options_.sphereSubdivisions);
        }
        if (kind == "ellipsoid") {
            const XMLElement* re = k->FirstChildElement("radii");
            if (!re) {
                error(src, k->GetLineNum(), "<ellipsoid> needs <radii>");
                return std::nullopt;
            }
            auto v = vec3(src, re);
            if (!v) return std::nullopt;
            if ((v->array() <= 0).any()) {
                error(src, re->GetLineNum(), "<ellipsoid><radii> must be positive");
                return std::nullopt;
            }
            sdk::Mesh m = sdk::makeIcosphere(1.0, options_.sphereSubdivisions);
            for (auto& p : m.vertices) p = p.cwiseProduct(*v);
            return m;
        }
        if (kind == "cylinder") {
            auto r = positive(src, k, "radius");
            auto l = positive(src, k, "length");
            if (!r || !l) return std::nullopt;
            sdk::Pose down;
            down.position = sdk::Vec3(0, 0, -0.5 * *l);  // SDF cylinders are centred on their origin
            return sdk::transformed(sdk::makeCylinder(*r, *l, options_.segments), down);
        }
        if (kind == "plane") return plane(k, src);
        if (kind == "mesh") return mesh(k, src, what);
        if (kind == "empty") return std::nullopt;
        warning(src, k->GetLineNum(), "<" + kind + "> geometry of " + what + " is not supported; skipped (supported: box, sphere, "
                                      "cylinder, ellipsoid, plane, mesh)");
        return std::nullopt;
    }

    // A plane as a thin box: its surface on the plane, `planeThickness` deep behind it.
    std::optional<sdk::Mesh> plane(const XMLElement* k, const Source& src) {
        sdk::Vec3 normal(0, 0, 1);
        double sx = 1, sy = 1;
        if (const XMLElement* n = k->FirstChildElement("normal")) {
            auto v = vec3(src, n);
            if (!v) return std::nullopt;
            if (v->norm() < 1e-12) {
                error(src, n->GetLineNum(), "<plane><normal> must not be zero");
                return std::nullopt;
            }
            normal = v->normalized();
        }
        if (const XMLElement* s = k->FirstChildElement("size")) {
            auto v = numbers(src, s, 2);
            if (!v) return std::nullopt;
            if ((*v)[0] <= 0 || (*v)[1] <= 0) {
                error(src, s->GetLineNum(), "<plane><size> must be positive");
                return std::nullopt;
            }
            sx = (*v)[0];
            sy = (*v)[1];
        }
        const double t = options_.planeThickness;
        sdk::Pose below;
        below.position = sdk::Vec3(0, 0, -0.5 * t);
        sdk::Pose tilt;
        tilt.orientation = sdk::Quat::FromTwoVectors(sdk::Vec3::UnitZ(), normal);
        return sdk::transformed(sdk::transformed(sdk::makeBox(sdk::Vec3(sx, sy, t)), below), tilt);
    }

    // Where a mesh URI points: model://MODEL/path under each model root, file:// and absolute
    // paths as they are, relative paths against the SDF file's directory, then the roots.
    std::optional<fs::path> meshPath(const std::string& uri, const Source& src, std::vector<fs::path>& tried) {
        auto tryFile = [&](const fs::path& p) {
            tried.push_back(p.lexically_normal());
            std::error_code ec;
            return fs::is_regular_file(p, ec);
        };
        for (const std::string scheme : {"model://", "package://"})
            if (uri.rfind(scheme, 0) == 0) {
                const fs::path rest(uri.substr(scheme.size()));
                for (const auto& r : roots_)
                    if (tryFile(r / rest)) return (r / rest).lexically_normal();
                // The model's own directory, wherever it was found.
                if (rest.empty()) return std::nullopt;
                fs::path tail;
                for (auto it = std::next(rest.begin()); it != rest.end(); ++it) tail /= *it;
                if (!tail.empty() && tryFile(src.dir / tail)) return (src.dir / tail).lexically_normal();
                return std::nullopt;
            }
        const std::string file = "file://";
        fs::path p(uri.rfind(file, 0) == 0 ? uri.substr(file.size()) : uri);
        if (p.is_absolute()) return tryFile(p) ? std::optional<fs::path>(p.lexically_normal()) : std::nullopt;
        if (tryFile(src.dir / p)) return (src.dir / p).lexically_normal();
        for (const auto& r : roots_)
            if (tryFile(r / p)) return (r / p).lexically_normal();
        return std::nullopt;
    }

    std::optional<sdk::Mesh> mesh(const XMLElement* k, const Source& src, const std::string& what) {
        const XMLElement* u = k->FirstChildElement("uri");
        const std::string uri = text(u);
        if (uri.empty()) {
            error(src, k->GetLineNum(), "<mesh> of " + what + " needs a <uri>");
            return std::nullopt;
        }
        sdk::Vec3 scale(1, 1, 1);
        if (const XMLElement* s = k->FirstChildElement("scale")) {
            auto v = vec3(src, s);
            if (!v) return std::nullopt;
            if ((v->array() == 0).any()) {
                error(src, s->GetLineNum(), "<mesh><scale> must not be zero");
                return std::nullopt;
            }
            scale = *v;
        }
        if (const XMLElement* sm = k->FirstChildElement("submesh"))
            warning(src, sm->GetLineNum(), "<submesh> of " + what + " is not supported; the whole mesh is used");
        std::vector<fs::path> tried;
        const auto path = meshPath(uri, src, tried);
        if (!path) {
            error(src, u->GetLineNum(), "mesh \"" + uri + "\" of " + what + " not found" +
                                            (tried.empty() ? std::string(" (no places to look in)") : "; tried " + joinPaths(tried)));
            return std::nullopt;
        }
        const sdk::Mesh* m = nestedMesh(*path, src, u->GetLineNum(), what);
        if (!m) return std::nullopt;
        sdk::Mesh scaled = *m;
        for (auto& v : scaled.vertices) v = v.cwiseProduct(scale);
        if (scale.prod() < 0)  // a mirroring scale: keep the triangles facing outwards
            for (auto& t : scaled.triangles) std::swap(t[1], t[2]);
        return scaled;
    }

    // A mesh file read by the host's other importers, once per file and import.
    const sdk::Mesh* nestedMesh(const fs::path& path, const Source& src, int line, const std::string& what) {
        const std::string key = path.string();
        if (auto it = meshes_.find(key); it != meshes_.end()) {
            if (!it->second) error(src, line, "mesh " + key + " of " + what + " could not be read (see above)");
            return it->second ? &*it->second : nullptr;
        }
        auto& slot = meshes_[key];
        if (!request_.importNested) {
            error(src, line, "this host cannot import the meshes an SDF file refers to");
            return nullptr;
        }
        sdk::ImportRequest nested;
        nested.file = path;
        nested.searchRoots = request_.searchRoots;
        nested.importNested = request_.importNested;
        sdk::ImportResult res = request_.importNested(nested);
        if (res.status != sdk::ImportStatus::Loaded) {
            diag_.append(res.diagnostics);
            error(src, line, "mesh " + key + " of " + what + " could not be read" +
                                 (res.status == sdk::ImportStatus::NotHandled ? " (no importer reads this format)" : ""));
            return nullptr;
        }
        sdk::Mesh merged;
        for (const auto& b : res.scene.bodies) sdk::append(merged, sdk::transformed(b.mesh, b.pose));
        slot = std::move(merged);
        return &*slot;
    }

    const sdk::ImportRequest& request_;
    const ReadOptions& options_;
    sdk::Diagnostics& diag_;
    std::vector<fs::path> roots_;  ///< where model://NAME is looked for, in order
    std::map<std::string, std::optional<sdk::Mesh>> meshes_;
    int includes_ = 0;  ///< includes read so far (kMaxIncludes)
};

}  // namespace

void readSdf(const sdk::ImportRequest& request, const ReadOptions& options, sdk::SceneDescription& scene,
             sdk::Diagnostics& diag) {
    Reader(request, options, diag).read(scene);
}

}  // namespace protoplan::plugins::importer_sdf_world
