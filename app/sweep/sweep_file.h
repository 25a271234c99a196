#pragma once

// A sweep file (docs/sweeps.md, resources/sweep.schema.json): a base study, values set in every
// variant, and axes — each a JSON pointer (or several) into the study with its values as a
// list, a grid or seeded random draws — combined as a grid or zipped. Reading checks the file's
// own structure and every axis against the base study (each pointer names a value, or a new key
// of an object; "add" and "multiply" meet numbers); every problem is a diagnostic at
// FILE:LINE:COL of the sweep file. Whether each variant is a valid study is variants.h's check.

#include "protoplan/diagnostics.h"
#include "protoplan/util/json_text.h"

#include <nlohmann/json.hpp>

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace protoplan::app::sweep {

/// The sweep format version this program reads ("protoplan_sweep": 1).
inline constexpr int kSweepFormatVersion = 1;

/// How an axis value meets the study's value at its pointer.
enum class AxisMode {
    Set,      ///< replaces it
    Add,      ///< is added to it (a number, or each element of an array of numbers)
    Multiply  ///< multiplies it
};

struct Axis {
    std::string name;                   ///< column name in summaries (default: the first pointer)
    std::vector<std::string> pointers;  ///< into the study; all get the same value
    AxisMode mode = AxisMode::Set;
    std::string group;                  ///< axes of one group are zipped; "" = a group of its own
    std::vector<nlohmann::json> values;  ///< as given or generated, in order
    std::string where;                  ///< the axis in the sweep file ("/axes/0")
    std::vector<std::string> valueWhere;  ///< per value: its place in the sweep file
};

/// A value that every variant sets (the sweep's "set").
struct SetValue {
    std::string pointer;
    nlohmann::json value;
    std::string where;  ///< in the sweep file
};

struct SweepFile {
    std::string path;  ///< as given
    std::string text;
    std::string sha256;
    std::unique_ptr<sdk::JsonText> locator;
    std::string name, description;
    std::string studyPath;             ///< the base study's file (resolved against the sweep's folder)
    std::string studyText;             ///< its text
    nlohmann::ordered_json study;      ///< the base study with "set" applied (key order kept)
    std::vector<SetValue> set;
    bool zip = false;                  ///< "combine": "zip" (else grid)
    std::vector<Axis> axes;

    /// FILE:LINE:COL of a JSON pointer into the sweep file.
    void locate(sdk::Diagnostic& d) const;
};

/// Reads and checks `path`. Nothing (and diagnostics) on any problem.
std::optional<SweepFile> readSweepFile(const std::string& path, sdk::Diagnostics& diag);

/// Applies `value` at `pointer` of `study` as `mode` says; the base value must suit the mode
/// (checked by readSweepFile). Throws std::logic_error otherwise.
void applyValue(nlohmann::ordered_json& study, const std::string& pointer, const nlohmann::json& value, AxisMode mode);

/// Short text of a value for messages and tables: numbers with round-trip precision, strings
/// without quotes, anything else as compact JSON.
std::string valueText(const nlohmann::json& v);

}  // namespace protoplan::app::sweep
