#pragma once

// constant_force: a soft constraint pushing a robot's reference body with a constant world
// force (wind, a spring-loaded fixture, gravity on one body only), scaled by its priority.

#include "protoplan/constraint.h"

namespace example {

class ConstantForce final : public protoplan::sdk::SoftConstraint {
public:
    ConstantForce(int body, const protoplan::sdk::Vec3& force, double priority)
        : SoftConstraint(priority), body_(body), force_(force) {}
    std::string type() const override { return "constant_force"; }

protected:
    void computeForces(const protoplan::sdk::ForceContext& ctx, std::span<protoplan::sdk::Wrench> w) override;

private:
    int body_;
    protoplan::sdk::Vec3 force_;
};

class ConstantForceProvider final : public protoplan::sdk::ConstraintProvider {
public:
    protoplan::sdk::ProviderInfo info() const override;
    bool hard() const override { return false; }
    std::unique_ptr<protoplan::sdk::Constraint> create(const protoplan::sdk::SceneModel& model,
                                                       const protoplan::sdk::ParamValues& params,
                                                       protoplan::sdk::Diagnostics& diag) const override;
};

}  // namespace example
