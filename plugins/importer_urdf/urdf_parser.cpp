#include "urdf_model.h"

#include "protoplan/util/pose_params.h"

#include <tinyxml2.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <set>
#include <sstream>

namespace protoplan::plugins::importer_urdf {
namespace {

using tinyxml2::XMLElement;

// "XML_ERROR_PARSING_ELEMENT" -> "error parsing element".
std::string xmlError(const tinyxml2::XMLDocument& doc) {
    std::string n = doc.ErrorName();
    if (n.rfind("XML_", 0) == 0) n = n.substr(4);
    for (auto& c : n) c = c == '_' ? ' ' : char(std::tolower(static_cast<unsigned char>(c)));
    return n;
}

class Reader {
public:
    Reader(const std::string& file, sdk::Diagnostics& diag) : file_(file), diag_(diag) {}

    void error(int line, const std::string& message) {
        sdk::Diagnostic d;
        d.file = file_;
        d.line = line;
        d.message = message;
        diag_.add(std::move(d));
    }

    // "x y z" (n numbers) in attribute `name` of `e`; `fallback` when the attribute is absent.
    std::optional<std::vector<double>> numbers(const XMLElement* e, const char* name, std::size_t n,
                                               std::optional<std::vector<double>> fallback = std::nullopt) {
        const char* text = e->Attribute(name);
        if (!text) {
            if (!fallback) error(e->GetLineNum(), std::string("<") + e->Name() + "> needs attribute \"" + name + "\"");
            return fallback;
        }
        std::istringstream in(text);
        std::vector<double> out;
        double x;
        while (in >> x) out.push_back(x);
        if (!in.eof() || out.size() != n || std::any_of(out.begin(), out.end(), [](double v) { return !std::isfinite(v); })) {
            error(e->GetLineNum(), std::string("<") + e->Name() + " " + name + "=\"" + text + "\"> must be " + std::to_string(n) +
                                       " finite number" + (n > 1 ? "s" : ""));
            return std::nullopt;
        }
        return out;
    }

    std::optional<double> number(const XMLElement* e, const char* name, std::optional<double> fallback = std::nullopt) {
        auto v = numbers(e, name, 1, fallback ? std::optional<std::vector<double>>(std::vector<double>{*fallback}) : std::nullopt);
        if (!v) return std::nullopt;
        return (*v)[0];
    }

    sdk::Pose origin(const XMLElement* parent) {
        sdk::Pose p;
        const XMLElement* o = parent->FirstChildElement("origin");
        if (!o) return p;
        if (auto xyz = numbers(o, "xyz", 3, std::vector<double>{0, 0, 0})) p.position = sdk::Vec3((*xyz)[0], (*xyz)[1], (*xyz)[2]);
        if (auto rpy = numbers(o, "rpy", 3, std::vector<double>{0, 0, 0}))
            p.orientation = sdk::quatFromRpy(sdk::Vec3((*rpy)[0], (*rpy)[1], (*rpy)[2]));
        return p;
    }

    std::optional<std::array<float, 4>> rgba(const XMLElement* material) {
        const XMLElement* c = material->FirstChildElement("color");
        if (!c) return std::nullopt;
        auto v = numbers(c, "rgba", 4);
        if (!v) return std::nullopt;
        for (double x : *v)
            if (x < 0 || x > 1) {
                error(c->GetLineNum(), "<color rgba> components must be in [0, 1]");
                return std::nullopt;
            }
        return std::array<float, 4>{float((*v)[0]), float((*v)[1]), float((*v)[2]), float((*v)[3])};
    }

    std::optional<UrdfShape> shape(const XMLElement* e, const std::map<std::string, std::array<float, 4>>& materials) {
        UrdfShape s;
        s.line = e->GetLineNum();
        s.origin = origin(e);
        const XMLElement* g = e->FirstChildElement("geometry");
        const XMLElement* k = g ? g->FirstChildElement() : nullptr;
        if (!k) {
            error(e->GetLineNum(), std::string("<") + e->Name() + "> needs a <geometry> with <mesh>, <box>, <cylinder> or <sphere>");
            return std::nullopt;
        }
        const std::string kind = k->Name();
        auto& geo = s.geometry;
        if (kind == "mesh") {
            geo.kind = UrdfGeometry::Kind::Mesh;
            const char* f = k->Attribute("filename");
            if (!f || !*f) {
                error(k->GetLineNum(), "<mesh> needs attribute \"filename\"");
                return std::nullopt;
            }
            geo.filename = f;
            if (auto sc = numbers(k, "scale", 3, std::vector<double>{1, 1, 1})) geo.scale = sdk::Vec3((*sc)[0], (*sc)[1], (*sc)[2]);
        } else if (kind == "box") {
            geo.kind = UrdfGeometry::Kind::Box;
            auto sz = numbers(k, "size", 3);
            if (!sz) return std::nullopt;
            geo.size = sdk::Vec3((*sz)[0], (*sz)[1], (*sz)[2]);
        } else if (kind == "cylinder") {
            geo.kind = UrdfGeometry::Kind::Cylinder;
            auto r = number(k, "radius"), l = number(k, "length");
            if (!r || !l) return std::nullopt;
            geo.radius = *r;
            geo.length = *l;
        } else if (kind == "sphere") {
            geo.kind = UrdfGeometry::Kind::Sphere;
            auto r = number(k, "radius");
            if (!r) return std::nullopt;
            geo.radius = *r;
        } else {
            error(k->GetLineNum(), "unknown geometry <" + kind + ">; valid: mesh, box, cylinder, sphere");
            return std::nullopt;
        }
        if (geo.kind != UrdfGeometry::Kind::Mesh && (geo.radius < 0 || geo.length < 0 || (geo.size.array() < 0).any())) {
            error(k->GetLineNum(), "<" + kind + "> dimensions must not be negative");
            return std::nullopt;
        }
        if (const XMLElement* m = e->FirstChildElement("material")) {
            if (auto c = rgba(m)) {
                s.color = c;
            } else if (const char* n = m->Attribute("name"); n && materials.count(n)) {
                s.color = materials.at(n);
            }
        }
        return s;
    }

    std::optional<UrdfInertial> inertial(const XMLElement* e) {
        UrdfInertial in;
        in.origin = origin(e);
        const XMLElement* m = e->FirstChildElement("mass");
        const XMLElement* i = e->FirstChildElement("inertia");
        if (!m || !i) {
            error(e->GetLineNum(), "<inertial> needs <mass value> and <inertia ixx ixy ixz iyy iyz izz>");
            return std::nullopt;
        }
        auto mass = number(m, "value");
        if (!mass) return std::nullopt;
        if (*mass < 0) {
            error(m->GetLineNum(), "<mass value> must not be negative");
            return std::nullopt;
        }
        in.mass = *mass;
        double v[6];
        const char* names[6] = {"ixx", "ixy", "ixz", "iyy", "iyz", "izz"};
        for (int k = 0; k < 6; ++k) {
            auto x = number(i, names[k], 0.0);
            if (!x) return std::nullopt;
            v[k] = *x;
        }
        in.inertia << v[0], v[1], v[2], v[1], v[3], v[4], v[2], v[4], v[5];
        return in;
    }

    std::optional<UrdfJoint> joint(const XMLElement* e) {
        UrdfJoint j;
        j.line = e->GetLineNum();
        const char* n = e->Attribute("name");
        const char* t = e->Attribute("type");
        if (!n || !t) {
            error(j.line, "<joint> needs attributes \"name\" and \"type\"");
            return std::nullopt;
        }
        j.name = n;
        j.type = t;
        static const std::set<std::string> known = {"revolute", "continuous", "prismatic", "fixed"};
        if (!known.count(j.type)) {
            error(j.line, "joint \"" + j.name + "\" has type \"" + j.type + "\"; supported: continuous, fixed, prismatic, revolute" +
                              (j.type == "floating" || j.type == "planar" ? " (floating and planar joints are not)" : ""));
            return std::nullopt;
        }
        const XMLElement* p = e->FirstChildElement("parent");
        const XMLElement* c = e->FirstChildElement("child");
        if (!p || !p->Attribute("link") || !c || !c->Attribute("link")) {
            error(j.line, "joint \"" + j.name + "\" needs <parent link=\"...\"/> and <child link=\"...\"/>");
            return std::nullopt;
        }
        j.parent = p->Attribute("link");
        j.child = c->Attribute("link");
        j.origin = origin(e);
        if (const XMLElement* a = e->FirstChildElement("axis")) {
            auto xyz = numbers(a, "xyz", 3);
            if (!xyz) return std::nullopt;
            j.axis = sdk::Vec3((*xyz)[0], (*xyz)[1], (*xyz)[2]);
            if (j.axis.norm() < 1e-12 && j.type != "fixed") {
                error(a->GetLineNum(), "joint \"" + j.name + "\": <axis xyz> must not be zero");
                return std::nullopt;
            }
            if (j.axis.norm() > 0) j.axis.normalize();
        }
        const XMLElement* l = e->FirstChildElement("limit");
        if (j.type == "revolute" || j.type == "prismatic") {
            if (!l) {
                error(j.line, "joint \"" + j.name + "\" is " + j.type + " and needs <limit lower=\"...\" upper=\"...\"/>");
                return std::nullopt;
            }
            auto lo = number(l, "lower", 0.0), hi = number(l, "upper", 0.0);
            if (!lo || !hi) return std::nullopt;
            if (*lo > *hi) {
                error(l->GetLineNum(), "joint \"" + j.name + "\": lower limit " + std::to_string(*lo) + " exceeds upper " + std::to_string(*hi));
                return std::nullopt;
            }
            j.hasLimits = true;
            j.lower = *lo;
            j.upper = *hi;
        }
        return j;
    }

private:
    std::string file_;
    sdk::Diagnostics& diag_;
};

// Parses `text` into `doc` and returns its <robot> element; null (with the error) when the XML is
// not well formed or the root is something else. `kind`: "URDF" or "SRDF", for the message.
const XMLElement* robotElement(tinyxml2::XMLDocument& doc, const std::string& text, Reader& rd, const std::string& kind) {
    if (doc.Parse(text.data(), text.size()) != tinyxml2::XML_SUCCESS) {
        rd.error(doc.ErrorLineNum(), "not well-formed XML: " + xmlError(doc));
        return nullptr;
    }
    const XMLElement* robot = doc.FirstChildElement("robot");
    if (!robot) rd.error(1, std::string("not ") + (kind == "URDF" ? "a " : "an ") + kind + " file: the root element must be <robot>");
    return robot;
}

}  // namespace

std::optional<UrdfModel> parseUrdf(const std::string& text, const std::string& file, sdk::Diagnostics& diag) {
    tinyxml2::XMLDocument doc;
    Reader rd(file, diag);
    const XMLElement* robot = robotElement(doc, text, rd, "URDF");
    if (!robot) return std::nullopt;
    const int before = diag.errorCount();
    UrdfModel m;
    if (const char* n = robot->Attribute("name")) m.name = n;
    std::map<std::string, std::array<float, 4>> materials;
    for (const XMLElement* e = robot->FirstChildElement("material"); e; e = e->NextSiblingElement("material"))
        if (const char* n = e->Attribute("name"))
            if (auto c = rd.rgba(e)) materials[n] = *c;
    std::map<std::string, int> linkIndex;
    for (const XMLElement* e = robot->FirstChildElement("link"); e; e = e->NextSiblingElement("link")) {
        UrdfLink l;
        l.line = e->GetLineNum();
        const char* n = e->Attribute("name");
        if (!n || !*n) {
            rd.error(l.line, "<link> needs attribute \"name\"");
            continue;
        }
        l.name = n;
        if (!linkIndex.emplace(l.name, int(m.links.size())).second) {
            rd.error(l.line, "link \"" + l.name + "\" is defined twice");
            continue;
        }
        if (const XMLElement* i = e->FirstChildElement("inertial")) l.inertial = rd.inertial(i);
        for (const XMLElement* v = e->FirstChildElement("visual"); v; v = v->NextSiblingElement("visual"))
            if (auto s = rd.shape(v, materials)) l.visuals.push_back(*s);
        for (const XMLElement* c = e->FirstChildElement("collision"); c; c = c->NextSiblingElement("collision"))
            if (auto s = rd.shape(c, materials)) l.collisions.push_back(*s);
        m.links.push_back(std::move(l));
    }
    if (m.links.empty()) {
        rd.error(robot->GetLineNum(), "the robot has no <link>");
        return std::nullopt;
    }
    std::vector<int> parentJoint(m.links.size(), -1);
    std::set<std::string> jointNames;
    for (const XMLElement* e = robot->FirstChildElement("joint"); e; e = e->NextSiblingElement("joint")) {
        auto j = rd.joint(e);
        if (!j) continue;
        if (!jointNames.insert(j->name).second) {
            rd.error(j->line, "joint \"" + j->name + "\" is defined twice");
            continue;
        }
        const auto p = linkIndex.find(j->parent), c = linkIndex.find(j->child);
        if (p == linkIndex.end() || c == linkIndex.end()) {
            rd.error(j->line, "joint \"" + j->name + "\" names link \"" + (p == linkIndex.end() ? j->parent : j->child) +
                                  "\", which is not defined");
            continue;
        }
        if (parentJoint[c->second] >= 0) {
            rd.error(j->line, "link \"" + j->child + "\" is the child of two joints (\"" + m.joints[parentJoint[c->second]].name +
                                  "\" and \"" + j->name + "\"); a URDF is a tree");
            continue;
        }
        parentJoint[c->second] = int(m.joints.size());
        m.joints.push_back(*j);
    }
    if (diag.errorCount() != before) return std::nullopt;
    std::vector<int> roots;
    for (std::size_t i = 0; i < m.links.size(); ++i)
        if (parentJoint[i] < 0) roots.push_back(int(i));
    if (roots.size() != 1) {
        std::string names;
        for (int r : roots) names += (names.empty() ? "" : ", ") + m.links[r].name;
        rd.error(robot->GetLineNum(), roots.empty() ? "the joints form a cycle: no link is the root"
                                                    : "the robot has " + std::to_string(roots.size()) +
                                                          " root links (" + names + "); a URDF is one tree");
        return std::nullopt;
    }
    m.root = roots.front();
    // Every link reachable from the root (a cycle elsewhere leaves links unreachable).
    std::vector<bool> seen(m.links.size(), false);
    std::vector<int> stack{m.root};
    while (!stack.empty()) {
        const int l = stack.back();
        stack.pop_back();
        seen[l] = true;
        for (const auto& j : m.joints)
            if (j.parent == m.links[l].name) stack.push_back(linkIndex[j.child]);
    }
    for (std::size_t i = 0; i < m.links.size(); ++i)
        if (!seen[i]) {
            rd.error(m.links[i].line, "link \"" + m.links[i].name + "\" is on a cycle of joints; a URDF is a tree");
            return std::nullopt;
        }
    return m;
}

std::optional<std::vector<std::pair<std::string, std::string>>> parseSrdfDisabledCollisions(const std::string& text,
                                                                                            const std::string& file,
                                                                                            sdk::Diagnostics& diag) {
    tinyxml2::XMLDocument doc;
    Reader rd(file, diag);
    const XMLElement* robot = robotElement(doc, text, rd, "SRDF");
    if (!robot) return std::nullopt;
    std::vector<std::pair<std::string, std::string>> out;
    for (const XMLElement* e = robot->FirstChildElement("disable_collisions"); e; e = e->NextSiblingElement("disable_collisions")) {
        const char* a = e->Attribute("link1");
        const char* b = e->Attribute("link2");
        if (!a || !b) {
            rd.error(e->GetLineNum(), "<disable_collisions> needs attributes \"link1\" and \"link2\"");
            return std::nullopt;
        }
        out.emplace_back(a, b);
    }
    return out;
}

}  // namespace protoplan::plugins::importer_urdf
