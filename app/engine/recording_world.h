#pragma once

// The planning loop's view of the collision world: every call goes on to the backend's world
// (the run's components see no difference, and its statistics and timings stay the backend's),
// and what the queries showed at the current poses is kept until a body moves — the pairs a
// collide() found free, the distances a distance() measured. The run hands that to its own
// check of each state it records, which then need not test those pairs there again ("reuse
// what the loop already checked exactly", issue 17): the same backend at the same poses gives
// the same answer.

#include "verify/verifier.h"

#include "protoplan/collision.h"
#include "protoplan/phase_timing.h"

#include <span>
#include <vector>

namespace protoplan::app {

class RecordingWorld final : public sdk::CollisionWorld, public sdk::PhaseTiming {
public:
    /// `inner` (the backend's world over `inner.model()`) must outlive this one.
    explicit RecordingWorld(sdk::CollisionWorld& inner);

    sdk::CollisionCapabilities capabilities() const override { return inner_.capabilities(); }
    std::vector<std::pair<std::string, double>> phaseSeconds() const override;

    /// What the queries since the bodies last moved showed, when the bodies are now at exactly
    /// `poses` (bit for bit); empty otherwise, after a mesh deformed, or for a backend whose
    /// answers are not exact (CollisionAccuracy). One entry per pair.
    std::vector<KnownPair> knownAt(std::span<const sdk::Pose> poses) const;

protected:
    void doUpdate(std::span<const sdk::Pose> poses) override;
    void doUpdateBody(int body, const sdk::Pose& pose) override;
    void doUpdateVertices(int body, std::span<const sdk::Vec3> vertices) override;
    void doCollide(const sdk::CollisionRequest& request, sdk::CollisionResult& result) override;
    void doDistance(const sdk::DistanceRequest& request, sdk::DistanceResult& result) override;

private:
    void moved();
    /// False (and forgets where the bodies are) when the backend's world was placed other than
    /// through this one since its last placement.
    bool inSync();

    sdk::CollisionWorld& inner_;
    std::vector<sdk::Pose> poses_;  ///< where the bodies are now
    bool placed_ = false;           ///< poses_ holds every body's pose
    bool deformed_ = false;         ///< a mesh deformed: nothing is kept
    /// The backend world's update count after our last placement: another count means someone
    /// placed it directly, and then nothing is known of where its bodies are.
    std::int64_t innerUpdates_ = -1;
    struct Tested {
        std::vector<sdk::BodyPair> pairs;  ///< the pairs asked (empty: every collision pair)
        std::vector<sdk::BodyPair> colliding;
        bool containment = false;
    };
    std::vector<Tested> tested_;              ///< collide() calls at the current poses
    std::vector<sdk::PairDistance> measured_;  ///< distance() answers at the current poses
};

}  // namespace protoplan::app
