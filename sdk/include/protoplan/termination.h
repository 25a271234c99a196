#pragma once

/// @file
/// Termination conditions: objects that long-running work polls so the host can stop it on
/// Ctrl-C or a time limit. Shaped after OMPL's PlannerTerminationCondition. In SDK 3.0 the one
/// consumer is a Sampler (SamplerQuery::termination); the host passes a FlagOrDeadline on its
/// Ctrl-C flag, with no deadline. The planning loop itself checks that flag between steps.

#include <atomic>
#include <chrono>

namespace protoplan::sdk {

/// Polled by long work. `shouldStop()` is cheap and thread-safe. Implemented by the host (and
/// by tests); held by reference for the length of one call, so it needs no copying.
class Termination {
public:
    virtual ~Termination() = default;
    /// True once the work should stop (and from then on); the caller then returns what it has
    /// (a sampler: SamplerStatus::Interrupted, or a path it already found).
    virtual bool shouldStop() const = 0;
};

/// Never stops.
class NeverTerminate final : public Termination {
public:
    bool shouldStop() const override { return false; }  ///< always false
};

/// Stops when a flag (e.g. set by a signal handler) is raised or a deadline passes.
class FlagOrDeadline final : public Termination {
public:
    /// `flag` may be null (no flag) and must outlive this object; the default deadline is never.
    explicit FlagOrDeadline(const std::atomic<bool>* flag,
                            std::chrono::steady_clock::time_point deadline =
                                std::chrono::steady_clock::time_point::max())
        : flag_(flag), deadline_(deadline) {}
    /// The flag is set (relaxed load) or the steady clock has reached the deadline.
    bool shouldStop() const override {
        return (flag_ && flag_->load(std::memory_order_relaxed)) ||
               std::chrono::steady_clock::now() >= deadline_;
    }

private:
    const std::atomic<bool>* flag_;
    std::chrono::steady_clock::time_point deadline_;
};

}  // namespace protoplan::sdk
