#pragma once

/// @file
/// Optional interface (SDK 2.1): a run component that reports named figures after every step
/// (a mass-spring robot's elastic energy, its volume error). A Dynamics or a Constraint object
/// may also derive from StepValues; the host finds it with dynamic_cast before the first step,
/// calls stepValues(state) after each step's relaxation (not after a step that ended the run
/// with a failure) and records every value as a series of the run (series.json "series", a
/// chart in the report) and its largest value (metrics.json "step_value_max"). The list's
/// length and names must not change during a run. A collision world that derives from it is
/// not asked.

#include "protoplan/run_state.h"

#include <string>
#include <vector>

namespace protoplan::sdk {

/// One named figure (also used by PlanFigures).
struct StepValue {
    std::string name;   ///< identifier, e.g. "elastic_energy.ball"
    std::string label;  ///< for charts, e.g. "Elastic energy of ball"
    std::string unit;   ///< e.g. "J"
    double value = 0;   ///< in `unit`
};

/// Mixed into a Dynamics or Constraint by a plugin (multiple inheritance); the host only reads it.
class StepValues {
public:
    virtual ~StepValues();
    /// The figures of the step that produced `state` (after its relaxation), in the same order
    /// every step. Called from the loop's thread.
    virtual std::vector<StepValue> stepValues(const RunState& state) const = 0;
};

}  // namespace protoplan::sdk
