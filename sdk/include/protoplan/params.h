#pragma once

/// @file
/// Parameter declarations and values. Every provider declares its parameters as data
/// (name, type, range, default, one doc line); the host checks a study against them before
/// anything runs, fills in defaults, and hands the provider a ParamValues it can read
/// without further checks. Shaped after OMPL's declareParam and MuJoCo plugin attributes.
///
/// Who calls what: a provider builds its ParamSpec list in ProviderInfo::parameters (info());
/// the host runs resolveParams() over every section and component of a study and passes the
/// result to the provider's create*(); providers that read nested objects of their own (a robot
/// builder's entry, a "material") run resolveParams() on them too. Everything here is plain
/// data or a pure function: const members may be called from any thread.

#include "protoplan/diagnostics.h"
#include "protoplan/geometry.h"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace protoplan::sdk {

/// The JSON shape a parameter takes. Only Int and Double are range-checked; RobotName and
/// BodyName are checked against the study's names only when resolveParams() is given a
/// NameContext. New types are added at the end (docs/stability.md).
enum class ParamType {
    Bool,        ///< true / false
    Int,         ///< integer (a number with an integral value, such as 3.0, is accepted too)
    Double,      ///< number
    String,      ///< any string
    Enum,        ///< one of `choices`
    Vec3,        ///< [x, y, z]
    Vec4,        ///< [a, b, c, d] (quaternions are written w, x, y, z)
    Vec3List,    ///< [[x, y, z], ...]
    StringList,  ///< ["a", "b"]
    RobotName,   ///< the name of a robot of the study
    BodyName,    ///< the name of a robot or obstacle of the study
    Object,      ///< any JSON object, checked by the provider itself
    Array        ///< any JSON array, checked by the provider itself
};

/// Name of a type as used in messages and in `protoplan plugins` ("boolean", "integer",
/// "number", "[x, y, z]", "robot name", ...).
std::string typeName(ParamType type);

/// One declared parameter. Build it with param() and the chained setters below (each returns
/// the spec itself); the host never checks a declaration, so a default outside the declared
/// range or of another type is the provider's bug and reaches it unchecked.
struct ParamSpec {
    std::string name;                    ///< the JSON key, lower_snake_case
    ParamType type = ParamType::Double;  ///< the JSON shape its value must have
    std::string doc;                     ///< one line for `protoplan plugins` and messages
    /// Default value, filled in when the study does not set the parameter (JSON null: none).
    nlohmann::json defaultValue;
    /// Required parameters have no default; optional() ones may be absent (has() is false).
    bool isRequired = true;
    /// Inclusive bounds for Int and Double (each element for Vec3 / Vec3List is not bounded):
    std::optional<double> minimum;
    std::optional<double> maximum;
    /// When set, `minimum` itself is not allowed (a strictly positive step, say).
    bool exclusiveMinimum = false;
    /// Valid values of an Enum.
    std::vector<std::string> choices;
    /// Unit in messages and docs ("m", "s", "1/s^2"); empty for dimensionless.
    std::string unit;

    /// Not required; `v` is used when the study does not set the parameter.
    ParamSpec& withDefault(nlohmann::json v) {
        defaultValue = std::move(v);
        isRequired = false;
        return *this;
    }
    /// Not required and without a default: absent unless the study sets it.
    ParamSpec& optional() {
        isRequired = false;
        return *this;
    }
    /// Inclusive bounds [lo, hi] (Int and Double).
    ParamSpec& range(double lo, double hi) {
        minimum = lo;
        maximum = hi;
        return *this;
    }
    /// Inclusive lower bound, no upper one.
    ParamSpec& atLeast(double lo) {
        minimum = lo;
        return *this;
    }
    /// Exclusive lower bound (the value must be > lo), no upper one.
    ParamSpec& above(double lo) {
        minimum = lo;
        exclusiveMinimum = true;
        return *this;
    }
    /// The valid values of an Enum (listed in the error for any other).
    ParamSpec& oneOf(std::vector<std::string> c) {
        choices = std::move(c);
        return *this;
    }
    /// The unit shown in messages and docs.
    ParamSpec& inUnit(std::string u) {
        unit = std::move(u);
        return *this;
    }
    /// True when the study must set it.
    bool required() const { return isRequired; }
    /// True when it is optional and has a (non-null) default.
    bool hasDefault() const { return !isRequired && !defaultValue.is_null(); }
};

/// Starts a declaration: `param("max_iterations", ParamType::Int, "cap").withDefault(30)`.
inline ParamSpec param(std::string name, ParamType type, std::string doc) {
    ParamSpec s;
    s.name = std::move(name);
    s.type = type;
    s.doc = std::move(doc);
    return s;
}

/// Names a study defines, for checking RobotName / BodyName parameters. Filled by the host as
/// it compiles the study: every robot's name first, then each body's as it is built (the robot
/// entries' bodies, then the obstacles').
struct NameContext {
    std::vector<std::string> robots;  ///< every robot's name
    std::vector<std::string> bodies;  ///< robots' bodies and obstacles
};

/// Validated parameter values with defaults filled in. Readers throw std::logic_error for a
/// name that is absent (not declared, or optional without a default and not set: ask has()
/// first) or has another type: that is a bug in the provider, since the host has already
/// checked the values against the declaration. Copyable plain data; const readers may be
/// called from any thread.
class ParamValues {
public:
    /// No values (an empty JSON object).
    ParamValues() : values_(nlohmann::json::object()) {}
    /// Wraps `object` as it is, unchecked (resolveParams() builds them; tests and robot builders
    /// build small ones by hand).
    explicit ParamValues(nlohmann::json object) : values_(std::move(object)) {}

    /// True when `name` has a value (set by the study or by a default).
    bool has(const std::string& name) const;
    /// A Bool value.
    bool getBool(const std::string& name) const;
    /// An Int value (a non-integral number is truncated towards zero).
    std::int64_t getInt(const std::string& name) const;
    /// A Double (or Int) value.
    double getDouble(const std::string& name) const;
    /// A String, Enum, RobotName or BodyName value.
    std::string getString(const std::string& name) const;
    /// A Vec3 value.
    Vec3 getVec3(const std::string& name) const;
    /// A Vec3List value; std::logic_error when an entry is not [x, y, z].
    std::vector<Vec3> getVec3List(const std::string& name) const;
    /// A StringList value. Unlike the other readers it does not check the type itself: a
    /// non-string entry throws nlohmann::json::type_error (not a std::logic_error).
    std::vector<std::string> getStringList(const std::string& name) const;
    /// The raw JSON of any value (Object, Array, Vec4, ...); std::logic_error when absent.
    const nlohmann::json& get(const std::string& name) const;
    /// All values as one JSON object (for provenance).
    const nlohmann::json& json() const { return values_; }

private:
    nlohmann::json values_;
};

/// Checks `given` (expected to be a JSON object at `pointer`) against `specs`: every key must
/// be declared or listed in `reservedKeys` (keys the host itself reads, such as "name" or
/// "type"); every value must have the declared type and lie in range; required parameters must
/// be present. Problems are added to `diag` with JSON pointers below `pointer`, and name
/// `owner` (e.g. `solver "gauss_seidel"`) and the valid choices. Returns the values with
/// defaults filled in (valid only when no error was added); reserved keys are not included.
/// `names` may be null: RobotName / BodyName values are then only checked to be strings. When
/// `given` is not an object, one error at `pointer` and no values. Never throws for bad input;
/// callers compare diag.errorCount() before and after.
ParamValues resolveParams(const std::vector<ParamSpec>& specs, const nlohmann::json& given,
                          const std::string& pointer, const std::vector<std::string>& reservedKeys,
                          const NameContext* names, const std::string& owner, Diagnostics& diag);

/// The declarations as JSON, for `protoplan plugins --json` and the docs: an array of
/// {name, type (typeName()), doc, required, and where set default, minimum or
/// exclusive_minimum, maximum, choices, unit}.
nlohmann::json describeParams(const std::vector<ParamSpec>& specs);

/// Appends a JSON-pointer reference token to `pointer`, escaping '~' and '/' (RFC 6901):
/// The largest magnitude of any number a parameter (Double, Vec3, Vec4, Vec3List) may have,
/// whatever its declared range: finite but absurd values are refused (SDK 3.1).
inline constexpr double kMaxParamMagnitude = 1e30;

/// childPointer("/scene", "robots") is "/scene/robots".
std::string childPointer(const std::string& pointer, const std::string& key);
/// Appends an array index: childPointer("/scene/robots", 2) is "/scene/robots/2".
std::string childPointer(const std::string& pointer, std::size_t index);

/// Reads "[x, y, z]"; nothing if `j` is not an array of three numbers.
std::optional<Vec3> vec3FromJson(const nlohmann::json& j);

}  // namespace protoplan::sdk
