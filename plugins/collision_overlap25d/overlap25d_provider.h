#pragma once

// The "overlap25d" collision backend: conservative collision between deforming triangle
// meshes by 2.5D overlap tests (OpenGL occlusion queries on an OSMesa or EGL off-screen context),
// set-based culling into potentially colliding sets and exact triangle-triangle tests
// (Gayle, Segars, Lin, Manocha 2005). See overlap25d_world.h for the method and the proof
// that it never reports "separate" for intersecting geometry.

#include "overlap25d_world.h"
#include "protoplan/collision.h"

#include <optional>

namespace protoplan::plugins::collision_overlap25d {

class Overlap25dCollisionProvider final : public sdk::CollisionProvider {
public:
    sdk::ProviderInfo info() const override;
    sdk::CollisionCapabilities capabilities(const sdk::ParamValues& params) const override;
    std::unique_ptr<sdk::CollisionWorld> createWorld(const sdk::SceneModel& model,
                                                     const sdk::ParamValues& params,
                                                     sdk::Diagnostics& diag) const override;
};

/// Reads and checks the parameters (absent ones take their defaults). Problems go to `diag`
/// with the parameter's name and its valid range; nothing is returned then.
std::optional<Overlap25dOptions> readOverlap25dOptions(const sdk::ParamValues& params, sdk::Diagnostics& diag);

/// createWorld() with the GPU half made by `factory` (tests use it to simulate a machine
/// where OSMesa cannot create a context).
std::unique_ptr<sdk::CollisionWorld> createOverlap25dWorld(const sdk::SceneModel& model, const sdk::ParamValues& params,
                                                           const TesterFactory& factory, sdk::Diagnostics& diag);

}  // namespace protoplan::plugins::collision_overlap25d
