#pragma once

// The host's ForceField: places the collision world at the evaluated state and sums the
// priority-scaled forces of every soft constraint. Times itself for the phase breakdown.

#include "protoplan/constraint.h"
#include "protoplan/dynamics.h"

#include <vector>

namespace protoplan::app {

class SoftForceField final : public sdk::ForceField {
public:
    SoftForceField(const sdk::SceneModel& model, sdk::CollisionWorld& collision,
                   std::vector<sdk::SoftConstraint*> soft)
        : model_(model), collision_(collision), soft_(std::move(soft)) {}

    void evaluate(const sdk::RunState& state, std::span<sdk::Wrench> wrenches) const override;

    /// Wall time spent in evaluate() since construction, s.
    double seconds() const { return seconds_; }

private:
    const sdk::SceneModel& model_;
    sdk::CollisionWorld& collision_;
    std::vector<sdk::SoftConstraint*> soft_;
    mutable std::vector<sdk::Pose> poses_;
    mutable double seconds_ = 0;
};

}  // namespace protoplan::app
