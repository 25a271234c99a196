#include "point_constraints.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace protoplan::plugins::constraints_standard {
namespace {

sdk::Vec3 rotateAbout(const sdk::Vec3& p, const sdk::Vec3& origin, const sdk::Vec3& axis, double angle) {
    return origin + Eigen::AngleAxisd(angle, axis) * (p - origin);
}

int attach(sdk::PointSystem& ps, const sdk::SceneModel& model, int body, const sdk::Vec3& world) {
    if (body < 0) return ps.addPoint({-1, world});
    return ps.addPoint({body, model.bodies[body].initialPose.inverseTransformPoint(world)});
}

int attachSpec(sdk::PointSystem& ps, const PointSpec& s) { return ps.addPoint({s.body, s.point}); }

sdk::Vec3 anyPerpendicular(const sdk::Vec3& a) {
    const sdk::Vec3 t = std::abs(a.x()) < 0.9 ? sdk::Vec3::UnitX() : sdk::Vec3::UnitY();
    return a.cross(t).normalized();
}

}  // namespace

std::optional<PointSpec> readPointSpec(const sdk::SceneModel& model, const nlohmann::json& j,
                                       const std::string& pointer, sdk::Diagnostics& diag) {
    auto vec = j.is_object() && j.contains("point") ? sdk::vec3FromJson(j["point"]) : std::nullopt;
    if (!j.is_object() || !j.contains("body") || !j["body"].is_string() || !vec || j.size() != 2) {
        diag.error(pointer, "a point is {\"body\": <body name> or \"world\", \"point\": [x, y, z]} (mesh frame of "
                            "the body, or world coordinates), got " + j.dump());
        return std::nullopt;
    }
    PointSpec s;
    s.point = *vec;
    const std::string name = j["body"].get<std::string>();
    if (name != "world") {
        s.body = model.findBody(name);
        if (s.body < 0) {
            std::vector<std::string> names{"world"};
            for (const auto& b : model.bodies) names.push_back(b.name);
            diag.error(sdk::childPointer(pointer, "body"), "no body named \"" + name + "\"; valid: " + sdk::joinNames(names));
            return std::nullopt;
        }
    }
    return s;
}

double planarAngle(const sdk::Vec3& u1in, const sdk::Vec3& u2in, const sdk::Vec3& axis) {
    const sdk::Vec3 u1 = u1in - axis * axis.dot(u1in), u2 = u2in - axis * axis.dot(u2in);
    if (u1.squaredNorm() < 1e-30 || u2.squaredNorm() < 1e-30) return 0;
    return std::atan2(axis.dot(u1.cross(u2)), u1.dot(u2));
}

double PointConstraintSet::angleOf(const sdk::PointSystem& ps, const Angle& a) {
    const sdk::Vec3 axis = (ps.position(a.axisB) - ps.position(a.axisA)).normalized();
    const sdk::Vec3& o = ps.position(a.origin);
    const double raw = planarAngle(ps.position(a.p1) - o, ps.position(a.p2) - o, axis);
    return a.offset == 0 ? raw : std::remainder(raw + a.offset, 2 * M_PI);
}

double PointConstraintSet::angleExcess(const sdk::PointSystem& ps, const Angle& a) {
    const double th = angleOf(ps, a);
    if (th >= a.lo && th <= a.hi) return 0;
    // Outside: the nearer limit around the circle.
    auto around = [](double x) { return x < 0 ? x + 2 * M_PI : x; };
    const double overHi = around(std::remainder(th - a.hi, 2 * M_PI));
    const double underLo = around(std::remainder(a.lo - th, 2 * M_PI));
    return overHi <= underLo ? overHi : -underLo;
}

namespace {

// Shares of a correction between a point and a line (its two points moving together).
std::pair<double, double> shares(const sdk::PointSystem& ps, int q, int a, int b) {
    const double wq = ps.weight(q), wl = 0.5 * (ps.weight(a) + ps.weight(b));
    if (wq + wl == 0) return {0, 0};
    return {wq / (wq + wl), wl / (wq + wl)};
}

}  // namespace

double PointConstraintSet::residual(const sdk::PointSystem& ps) const {
    double r = 0;
    for (const auto& d : distances_) r += ps.distanceResidual(d.a, d.b, d.d);
    for (const auto& a : angles_) r += std::abs(angleExcess(ps, a));
    for (const auto& l : lines_) {
        const sdk::Vec3 u = (ps.position(l.b) - ps.position(l.a)).normalized();
        const sdk::Vec3 e = ps.position(l.q) - ps.position(l.a);
        r += (e - u * u.dot(e)).norm();
    }
    return r;
}

std::string PointConstraintSet::explain(const sdk::PointSystem& ps) const {
    double metres = 0, largest = 0, radians = 0;
    for (const auto& d : distances_) {
        const double e = ps.distanceResidual(d.a, d.b, d.d);
        metres += e;
        largest = std::max(largest, e);
    }
    for (const auto& l : lines_) {
        const sdk::Vec3 u = (ps.position(l.b) - ps.position(l.a)).normalized();
        const sdk::Vec3 e = ps.position(l.q) - ps.position(l.a);
        const double off = (e - u * u.dot(e)).norm();
        metres += off;
        largest = std::max(largest, off);
    }
    for (const auto& a : angles_) radians += std::abs(angleExcess(ps, a));
    if (metres <= 0 && radians <= 0) return {};
    char b[160];
    if (radians > 0)
        std::snprintf(b, sizeof b, "%.3g m of distance error (largest %.3g m), %.3g rad of angle error", metres, largest, radians);
    else
        std::snprintf(b, sizeof b, "%.3g m of distance error (largest %.3g m)", metres, largest);
    return b;
}

void PointConstraintSet::project(sdk::PointSystem& ps) const {
    for (const auto& d : distances_) ps.projectDistance(d.a, d.b, d.d);
    for (const auto& l : lines_) {
        const sdk::Vec3 u = (ps.position(l.b) - ps.position(l.a)).normalized();
        const sdk::Vec3 d = ps.position(l.q) - ps.position(l.a);
        const sdk::Vec3 e = d - u * u.dot(d);  // from the line to q
        const auto [sq, sl] = shares(ps, l.q, l.a, l.b);
        ps.position(l.q) -= e * sq;
        ps.position(l.a) += e * sl;
        ps.position(l.b) += e * sl;
    }
    for (const auto& a : angles_) {
        const double excess = angleExcess(ps, a);
        if (excess == 0) continue;
        const double w1 = ps.weight(a.p1), w2 = ps.weight(a.p2);
        if (w1 + w2 == 0) continue;
        // Reduce the angle from p1 to p2 by `excess`: p1 turns forward, p2 back, by shares.
        const sdk::Vec3 axis = (ps.position(a.axisB) - ps.position(a.axisA)).normalized();
        const sdk::Vec3 o = ps.position(a.origin);
        ps.position(a.p1) = rotateAbout(ps.position(a.p1), o, axis, excess * w1 / (w1 + w2));
        ps.position(a.p2) = rotateAbout(ps.position(a.p2), o, axis, -excess * w2 / (w1 + w2));
    }
}

void PointDistance::registerPoints(sdk::PointSystem& ps) { set_.addDistance(attachSpec(ps, a_), attachSpec(ps, b_), d_); }

void PointPlanarAngle::registerPoints(sdk::PointSystem& ps) {
    const int o = attachSpec(ps, origin_);
    const int ax = attachSpec(ps, axisTo_);
    set_.addAngle(attachSpec(ps, p1_), attachSpec(ps, p2_), o, o, ax, lo_, hi_);
}

std::string Joints::describe() const {
    std::ostringstream os;
    os << "joints(" << model_.joints.size() << " joints, " << set_.size() << " point constraints)";
    return os.str();
}

void Joints::registerPoints(sdk::PointSystem& ps) {
    for (const auto& j : model_.joints) {
        const sdk::Pose parentPose = j.parent >= 0 ? model_.bodies[j.parent].initialPose : sdk::Pose{};
        const sdk::Pose w = parentPose * j.origin;  // the joint frame at the start, where q = 0
        const sdk::Vec3 a = (w.orientation * j.axis).normalized();
        const sdk::Vec3 c = w.position;
        const double s = span_ > 0 ? span_ : std::max(1e-3, 0.5 * model_.bodies[j.child].boundingRadius);
        auto pair = [&](const sdk::Vec3& at) {
            const int p = attach(ps, model_, j.parent, at), q = attach(ps, model_, j.child, at);
            set_.addDistance(p, q, 0.0);
            return std::pair{p, q};
        };
        switch (j.type) {
            case sdk::JointType::Ball: pair(c); break;
            case sdk::JointType::Revolute:
            case sdk::JointType::Continuous: {
                const auto [p1, q1] = pair(c - 0.5 * s * a);
                const auto [p2, q2] = pair(c + 0.5 * s * a);
                set_.addDistance(p1, q2, s);  // the redundant distance between the two centres
                (void)q1;
                break;
            }
            case sdk::JointType::Prismatic: {
                // The parent's axis line through the joint frame; two child points ride on it.
                const int la = attach(ps, model_, j.parent, c), lb = attach(ps, model_, j.parent, c + s * a);
                const int q1 = attach(ps, model_, j.child, c), q2 = attach(ps, model_, j.child, c + s * a);
                set_.addOnLine(q1, la, lb);
                set_.addOnLine(q2, la, lb);
                const sdk::Vec3 ref = c + s * anyPerpendicular(a);
                const int r1 = attach(ps, model_, j.parent, ref), r2 = attach(ps, model_, j.child, ref);
                set_.addAngle(r1, r2, la, la, lb, 0.0, 0.0);  // no turn about the axis
                break;
            }
            case sdk::JointType::Fixed:
                pair(c);
                pair(c + s * sdk::Vec3::UnitX());
                pair(c + s * sdk::Vec3::UnitY());
                break;
        }
    }
}

sdk::ProviderInfo PointDistanceProvider::info() const {
    sdk::ProviderInfo i;
    i.name = "point_distance";
    i.version = PROTOPLAN_PLUGIN_VERSION;
    i.summary = "hard: two points (world- or body-fixed) at a fixed distance";
    i.parameters = {sdk::param("a", sdk::ParamType::Object, "{\"body\": name or \"world\", \"point\": [x, y, z]}"),
                    sdk::param("b", sdk::ParamType::Object, "{\"body\": name or \"world\", \"point\": [x, y, z]}"),
                    sdk::param("distance", sdk::ParamType::Double, "required separation").atLeast(0).inUnit("m")};
    i.capabilities = {"hard", "point-level"};
    return i;
}

std::unique_ptr<sdk::Constraint> PointDistanceProvider::create(const sdk::SceneModel& model, const sdk::ParamValues& params,
                                                               sdk::Diagnostics& diag) const {
    auto a = readPointSpec(model, params.get("a"), "/a", diag);
    auto b = readPointSpec(model, params.get("b"), "/b", diag);
    if (!a || !b) return nullptr;
    return std::make_unique<PointDistance>(*a, *b, params.getDouble("distance"));
}

sdk::ProviderInfo PointPlanarAngleProvider::info() const {
    sdk::ProviderInfo i;
    i.name = "point_planar_angle";
    i.version = PROTOPLAN_PLUGIN_VERSION;
    i.summary = "hard: the angle from (p1 - origin) to (p2 - origin) about an axis stays within limits";
    const char* pt = "{\"body\": name or \"world\", \"point\": [x, y, z]}";
    i.parameters = {sdk::param("p1", sdk::ParamType::Object, pt),
                    sdk::param("p2", sdk::ParamType::Object, pt),
                    sdk::param("origin", sdk::ParamType::Object, std::string("the axis passes through it; ") + pt),
                    sdk::param("axis_to", sdk::ParamType::Object, std::string("a second point of the axis; ") + pt),
                    sdk::param("min", sdk::ParamType::Double, "lower limit").range(-M_PI, M_PI).inUnit("rad"),
                    sdk::param("max", sdk::ParamType::Double, "upper limit").range(-M_PI, M_PI).inUnit("rad")};
    i.capabilities = {"hard", "point-level"};
    return i;
}

std::unique_ptr<sdk::Constraint> PointPlanarAngleProvider::create(const sdk::SceneModel& model, const sdk::ParamValues& params,
                                                                  sdk::Diagnostics& diag) const {
    auto p1 = readPointSpec(model, params.get("p1"), "/p1", diag);
    auto p2 = readPointSpec(model, params.get("p2"), "/p2", diag);
    auto o = readPointSpec(model, params.get("origin"), "/origin", diag);
    auto ax = readPointSpec(model, params.get("axis_to"), "/axis_to", diag);
    const double lo = params.getDouble("min"), hi = params.getDouble("max");
    if (lo > hi) diag.error("/min", "point_planar_angle: min (" + std::to_string(lo) + ") exceeds max (" + std::to_string(hi) + ")");
    if (!p1 || !p2 || !o || !ax || lo > hi) return nullptr;
    return std::make_unique<PointPlanarAngle>(*p1, *p2, *o, *ax, lo, hi);
}

sdk::ProviderInfo JointsProvider::info() const {
    sdk::ProviderInfo i;
    i.name = "joints";
    i.version = PROTOPLAN_PLUGIN_VERSION;
    i.summary = "hard: the scene's joints (ball, revolute, continuous, prismatic, fixed) as point constraints; their limits are joint_limits";
    i.parameters = {sdk::param("axis_span", sdk::ParamType::Double,
                               "distance between the two ball joints of a revolute joint; 0 = half the child's "
                               "bounding radius")
                        .withDefault(0.0).atLeast(0).inUnit("m")};
    i.capabilities = {"hard", "point-level"};
    return i;
}

std::unique_ptr<sdk::Constraint> JointsProvider::create(const sdk::SceneModel& model, const sdk::ParamValues& params,
                                                        sdk::Diagnostics&) const {
    return std::make_unique<Joints>(model, params.getDouble("axis_span"));
}

}  // namespace protoplan::plugins::constraints_standard
