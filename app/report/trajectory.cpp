#include "report/trajectory.h"

#include "protoplan/util/json_locator.h"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <fstream>
#include <sstream>

namespace protoplan::app {

std::string trajectoryJson(const Trajectory& t) {
    nlohmann::json j;
    j["format"] = "protoplan-trajectory";
    j["version"] = kTrajectoryFormatVersion;
    j["study"] = t.study;
    j["seed"] = t.seed;
    j["time_step"] = t.timeStep;
    j["bodies"] = t.bodies;
    if (!t.joints.empty()) j["joints"] = t.joints;
    if (!t.deformable.empty()) j["deformable"] = t.deformable;
    j["pose_layout"] = {"px", "py", "pz", "qw", "qx", "qy", "qz"};
    auto& guides = j["guides"] = nlohmann::json::array();
    for (const auto& g : t.guides) {
        nlohmann::json ms = nlohmann::json::array();
        for (const auto& m : g) ms.push_back({m.x(), m.y(), m.z()});
        guides.push_back(std::move(ms));
    }
    auto& states = j["states"] = nlohmann::json::array();
    for (const auto& s : t.states) {
        nlohmann::json poses = nlohmann::json::array();
        for (const auto& p : s.poses)
            poses.push_back({p.position.x(), p.position.y(), p.position.z(), p.orientation.w(),
                             p.orientation.x(), p.orientation.y(), p.orientation.z()});
        nlohmann::json st = {{"step", s.step}, {"time", s.time}, {"residual", s.residual}, {"poses", std::move(poses)}};
        if (!t.joints.empty()) st["joints"] = s.joints;
        if (!s.vertices.empty()) {
            auto& vs = st["vertices"] = nlohmann::json::array();
            for (const auto& body : s.vertices) {
                std::vector<double> flat;
                flat.reserve(body.size() * 3);
                for (const auto& v : body) flat.insert(flat.end(), {v.x(), v.y(), v.z()});
                vs.push_back(std::move(flat));
            }
        }
        if (!s.contacts.empty()) {
            auto& cs = st["contacts"] = nlohmann::json::array();
            for (const auto& c : s.contacts) cs.push_back({c.x(), c.y(), c.z()});
        }
        states.push_back(std::move(st));
    }
    return j.dump(1) + "\n";
}

std::string trajectoryCsv(const Trajectory& t) {
    std::string out = "step,time,hard_residual";
    for (const auto& b : t.bodies)
        for (const char* c : {"px", "py", "pz", "qw", "qx", "qy", "qz"}) out += "," + b + "." + c;
    for (const auto& jn : t.joints) out += "," + jn;
    out += "\n";
    char buf[64];
    for (const auto& s : t.states) {
        out += std::to_string(s.step);
        std::snprintf(buf, sizeof buf, ",%.17g,%.17g", s.time, s.residual);
        out += buf;
        for (const auto& p : s.poses) {
            const double v[7] = {p.position.x(), p.position.y(), p.position.z(), p.orientation.w(),
                                 p.orientation.x(), p.orientation.y(), p.orientation.z()};
            for (double x : v) {
                std::snprintf(buf, sizeof buf, ",%.17g", x);
                out += buf;
            }
        }
        for (double q : s.joints) {
            std::snprintf(buf, sizeof buf, ",%.17g", q);
            out += buf;
        }
        out += "\n";
    }
    return out;
}

std::optional<Trajectory> readTrajectory(const std::string& path, sdk::Diagnostics& diag) {
    auto fail = [&](const std::string& pointer, const std::string& msg, int line = 0, int col = 0) {
        diag.add({sdk::Severity::Error, path, line, col, pointer, msg});
        return std::nullopt;
    };
    std::ifstream in(path, std::ios::binary);
    if (!in) return fail("", "cannot open the trajectory file");
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string text = ss.str();
    nlohmann::json j;
    try {
        j = nlohmann::json::parse(text);
    } catch (const nlohmann::json::parse_error& e) {
        const sdk::SourcePos p = sdk::JsonLocator::position(text, e.byte > 0 ? e.byte - 1 : 0);
        return fail("", std::string("not valid JSON: ") + e.what(), p.line, p.column);
    }
    if (!j.is_object() || j.value("format", "") != "protoplan-trajectory")
        return fail("/format", "not a Protoplan trajectory (expected \"format\": \"protoplan-trajectory\")");
    if (j.value("version", 0) != kTrajectoryFormatVersion)
        return fail("/version", "unsupported trajectory version; this program reads version " +
                                    std::to_string(kTrajectoryFormatVersion));
    Trajectory t;
    try {
        t.study = j.at("study").get<std::string>();
        t.seed = j.at("seed").get<std::uint64_t>();
        t.timeStep = j.at("time_step").get<double>();
        t.bodies = j.at("bodies").get<std::vector<std::string>>();
        if (j.contains("joints")) t.joints = j["joints"].get<std::vector<std::string>>();
        if (j.contains("deformable")) t.deformable = j["deformable"].get<std::vector<std::string>>();
        if (j.contains("guides"))
            for (const auto& g : j["guides"]) {
                std::vector<sdk::Vec3> ms;
                for (const auto& m : g) ms.emplace_back(m[0].get<double>(), m[1].get<double>(), m[2].get<double>());
                t.guides.push_back(std::move(ms));
            }
        const auto& states = j.at("states");
        for (std::size_t i = 0; i < states.size(); ++i) {
            const auto& s = states[i];
            TrajectoryState ts;
            ts.step = s.at("step").get<std::int64_t>();
            ts.time = s.at("time").get<double>();
            ts.residual = s.value("residual", 0.0);
            if (s.contains("joints")) ts.joints = s["joints"].get<std::vector<double>>();
            if (!t.deformable.empty()) {
                const std::string vptr = "/states/" + std::to_string(i) + "/vertices";
                if (!s.contains("vertices") || s["vertices"].size() != t.deformable.size())
                    return fail(vptr, "needs one vertex list per deformable body (" + std::to_string(t.deformable.size()) + ")");
                for (const auto& body : s["vertices"]) {
                    const auto flat = body.get<std::vector<double>>();
                    if (flat.size() % 3 != 0) return fail(vptr, "a vertex list holds x y z triples");
                    std::vector<sdk::Vec3> vs;
                    for (std::size_t k = 0; k < flat.size(); k += 3) vs.emplace_back(flat[k], flat[k + 1], flat[k + 2]);
                    ts.vertices.push_back(std::move(vs));
                }
            }
            if (s.contains("contacts"))
                for (const auto& c : s["contacts"]) ts.contacts.emplace_back(c[0].get<double>(), c[1].get<double>(), c[2].get<double>());
            const auto& poses = s.at("poses");
            if (poses.size() != t.bodies.size())
                return fail("/states/" + std::to_string(i) + "/poses",
                            "has " + std::to_string(poses.size()) + " poses for " +
                                std::to_string(t.bodies.size()) + " bodies");
            for (const auto& p : poses) {
                const auto v = p.get<std::vector<double>>();
                if (v.size() != 7) return fail("/states/" + std::to_string(i), "a pose has 7 numbers: px py pz qw qx qy qz");
                sdk::Pose pose;
                pose.position = {v[0], v[1], v[2]};
                pose.orientation = sdk::Quat(v[3], v[4], v[5], v[6]).normalized();
                ts.poses.push_back(pose);
            }
            t.states.push_back(std::move(ts));
        }
    } catch (const nlohmann::json::exception& e) {
        return fail("", std::string("malformed trajectory: ") + e.what());
    }
    return t;
}

}  // namespace protoplan::app
