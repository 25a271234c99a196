#pragma once

/// @file
/// Sampler kind: computes a coarse guiding path (or roadmap query) for a robot's reference
/// body, which the soft constraints then follow. Randomness comes only from the run's Rng in
/// the query; long work polls the termination condition. Shaped after OMPL's Planner +
/// PlannerTerminationCondition.

#include "protoplan/collision.h"
#include "protoplan/plugin.h"
#include "protoplan/rng.h"
#include "protoplan/run_state.h"
#include "protoplan/scene_model.h"
#include "protoplan/termination.h"

#include <memory>
#include <string>

namespace protoplan::sdk {

enum class SamplerStatus { Found, NotFound, Interrupted };

struct SamplerQuery {
    const SceneModel& model;
    int robot;                 ///< index into model.robots
    Pose start;                ///< reference body pose to plan from
    CollisionWorld& collision;  ///< poses unspecified on entry
    Rng& rng;
    const Termination& termination;
};

struct SamplerResult {
    SamplerStatus status = SamplerStatus::NotFound;
    GuidingPath path;     ///< when Found: milestones, the last one the goal position
    std::string message;  ///< why not found
};

/// Per-run sampler. Not thread-safe.
class Sampler {
public:
    virtual ~Sampler();
    virtual SamplerResult plan(SamplerQuery& query) = 0;
};

class SamplerProvider : public Provider {
public:
    ProviderKind kind() const final { return ProviderKind::Sampler; }
    virtual std::unique_ptr<Sampler> create(const SceneModel& model, const ParamValues& params,
                                            Diagnostics& diag) const = 0;
};

}  // namespace protoplan::sdk
