#pragma once

// Aim (soft): keeps a tool axis of a robot's end effector pointing at a target surface along
// its local normal, as a spray gun or a sensor is held. Each evaluation finds the target
// surface point c nearest the tool point p; the wanted axis is n = (c - p) / |c - p| (into the
// surface, along its normal there). The torque on the end-effector body is
// I sat(k theta e - d w, alpha_max), theta e the rotation from the tool axis to n, w its
// angular velocity, I its inertia — times SceneModel::pullScale() for an articulated robot, as
// goal_attraction scales its pull.

#include "protoplan/constraint.h"
#include "protoplan/util/mesh_query.h"

#include <limits>
#include <memory>

namespace protoplan::plugins::constraints_standard {

struct AimOptions {
    int robot = -1;
    int target = -1;
    sdk::Vec3 axis = sdk::Vec3::UnitZ();  ///< in the robot's reference (end-effector) frame, unit
    double stiffness = 25;                ///< 1/s^2
    double damping = 10;                  ///< 1/s
    double maxAngularAcceleration = 10;   ///< rad/s^2
    double range = std::numeric_limits<double>::infinity();  ///< m: no torque farther from the surface
};

class Aim final : public sdk::SoftConstraint {
public:
    Aim(const sdk::SceneModel& model, double priority, const AimOptions& o);
    std::string type() const override { return "aim"; }
    std::string describe() const override;

protected:
    void computeForces(const sdk::ForceContext& ctx, std::span<sdk::Wrench> wrenches) override;

private:
    const sdk::SceneModel& model_;
    AimOptions o_;
};

class AimProvider final : public sdk::ConstraintProvider {
public:
    sdk::ProviderInfo info() const override;
    bool hard() const override { return false; }
    std::unique_ptr<sdk::Constraint> create(const sdk::SceneModel& model, const sdk::ParamValues& params,
                                            sdk::Diagnostics& diag) const override;
};

}  // namespace protoplan::plugins::constraints_standard
