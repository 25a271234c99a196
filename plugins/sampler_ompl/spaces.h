#pragma once

// The state spaces sampler_ompl plans in, and what makes OMPL's randomness the run's: an arm's
// joint space (its degrees of freedom: a RealVectorStateSpace bounded by the joint limits, with
// SO(2) components for continuous joints) or a rigid robot's SE(3) (its mesh-frame pose, in a
// box). Every state sampler they allocate draws from an ompl::RNG seeded from the query's Rng
// (the n-th sampler of a plan with seed + n), and the projection that KPIECE-like planners need
// is a fixed one (no random matrix): so the same study and seed give the same path.

#include "protoplan/scene_model.h"
#include "protoplan/util/robot_kinematics.h"

#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>

#include <cstdint>
#include <memory>
#include <vector>

namespace protoplan::plugins::sampler_ompl {

/// A space of configurations of one robot, converting between OMPL states and plain values.
class PlanningSpace {
public:
    virtual ~PlanningSpace() = default;
    /// The OMPL space (bounds set, samplers seeded from `seed` on every allocation).
    const ompl::base::StateSpacePtr& space() const { return space_; }
    /// Number of values of a configuration (degrees of freedom; 7 for SE(3): x y z qw qx qy qz).
    virtual int size() const = 0;
    virtual void toState(const std::vector<double>& values, ompl::base::State* state) const = 0;
    virtual std::vector<double> fromState(const ompl::base::State* state) const = 0;
    /// Sets the seed the next allocated samplers start from (each allocation takes the next one).
    void seed(std::uint32_t s) { *seed_ = s; }

protected:
    ompl::base::StateSpacePtr space_;
    std::shared_ptr<std::uint32_t> seed_ = std::make_shared<std::uint32_t>(1);
};

/// An arm's degrees of freedom (RobotKinematics::dofs()): revolute and prismatic joints bounded
/// by their limits (a revolute joint without limits by [-pi, pi]), continuous joints SO(2).
class JointSpace final : public PlanningSpace {
public:
    JointSpace(const sdk::SceneModel& model, int robot);
    int size() const override { return int(dofs_); }
    void toState(const std::vector<double>& values, ompl::base::State* state) const override;
    std::vector<double> fromState(const ompl::base::State* state) const override;
    /// Makes the fixed projection (the first up to three degrees of freedom) the space's default.
    /// Call it after SpaceInformation::setup(): a space's setup registers OMPL's own default
    /// projections over whatever was registered before.
    void registerProjection();

private:
    std::size_t dofs_ = 0;
    bool compound_ = false;  ///< some joint is continuous: one subspace per dof
};

/// A rigid robot's mesh-frame pose in a box: SE(3), values x y z qw qx qy qz.
class PoseSpace final : public PlanningSpace {
public:
    explicit PoseSpace(const sdk::Aabb& box);
    int size() const override { return 7; }
    void toState(const std::vector<double>& values, ompl::base::State* state) const override;
    std::vector<double> fromState(const ompl::base::State* state) const override;
};

}  // namespace protoplan::plugins::sampler_ompl
