#include "urdf_model.h"

#include "protoplan/util/pose_params.h"

#include <console_bridge/console.h>
#include <tinyxml2.h>

#include <Eigen/Eigenvalues>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cctype>
#include <map>
#include <mutex>
#include <regex>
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

class Reporter {
public:
    Reporter(const std::string& file, sdk::Diagnostics& diag) : file_(file), diag_(diag) {}

    void error(int line, const std::string& message) { add(line, message, sdk::Severity::Error); }
    void warning(int line, const std::string& message) { add(line, message, sdk::Severity::Warning); }

private:
    void add(int line, const std::string& message, sdk::Severity severity) {
        sdk::Diagnostic d;
        d.severity = severity;
        d.file = file_;
        d.line = line;
        d.message = message;
        diag_.add(std::move(d));
    }

    std::string file_;
    sdk::Diagnostics& diag_;
};

struct LogMessage {
    bool error = false;  ///< else a warning
    std::string text;
};

// urdfdom's messages of one parse, taken from console_bridge instead of going to stderr: they
// are what the diagnostics say when urdfdom rejects a file. console_bridge's handler and level
// are process-wide, so parses through it are serialised.
class UrdfdomLog final : public console_bridge::OutputHandler {
public:
    UrdfdomLog() : lock_(mutex()), level_(console_bridge::getLogLevel()) {
        console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_WARN);
        console_bridge::useOutputHandler(this);
    }
    ~UrdfdomLog() override {
        console_bridge::restorePreviousOutputHandler();
        console_bridge::setLogLevel(level_);
    }
    UrdfdomLog(const UrdfdomLog&) = delete;
    UrdfdomLog& operator=(const UrdfdomLog&) = delete;

    void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
        if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) messages.push_back({level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR, text});
    }

    std::vector<LogMessage> messages;

private:
    static std::mutex& mutex() {
        static std::mutex m;
        return m;
    }

    std::lock_guard<std::mutex> lock_;
    console_bridge::LogLevel level_;
};

// The elements of the text by tag and name attribute, for the lines urdfdom does not keep.
class Locator {
public:
    explicit Locator(const XMLElement* robot) : robot_(robot) {
        for (const XMLElement* e = robot->FirstChildElement(); e; e = e->NextSiblingElement()) {
            const char* n = e->Attribute("name");
            byName_[{e->Name(), n ? n : ""}].push_back(e);
        }
    }

    const XMLElement* robot() const { return robot_; }

    /// The `n`th (from 0) <tag name="name"> under <robot>; null when there is none.
    const XMLElement* named(const std::string& tag, const std::string& name, std::size_t n = 0) const {
        const auto it = byName_.find({tag, name});
        return it != byName_.end() && n < it->second.size() ? it->second[n] : nullptr;
    }

    int line(const XMLElement* e) const { return e ? e->GetLineNum() : robot_->GetLineNum(); }

    /// The first link, joint or material a urdfdom message names ("joint [j]", "link 'a'",
    /// "Material [m]"), in the order it names them; null when it names none of the text's.
    const XMLElement* elementOf(const std::string& message) const {
        static const std::regex named(R"((link|joint|material)\s*(?:\[([^\]]*)\]|'([^']*)'))", std::regex::icase);
        for (std::sregex_iterator it(message.begin(), message.end(), named), end; it != end; ++it) {
            std::string tag = (*it)[1];
            for (auto& c : tag) c = char(std::tolower(static_cast<unsigned char>(c)));
            if (const XMLElement* e = this->named(tag, (*it)[2].matched ? (*it)[2] : (*it)[3])) return e;
        }
        return nullptr;
    }

    /// The children of `e` called `tag`, in order.
    static std::vector<const XMLElement*> children(const XMLElement* e, const char* tag) {
        std::vector<const XMLElement*> out;
        for (const XMLElement* c = e ? e->FirstChildElement(tag) : nullptr; c; c = c->NextSiblingElement(tag)) out.push_back(c);
        return out;
    }

private:
    const XMLElement* robot_;
    std::map<std::pair<std::string, std::string>, std::vector<const XMLElement*>> byName_;
};

// Parses `text` into `doc` and returns its <robot> element; null (with the error) when the XML is
// not well formed or the root is something else. `kind`: "URDF" or "SRDF", for the message.
const XMLElement* robotElement(tinyxml2::XMLDocument& doc, const std::string& text, Reporter& rd, const std::string& kind) {
    if (doc.Parse(text.data(), text.size()) != tinyxml2::XML_SUCCESS) {
        rd.error(doc.ErrorLineNum(), "not well-formed XML: " + xmlError(doc));
        return nullptr;
    }
    const XMLElement* robot = doc.FirstChildElement("robot");
    if (!robot) rd.error(1, std::string("not ") + (kind == "URDF" ? "a " : "an ") + kind + " file: the root element must be <robot>");
    return robot;
}

std::string attr(const XMLElement* e, const char* name) {
    const char* a = e ? e->Attribute(name) : nullptr;
    return a ? a : "";
}

// The links no joint has as child, in the order of the text.
std::vector<std::string> rootLinks(const Locator& at) {
    std::set<std::string> children;
    for (const XMLElement* j : Locator::children(at.robot(), "joint")) children.insert(attr(j->FirstChildElement("child"), "link"));
    std::vector<std::string> roots;
    for (const XMLElement* l : Locator::children(at.robot(), "link"))
        if (!children.count(attr(l, "name"))) roots.push_back(attr(l, "name"));
    return roots;
}

std::string rootsMessage(const std::vector<std::string>& roots) {
    if (roots.empty()) return "the joints form a cycle: no link is the root";
    std::string names;
    for (const auto& r : roots) names += (names.empty() ? "" : ", ") + r;
    return "the robot has " + std::to_string(roots.size()) + " root links (" + names + "); a URDF is one tree";
}

// The first element at or below `e`, in the order of the text, that `pred` accepts.
template <class Pred>
const XMLElement* findBelow(const XMLElement* e, Pred&& pred) {
    if (!e) return nullptr;
    if (pred(e)) return e;
    for (const XMLElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement())
        if (const XMLElement* f = findBelow(c, pred)) return f;
    return nullptr;
}

// The element below `in` (a link, joint or material) that urdfdom's messages are about: the
// first with an attribute holding a value they quote ("mass [x y] is not a float", "component
// [x]"), else the first of the kind their words name ("joint limit: no effort"); `in` itself
// when neither is there.
const XMLElement* refine(const XMLElement* in, const std::vector<std::string>& messages) {
    static const std::regex quoted(R"(\[([^\]]*)\]|\(([^)]*)\)|'([^']*)')");
    const std::string own = attr(in, "name");
    for (const auto& text : messages)
        for (std::sregex_iterator it(text.begin(), text.end(), quoted), end; it != end; ++it) {
            const std::string v = (*it)[1].matched ? (*it)[1] : (*it)[2].matched ? (*it)[2] : (*it)[3];
            if (v.empty() || v == own) continue;
            const XMLElement* f = findBelow(in, [&](const XMLElement* e) {
                for (const tinyxml2::XMLAttribute* a = e->FirstAttribute(); a; a = a->Next()) {
                    std::istringstream pieces(a->Value());
                    std::string piece;
                    if (a->Value() == v) return e != in;
                    while (pieces >> piece)
                        if (piece == v) return e != in;
                }
                return false;
            });
            if (f) return f;
        }
    static const std::pair<const char*, const char*> words[] = {
        {"limit", "limit"},       {"safety", "safety_controller"}, {"dynamics", "dynamics"}, {"calibration", "calibration"},
        {"mimic", "mimic"},       {"inertia element", "inertia"}, {"mass", "mass"},         {"Inertial", "inertial"},
        {"origin", "origin"},     {"axis", "axis"},               {"Geometry tag", "geometry"}, {"Box", "box"},
        {"Sphere", "sphere"},     {"Cylinder", "cylinder"},       {"Mesh", "mesh"},         {"Visual material", "material"}};
    // Of that kind, preferably one without the attribute a message says is missing ("joint
    // limit: no effort", "inertia element missing ixx attribute"), or a <geometry> without child.
    static const std::regex missing(R"((?:missing|no|contain a|have a) (\w+))");
    std::string lacking;
    std::smatch mm;
    for (const auto& text : messages)
        if (lacking.empty() && std::regex_search(text, mm, missing)) lacking = mm[1];
    for (const auto& text : messages)
        for (const auto& [word, tag] : words) {
            if (text.find(word) == std::string::npos) continue;
            const std::string t = tag;
            auto ofKind = [&](const XMLElement* e) { return e != in && t == e->Name(); };
            const XMLElement* f = findBelow(in, [&](const XMLElement* e) {
                return ofKind(e) && (t == "geometry" ? !e->FirstChildElement() : lacking.empty() || !e->Attribute(lacking.c_str()));
            });
            if (!f) f = findBelow(in, ofKind);
            if (f) return f;
        }
    return in;
}

const char* kSupportedJoints = "supported: continuous, fixed, prismatic, revolute";

// urdfdom rejected the text (it stops at the first problem, or drops the element, and names it
// without a position):
// the error at the element it names, in the words the tinyxml2 reader used for the problems
// both find, else urdfdom's own.
void explainRejection(const std::vector<LogMessage>& log, const Locator& at, Reporter& rd) {
    // The first error is the cause; those after it are urdfdom's consequences of it.
    std::string first;
    for (const auto& msg : log)
        if (msg.error && first.empty()) first = msg.text;
    std::smatch m;
    auto find = [&](const char* pattern) { return std::regex_search(first, m, std::regex(pattern)); };
    const auto jointLine = [&](const std::string& name, std::size_t n = 0) { return at.line(at.named("joint", name, n)); };
    if (find(R"(Joint \[(.*)\] is of type (REVOLUTE|PRISMATIC))")) {
        const std::string type = m[2] == "REVOLUTE" ? "revolute" : "prismatic";
        rd.error(jointLine(m[1]), "joint \"" + m[1].str() + "\" is " + type + " and needs <limit lower=\"...\" upper=\"...\"/>");
    } else if (find(R"((?:child|parent) link \[(.*)\] of joint \[(.*)\] not found)")) {
        rd.error(jointLine(m[2]), "joint \"" + m[2].str() + "\" names link \"" + m[1].str() + "\", which is not defined");
    } else if (find(R"(Joint \[(.*)\] is missing a parent and/or child)")) {
        rd.error(jointLine(m[1]), "joint \"" + m[1].str() + "\" needs <parent link=\"...\"/> and <child link=\"...\"/>");
    } else if (find(R"(Two root links found|No root link found)")) {
        rd.error(at.robot()->GetLineNum(), rootsMessage(rootLinks(at)));
    } else if (find(R"(link '(.*)' is not unique)")) {
        rd.error(at.line(at.named("link", m[1], 1)), "link \"" + m[1].str() + "\" is defined twice");
    } else if (find(R"(joint '(.*)' is not unique)")) {
        rd.error(jointLine(m[1], 1), "joint \"" + m[1].str() + "\" is defined twice");
    } else if (find(R"(Joint \[(.*)\] has no known type \[(.*)\])")) {
        rd.error(jointLine(m[1]), "joint \"" + m[1].str() + "\" has type \"" + m[2].str() + "\"; " + kSupportedJoints);
    } else if (find(R"(No name given for the link)")) {
        rd.error(at.line(at.named("link", "")), "<link> needs attribute \"name\"");
    } else if (find(R"(unnamed joint found|joint \[(.*)\] has no type)")) {
        rd.error(m[1].matched ? jointLine(m[1]) : at.line(at.named("joint", "")), "<joint> needs attributes \"name\" and \"type\"");
    } else if (find(R"(No link elements found)")) {
        rd.error(at.robot()->GetLineNum(), "the robot has no <link>");
    } else if (find(R"(No name given for the robot)")) {
        rd.error(at.robot()->GetLineNum(), "<robot> needs attribute \"name\"");
    } else {
        // Its detail and the element it names ("Box shape has no size attribute", "Could not
        // parse collision element for Link [a]"); the closing summaries add nothing.
        std::vector<std::string> messages;
        const XMLElement* in = nullptr;
        for (const auto& msg : log) {
            if (!msg.error || msg.text.find("is not initialized correctly") != std::string::npos) continue;
            messages.push_back(msg.text);
            if (!in) in = at.elementOf(msg.text);
        }
        const XMLElement* e = in ? refine(in, messages) : at.robot();
        if (find(R"(Unknown geometry type '(.*)')")) {
            const std::string kind = m[1];
            const XMLElement* k = findBelow(in ? in : at.robot(), [&](const XMLElement* x) { return kind == x->Name(); });
            rd.error(at.line(k ? k : e), "unknown geometry <" + kind + ">; valid: mesh, box, cylinder, sphere");
            return;
        }
        std::string text;
        for (const auto& t : messages) text += (text.empty() ? "" : "; ") + t;
        rd.error(e->GetLineNum(), "urdfdom rejects the file: " + (text.empty() ? "(no reason given)" : text));
    }
}

sdk::Vec3 vec(const urdf::Vector3& v) { return sdk::Vec3(v.x, v.y, v.z); }

sdk::Pose pose(const urdf::Pose& p) {
    sdk::Pose out;
    out.position = vec(p.position);
    out.orientation = sdk::Quat(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z);
    return out;
}

// urdfdom's model in the plugin's terms, in the order of the text and with its lines, and the
// checks urdfdom does not make.
class Builder {
public:
    Builder(const Locator& at, Reporter& rd) : at_(at), rd_(rd) {}

    std::optional<UrdfShape> shape(const urdf::Collision* c, const urdf::Visual* v, const XMLElement* e) {
        UrdfShape s;
        s.line = at_.line(e);
        s.origin = pose(c ? c->origin : v->origin);
        const urdf::Geometry* g = (c ? c->geometry : v->geometry).get();
        const XMLElement* ge = e ? e->FirstChildElement("geometry") : nullptr;
        const XMLElement* k = ge ? ge->FirstChildElement() : e;
        auto& geo = s.geometry;
        switch (g->type) {
            case urdf::Geometry::MESH: {
                const auto& mesh = static_cast<const urdf::Mesh&>(*g);
                geo.kind = UrdfGeometry::Kind::Mesh;
                geo.filename = mesh.filename;
                geo.scale = vec(mesh.scale);
                // Zero flattens the mesh, a negative factor mirrors it (inside out): both refused.
                if (!geo.scale.allFinite() || (geo.scale.array() < 1e-6).any() || (geo.scale.array() > 1e6).any()) {
                    std::ostringstream os;
                    os << "<mesh scale> must be three factors in [1e-6, 1e6] (no zero, no mirroring), got \"" << geo.scale.x() << " "
                       << geo.scale.y() << " " << geo.scale.z() << "\"";
                    rd_.error(at_.line(k), os.str());
                    return std::nullopt;
                }
                if (geo.filename.empty()) {
                    rd_.error(at_.line(k), "<mesh> needs attribute \"filename\"");
                    return std::nullopt;
                }
                break;
            }
            case urdf::Geometry::BOX:
                geo.kind = UrdfGeometry::Kind::Box;
                geo.size = vec(static_cast<const urdf::Box&>(*g).dim);
                break;
            case urdf::Geometry::CYLINDER:
                geo.kind = UrdfGeometry::Kind::Cylinder;
                geo.radius = static_cast<const urdf::Cylinder&>(*g).radius;
                geo.length = static_cast<const urdf::Cylinder&>(*g).length;
                break;
            case urdf::Geometry::SPHERE:
                geo.kind = UrdfGeometry::Kind::Sphere;
                geo.radius = static_cast<const urdf::Sphere&>(*g).radius;
                break;
        }
        if (geo.kind != UrdfGeometry::Kind::Mesh && (geo.radius < 0 || geo.length < 0 || (geo.size.array() < 0).any())) {
            rd_.error(at_.line(k), "<" + std::string(k ? k->Name() : "geometry") + "> dimensions must not be negative");
            return std::nullopt;
        }
        // urdfdom resolves a named material to the top-level one; a texture-only material has
        // its default colour (black), which is no colour of the file's.
        if (v && v->material) {
            const auto& mat = *v->material;
            const urdf::Color& c = mat.color;
            const bool defaultColor = c.r == 0 && c.g == 0 && c.b == 0 && c.a == 1;
            if (mat.texture_filename.empty() || !defaultColor) s.color = std::array<float, 4>{c.r, c.g, c.b, c.a};
        }
        return s;
    }

    std::optional<UrdfInertial> inertial(const urdf::Inertial& i, const XMLElement* e) {
        UrdfInertial in;
        in.origin = pose(i.origin);
        if (i.mass < 0) {
            rd_.error(at_.line(e ? e->FirstChildElement("mass") : nullptr), "<mass value> must not be negative");
            return std::nullopt;
        }
        in.mass = i.mass;
        in.inertia << i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz;
        // A physical inertia is symmetric positive semi-definite (its principal moments >= 0).
        const Eigen::SelfAdjointEigenSolver<sdk::Mat3> eig(in.inertia);
        const double scale = in.inertia.cwiseAbs().maxCoeff();
        if (!std::isfinite(i.mass) || !in.inertia.allFinite() || eig.eigenvalues().minCoeff() < -1e-9 * scale) {
            std::ostringstream os;
            os << "<inertia> must be positive semi-definite (principal moments >= 0), got ixx " << i.ixx << ", iyy " << i.iyy << ", izz "
               << i.izz << ", ixy " << i.ixy << ", ixz " << i.ixz << ", iyz " << i.iyz;
            rd_.error(at_.line(e ? e->FirstChildElement("inertia") : nullptr), os.str());
            return std::nullopt;
        }
        return in;
    }

    std::optional<UrdfLink> link(const urdf::Link& ul, const XMLElement* e) {
        UrdfLink l;
        l.name = ul.name;
        l.line = at_.line(e);
        bool ok = true;
        if (ul.inertial) {
            l.inertial = inertial(*ul.inertial, e->FirstChildElement("inertial"));
            ok = ok && l.inertial.has_value();
        }
        // urdfdom keeps the elements' order and fails the link on any bad one, so the i-th of its
        // array is the i-th element of the text.
        const auto vx = Locator::children(e, "visual"), cx = Locator::children(e, "collision");
        for (std::size_t i = 0; i < ul.visual_array.size(); ++i) {
            if (auto s = shape(nullptr, ul.visual_array[i].get(), i < vx.size() ? vx[i] : e)) l.visuals.push_back(*s);
            else ok = false;
        }
        for (std::size_t i = 0; i < ul.collision_array.size(); ++i) {
            if (auto s = shape(ul.collision_array[i].get(), nullptr, i < cx.size() ? cx[i] : e)) l.collisions.push_back(*s);
            else ok = false;
        }
        if (!ok) return std::nullopt;
        return l;
    }

    std::optional<UrdfJoint> joint(const urdf::Joint& uj, const XMLElement* e) {
        UrdfJoint j;
        j.name = uj.name;
        j.line = at_.line(e);
        switch (uj.type) {
            case urdf::Joint::REVOLUTE: j.type = "revolute"; break;
            case urdf::Joint::CONTINUOUS: j.type = "continuous"; break;
            case urdf::Joint::PRISMATIC: j.type = "prismatic"; break;
            case urdf::Joint::FIXED: j.type = "fixed"; break;
            default: {
                const std::string t = attr(e, "type");
                rd_.error(j.line, "joint \"" + j.name + "\" has type \"" + t + "\"; " + kSupportedJoints +
                                      (t == "floating" || t == "planar" ? " (floating and planar joints are not)" : ""));
                return std::nullopt;
            }
        }
        j.parent = uj.parent_link_name;
        j.child = uj.child_link_name;
        j.origin = pose(uj.parent_to_joint_origin_transform);
        const XMLElement* a = e ? e->FirstChildElement("axis") : nullptr;
        if (j.type != "fixed") {
            j.axis = vec(uj.axis);
            if (j.axis.norm() < 1e-12) {
                rd_.error(at_.line(a ? a : e), "joint \"" + j.name + "\": <axis xyz> must not be zero");
                return std::nullopt;
            }
            j.axis.normalize();
        } else if (const char* xyz = a ? a->Attribute("xyz") : nullptr) {
            // urdfdom skips a fixed joint's axis; it is kept as written (urdfdom's number parser).
            try {
                urdf::Vector3 v;
                v.init(xyz);
                j.axis = vec(v);
                if (j.axis.norm() > 0) j.axis.normalize();
            } catch (const std::exception&) {
                rd_.error(a->GetLineNum(), std::string("<axis xyz=\"") + xyz + "\"> must be 3 finite numbers");
                return std::nullopt;
            }
        }
        if ((j.type == "revolute" || j.type == "prismatic") && uj.limits) {
            const XMLElement* l = e ? e->FirstChildElement("limit") : nullptr;
            if (uj.limits->lower > uj.limits->upper) {
                rd_.error(at_.line(l ? l : e), "joint \"" + j.name + "\": lower limit " + std::to_string(uj.limits->lower) +
                                                  " exceeds upper " + std::to_string(uj.limits->upper));
                return std::nullopt;
            }
            j.hasLimits = true;
            j.lower = uj.limits->lower;
            j.upper = uj.limits->upper;
        }
        if (j.type != "fixed" && uj.limits && uj.limits->velocity > 0) j.velocity = uj.limits->velocity;
        if (uj.mimic) j.mimic = UrdfMimic{uj.mimic->joint_name, uj.mimic->multiplier, uj.mimic->offset};
        return j;
    }

private:
    const Locator& at_;
    Reporter& rd_;
};

}  // namespace

std::optional<UrdfModel> parseUrdf(const std::string& text, const std::string& file, sdk::Diagnostics& diag) {
    // tinyxml2 first: it gives the line of a malformed text and of every element urdfdom names.
    tinyxml2::XMLDocument doc;
    Reporter rd(file, diag);
    const XMLElement* robot = robotElement(doc, text, rd, "URDF");
    if (!robot) return std::nullopt;
    const Locator at(robot);
    urdf::ModelInterfaceSharedPtr um;
    std::vector<LogMessage> log;
    {
        UrdfdomLog capture;
        try {
            um = urdf::parseURDF(text);
        } catch (const std::exception& e) {
            um.reset();
            capture.messages.push_back({true, e.what()});
        }
        log = std::move(capture.messages);
    }
    // urdfdom returns a model without the links, shapes or colours it logged an error for (it
    // ignores parseLink's result): an error is a rejection.
    if (!um || std::any_of(log.begin(), log.end(), [](const LogMessage& msg) { return msg.error; })) {
        explainRejection(log, at, rd);
        return std::nullopt;
    }
    // What urdfdom warned of (a visual's material that is defined nowhere: no colour).
    for (const auto& msg : log) rd.warning(at.line(at.elementOf(msg.text)), "urdfdom: " + msg.text);

    const int before = diag.errorCount();
    UrdfModel m;
    m.name = um->getName();
    Builder build(at, rd);
    std::map<std::string, int> linkIndex;
    for (const XMLElement* e : Locator::children(robot, "link")) {
        const auto ul = um->getLink(attr(e, "name"));
        if (!ul) continue;  // urdfdom has every named link once; nameless ones it rejects
        if (auto l = build.link(*ul, e)) {
            linkIndex[l->name] = int(m.links.size());
            m.links.push_back(std::move(*l));
        }
    }
    std::vector<int> parentJoint(m.links.size(), -1);
    for (const XMLElement* e : Locator::children(robot, "joint")) {
        const auto uj = um->getJoint(attr(e, "name"));
        if (!uj) continue;
        auto j = build.joint(*uj, e);
        if (!j) continue;
        const auto c = linkIndex.find(j->child);
        if (c == linkIndex.end() || !linkIndex.count(j->parent)) continue;  // a link with an error above
        // urdfdom lets a later joint take a child silently.
        if (parentJoint[c->second] >= 0) {
            rd.error(j->line, "link \"" + j->child + "\" is the child of two joints (\"" + m.joints[parentJoint[c->second]].name +
                                  "\" and \"" + j->name + "\"); a URDF is a tree");
            continue;
        }
        parentJoint[c->second] = int(m.joints.size());
        m.joints.push_back(std::move(*j));
    }
    if (diag.errorCount() != before) return std::nullopt;
    std::set<std::string> jointNames;
    for (const auto& j : m.joints) jointNames.insert(j.name);
    for (auto& j : m.joints)
        if (j.mimic && !jointNames.count(j.mimic->joint)) {
            const XMLElement* e = at.named("joint", j.name);
            rd.warning(at.line(e ? e->FirstChildElement("mimic") : nullptr),
                       "joint \"" + j.name + "\" mimics joint \"" + j.mimic->joint + "\", which is not defined; the mimic is ignored");
            j.mimic.reset();
        }
    // urdfdom's root must be one of the links read from the <robot> element above (a text with a
    // second <robot> after the first, say, can give it another one).
    const auto rootLink = um->getRoot();
    const auto rootIt = rootLink ? linkIndex.find(rootLink->name) : linkIndex.end();
    if (rootIt == linkIndex.end()) {
        rd.error(at.line(robot), "the URDF's root link" + (rootLink ? " \"" + rootLink->name + "\"" : std::string()) +
                                     " is not one of the links of its <robot> element; a URDF is one <robot> element whose links form a tree");
        return std::nullopt;
    }
    m.root = rootIt->second;
    // Every link reachable from the root: urdfdom finds one root, and a cycle elsewhere leaves
    // links unreachable.
    std::vector<bool> seen(m.links.size(), false);
    std::vector<int> stack{m.root};
    while (!stack.empty()) {
        const int l = stack.back();
        stack.pop_back();
        seen[l] = true;
        for (const auto& j : m.joints)
            if (j.parent == m.links[l].name && !seen[linkIndex[j.child]]) stack.push_back(linkIndex[j.child]);
    }
    for (std::size_t i = 0; i < m.links.size(); ++i)
        if (!seen[i]) {
            rd.error(m.links[i].line, "link \"" + m.links[i].name + "\" is on a cycle of joints; a URDF is a tree");
            return std::nullopt;
        }
    // A link that says it weighs nothing is a frame; it must then ride on a link with mass
    // (through fixed joints) or on the base. A moving part of zero mass would be given a
    // guessed one silently.
    std::vector<int> group(m.links.size());
    for (std::size_t i = 0; i < group.size(); ++i) group[i] = int(i);
    auto top = [&](int l) {
        while (group[std::size_t(l)] != l) l = group[std::size_t(l)];
        return l;
    };
    std::vector<const UrdfJoint*> moving(m.links.size(), nullptr);
    for (const auto& j : m.joints) {
        const int p = linkIndex[j.parent], c = linkIndex[j.child];
        if (j.type == "fixed") group[std::size_t(top(c))] = top(p);
        else moving[std::size_t(c)] = &j;
    }
    std::vector<bool> massive(m.links.size(), false);
    std::vector<const UrdfJoint*> carrier(m.links.size(), nullptr);
    for (std::size_t i = 0; i < m.links.size(); ++i) {
        const std::size_t g = std::size_t(top(int(i)));
        if (!m.links[i].inertial || m.links[i].inertial->mass > 0) massive[g] = true;  // no inertial: a mass is guessed
        if (moving[i]) carrier[g] = moving[i];
    }
    for (std::size_t i = 0; i < m.links.size(); ++i) {
        const std::size_t g = std::size_t(top(int(i)));
        if (m.links[i].inertial && m.links[i].inertial->mass == 0 && !massive[g] && carrier[g]) {
            const XMLElement* e = at.named("link", m.links[i].name);
            const XMLElement* in = e ? e->FirstChildElement("inertial") : nullptr;
            rd.error(at.line(in ? in->FirstChildElement("mass") : e), "link \"" + m.links[i].name + "\" has zero mass and moves on joint \"" +
                                                          carrier[g]->name + "\"; a moving link needs a mass > 0 (or no <inertial>, "
                                                          "to have one estimated from its geometry)");
            return std::nullopt;
        }
    }
    return m;
}

std::optional<std::vector<std::pair<std::string, std::string>>> parseSrdfDisabledCollisions(const std::string& text,
                                                                                            const std::string& file,
                                                                                            sdk::Diagnostics& diag) {
    tinyxml2::XMLDocument doc;
    Reporter rd(file, diag);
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
