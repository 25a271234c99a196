#include "moveit_request.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <sstream>

namespace protoplan::plugins::robot_urdf {
namespace {

// As in importer_moveit_scene: never assign YAML nodes, look keys up through child().
YAML::Node undefined() { return YAML::Node(YAML::NodeType::Undefined); }
bool present(const YAML::Node& n) { return n.IsDefined() && !n.IsNull(); }
YAML::Node child(const YAML::Node& map, const char* key) {
    if (!map.IsDefined() || !map.IsMap()) return undefined();
    const YAML::Node v = map[key];
    return v.IsDefined() ? v : undefined();
}
int line(const YAML::Node& n) { return n.Mark().line >= 0 ? n.Mark().line + 1 : 0; }

struct Reader {
    const std::string& file;
    std::vector<std::string>& errors;
    bool ok = true;
    void error(const YAML::Node& at, const std::string& what) {
        errors.push_back(file + ":" + std::to_string(present(at) ? line(at) : 0) + ": " + what);
        ok = false;
    }
    std::optional<double> number(const YAML::Node& n, const std::string& what) {
        if (!present(n) || !n.IsScalar()) {
            error(n, what + " must be a number");
            return std::nullopt;
        }
        try {
            const double v = n.as<double>();
            if (std::isfinite(v)) return v;
        } catch (const YAML::Exception&) {
        }
        error(n, what + " must be a finite number, got \"" + n.Scalar() + "\"");
        return std::nullopt;
    }
};

}  // namespace

std::optional<MoveitRequest> readMoveitRequest(const std::string& file, std::vector<std::string>& errors) {
    std::ifstream in(file);
    if (!in) {
        errors.push_back(file + ": cannot be read");
        return std::nullopt;
    }
    std::optional<YAML::Node> loaded;
    try {
        loaded.emplace(YAML::Load(in));
    } catch (const YAML::ParserException& e) {
        errors.push_back(file + ":" + std::to_string(e.mark.line + 1) + ": malformed YAML: " + e.msg);
        return std::nullopt;
    }
    const YAML::Node& root = *loaded;
    Reader rd{file, errors};
    if (!root.IsMap()) {
        rd.error(root, "a motion-plan request is a map (start_state, goal_constraints, ...)");
        return std::nullopt;
    }
    MoveitRequest out;
    if (const YAML::Node g = child(root, "group_name"); present(g) && g.IsScalar()) out.group = g.Scalar();
    if (const YAML::Node t = child(root, "allowed_planning_time"); present(t))
        if (auto v = rd.number(t, "allowed_planning_time")) out.allowedPlanningTime = *v;
    // The start: joint_state name and position lists of equal length.
    const YAML::Node js = child(child(root, "start_state"), "joint_state");
    if (present(js)) {
        const YAML::Node names = child(js, "name"), positions = child(js, "position");
        if (!names.IsSequence() || !positions.IsSequence()) {
            rd.error(js, "start_state.joint_state needs the lists \"name\" and \"position\"");
        } else if (names.size() != positions.size()) {
            rd.error(positions, "start_state.joint_state has " + std::to_string(names.size()) + " names and " +
                                    std::to_string(positions.size()) + " positions");
        } else {
            for (std::size_t i = 0; i < names.size(); ++i) {
                if (!names[i].IsScalar()) {
                    rd.error(names[i], "a joint name is a string");
                    continue;
                }
                if (auto v = rd.number(positions[i], "the position of joint \"" + names[i].Scalar() + "\""))
                    out.start.push_back({names[i].Scalar(), *v, 0, line(names[i])});
            }
        }
    }
    // The goal: the joint constraints of the one goal constraint set.
    const YAML::Node gc = child(root, "goal_constraints");
    if (present(gc)) {
        out.goalLine = line(gc);
        if (!gc.IsSequence() || gc.size() == 0) {
            rd.error(gc, "goal_constraints is a list of constraint sets");
        } else {
            if (gc.size() > 1)
                rd.error(gc[1], "goal_constraints has " + std::to_string(gc.size()) +
                                    " constraint sets (MoveIt's alternatives); an arm's goal is one configuration: keep one");
            const YAML::Node set = gc[0];
            for (const char* k : {"position_constraints", "orientation_constraints", "visibility_constraints"})
                if (const YAML::Node c = child(set, k); present(c) && c.IsSequence() && c.size() > 0)
                    rd.error(c, std::string("goal_constraints[0].") + k + " is not supported: give the goal as joint_constraints");
            const YAML::Node jc = child(set, "joint_constraints");
            if (!jc.IsSequence()) {
                rd.error(present(jc) ? jc : set, "goal_constraints[0] needs a list \"joint_constraints\"");
            } else {
                for (std::size_t i = 0; i < jc.size(); ++i) {
                    const YAML::Node c = jc[i];
                    const YAML::Node name = child(c, "joint_name");
                    if (!present(name) || !name.IsScalar()) {
                        rd.error(c, "a joint constraint needs \"joint_name\"");
                        continue;
                    }
                    const auto p = rd.number(child(c, "position"), "the position of joint \"" + name.Scalar() + "\"");
                    if (!p) continue;
                    double tol = 0;
                    for (const char* k : {"tolerance_above", "tolerance_below"})
                        if (const YAML::Node t = child(c, k); present(t))
                            if (auto v = rd.number(t, std::string(k) + " of joint \"" + name.Scalar() + "\"")) {
                                if (*v < 0) rd.error(t, std::string(k) + " must be >= 0");
                                tol = tol == 0 ? *v : std::min(tol, *v);
                            }
                    out.goal.push_back({name.Scalar(), *p, tol, line(name)});
                }
            }
        }
    }
    if (!rd.ok) return std::nullopt;
    return out;
}

}  // namespace protoplan::plugins::robot_urdf
