#include "engine/force_field.h"

#include <chrono>

namespace protoplan::app {

void SoftForceField::evaluate(const sdk::RunState& state, std::span<sdk::Wrench> wrenches) const {
    const auto t0 = std::chrono::steady_clock::now();
    poses_.resize(state.bodies.size());
    for (std::size_t i = 0; i < state.bodies.size(); ++i) poses_[i] = state.bodies[i].pose;
    collision_.update(poses_);
    const sdk::ForceContext ctx{model_, state, collision_};
    for (auto* c : soft_) c->addForces(ctx, wrenches);
    seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace protoplan::app
