#pragma once

// A collision world that answers nothing: no capabilities, every query empty. For tests of
// components that need a world to exist but never rely on its answers (samplers, solvers), or
// that must refuse a backend unable to follow deforming meshes.

#include "protoplan/collision.h"

namespace protoplan::testing {

class NullCollisionWorld final : public sdk::CollisionWorld {
public:
    using sdk::CollisionWorld::CollisionWorld;
    sdk::CollisionCapabilities capabilities() const override { return {}; }

protected:
    void doUpdate(std::span<const sdk::Pose>) override {}
    void doUpdateBody(int, const sdk::Pose&) override {}
    void doCollide(const sdk::CollisionRequest&, sdk::CollisionResult&) override {}
    void doDistance(const sdk::DistanceRequest&, sdk::DistanceResult&) override {}
};

}  // namespace protoplan::testing
