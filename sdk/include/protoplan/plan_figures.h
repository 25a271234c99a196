#pragma once

/// @file
/// Optional interface (SDK 2.1, header added later, compatible): a Sampler that reports named
/// figures of its last plan() — a roadmap's size by kind of milestone, its edges, the planes it
/// found. A Sampler may also derive from PlanFigures; the host finds it with dynamic_cast after
/// each plan() it makes before the first step (one per robot; the plans of a backtrack are not
/// asked) and records the figures with the plan's time (metrics.json "plans", the report's
/// sampler comparison).

#include "protoplan/step_values.h"

#include <vector>

namespace protoplan::sdk {

/// Mixed into a Sampler by a plugin (multiple inheritance); the host only reads it.
class PlanFigures {
public:
    virtual ~PlanFigures();
    /// The figures of the last plan() (name, label, unit, value); empty before the first. In
    /// metrics.json each plan's figures are {name: value}.
    virtual std::vector<StepValue> planFigures() const = 0;
};

}  // namespace protoplan::sdk
