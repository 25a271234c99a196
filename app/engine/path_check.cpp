#include "engine/path_check.h"

#include <chrono>

namespace protoplan::app {

PathCheck::PathCheck(const sdk::SceneModel& model, const Trajectory& header, sdk::CollisionWorld& world, const VerifyOptions& options)
    : verifier_(model, header, world, options), thread_([this] { work(); }) {}

PathCheck::~PathCheck() {
    {
        std::lock_guard lock(mutex_);
        closed_ = abandon_ = true;
    }
    ready_.notify_all();
    if (thread_.joinable()) thread_.join();
}

void PathCheck::push(const TrajectoryState& state, std::vector<KnownPair> known) {
    {
        std::lock_guard lock(mutex_);
        queue_.push_back({state, std::move(known)});
    }
    ready_.notify_one();
}

void PathCheck::work() {
    for (;;) {
        Item s;
        {
            std::unique_lock lock(mutex_);
            ready_.wait(lock, [this] { return !queue_.empty() || closed_; });
            if (abandon_ || queue_.empty()) return;
            s = std::move(queue_.front());
            queue_.pop_front();
        }
        verifier_.add(s.state, s.known.empty() ? nullptr : &s.known);
    }
}

VerifyReport PathCheck::finish(bool abandon, bool& complete) {
    const auto t0 = std::chrono::steady_clock::now();
    {
        std::lock_guard lock(mutex_);
        closed_ = true;
        abandon_ = abandon;
    }
    ready_.notify_all();
    if (thread_.joinable()) thread_.join();
    wait_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::lock_guard lock(mutex_);
    complete = queue_.empty() && verifier_.ready();
    return verifier_.report();
}

}  // namespace protoplan::app
