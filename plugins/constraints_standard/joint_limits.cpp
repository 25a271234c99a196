#include "joint_limits.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

namespace protoplan::plugins::constraints_standard {
namespace {

bool movable(const sdk::SceneModel& m, int body) {
    return body >= 0 && m.bodies[body].role == sdk::BodyRole::Robot && m.bodies[body].mass > 0;
}

}  // namespace

JointLimits::JointLimits(const sdk::SceneModel& model) : model_(model) {
    auto reduced = [&](const sdk::Joint& j) {  // kept by its robot's dynamics, not by this constraint
        const int r = j.child >= 0 ? model.bodies[std::size_t(j.child)].robot : -1;
        return r >= 0 && model.robots[std::size_t(r)].properties.reducedCoordinates;
    };
    for (std::size_t k = 0; k < model.joints.size(); ++k) {
        const auto& j = model.joints[k];
        if (reduced(j)) continue;
        if (j.limited && (j.type == sdk::JointType::Revolute || j.type == sdk::JointType::Prismatic)) {
            limited_.push_back(int(k));
            wide_.push_back(j.type == sdk::JointType::Revolute && j.upper - j.lower >= 2 * M_PI - 1e-9);
        }
        if (j.mimic >= 0 && j.type != sdk::JointType::Fixed) mimics_.push_back({int(k), j.mimic, j.mimicMultiplier, j.mimicOffset});
    }
}

std::string JointLimits::describe() const {
    return "joint_limits(" + std::to_string(limited_.size()) + " joints" +
           (mimics_.empty() ? "" : ", " + std::to_string(mimics_.size()) + " mimic" + (mimics_.size() == 1 ? "" : "s")) + ")";
}

double JointLimits::unwrapped(int k, sdk::ConstraintContext& ctx) {
    const sdk::Joint& j = model_.joints[std::size_t(k)];
    // The previous state's angle: recorded, or from the nearest earlier one (the start: the
    // joint's initial position), then this state's from it. Each step turns a joint by far less
    // than half a turn, so the wrapped change is the change.
    auto& at = history_[ctx.previous.time];
    auto it = at.find(k);
    if (it == at.end()) {
        double before = j.initialPosition;
        for (auto e = history_.find(ctx.previous.time); e != history_.begin();) {
            --e;
            if (const auto f = e->second.find(k); f != e->second.end()) {
                before = f->second;
                break;
            }
        }
        ctx.previous.copyPoses(poses_);
        const double w = model_.jointPosition(j, poses_);
        it = at.emplace(k, before + std::remainder(w - before, 2 * M_PI)).first;
    }
    ctx.state.copyPoses(poses_);
    return it->second + std::remainder(model_.jointPosition(j, poses_) - it->second, 2 * M_PI);
}

double JointLimits::limitError(std::size_t i, sdk::ConstraintContext& ctx) {
    const sdk::Joint& j = model_.joints[std::size_t(limited_[i])];
    if (!wide_[i]) {
        ctx.state.copyPoses(poses_);
        return model_.jointLimitError(j, poses_);
    }
    const double q = unwrapped(limited_[i], ctx);
    return q > j.upper ? q - j.upper : q < j.lower ? q - j.lower : 0.0;
}

double JointLimits::mimicError(std::size_t m, sdk::ConstraintContext& ctx) {
    const Mimic& mi = mimics_[m];
    const sdk::Joint& j = model_.joints[std::size_t(mi.joint)];
    const sdk::Joint& s = model_.joints[std::size_t(mi.source)];
    auto position = [&](const sdk::Joint& x, int k) {
        if (x.type == sdk::JointType::Prismatic) {
            ctx.state.copyPoses(poses_);
            return model_.jointPosition(x, poses_);
        }
        return unwrapped(k, ctx);
    };
    const double want = mi.ratio * position(s, mi.source) + mi.offset;
    const double e = position(j, mi.joint) - want;
    return j.type == sdk::JointType::Prismatic ? e : std::remainder(e, 2 * M_PI);
}

double JointLimits::residual(sdk::ConstraintContext& ctx) {
    double r = 0;
    for (std::size_t i = 0; i < limited_.size(); ++i) r += std::abs(limitError(i, ctx));
    for (std::size_t m = 0; m < mimics_.size(); ++m) r += std::abs(mimicError(m, ctx));
    return r;
}

std::string JointLimits::explainResidual(sdk::ConstraintContext& ctx) {
    std::string out;
    int listed = 0, more = 0;
    auto add = [&](const sdk::Joint& j, double e, const char* what) {
        if (e == 0) return;
        if (listed == 4) {
            ++more;
            return;
        }
        char b[200];
        std::snprintf(b, sizeof b, "%sjoint \"%s\" %.3g %s %s", out.empty() ? "" : ", ", j.name.c_str(), std::abs(e),
                      j.type == sdk::JointType::Prismatic ? "m" : "rad", what);
        out += b;
        ++listed;
    };
    for (std::size_t i = 0; i < limited_.size(); ++i) {
        const double e = limitError(i, ctx);
        add(model_.joints[std::size_t(limited_[i])], e, e > 0 ? "beyond its upper limit" : "beyond its lower limit");
    }
    for (std::size_t m = 0; m < mimics_.size(); ++m) add(model_.joints[std::size_t(mimics_[m].joint)], mimicError(m, ctx), "off its mimic");
    if (more) out += " and " + std::to_string(more) + " more";
    return out;
}

void JointLimits::move(const sdk::Joint& j, double e, sdk::ConstraintContext& ctx) {
    ctx.state.copyPoses(poses_);
    const bool child = movable(model_, j.child);
    const int body = child ? j.child : j.parent;
    if (!movable(model_, body)) return;
    const sdk::Pose frame = (j.parent >= 0 ? poses_[j.parent] : sdk::Pose{}) * j.origin;
    const sdk::Vec3 a = (frame.orientation * j.axis).normalized();
    // The child goes back by e; the parent, when it moves instead, forward by e.
    const double amount = child ? -e : e;
    sdk::BodyState& b = ctx.state.bodies[body];
    if (j.type == sdk::JointType::Prismatic) {
        b.pose.position += a * amount;
    } else {
        const sdk::Quat r(Eigen::AngleAxisd(amount, a));
        b.pose.position = frame.position + r * (b.pose.position - frame.position);
        b.pose.orientation = (r * b.pose.orientation).normalized();
    }
    sdk::setVelocityFromMotion(b, model_.bodies[body].centerOfMass, ctx.previous.bodies[body].pose, ctx.timeStep);
}

void JointLimits::project(sdk::ConstraintContext& ctx) {
    for (std::size_t i = 0; i < limited_.size(); ++i)
        if (const double e = limitError(i, ctx); e != 0) move(model_.joints[std::size_t(limited_[i])], e, ctx);
    for (std::size_t m = 0; m < mimics_.size(); ++m)
        if (const double e = mimicError(m, ctx); e != 0) move(model_.joints[std::size_t(mimics_[m].joint)], e, ctx);
}

sdk::ProviderInfo JointLimitsProvider::info() const {
    sdk::ProviderInfo i;
    i.name = "joint_limits";
    i.version = PROTOPLAN_PLUGIN_VERSION;
    i.summary = "hard: the scene's revolute and prismatic joint limits, on the bodies' poses (added with the joints)";
    i.capabilities = {"hard", "body-level"};
    return i;
}

std::unique_ptr<sdk::Constraint> JointLimitsProvider::create(const sdk::SceneModel& model, const sdk::ParamValues&,
                                                             sdk::Diagnostics&) const {
    return std::make_unique<JointLimits>(model);
}

}  // namespace protoplan::plugins::constraints_standard
