#pragma once

// An axis's values (a list, a grid, or seeded random draws from sdk::Rng, so the same seed
// gives the same values on every platform), the checks of each value against the study value
// it meets, and how the axes combine into variants.

#include "sweep/sweep_file.h"

#include <cstddef>
#include <vector>

namespace protoplan::app::sweep {

/// Fills a.values and a.valueWhere from the axis entry `j` ("values", "grid" or "random");
/// false (with diagnostics) when the generator is malformed.
bool axisValues(const nlohmann::json& j, Axis& a, sdk::Diagnostics& diag);

/// Whether `value` may meet `base` (null: a new key) as `mode` says; empty when it may.
std::string modeProblem(const nlohmann::ordered_json* base, const nlohmann::json& value, const std::string& pointer,
                        AxisMode mode);

/// Integral numbers become integers where the study holds an integer (a grid over "/seed").
void integralValues(const nlohmann::ordered_json* base, std::vector<nlohmann::json>& values);

/// Warns when two random axes have the same distribution and seed (they would draw the same
/// values, which zipped move together).
void warnSharedStreams(const SweepFile& f, const nlohmann::json& axes, sdk::Diagnostics& diag);

/// Axis indices per combined group, in order of first appearance: all axes when zipped, else
/// each "group" together and every other axis alone.
std::vector<std::vector<std::size_t>> axisGroups(const SweepFile& f);

/// Number of variants: the product of the groups' lengths.
std::size_t variantCount(const SweepFile& f);

/// Per variant, in order (the first group varies slowest): the index of each axis's value.
std::vector<std::vector<std::size_t>> combinations(const SweepFile& f);

}  // namespace protoplan::app::sweep
