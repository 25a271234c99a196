#pragma once

// Non-penetration (hard, body level; SPEC §1): no two bodies of a collision pair may
// interpenetrate at the end of a step, nor on the way there. The motion of a step is
// sub-sampled (no vertex moves more than `max_substep_motion` between samples); at the first
// contact the bodies are backed off to the last free fraction (bisection), an impulse with
// restitution and Coulomb friction is applied at the closest points, and the rest of the
// step is flown with the new velocities, for at most `max_events` contacts per step.
// Residual: the number of colliding pairs (0 when disjoint, 1 per pair otherwise).

#include "protoplan/constraint.h"
#include "protoplan/residual_explanation.h"

namespace protoplan::plugins::constraints_standard {

struct NonPenetrationOptions {
    double restitution = 0;
    double friction = 0;
    double maxSubstepMotion = 0;  ///< m; 0: motionFraction x smallest feature
    double motionFraction = 0.1;
    int bisections = 20;
    double contactTolerance = 2e-6;  ///< m
    int maxEvents = 8;
};

class NonPenetration final : public sdk::HardConstraint, public sdk::ResidualExplanation {
public:
    NonPenetration(const sdk::SceneModel& model, const NonPenetrationOptions& options);
    std::string type() const override { return "non_penetration"; }
    std::string describe() const override;
    sdk::ConstraintLevel level() const override { return sdk::ConstraintLevel::Body; }
    double residual(sdk::ConstraintContext& ctx) override;
    void project(sdk::ConstraintContext& ctx) override;
    /// The colliding pairs at ctx.state, by name (the residual counts them).
    std::string explainResidual(sdk::ConstraintContext& ctx) override;

    /// The motion resolution in use, m.
    double substepMotion() const;

private:
    void applyImpulse(sdk::ConstraintContext& ctx, const sdk::BodyPair& pair,
                      const std::vector<sdk::Pose>& freePoses, const std::vector<sdk::Pose>& hitPoses);
    void fly(const sdk::ConstraintContext& ctx, const std::vector<sdk::Pose>& from, double dt,
             std::vector<sdk::Pose>& to) const;
    int discreteCollisions(sdk::ConstraintContext& ctx);
    /// The collision pairs less those still suspended (initial contact not yet released).
    const std::vector<sdk::BodyPair>& activePairs(const sdk::ConstraintContext& ctx);

    const sdk::SceneModel& model_;
    NonPenetrationOptions options_;
    mutable double maxStep_ = 0;  ///< computed on first use
    /// The model's collision pairs, but those of arms in reduced coordinates (type "arm"; built on
    /// first use, when the model's pairs are final).
    const std::vector<sdk::BodyPair>& pairs() const;
    bool anyReduced_ = false;                   ///< some arm keeps its own contacts
    mutable bool pairsBuilt_ = false;
    mutable std::vector<sdk::BodyPair> pairs_;  ///< pairs() when anyReduced_
    std::vector<sdk::BodyPair> active_;
    std::vector<bool> dynamic_;
    std::int64_t projectedStep_ = -1;  ///< previous.step of the last project() call
    std::vector<sdk::Pose> a_, b_, scratch_, free_, hit_;
};

class NonPenetrationProvider final : public sdk::ConstraintProvider {
public:
    sdk::ProviderInfo info() const override;
    bool hard() const override { return true; }
    std::unique_ptr<sdk::Constraint> create(const sdk::SceneModel& model, const sdk::ParamValues& params,
                                            sdk::Diagnostics& diag) const override;
};

}  // namespace protoplan::plugins::constraints_standard
