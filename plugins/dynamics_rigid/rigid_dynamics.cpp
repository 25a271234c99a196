#include "rigid_dynamics.h"

namespace protoplan::plugins::dynamics_rigid {
RigidDynamics::RigidDynamics(const sdk::SceneModel& model, const RigidOptions& options)
    : sdk::Dynamics(model), model_(model), options_(options) {
    for (const auto& r : model.robots)
        for (int b : r.bodies) bodies_.push_back(b);
    wrenches_.resize(model.bodies.size());
    deriv_.resize(model.bodies.size());
}

void RigidDynamics::doInitialize(sdk::RunState& state) {
    for (int b : bodies_) {
        auto& s = state.bodies[b];
        s.pose = model_.bodies[b].initialPose;
        s.linearVelocity.setZero();
        s.angularVelocity.setZero();
    }
}

void RigidDynamics::derivatives(const sdk::RunState& state, const sdk::ForceField& forces) {
    std::fill(wrenches_.begin(), wrenches_.end(), sdk::Wrench{});
    forces.evaluate(state, wrenches_);
    for (int b : bodies_) {
        const auto& body = model_.bodies[b];
        const auto& s = state.bodies[b];
        const sdk::Mat3 r = s.pose.orientation.toRotationMatrix();
        const sdk::Mat3 iWorld = r * body.inertia * r.transpose();
        const sdk::Vec3& w = s.angularVelocity;
        Derivative& d = deriv_[b];
        d.acceleration = wrenches_[b].force / body.mass + options_.gravity -
                         options_.linearDamping * s.linearVelocity;
        d.angularAcceleration = iWorld.ldlt().solve(wrenches_[b].torque - w.cross(iWorld * w)) -
                                options_.angularDamping * w;
    }
}

// out = base advanced by h: positions with the rates (velocities) of `rates`, velocities
// with the accelerations last computed by derivatives().
void RigidDynamics::advance(const sdk::RunState& base, const sdk::RunState& rates,
                            sdk::RunState& out, double h) {
    for (int b : bodies_) {
        const auto& body = model_.bodies[b];
        const auto& s0 = base.bodies[b];
        const auto& r = rates.bodies[b];
        auto& s1 = out.bodies[b];
        const sdk::Vec3 com1 = s0.pose.transformPoint(body.centerOfMass) + h * r.linearVelocity;
        s1.pose.orientation = (sdk::rotationFromAngularVelocity(r.angularVelocity, h) * s0.pose.orientation).normalized();
        s1.pose.position = com1 - s1.pose.orientation * body.centerOfMass;
        s1.linearVelocity = s0.linearVelocity + h * deriv_[b].acceleration;
        s1.angularVelocity = s0.angularVelocity + h * deriv_[b].angularAcceleration;
        clamp(s1);
    }
}

void RigidDynamics::clamp(sdk::BodyState& b) const {
    if (options_.maxSpeed > 0 && b.linearVelocity.norm() > options_.maxSpeed)
        b.linearVelocity *= options_.maxSpeed / b.linearVelocity.norm();
    if (options_.maxAngularSpeed > 0 && b.angularVelocity.norm() > options_.maxAngularSpeed)
        b.angularVelocity *= options_.maxAngularSpeed / b.angularVelocity.norm();
}

void RigidDynamics::doStep(sdk::RunState& state, const sdk::ForceField& forces, double h) {
    // Explicit midpoint: y_mid = y0 + h/2 f(y0); y1 = y0 + h f(y_mid).
    derivatives(state, forces);
    mid_ = state;
    advance(state, state, mid_, 0.5 * h);
    derivatives(mid_, forces);
    start_ = state;
    advance(start_, mid_, state, h);
}

sdk::ProviderInfo RigidDynamicsProvider::info() const {
    sdk::ProviderInfo i;
    i.name = "rigid";
    i.version = PROTOPLAN_PLUGIN_VERSION;
    i.summary = "rigid bodies (position, quaternion, linear and angular velocity), explicit "
                "midpoint integration";
    using sdk::ParamType;
    i.parameters = {
        sdk::param("gravity", ParamType::Vec3, "gravitational acceleration").withDefault({0, 0, 0}).inUnit("m/s^2"),
        sdk::param("linear_damping", ParamType::Double, "viscous damping of linear velocity")
            .withDefault(0.0).range(0, 1e4).inUnit("1/s"),
        sdk::param("angular_damping", ParamType::Double, "viscous damping of angular velocity")
            .withDefault(0.0).range(0, 1e4).inUnit("1/s"),
        sdk::param("max_speed", ParamType::Double, "cap on linear speed, 0 = none")
            .withDefault(0.0).range(0, 1e6).inUnit("m/s"),
        sdk::param("max_angular_speed", ParamType::Double, "cap on angular speed, 0 = none")
            .withDefault(0.0).range(0, 1e6).inUnit("rad/s")};
    i.capabilities = {"rigid"};
    return i;
}

std::unique_ptr<sdk::Dynamics> RigidDynamicsProvider::create(const sdk::SceneModel& model,
                                                             const sdk::ParamValues& params,
                                                             sdk::Diagnostics& diag) const {
    for (const auto& r : model.robots) {
        if (r.type != "rigid" && r.type != "articulated") {
            diag.error("", "dynamics \"rigid\" simulates robots of type rigid and articulated; robot \"" + r.name +
                               "\" is of type " + r.type);
            return nullptr;
        }
        if (r.type == "rigid" && r.bodies.size() != 1) {
            diag.error("", "dynamics \"rigid\": the rigid robot \"" + r.name + "\" must have exactly one body");
            return nullptr;
        }
    }
    RigidOptions o;
    o.gravity = params.getVec3("gravity");
    o.linearDamping = params.getDouble("linear_damping");
    o.angularDamping = params.getDouble("angular_damping");
    o.maxSpeed = params.getDouble("max_speed");
    o.maxAngularSpeed = params.getDouble("max_angular_speed");
    return std::make_unique<RigidDynamics>(model, o);
}

}  // namespace protoplan::plugins::dynamics_rigid
