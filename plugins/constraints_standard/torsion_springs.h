#pragma once

// Torsion springs (soft; SPEC §3, the seed's Algorithm 1): on every joint of a robot,
// tau = -k_s (q - q_rest) - k_d qdot, as a torque tau a on the child and -tau a on the parent
// (a force along a for a prismatic joint), a the joint's world axis. q and qdot are the robot
// state's generalised coordinates when its dynamics keeps them (chains), else read from the
// link poses and velocities. The rest configuration q_rest is a pattern repeated along the
// joints ([0] = straight; [c, 0] = a constant bend of c about every other joint, a coil).

#include "protoplan/constraint.h"

#include <vector>

namespace protoplan::plugins::constraints_standard {

struct TorsionSpringOptions {
    int robot = -1;
    double stiffness = 0.01;  ///< k_s, N m/rad (N/m for prismatic joints)
    double damping = 0.001;   ///< k_d, N m s/rad
    std::vector<double> rest{0.0};  ///< repeated over the joints, rad
    bool skipPrismatic = true;      ///< feed joints are not sprung
};

class TorsionSprings final : public sdk::SoftConstraint {
public:
    TorsionSprings(const sdk::SceneModel& model, double priority, const TorsionSpringOptions& o);
    std::string type() const override { return "torsion_springs"; }
    std::string describe() const override;
    /// The rest position of the robot's k-th joint.
    double rest(std::size_t k) const { return o_.rest[k % o_.rest.size()]; }

protected:
    void computeForces(const sdk::ForceContext& ctx, std::span<sdk::Wrench> wrenches) override;

private:
    const sdk::SceneModel& model_;
    TorsionSpringOptions o_;
    std::vector<sdk::Pose> poses_;  ///< scratch
};

class TorsionSpringsProvider final : public sdk::ConstraintProvider {
public:
    sdk::ProviderInfo info() const override;
    bool hard() const override { return false; }
    std::unique_ptr<sdk::Constraint> create(const sdk::SceneModel& model, const sdk::ParamValues& params,
                                            sdk::Diagnostics& diag) const override;
};

}  // namespace protoplan::plugins::constraints_standard
