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
/// velocities, for the forces' damping). Implemented by the host (and by test harnesses); the
/// host's object lives for the run and is passed to every Dynamics::step().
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
/// broken contract as std::logic_error whose message names the call and the check
/// ("Dynamics::step: the dynamics moved obstacle ..."); the host ends the run with it as an
/// internal error. A provider implements the protected do*() hooks.
class Dynamics {
public:
    /// `model` must outlive the dynamics.
    explicit Dynamics(const SceneModel& model) : model_(&model) {}
    virtual ~Dynamics();
    Dynamics(const Dynamics&) = delete;
    Dynamics& operator=(const Dynamics&) = delete;

    /// Sets the robots' initial state in `state` (bodies at their start poses, zero
    /// velocity, generalised coordinates where the model has any). Called once, before the
    /// first step, with state.bodies and state.robots sized to the model and every body at its
    /// initial pose. Checks the sizes before and after doInitialize() (nothing else).
    void initialize(RunState& state);
    /// Advances every robot body by `h` seconds (h > 0): writes poses and velocities of robot
    /// bodies (and q, qd, points) in `state`; obstacle bodies, `state.time` and `state.step`
    /// are the host's and stay as they were. Contacts the dynamics resolves itself are appended
    /// to state.contacts. Called once per step by the host's loop, with h =
    /// SimulationSettings::timeStep; the host sets the new time and samples the obstacles
    /// afterwards. Obstacle states are compared exactly (bit for bit) before and after.
    void step(RunState& state, const ForceField& forces, double h);

    /// The model given at construction.
    const SceneModel& model() const { return *model_; }
    /// The run's collision world, set by the host before initialize(); a dynamics that resolves
    /// contacts itself asks it point queries (CollisionWorld::closestPoint, surfaceMayMeet) about
    /// obstacles at the poses of the state it steps. The world must outlive the dynamics.
    void setCollisionWorld(CollisionWorld* world) { world_ = world; }

protected:
    /// The world set by setCollisionWorld(); null when none was set.
    CollisionWorld* collisionWorld() const { return world_; }
    /// Implements initialize(): set what the dynamics owns (robot bodies, q, qd, points; a
    /// deformable robot needs at least one point per vertex of its mesh, or the host refuses
    /// the run), and leave the vector sizes as they are.
    virtual void doInitialize(RunState& state) = 0;
    /// Implements step(): advance every robot body by `h` (> 0, finite), evaluating `forces`
    /// (into wrenches the dynamics zeroes) at whatever states the integrator needs. Touch no
    /// obstacle state, no time or step, no vector size.
    virtual void doStep(RunState& state, const ForceField& forces, double h) = 0;

private:
    void checkSizes(const RunState& state, const char* call) const;
    const SceneModel* model_;
    CollisionWorld* world_ = nullptr;
    std::vector<BodyState> obstacles_;  ///< scratch: obstacle states before a step
};

/// A dynamics ("rigid", "articulated", "mass_spring"). Created once per process; const and
/// thread-safe.
class DynamicsProvider : public Provider {
public:
    ProviderKind kind() const final { return ProviderKind::Dynamics; }  ///< Dynamics
    /// Robot types (Robot::type: "rigid", ...) this provider simulates. The study compiler
    /// refuses a study with a robot of another type, naming the types listed here.
    virtual std::vector<std::string> robotTypes() const = 0;
    /// Creates the dynamics for `model` (which must outlive it) with validated `params`;
    /// problems with the model (a robot it cannot simulate) go to `diag`, null then. Called
    /// once per run, first of the run's components; the host then sets the collision world.
    virtual std::unique_ptr<Dynamics> create(const SceneModel& model, const ParamValues& params,
                                             Diagnostics& diag) const = 0;
};

}  // namespace protoplan::sdk
