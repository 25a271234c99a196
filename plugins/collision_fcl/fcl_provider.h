#pragma once

// The "fcl" collision backend: exact mesh-mesh collision and distance over FCL BVHs of
// OBBRSS, a dynamic AABB tree as broad phase, and containment tests that FCL's surface-only
// mesh collision misses.

#include "protoplan/collision.h"

namespace protoplan::plugins::collision_fcl {

class FclCollisionProvider final : public sdk::CollisionProvider {
public:
    sdk::ProviderInfo info() const override;
    sdk::CollisionCapabilities capabilities(const sdk::ParamValues& params) const override;
    std::unique_ptr<sdk::CollisionWorld> createWorld(const sdk::SceneModel& model,
                                                     const sdk::ParamValues& params,
                                                     sdk::Diagnostics& diag) const override;
};

}  // namespace protoplan::plugins::collision_fcl
