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

/// Found: `path` holds the milestones. NotFound: the sampler looked and found none (`message`
/// says why and what might help). Interrupted: the termination condition stopped it first.
enum class SamplerStatus { Found, NotFound, Interrupted };

/// One planning query: a guiding path for robot `robot` from `start` to its goal.
/// Built by the host for each plan() call and valid only during it.
struct SamplerQuery {
    const SceneModel& model;   ///< the run's model (a copy of it in a sampler comparison)
    int robot;                 ///< index into model.robots
    /// The reference frame's pose to plan from (Robot::reference of the reference body's pose;
    /// world frame): the robot's start, or the last valid milestone when the host backtracks.
    Pose start;
    /// The run's collision world, for validity checks; its poses are unspecified on entry and
    /// the sampler may move the robot's bodies in it (the host places every body afterwards).
    CollisionWorld& collision;
    Rng& rng;  ///< the run's only source of randomness: same seed, same path
    /// Polled by long work; when it fires the sampler returns Interrupted (or a path it has).
    const Termination& termination;
    /// The robot's joint positions at `start`, one per Robot::joints entry in the joints' own
    /// coordinates (as GuidingPath::configurations), or empty when the caller does not give
    /// them (a joint-space sampler then starts from the joints' initial positions). The host
    /// gives them for every robot with joints: at the start, and when it backtracks (the
    /// configuration of the last milestone passed, on a joint-space path).
    std::vector<double> startJoints = {};
};

/// What plan() found.
struct SamplerResult {
    SamplerStatus status = SamplerStatus::NotFound;  ///< Found, NotFound or Interrupted
    /// When Found: milestones of the reference frame, world frame, at least one, the last one
    /// the goal position (or, for an end_of_path goal, where the path ends).
    GuidingPath path;
    std::string message;  ///< why not found; a note on a path found (may be empty)
};

/// Per-run sampler. Not thread-safe; one per run, called by the host.
///
/// plan() is non-virtual: it checks the query (a robot of the model, a finite start), calls
/// doPlan(), and checks the result (a Found path has milestones, every one finite), reporting
/// a broken contract as std::logic_error whose message names the check ("Sampler::plan: ...").
class Sampler {
public:
    virtual ~Sampler();
    /// Plans a guiding path for query.robot. The host calls it for every robot before the
    /// first step (in robot order, from the robot's start) and again when it backtracks after
    /// a failure (from the last milestone passed); a result other than Found ends the run with
    /// `message` (or, when backtracking, the failure stands). If the sampler also derives from
    /// PlanFigures, the host reads its figures after each plan before the first step.
    SamplerResult plan(SamplerQuery& query);
    /// What would keep plan() from even starting on `query` — a budget exceeded (too many voxels
    /// or samples), a box that cannot hold the path — in one line naming the parameter that
    /// would fix it; empty when nothing does. Cheap (no planning): `protoplan validate` and the
    /// run's preparation ask it. Checks the query as plan() does.
    std::string check(SamplerQuery& query);

protected:
    /// Implements plan(): the query is valid (robot index, finite start).
    virtual SamplerResult doPlan(SamplerQuery& query) = 0;
    /// Implements check(); the default finds nothing.
    virtual std::string doCheck(SamplerQuery& query) {
        (void)query;
        return {};
    }
};

/// A sampler ("waypoints", "prm", ...). Created once per process; const and thread-safe.
class SamplerProvider : public Provider {
public:
    ProviderKind kind() const final { return ProviderKind::Sampler; }  ///< Sampler
    /// Creates the sampler for `model` (which must outlive it) with validated `params`;
    /// problems (a parameter naming a body the model lacks) go to `diag`, null then. Called
    /// once per run (and per sampler of a sampler comparison).
    virtual std::unique_ptr<Sampler> create(const SceneModel& model, const ParamValues& params,
                                            Diagnostics& diag) const = 0;
};

}  // namespace protoplan::sdk
