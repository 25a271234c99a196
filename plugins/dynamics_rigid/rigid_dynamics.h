#pragma once

// Rigid-body dynamics (SPEC §1): state = position, quaternion, linear and angular velocity
// per body; soft forces integrated with the explicit midpoint method (two force evaluations
// per step). Orientation is advanced with the exponential map, so it stays a unit quaternion.

#include "protoplan/dynamics.h"

namespace protoplan::plugins::dynamics_rigid {

struct RigidOptions {
    sdk::Vec3 gravity = sdk::Vec3::Zero();  ///< m/s^2
    double linearDamping = 0;               ///< 1/s, dv/dt = -c v
    double angularDamping = 0;              ///< 1/s
    double maxSpeed = 0;                    ///< m/s, 0 = unbounded
    double maxAngularSpeed = 0;             ///< rad/s, 0 = unbounded
};

class RigidDynamics final : public sdk::Dynamics {
public:
    RigidDynamics(const sdk::SceneModel& model, const RigidOptions& options);
protected:
    void doInitialize(sdk::RunState& state) override;
    void doStep(sdk::RunState& state, const sdk::ForceField& forces, double h) override;

private:
    struct Derivative {
        sdk::Vec3 acceleration, angularAcceleration;
    };
    void derivatives(const sdk::RunState& state, const sdk::ForceField& forces);
    void advance(const sdk::RunState& base, const sdk::RunState& rates, sdk::RunState& out, double h);
    void clamp(sdk::BodyState& b) const;

    const sdk::SceneModel& model_;
    RigidOptions options_;
    std::vector<int> bodies_;  ///< robot bodies this dynamics moves
    std::vector<sdk::Wrench> wrenches_;
    std::vector<Derivative> deriv_;
    sdk::RunState mid_, start_;  ///< scratch, reused every step
};

class RigidDynamicsProvider final : public sdk::DynamicsProvider {
public:
    sdk::ProviderInfo info() const override;
    /// rigid: one body; articulated: rigid links that the hard constraints (joints) hold together.
    std::vector<std::string> robotTypes() const override { return {"articulated", "rigid"}; }
    std::unique_ptr<sdk::Dynamics> create(const sdk::SceneModel& model, const sdk::ParamValues& params,
                                          sdk::Diagnostics& diag) const override;
};

}  // namespace protoplan::plugins::dynamics_rigid
