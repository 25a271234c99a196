#pragma once

// The one check of a trajectory (principle 8, "one truth"): `protoplan verify` runs it on a
// saved trajectory and `protoplan run` on its own before it reports a goal reached. Every
// recorded state, and the motion between consecutive states sub-sampled so that no vertex moves
// more than the resolution between samples, must be free of collisions among the study's
// collision pairs; joint limits hold where the study has any; deformable robots are checked with
// their recorded vertices (interpolated linearly between states), every edge of their meshes
// within the strain limit of the study's material_limits constraint on them.
//
// The resolution follows from the study: a tenth of the smallest feature of the bodies in
// collision pairs (their smallest bounding-box extent), or the smallest clearance between a
// collision pair at the first state when that is less (a peg with 0.1 mm of play is sampled at
// 0.1 mm), but never below a hundredth of the smallest feature. An explicit resolution overrides.
//
// Pairs allowed to start in contact (scene.allow_initial_contact) may separate but never
// deepen: each is exempt while its interpenetration — the deepest contact the backend reports —
// stays within scene.initial_contact_tolerance of what it was at the first state, and is
// enforced like any pair from the first recorded state at which it is apart.
//
// The shortcut (VerifyOptions::shortcut): the samples stay the same, but a sample's query
// leaves out the pairs proven apart there — by how far each body's points can move (translation
// plus rotation times reach) against a lower bound of the pair's distance at a nearby pose
// (boxes, the triangles' boxes of one body, or the backend's exact distance). It finds the same
// first violation of every motion as a test of every pair; only the count of queries differs.

#include "report/trajectory.h"
#include "protoplan/collision.h"
#include "protoplan/scene_model.h"

#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace protoplan::app {

/// What the caller already knows of a pair at a state it hands to TrajectoryVerifier::add(),
/// from queries of the same backend over the same model at exactly that state's poses (the
/// planning loop's: its collision tests and clearance distances, app/engine/recording_world.h).
struct KnownPair {
    sdk::BodyPair pair{-1, -1};  ///< first < second
    double lower = 0;            ///< m: the bodies are at least this far apart (0: not known)
    bool exact = false;          ///< `lower` is the backend's distance()
    bool free = false;           ///< a collide() of the pair found no collision there
    bool containment = false;    ///< that collide() tested containment too
};

/// The most collision checks one motion between two recorded states is sampled with.
inline constexpr std::int64_t kMaxMotionSamples = 1'000'000;

struct VerifyOptions {
    double fraction = 0.1;  ///< of the smallest feature
    double resolution = 0;  ///< m; overrides the rule when > 0
    double jointTolerance = 1e-4;  ///< rad beyond a limit that still counts as within it
    double strainTolerance = 1e-6;  ///< strain beyond a material limit that still counts as within it
    /// Leave out of a sample's collision test the pairs proven apart there (bounding boxes, or
    /// a distance at a nearby pose against how far the bodies can move); false: test every pair
    /// at every sample. The verdict and the violations found are the same either way.
    bool shortcut = true;
};

/// One violation, as found (the first of each motion; every state's).
struct Violation {
    /// Unsampled: a motion too long to sample at the resolution (more than kMaxMotionSamples).
    enum class Kind { Collision, Exemption, JointLimit, Strain, Unsampled } kind = Kind::Collision;
    std::int64_t step = 0;  ///< the state's step, or the step the motion ends at
    double time = 0;        ///< s
    double fraction = 1;    ///< along the motion into `step` (1: the state itself)
    std::string bodyA, bodyB;  ///< the pair (collisions, exemptions), the joint or body otherwise
    double depth = 0;       ///< m (collisions: the deepest contact; exemptions: the growth), rad, strain
    sdk::Vec3 point = sdk::Vec3::Zero();  ///< world, where the deepest contact is
    std::string text;       ///< one line, as printed
};

/// What became of a pair allowed to start in contact.
struct ExemptionOutcome {
    std::string bodyA, bodyB;
    double initialDepth = 0;      ///< m, at the first state (0: they start apart)
    std::int64_t releasedAt = -1;  ///< the first recorded step at which they are apart; -1: never
    double largestGrowth = 0;     ///< m, the most the interpenetration grew while exempt
};

struct VerifyReport {
    std::size_t states = 0;
    std::size_t motions = 0;
    std::size_t samples = 0;  ///< collision checks made (queries of the world, each over the pairs not proven apart)
    std::size_t distances = 0;   ///< exact pair distances measured for the shortcut
    std::size_t boxQueries = 0;  ///< triangle-box tests of one body against another's box, for the shortcut
    std::size_t reused = 0;      ///< pairs at states left out of a test or bounded by what the caller knew (KnownPair)
    double resolution = 0;    ///< m
    std::string resolutionRule;  ///< where the resolution came from, one phrase
    std::size_t jointsChecked = 0;  ///< limited joints checked at every state
    double worstJointExcess = 0;    ///< rad, largest excursion beyond a limit
    std::size_t edgesChecked = 0;   ///< mesh edges of deformable robots under a material limit
    double worstStrainRatio = 0;    ///< largest strain / limit over those edges and states
    double maxPenetration = 0;      ///< m, the deepest contact among the collisions found
    double seconds = 0;             ///< wall time of the check
    double cpuSeconds = 0;          ///< CPU time of the check (its thread)
    std::vector<Violation> details;
    std::vector<std::string> violations;  ///< the details' texts
    std::vector<ExemptionOutcome> exemptions;
    std::vector<std::string> errors;  ///< the trajectory does not match the study
    bool valid() const { return errors.empty() && violations.empty(); }
};

/// The check, a state at a time: start() with the first recorded state, add() with each next
/// one (the motion to it, then it), finish(). The run feeds it as it records; verify with a
/// whole trajectory (verifyTrajectory). Uses `world` (which it places as it goes) and nothing
/// of the run that wrote the trajectory. Not thread-safe; one per trajectory.
class TrajectoryVerifier {
public:
    /// `trajectory` gives the bodies, joints and deformable bodies of the states to come (its
    /// states are not read); a mismatch with the model is an error in report().errors.
    TrajectoryVerifier(const sdk::SceneModel& model, const Trajectory& trajectory, sdk::CollisionWorld& world,
                       const VerifyOptions& options);
    ~TrajectoryVerifier();
    TrajectoryVerifier(const TrajectoryVerifier&) = delete;
    TrajectoryVerifier& operator=(const TrajectoryVerifier&) = delete;

    /// False when the trajectory cannot be checked against the model (see report().errors).
    bool ready() const;
    /// `known` (optional): what the caller's queries showed at exactly `state`'s poses. With the
    /// shortcut on, a pair they show free or apart is not tested at that state, and a distance
    /// bounds the motions to and from it; the verdict and the violations are those without.
    void add(const TrajectoryState& state, const std::vector<KnownPair>* known = nullptr);
    /// The report so far (complete once every state was added).
    const VerifyReport& report() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

/// Every state of `trajectory`, in order.
VerifyReport verifyTrajectory(const sdk::SceneModel& model, const Trajectory& trajectory, sdk::CollisionWorld& world,
                              const VerifyOptions& options);

}  // namespace protoplan::app
