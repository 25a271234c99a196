#pragma once

/// @file
/// Parameter declarations and values. Every provider declares its parameters as data
/// (name, type, range, default, one doc line); the host checks a study against them before
/// anything runs, fills in defaults, and hands the provider a ParamValues it can read
/// without further checks. Shaped after OMPL's declareParam and MuJoCo plugin attributes.

#include "protoplan/diagnostics.h"
#include "protoplan/geometry.h"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace protoplan::sdk {

/// The JSON shape a parameter takes.
enum class ParamType {
    Bool,        ///< true / false
    Int,         ///< integer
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

/// Name of a type as used in messages and in `protoplan plugins` ("number", "[x, y, z]", ...).
std::string typeName(ParamType type);

/// One declared parameter.
struct ParamSpec {
    std::string name;
    ParamType type = ParamType::Double;
    std::string doc;
    /// Default value, filled in when the study does not set the parameter.
    nlohmann::json defaultValue;
    /// Required parameters have no default; optional() ones may be absent (has() is false).
    bool isRequired = true;
    /// Inclusive bounds for Int and Double (each element for Vec3 / Vec3List is not bounded).
    std::optional<double> minimum;
    std::optional<double> maximum;
    /// When set, `minimum` itself is not allowed (a strictly positive step, say).
    bool exclusiveMinimum = false;
    /// Valid values of an Enum.
    std::vector<std::string> choices;
    /// Unit in messages and docs ("m", "s", "1/s^2"); empty for dimensionless.
    std::string unit;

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
    ParamSpec& range(double lo, double hi) {
        minimum = lo;
        maximum = hi;
        return *this;
    }
    ParamSpec& atLeast(double lo) {
        minimum = lo;
        return *this;
    }
    ParamSpec& above(double lo) {
        minimum = lo;
        exclusiveMinimum = true;
        return *this;
    }
    ParamSpec& oneOf(std::vector<std::string> c) {
        choices = std::move(c);
        return *this;
    }
    ParamSpec& inUnit(std::string u) {
        unit = std::move(u);
        return *this;
    }
    bool required() const { return isRequired; }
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

/// Names a study defines, for checking RobotName / BodyName parameters.
struct NameContext {
    std::vector<std::string> robots;
    std::vector<std::string> bodies;  ///< robots' bodies and obstacles
};

/// Validated parameter values with defaults filled in. Readers throw std::logic_error for a
/// name that was not declared or has another type: that is a bug in the provider, since the
/// host has already checked the values against the declaration.
class ParamValues {
public:
    ParamValues() : values_(nlohmann::json::object()) {}
    explicit ParamValues(nlohmann::json object) : values_(std::move(object)) {}

    bool has(const std::string& name) const;
    bool getBool(const std::string& name) const;
    std::int64_t getInt(const std::string& name) const;
    double getDouble(const std::string& name) const;
    std::string getString(const std::string& name) const;
    Vec3 getVec3(const std::string& name) const;
    std::vector<Vec3> getVec3List(const std::string& name) const;
    std::vector<std::string> getStringList(const std::string& name) const;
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
ParamValues resolveParams(const std::vector<ParamSpec>& specs, const nlohmann::json& given,
                          const std::string& pointer, const std::vector<std::string>& reservedKeys,
                          const NameContext* names, const std::string& owner, Diagnostics& diag);

/// The declarations as JSON, for `protoplan plugins --json` and the docs.
nlohmann::json describeParams(const std::vector<ParamSpec>& specs);

/// Appends a JSON-pointer reference token to `pointer`, escaping '~' and '/' (RFC 6901).
std::string childPointer(const std::string& pointer, const std::string& key);
std::string childPointer(const std::string& pointer, std::size_t index);

/// Reads "[x, y, z]"; nothing if `j` is not an array of three numbers.
std::optional<Vec3> vec3FromJson(const nlohmann::json& j);

}  // namespace protoplan::sdk
