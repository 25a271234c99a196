#pragma once

/// @file
/// Optional interface (SDK 2.1): a run component that reports named figures after every step
/// (a mass-spring robot's elastic energy, its volume error). A Dynamics or a Constraint object
/// may also derive from StepValues; the host finds it with dynamic_cast before the first step,
/// calls stepValues(state) after each step's relaxation and records every value as a series of the
/// run (metrics.json "series", a chart in the report, its largest value in the summary).
/// The list's length and names must not change during a run.

#include "protoplan/run_state.h"

#include <string>
#include <vector>

namespace protoplan::sdk {

struct StepValue {
    std::string name;   ///< identifier, e.g. "elastic_energy.ball"
    std::string label;  ///< for charts, e.g. "Elastic energy of ball"
    std::string unit;   ///< e.g. "J"
    double value = 0;
};

class StepValues {
public:
    virtual ~StepValues();
    /// The figures of the step that produced `state` (after its relaxation).
    virtual std::vector<StepValue> stepValues(const RunState& state) const = 0;
};

}  // namespace protoplan::sdk
