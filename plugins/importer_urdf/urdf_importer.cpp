#include "urdf_importer.h"

#include "package_resolver.h"
#include "urdf_model.h"

#include "protoplan/util/io.h"

#include <algorithm>
#include <cctype>
#include <map>

namespace protoplan::plugins::importer_urdf {
namespace {

namespace fs = std::filesystem;

void lineError(sdk::Diagnostics& diag, const std::string& file, int line, const std::string& message, bool warning = false) {
    sdk::Diagnostic d;
    d.severity = warning ? sdk::Severity::Warning : sdk::Severity::Error;
    d.file = file;
    d.line = line;
    d.message = message;
    diag.add(std::move(d));
}

class LinkBuilder {
public:
    LinkBuilder(const sdk::ImportRequest& request, const std::string& file, sdk::Diagnostics& diag)
        : request_(request), file_(file), urdfDir_(fs::path(request.file).parent_path()), diag_(diag) {}

    // The shape's geometry in the link frame; nullopt when it could not be made (an error or,
    // for `visual`, a warning is recorded).
    std::optional<sdk::Mesh> shape(const UrdfShape& s, const std::string& link, bool visual) {
        const char* what = visual ? "visual" : "collision";
        sdk::Mesh m;
        const auto& g = s.geometry;
        switch (g.kind) {
            case UrdfGeometry::Kind::Box: m = sdk::makeBox(g.size); break;
            case UrdfGeometry::Kind::Sphere: m = sdk::makeIcosphere(g.radius, 2); break;
            case UrdfGeometry::Kind::Cylinder: {
                m = sdk::makeCylinder(g.radius, g.length, 32);
                sdk::Pose down;
                down.position = sdk::Vec3(0, 0, -0.5 * g.length);  // URDF cylinders are centred
                m = sdk::transformed(m, down);
                break;
            }
            case UrdfGeometry::Kind::Mesh: {
                auto mesh = loadMesh(s, link, what, visual);
                if (!mesh) return std::nullopt;
                m = std::move(*mesh);
                for (auto& v : m.vertices) v = v.cwiseProduct(g.scale);
                break;
            }
        }
        return sdk::transformed(m, s.origin);
    }

private:
    std::optional<sdk::Mesh> loadMesh(const UrdfShape& s, const std::string& link, const char* what, bool visual) {
        const Resolved r = resolveUri(s.geometry.filename, urdfDir_, request_.searchRoots);
        if (!r.path) {
            // A missing visual is only a warning: name fewer of the places looked in.
            const std::size_t shown = visual ? 2 : 6;
            std::string tried;
            for (std::size_t i = 0; i < r.tried.size() && i < shown; ++i) tried += (i ? ", " : "") + r.tried[i].string();
            if (r.tried.size() > shown) tried += ", ... (" + std::to_string(r.tried.size()) + " in all)";
            lineError(diag_, file_, s.line,
                      std::string(what) + " mesh \"" + s.geometry.filename + "\" of link \"" + link + "\" not found" +
                          (r.tried.empty() ? " (no search roots to look in)" : "; tried " + tried) +
                          (visual ? "; the link is drawn with its collision geometry" : ""),
                      visual);
            return std::nullopt;
        }
        if (!request_.importNested) {
            lineError(diag_, file_, s.line, "this host cannot import the meshes a URDF refers to");
            return std::nullopt;
        }
        sdk::ImportRequest nested;
        nested.file = *r.path;
        nested.searchRoots = request_.searchRoots;
        nested.importNested = request_.importNested;
        sdk::ImportResult res = request_.importNested(nested);
        if (res.status != sdk::ImportStatus::Loaded) {
            if (!visual) diag_.append(res.diagnostics);
            lineError(diag_, file_, s.line,
                      std::string(what) + " mesh " + r.path->string() + " of link \"" + link + "\" could not be read" +
                          (visual ? "; the link is drawn with its collision geometry" : ""),
                      visual);
            return std::nullopt;
        }
        sdk::Mesh merged;
        for (const auto& b : res.scene.bodies) sdk::append(merged, sdk::transformed(b.mesh, b.pose));
        return merged;
    }

    const sdk::ImportRequest& request_;
    std::string file_;
    fs::path urdfDir_;
    sdk::Diagnostics& diag_;
};

}  // namespace

bool UrdfImporter::canImport(const sdk::ImportRequest& request) const {
    std::string ext = fs::path(request.file).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return ext == ".urdf";
}

sdk::ImportResult UrdfImporter::import(const sdk::ImportRequest& request) const {
    sdk::ImportResult result;
    if (!canImport(request)) return result;  // not a URDF: NotHandled, not an error
    const std::string file = request.file.string();
    const auto text = sdk::readFile(file);
    if (!text) {
        std::error_code ec;
        result.status = fs::exists(request.file, ec) ? sdk::ImportStatus::Error : sdk::ImportStatus::NotFound;
        if (result.status == sdk::ImportStatus::Error) result.diagnostics.error("", "cannot read " + file);
        return result;
    }
    result.status = sdk::ImportStatus::Error;
    if (request.scale != 1.0 || request.upAxis != sdk::UpAxis::Z) {
        result.diagnostics.error("", "a URDF is in metres with +z up by definition; \"scale\" and \"up_axis\" do not apply to it");
        return result;
    }
    auto model = parseUrdf(*text, file, result.diagnostics);
    if (!model) return result;

    auto& scene = result.scene;
    scene.name = model->name;
    std::map<std::string, int> index;
    LinkBuilder build(request, file, result.diagnostics);
    for (const auto& l : model->links) {
        sdk::ImportedBody b;
        b.name = l.name;
        for (const auto& c : l.collisions)
            if (auto m = build.shape(c, l.name, false)) sdk::append(b.mesh, *m);
        sdk::Mesh visual;
        bool anyVisual = false;
        for (const auto& v : l.visuals) {
            if (!b.color && v.color) b.color = v.color;
            if (auto m = build.shape(v, l.name, true)) {
                sdk::append(visual, *m);
                anyVisual = true;
            }
        }
        if (anyVisual) b.visual = std::move(visual);
        if (l.inertial && l.inertial->mass > 0) {
            sdk::Inertial in;
            in.mass = l.inertial->mass;
            in.centerOfMass = l.inertial->origin.position;
            const sdk::Mat3 r = l.inertial->origin.orientation.toRotationMatrix();
            in.inertia = r * l.inertial->inertia * r.transpose();
            b.inertial = in;
        }
        index[l.name] = int(scene.bodies.size());
        scene.bodies.push_back(std::move(b));
    }
    // Link frames with every joint at 0: the child's frame is the joint frame.
    std::vector<bool> placed(scene.bodies.size(), false);
    placed[model->root] = true;
    for (bool progress = true; progress;) {
        progress = false;
        for (const auto& j : model->joints) {
            const int p = index[j.parent], c = index[j.child];
            if (placed[p] && !placed[c]) {
                scene.bodies[c].pose = scene.bodies[p].pose * j.origin;
                placed[c] = progress = true;
            }
        }
    }
    for (const auto& uj : model->joints) {
        sdk::Joint j;
        j.name = uj.name;
        j.parent = index[uj.parent];
        j.child = index[uj.child];
        j.origin = uj.origin;
        j.axis = uj.axis;
        j.type = uj.type == "revolute"     ? sdk::JointType::Revolute
                 : uj.type == "continuous" ? sdk::JointType::Continuous
                 : uj.type == "prismatic"  ? sdk::JointType::Prismatic
                                           : sdk::JointType::Fixed;
        j.limited = uj.hasLimits;
        j.lower = uj.lower;
        j.upper = uj.upper;
        j.maxVelocity = uj.velocity;
        scene.joints.push_back(j);
    }
    // Mimics by index into the description's joints (the parser dropped those of unknown joints).
    for (std::size_t k = 0; k < model->joints.size(); ++k) {
        const auto& m = model->joints[k].mimic;
        if (!m) continue;
        for (std::size_t s = 0; s < model->joints.size(); ++s)
            if (model->joints[s].name == m->joint) {
                scene.joints[k].mimic = int(s);
                scene.joints[k].mimicMultiplier = m->multiplier;
                scene.joints[k].mimicOffset = m->offset;
            }
    }
    if (request.options.has("srdf") && request.options.get("srdf").is_string() && !request.options.getString("srdf").empty()) {
        const std::string srdf = request.options.getString("srdf");
        const auto stext = sdk::readFile(srdf);
        if (!stext) {
            result.diagnostics.error("", "SRDF file " + srdf + " cannot be read");
        } else if (auto pairs = parseSrdfDisabledCollisions(*stext, srdf, result.diagnostics)) {
            for (const auto& [a, b] : *pairs) {
                if (!index.count(a) || !index.count(b)) {
                    sdk::Diagnostic d;
                    d.severity = sdk::Severity::Warning;
                    d.file = srdf;
                    d.message = "disable_collisions names link \"" + (index.count(a) ? b : a) + "\", which the URDF does not have; ignored";
                    result.diagnostics.add(std::move(d));
                    continue;
                }
                scene.disabledCollisions.emplace_back(a, b);
            }
        }
    }
    if (!result.diagnostics.hasErrors()) result.status = sdk::ImportStatus::Loaded;
    return result;
}

sdk::ProviderInfo UrdfImporterProvider::info() const {
    sdk::ProviderInfo i;
    i.name = "urdf";
    i.version = PROTOPLAN_PLUGIN_VERSION;
    i.summary = "robots from URDF (*.urdf): links with collision and visual geometry, inertials, and revolute, "
                "continuous, prismatic and fixed joints; package:// URIs against search roots; SRDF "
                "disable_collisions";
    i.parameters = {sdk::param("srdf", sdk::ParamType::String, "SRDF file whose disable_collisions pairs are never checked")
                        .withDefault("")};
    i.capabilities = {"robot"};
    return i;
}

std::unique_ptr<sdk::Importer> UrdfImporterProvider::create(const sdk::ParamValues&) const {
    return std::make_unique<UrdfImporter>();
}

}  // namespace protoplan::plugins::importer_urdf
