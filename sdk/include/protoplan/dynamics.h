#pragma once

/// @file
/// Dynamics kind: advances the robots' state by one time step under the soft-constraint
/// forces. Rigid bodies integrate with the midpoint method (SPEC §1), chains with adaptive
/// divide-and-conquer dynamics (§3), mass-spring robots with semi-implicit Verlet (§4).
/// Obstacles are kinematic: the engine sets their poses from their scripts; dynamics never
/// moves them.

#include "protoplan/collision.h"
#include "protoplan/geometry.h"
#include "protoplan/plugin.h"
#include "protoplan/run_state.h"
#include "protoplan/scene_model.h"

#include <memory>
#include <span>
#include <string>
#include <vector>

namespace protoplan::sdk {

/// The soft forces of a run, evaluated by the host at any state the integrator asks for
/// (the midpoint method asks twice per step; a chain's dynamics once more with perturbed
/// velocities, for the forces' damping). Implemented by the host.
class ForceField {
public:
    virtual ~ForceField() = default;
    /// Adds to `wrenches` (one per body, zeroed by the caller; world frame) the priority-scaled
    /// force at each body's centre of mass (N) and torque about it (N m) of every soft
    /// constraint, at the poses and velocities of `state` (the collision world is placed there
    /// first). Not thread-safe: the dynamics calls it from its own step only.
    virtual void evaluate(const RunState& state, std::span<Wrench> wrenches) const = 0;
};

/// Per-run dynamics of every robot of a model. Not thread-safe; one per run, called by the
/// host's loop only.
///
/// The public methods are non-virtual: they check the call against the model (one BodyState
/// per body, one RobotState per robot, a positive finite step) and, after the hook, that the
/// contract held (obstacle poses and velocities, time and step untouched), then report a
/// broken contract as std::logic_error naming the dynamics. A provider implements the
/// protected do*() hooks.
class Dynamics {
public:
    /// `model` must outlive the dynamics.
    explicit Dynamics(const SceneModel& model) : model_(&model) {}
    virtual ~Dynamics();
    Dynamics(const Dynamics&) = delete;
    Dynamics& operator=(const Dynamics&) = delete;

    /// Sets the robots' initial state in `state` (bodies at their start poses, zero
    /// velocity, generalised coordinates where the model has any). Called once, before the
    /// first step, with state.bodies and state.robots sized to the model.
    void initialize(RunState& state);
    /// Advances every robot body by `h` seconds (h > 0): writes poses and velocities of robot
    /// bodies (and q, qd, points) in `state`; obstacle bodies, `state.time` and `state.step`
    /// are the host's and stay as they were. Contacts the dynamics resolves itself are appended
    /// to state.contacts.
    void step(RunState& state, const ForceField& forces, double h);

    const SceneModel& model() const { return *model_; }
    /// The run's collision world, set by the host before initialize(); a dynamics that resolves
    /// contacts itself asks it point queries (CollisionWorld::closestPoint, surfaceMayMeet) about
    /// obstacles at the poses of the state it steps. The world must outlive the dynamics.
    void setCollisionWorld(CollisionWorld* world) { world_ = world; }

protected:
    /// The world set by setCollisionWorld(); null when none was set.
    CollisionWorld* collisionWorld() const { return world_; }
    virtual void doInitialize(RunState& state) = 0;
    virtual void doStep(RunState& state, const ForceField& forces, double h) = 0;

private:
    void checkSizes(const RunState& state, const char* call) const;
    const SceneModel* model_;
    CollisionWorld* world_ = nullptr;
    std::vector<BodyState> obstacles_;  ///< scratch: obstacle states before a step
};

class DynamicsProvider : public Provider {
public:
    ProviderKind kind() const final { return ProviderKind::Dynamics; }
    /// Robot types (Robot::type: "rigid", ...) this provider simulates.
    virtual std::vector<std::string> robotTypes() const = 0;
    /// Creates the dynamics for `model` (which must outlive it) with validated `params`;
    /// problems with the model (a robot it cannot simulate) go to `diag`, null then.
    virtual std::unique_ptr<Dynamics> create(const SceneModel& model, const ParamValues& params,
                                             Diagnostics& diag) const = 0;
};

}  // namespace protoplan::sdk
