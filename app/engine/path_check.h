#pragma once

// The run's own check of its trajectory (principle 8, "one truth"): the states the loop records
// go to a TrajectoryVerifier — the check `protoplan verify` makes — on a thread of its own with a
// collision world of its own, so that the check runs beside the planning loop and its verdict is
// ready (or nearly) when the loop ends. The loop never waits for it and nothing it finds feeds
// back into the loop: the trajectory is what it would be without it.

#include "report/trajectory.h"
#include "verify/verifier.h"

#include "protoplan/collision.h"
#include "protoplan/scene_model.h"

#include <condition_variable>
#include <deque>
#include <mutex>
#include <thread>

namespace protoplan::app {

class PathCheck {
public:
    /// `header` gives the trajectory's bodies, joints and deformable bodies (its states are not
    /// read); `world` is used by the check's thread only, from now until finish().
    PathCheck(const sdk::SceneModel& model, const Trajectory& header, sdk::CollisionWorld& world, const VerifyOptions& options);
    ~PathCheck();
    PathCheck(const PathCheck&) = delete;
    PathCheck& operator=(const PathCheck&) = delete;

    /// Hands a recorded state (copied) to the check, in recording order, with what the loop
    /// measured of its pairs at exactly its poses (the clearance metric's distances; empty: none).
    void push(const TrajectoryState& state, std::vector<KnownPair> known = {});
    /// Waits until every state pushed has been checked — or, with `abandon` (an interrupted
    /// run), stops after the state in hand — and returns the report; `complete` says whether
    /// every state was checked.
    VerifyReport finish(bool abandon, bool& complete);
    /// Seconds the loop spent waiting in finish() for the check to catch up.
    double waitSeconds() const { return wait_; }

private:
    void work();

    TrajectoryVerifier verifier_;
    std::mutex mutex_;
    std::condition_variable ready_;
    struct Item {
        TrajectoryState state;
        std::vector<KnownPair> known;
    };
    std::deque<Item> queue_;
    bool closed_ = false, abandon_ = false;
    double wait_ = 0;
    std::thread thread_;
};

}  // namespace protoplan::app
