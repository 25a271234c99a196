#pragma once

// Path following (soft; SPEC §1, Garber & Lin §5.3.3) of the robot's guiding path (milestones
// from the sampler, the last one the goal). Find the point of the path nearest the centre of
// mass; if it is farther than r, pull towards it; else push along the path, p(i+1) - p(i). The
// push is a velocity servo, F = m sat(g (v* - v), a_max), with v* of the given speed along that
// direction (slowing down within r of the goal). Progress along the path only moves forward,
// so milestones are visited in order. Orientation is left to other constraints.

#include "protoplan/constraint.h"

namespace protoplan::plugins::constraints_standard {

struct PathFollowingOptions {
    int robot = -1;
    double threshold = 0;   ///< r, m; 0 = the radius of the body's bounding sphere
    double speed = 0.05;    ///< m/s
    double gain = 10;       ///< 1/s
    double maxAcceleration = 1;  ///< m/s^2
};

class PathFollowing final : public sdk::SoftConstraint {
public:
    PathFollowing(const sdk::SceneModel& model, double priority, const PathFollowingOptions& o);
    std::string type() const override { return "path_following"; }
    std::string describe() const override;
    /// Index of the path segment currently followed (0-based).
    int segment() const { return segment_; }

protected:
    void computeForces(const sdk::ForceContext& ctx, std::span<sdk::Wrench> wrenches) override;

private:
    const sdk::SceneModel& model_;
    PathFollowingOptions o_;
    int body_;
    double mass_;  ///< SceneModel::pullMass
    int segment_ = 0;
    // The guiding path being followed and where following it began: the robot's start, or
    // where it was when the host replaced the path (backtracking, SPEC 4).
    std::vector<sdk::Vec3> guide_;
    sdk::Vec3 origin_ = sdk::Vec3::Zero();
    bool started_ = false;
};

class PathFollowingProvider final : public sdk::ConstraintProvider {
public:
    sdk::ProviderInfo info() const override;
    bool hard() const override { return false; }
    std::unique_ptr<sdk::Constraint> create(const sdk::SceneModel& model, const sdk::ParamValues& params,
                                            sdk::Diagnostics& diag) const override;
};

}  // namespace protoplan::plugins::constraints_standard
