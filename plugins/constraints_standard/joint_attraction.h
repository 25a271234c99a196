#pragma once

// Joint attraction (soft): drives each joint of a robot's joint-space goal towards its target
// like a servo. For a revolute or continuous joint with world axis a, position q and rate
// q' = a . (w_child - w_parent), a torque tau = I_a sat(k (q* - q) - d q', alpha_max) about a
// on the child and -tau on the parent, I_a being the child's inertia about the joint axis; for a
// prismatic joint a force m_child sat(...) along a. Equal and opposite, so the robot's base
// takes the reaction, as an actuator's would.

#include "protoplan/constraint.h"

namespace protoplan::plugins::constraints_standard {

struct JointAttractionOptions {
    int robot = -1;
    double stiffness = 25;       ///< 1/s^2
    double damping = 10;         ///< 1/s
    double maxAcceleration = 5;  ///< rad/s^2 (m/s^2 for prismatic joints)
};

class JointAttraction final : public sdk::SoftConstraint {
public:
    JointAttraction(const sdk::SceneModel& model, double priority, const JointAttractionOptions& o);
    std::string type() const override { return "joint_attraction"; }
    std::string describe() const override;

protected:
    void computeForces(const sdk::ForceContext& ctx, std::span<sdk::Wrench> wrenches) override;

private:
    const sdk::SceneModel& model_;
    JointAttractionOptions o_;
    std::vector<sdk::Pose> poses_;  ///< scratch
};

class JointAttractionProvider final : public sdk::ConstraintProvider {
public:
    sdk::ProviderInfo info() const override;
    bool hard() const override { return false; }
    std::unique_ptr<sdk::Constraint> create(const sdk::SceneModel& model, const sdk::ParamValues& params,
                                            sdk::Diagnostics& diag) const override;
};

}  // namespace protoplan::plugins::constraints_standard
