#pragma once

/// @file
/// Dynamics kind: advances the robots' state by one time step under the soft-constraint
/// forces. Rigid bodies integrate with the midpoint method (SPEC §1), chains with adaptive
/// divide-and-conquer dynamics (§3), mass-spring robots with semi-implicit Verlet (§4).
/// Obstacles are kinematic: the engine sets their poses from their scripts; dynamics never
/// moves them.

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
/// (the midpoint method asks twice per step). `wrenches` has one entry per body, zeroed by
/// the caller; the field adds the priority-scaled force (at the centre of mass) and torque of
/// every soft constraint.
class ForceField {
public:
    virtual ~ForceField() = default;
    virtual void evaluate(const RunState& state, std::span<Wrench> wrenches) const = 0;
};

/// Per-run dynamics of every robot of a model. Not thread-safe; one per run.
class Dynamics {
public:
    virtual ~Dynamics();
    /// Sets the robots' initial state in `state` (bodies at their start poses, zero
    /// velocity, generalised coordinates where the model has any).
    virtual void initialize(RunState& state) = 0;
    /// Advances every robot body by `h` seconds; writes poses and velocities of robot bodies
    /// (and q, qd, points) in `state`; leaves obstacle bodies and `state.time` alone.
    virtual void step(RunState& state, const ForceField& forces, double h) = 0;
};

class DynamicsProvider : public Provider {
public:
    ProviderKind kind() const final { return ProviderKind::Dynamics; }
    /// Robot types ("rigid", ...) this provider simulates.
    virtual std::vector<std::string> robotTypes() const = 0;
    /// Creates the dynamics for `model` (which must outlive it); problems go to `diag`.
    virtual std::unique_ptr<Dynamics> create(const SceneModel& model, const ParamValues& params,
                                             Diagnostics& diag) const = 0;
};

}  // namespace protoplan::sdk
