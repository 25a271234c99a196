#pragma once

// The check a run makes before its first step, shared with `protoplan validate`: no robot may
// start in collision with anything it forms a collision pair with, except the pairs allowed to
// start in contact (scene.allow_initial_contact). One error per robot and body it touches,
// naming the robot's bodies in contact (a chain's links) and the ways out.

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

}  // namespace protoplan::app
