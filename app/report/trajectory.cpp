#include "report/trajectory.h"

#include "protoplan/util/json_text.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <set>

namespace protoplan::app {

std::string trajectoryJson(const Trajectory& t) {
    nlohmann::json j;
    j["format"] = "protoplan-trajectory";
    j["version"] = kTrajectoryFormatVersion;
    j["study"] = t.study;
    if (!t.studySha256.empty()) j["study_sha256"] = t.studySha256;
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

namespace {

// Reading one trajectory: every value checked before use, each problem at its JSON pointer.
struct Reader {
    const std::string& path;
    sdk::Diagnostics& diag;
    bool failed = false;

    void fail(const std::string& pointer, const std::string& msg) {
        if (!failed) diag.add({sdk::Severity::Error, path, 0, 0, pointer, msg});
        failed = true;
    }
    // A finite number of plausible size (|x| <= 1e9: the study decides what is absurd for it).
    bool number(const nlohmann::json& v, const std::string& ptr, double& out) {
        if (!v.is_number()) {
            fail(ptr, "must be a number, got " + std::string(v.type_name()));
            return false;
        }
        out = v.get<double>();
        if (!std::isfinite(out) || std::abs(out) > 1e9) {
            fail(ptr, "must be a finite number of at most 1e9 in magnitude, got " + v.dump());
            return false;
        }
        return true;
    }
    bool vec3(const nlohmann::json& v, const std::string& ptr, sdk::Vec3& out) {
        if (!v.is_array() || v.size() != 3) {
            fail(ptr, "must be [x, y, z]");
            return false;
        }
        for (int k = 0; k < 3; ++k)
            if (!number(v[std::size_t(k)], ptr + "/" + std::to_string(k), out[k])) return false;
        return true;
    }
    bool names(const nlohmann::json& j, const char* key, std::vector<std::string>& out, bool required) {
        const std::string ptr = std::string("/") + key;
        if (!j.contains(key)) {
            if (required) fail(ptr, std::string("missing; a trajectory lists its ") + key);
            return !required;
        }
        const auto& v = j[key];
        if (!v.is_array()) {
            fail(ptr, "must be an array of names");
            return false;
        }
        std::set<std::string> seen;
        for (std::size_t i = 0; i < v.size(); ++i) {
            if (!v[i].is_string()) {
                fail(ptr + "/" + std::to_string(i), "must be a name (a string)");
                return false;
            }
            if (!seen.insert(v[i].get<std::string>()).second) {
                fail(ptr + "/" + std::to_string(i), "\"" + v[i].get<std::string>() + "\" is listed twice");
                return false;
            }
            out.push_back(v[i].get<std::string>());
        }
        return true;
    }
};

}  // namespace

std::optional<Trajectory> readTrajectory(const std::string& path, sdk::Diagnostics& diag) {
    std::string why;
    auto text = sdk::readRegularFile(path, kTrajectoryMaxBytes, why);
    if (!text) {
        diag.add({sdk::Severity::Error, path, 0, 0, "", "the trajectory file " + why});
        return std::nullopt;
    }
    return parseTrajectory(std::move(*text), path, diag);
}

std::optional<Trajectory> parseTrajectory(std::string text, const std::string& path, sdk::Diagnostics& diag) {
    sdk::JsonLimits limits;
    limits.maxBytes = kTrajectoryMaxBytes;
    limits.maxDepth = 16;
    limits.what = "a trajectory";
    limits.positions = false;
    sdk::JsonText source(std::move(text), limits);
    if (!source.ok()) {
        for (const auto& p : source.problems()) diag.add({sdk::Severity::Error, path, p.pos.line, p.pos.column, p.pointer, p.message});
        return std::nullopt;
    }
    const nlohmann::json& j = source.json();
    Reader r{path, diag};
    if (!j.is_object() || !j.contains("format") || j["format"] != "protoplan-trajectory") {
        r.fail("/format", "not a Protoplan trajectory (expected \"format\": \"protoplan-trajectory\")");
        return std::nullopt;
    }
    if (!j.contains("version") || j["version"] != kTrajectoryFormatVersion) {
        r.fail("/version", "unsupported trajectory version; this program reads version " + std::to_string(kTrajectoryFormatVersion));
        return std::nullopt;
    }
    Trajectory t;
    if (!j.contains("study") || !j["study"].is_string()) return r.fail("/study", "must be the study's name (a string)"), std::nullopt;
    t.study = j["study"].get<std::string>();
    if (j.contains("study_sha256")) {
        const auto& h = j["study_sha256"];
        if (!h.is_string() || h.get<std::string>().size() != 64 || h.get<std::string>().find_first_not_of("0123456789abcdef") != std::string::npos)
            return r.fail("/study_sha256", "must be a SHA-256 in hex (64 digits 0-9a-f)"), std::nullopt;
        t.studySha256 = h.get<std::string>();
    }
    if (!j.contains("seed") || !j["seed"].is_number_unsigned()) return r.fail("/seed", "must be a non-negative integer"), std::nullopt;
    t.seed = j["seed"].get<std::uint64_t>();
    if (!j.contains("time_step") || !r.number(j["time_step"], "/time_step", t.timeStep) || !(t.timeStep > 0)) {
        r.fail("/time_step", "must be a positive number of seconds");
        return std::nullopt;
    }
    if (!r.names(j, "bodies", t.bodies, true) || !r.names(j, "joints", t.joints, false) || !r.names(j, "deformable", t.deformable, false))
        return std::nullopt;
    if (j.contains("guides")) {
        if (!j["guides"].is_array()) return r.fail("/guides", "must be an array of milestone lists"), std::nullopt;
        for (std::size_t g = 0; g < j["guides"].size(); ++g) {
            const auto& list = j["guides"][g];
            const std::string gp = "/guides/" + std::to_string(g);
            if (!list.is_array()) return r.fail(gp, "must be an array of [x, y, z]"), std::nullopt;
            std::vector<sdk::Vec3> ms(list.size());
            for (std::size_t k = 0; k < list.size(); ++k)
                if (!r.vec3(list[k], gp + "/" + std::to_string(k), ms[k])) return std::nullopt;
            t.guides.push_back(std::move(ms));
        }
    }
    if (!j.contains("states") || !j["states"].is_array()) return r.fail("/states", "must be an array of states"), std::nullopt;
    const auto& states = j["states"];
    if (states.empty()) return r.fail("/states", "holds no state; a trajectory has at least one (the start)"), std::nullopt;
    t.states.reserve(states.size());
    for (std::size_t i = 0; i < states.size(); ++i) {
        const auto& s = states[i];
        const std::string sp = "/states/" + std::to_string(i);
        if (!s.is_object()) return r.fail(sp, "must be an object {step, time, poses, ...}"), std::nullopt;
        TrajectoryState ts;
        if (!s.contains("step") || !s["step"].is_number_integer() || s["step"].get<std::int64_t>() < 0)
            return r.fail(sp + "/step", "must be a non-negative integer"), std::nullopt;
        ts.step = s["step"].get<std::int64_t>();
        if (!s.contains("time") || !r.number(s["time"], sp + "/time", ts.time)) return r.fail(sp + "/time", "must be a number"), std::nullopt;
        if (!t.states.empty()) {
            const auto& prev = t.states.back();
            if (ts.step <= prev.step)
                return r.fail(sp + "/step", "step " + std::to_string(ts.step) + " does not follow step " + std::to_string(prev.step) +
                                                "; steps must increase"),
                       std::nullopt;
            if (!(ts.time > prev.time))
                return r.fail(sp + "/time", "time " + nlohmann::json(ts.time).dump() + " s does not follow " +
                                                nlohmann::json(prev.time).dump() + " s; times must increase"),
                       std::nullopt;
        }
        if (s.contains("residual") && !r.number(s["residual"], sp + "/residual", ts.residual)) return std::nullopt;
        if (s.contains("joints") || !t.joints.empty()) {
            if (!s.contains("joints") || !s["joints"].is_array() || s["joints"].size() != t.joints.size())
                return r.fail(sp + "/joints", "needs one value per joint of \"joints\" (" + std::to_string(t.joints.size()) + ")"), std::nullopt;
            ts.joints.resize(t.joints.size());
            for (std::size_t k = 0; k < t.joints.size(); ++k)
                if (!r.number(s["joints"][k], sp + "/joints/" + std::to_string(k), ts.joints[k])) return std::nullopt;
        }
        if (!t.deformable.empty()) {
            const std::string vptr = sp + "/vertices";
            if (!s.contains("vertices") || !s["vertices"].is_array() || s["vertices"].size() != t.deformable.size())
                return r.fail(vptr, "needs one vertex list per deformable body (" + std::to_string(t.deformable.size()) + ")"), std::nullopt;
            for (std::size_t b = 0; b < t.deformable.size(); ++b) {
                const auto& flat = s["vertices"][b];
                const std::string bp = vptr + "/" + std::to_string(b);
                if (!flat.is_array() || flat.size() % 3 != 0) return r.fail(bp, "a vertex list holds x y z triples"), std::nullopt;
                std::vector<sdk::Vec3> vs(flat.size() / 3);
                for (std::size_t k = 0; k < flat.size(); ++k)
                    if (!r.number(flat[k], bp + "/" + std::to_string(k), vs[k / 3][int(k % 3)])) return std::nullopt;
                ts.vertices.push_back(std::move(vs));
            }
        }
        if (s.contains("contacts")) {
            if (!s["contacts"].is_array()) return r.fail(sp + "/contacts", "must be an array of [x, y, z]"), std::nullopt;
            ts.contacts.resize(s["contacts"].size());
            for (std::size_t k = 0; k < ts.contacts.size(); ++k)
                if (!r.vec3(s["contacts"][k], sp + "/contacts/" + std::to_string(k), ts.contacts[k])) return std::nullopt;
        }
        if (!s.contains("poses") || !s["poses"].is_array()) return r.fail(sp + "/poses", "must be an array of poses"), std::nullopt;
        const auto& poses = s["poses"];
        if (poses.size() != t.bodies.size())
            return r.fail(sp + "/poses", "has " + std::to_string(poses.size()) + " poses for " + std::to_string(t.bodies.size()) + " bodies"),
                   std::nullopt;
        ts.poses.reserve(poses.size());
        for (std::size_t b = 0; b < poses.size(); ++b) {
            const auto& p = poses[b];
            const std::string pp = sp + "/poses/" + std::to_string(b);
            if (!p.is_array() || p.size() != 7) return r.fail(pp, "a pose has 7 numbers: px py pz qw qx qy qz"), std::nullopt;
            double v[7];
            for (std::size_t k = 0; k < 7; ++k)
                if (!r.number(p[k], pp + "/" + std::to_string(k), v[k])) return std::nullopt;
            const sdk::Quat q(v[3], v[4], v[5], v[6]);
            if (!(std::abs(q.norm() - 1) <= 1e-6))
                return r.fail(pp, "the orientation (qw qx qy qz) of body \"" + t.bodies[b] + "\" has norm " + nlohmann::json(q.norm()).dump() +
                                      "; poses hold unit quaternions (norm 1 within 1e-6)"),
                       std::nullopt;
            sdk::Pose pose;
            pose.position = {v[0], v[1], v[2]};
            pose.orientation = q.normalized();
            ts.poses.push_back(pose);
        }
        t.states.push_back(std::move(ts));
    }
    return t;
}

}  // namespace protoplan::app
