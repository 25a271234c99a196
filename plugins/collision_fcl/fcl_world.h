#pragma once

// FclWorld: one FCL collision object per body, geometry shared between bodies whose meshes
// have the same content hash. FCL types stay in fcl_world.cpp.

#include "protoplan/collision.h"

#include <memory>

namespace protoplan::plugins::collision_fcl {

struct FclOptions {
    /// Detect a body wholly inside another (closed meshes only).
    bool containment = true;
};

std::unique_ptr<sdk::CollisionWorld> makeFclWorld(const sdk::SceneModel& model,
                                                  const FclOptions& options);

}  // namespace protoplan::plugins::collision_fcl
