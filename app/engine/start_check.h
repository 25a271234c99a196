#pragma once

// The checks a run makes before its first step, shared with `protoplan validate`: no robot may
// start in collision with anything it forms a collision pair with, except the pairs allowed to
// start in contact (scene.allow_initial_contact) — one error per robot and body it touches,
// naming the robot's bodies in contact (a chain's links), how deep, whether one lies inside a
// closed solid, and the ways out — and no goal may be unreachable on its face.

#include "protoplan/collision.h"
#include "protoplan/diagnostics.h"
#include "protoplan/run_state.h"
#include "protoplan/scene_model.h"

#include <string>
#include <vector>

namespace protoplan::app {

/// Tests every collision pair at `state`'s poses (the world is placed there first). Errors go to
/// `diag` at /scene/robots/<r>/start; a line per allowed initial contact goes to `log` (whether
/// the pair does start in contact). True when no robot starts in a forbidden collision.
bool checkStart(const sdk::SceneModel& model, sdk::CollisionWorld& world, const sdk::RunState& state, sdk::Diagnostics& diag,
                std::vector<std::string>& log);

/// The goals a run cannot reach whatever it does: a rigid part's goal pose in collision (the body
/// placed there, obstacles as at the start), a jointed robot's goal farther from its base than
/// its links reach. Errors at /scene/robots/<r>/goal; the world is left at `state`'s poses.
bool checkGoals(const sdk::SceneModel& model, sdk::CollisionWorld& world, const sdk::RunState& state, sdk::Diagnostics& diag);

}  // namespace protoplan::app
