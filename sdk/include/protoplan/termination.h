#pragma once

/// @file
/// Termination conditions: objects that long-running work (samplers, relaxations) polls so
/// the host can stop it on Ctrl-C or a time limit. Shaped after OMPL's
/// PlannerTerminationCondition.

#include <atomic>
#include <chrono>

namespace protoplan::sdk {

/// Polled by long work. `shouldStop()` is cheap and thread-safe.
class Termination {
public:
    virtual ~Termination() = default;
    virtual bool shouldStop() const = 0;
};

/// Never stops.
class NeverTerminate final : public Termination {
public:
    bool shouldStop() const override { return false; }
};

/// Stops when a flag (e.g. set by a signal handler) is raised or a deadline passes.
class FlagOrDeadline final : public Termination {
public:
    explicit FlagOrDeadline(const std::atomic<bool>* flag,
                            std::chrono::steady_clock::time_point deadline =
                                std::chrono::steady_clock::time_point::max())
        : flag_(flag), deadline_(deadline) {}
    bool shouldStop() const override {
        return (flag_ && flag_->load(std::memory_order_relaxed)) ||
               std::chrono::steady_clock::now() >= deadline_;
    }

private:
    const std::atomic<bool>* flag_;
    std::chrono::steady_clock::time_point deadline_;
};

}  // namespace protoplan::sdk
