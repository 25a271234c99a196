#pragma once

/// @file
/// Optional interface (SDK 2.1): a run component that splits its own wall time into named
/// phases. A collision world, a Dynamics or a Constraint object may also derive from
/// PhaseTiming; the host finds it with dynamic_cast after the run (a sampler or solver that
/// derives from it is not asked) and reports each phase as "<component>.<phase>" in
/// milliseconds per step (metrics.json "subphase_ms_per_step", the report's timing table), the
/// component being "collision <name>", "dynamics <name>" or the constraint's describe(). The
/// phases are cumulative over the object's life and need not add up to the component's total:
/// they name the parts worth knowing (a collision world's culling and exact stages, a
/// constraint's detection and response).

#include <string>
#include <utility>
#include <vector>

namespace protoplan::sdk {

/// Mixed into a run component by a plugin (multiple inheritance); the host only reads it.
class PhaseTiming {
public:
    virtual ~PhaseTiming();
    /// (phase name, seconds) pairs, cumulative since creation; names are short identifiers
    /// ("culling", "exact") and stable over the object's life. Called from the loop's thread,
    /// once, after the last step.
    virtual std::vector<std::pair<std::string, double>> phaseSeconds() const = 0;
};

}  // namespace protoplan::sdk
