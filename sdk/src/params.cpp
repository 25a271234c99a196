#include "protoplan/params.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace protoplan::sdk {

std::string typeName(ParamType type) {
    switch (type) {
        case ParamType::Bool: return "boolean";
        case ParamType::Int: return "integer";
        case ParamType::Double: return "number";
        case ParamType::String: return "string";
        case ParamType::Enum: return "string (enum)";
        case ParamType::Vec3: return "[x, y, z]";
        case ParamType::Vec4: return "[a, b, c, d]";
        case ParamType::Vec3List: return "list of [x, y, z]";
        case ParamType::StringList: return "list of strings";
        case ParamType::RobotName: return "robot name";
        case ParamType::BodyName: return "body name";
        case ParamType::Object: return "object";
        case ParamType::Array: return "array";
    }
    return "?";
}

std::string childPointer(const std::string& pointer, const std::string& key) {
    std::string out = pointer + "/";
    for (char c : key) {
        if (c == '~') out += "~0";
        else if (c == '/') out += "~1";
        else out += c;
    }
    return out;
}

std::string childPointer(const std::string& pointer, std::size_t index) {
    return pointer + "/" + std::to_string(index);
}

std::optional<Vec3> vec3FromJson(const nlohmann::json& j) {
    if (!j.is_array() || j.size() != 3) return std::nullopt;
    for (const auto& e : j)
        if (!e.is_number()) return std::nullopt;
    return Vec3(j[0].get<double>(), j[1].get<double>(), j[2].get<double>());
}

namespace {

std::string shortDump(const nlohmann::json& v) {
    std::string s = v.dump();
    if (s.size() > 48) s = s.substr(0, 45) + "...";
    std::string kind = v.is_string() ? "string" : v.is_boolean() ? "boolean"
                     : v.is_number() ? "number" : v.is_array() ? "array"
                     : v.is_object() ? "object" : "null";
    return kind + " " + s;
}

std::string formatNumber(double x) {
    std::ostringstream os;
    os << x;
    return os.str();
}

std::string rangeText(const ParamSpec& s) {
    std::string lo = s.minimum ? formatNumber(*s.minimum) : "-inf";
    std::string hi = s.maximum ? formatNumber(*s.maximum) : "inf";
    return std::string(s.exclusiveMinimum ? "(" : "[") + lo + ", " + hi + (s.maximum ? "]" : ")");
}

bool isIntegral(const nlohmann::json& v) {
    if (v.is_number_integer()) return true;
    if (!v.is_number_float()) return false;
    const double d = v.get<double>();
    return std::isfinite(d) && d == std::floor(d) && std::abs(d) < 9.0e15;
}

void checkValue(const ParamSpec& s, const nlohmann::json& v, const std::string& ptr,
                const NameContext* names, const std::string& owner, Diagnostics& diag) {
    const std::string who = owner + ": \"" + s.name + "\"";
    auto typeError = [&] {
        const std::string t = typeName(s.type);
        const bool vowel = std::string("aeiou").find(t[0]) != std::string::npos;
        diag.error(ptr, who + " must be " + (t[0] == '[' ? "" : vowel ? "an " : "a ") + t + ", got " + shortDump(v));
    };
    auto rangeCheck = [&](double x) {
        const bool lowOk = !s.minimum || (s.exclusiveMinimum ? x > *s.minimum : x >= *s.minimum);
        const bool highOk = !s.maximum || x <= *s.maximum;
        if (!lowOk || !highOk)
            diag.error(ptr, who + " must be in " + rangeText(s) +
                                (s.unit.empty() ? "" : " " + s.unit) + ", got " + formatNumber(x));
    };
    // No number of a study is beyond kMaxParamMagnitude (finite but absurd: 1e155 m overflows
    // squared distances); declared ranges are tighter where a provider knows better.
    auto huge = [&](const nlohmann::json& n, const std::string& at) {
        if (n.is_number() && !(std::abs(n.get<double>()) <= kMaxParamMagnitude)) {
            diag.error(at, who + " must be at most " + formatNumber(kMaxParamMagnitude) + " in magnitude, got " + formatNumber(n.get<double>()));
            return true;
        }
        return false;
    };
    switch (s.type) {
        case ParamType::Bool:
            if (!v.is_boolean()) typeError();
            break;
        case ParamType::Int:
            if (!isIntegral(v)) return typeError();
            rangeCheck(v.get<double>());
            break;
        case ParamType::Double:
            if (!v.is_number()) return typeError();
            if (huge(v, ptr)) return;
            rangeCheck(v.get<double>());
            break;
        case ParamType::String:
            if (!v.is_string()) typeError();
            break;
        case ParamType::Enum:
            if (!v.is_string()) return typeError();
            if (std::find(s.choices.begin(), s.choices.end(), v.get<std::string>()) ==
                s.choices.end())
                diag.error(ptr, who + " has no value \"" + v.get<std::string>() +
                                    "\"; valid values: " + joinNames(s.choices));
            break;
        case ParamType::Vec3:
            if (!vec3FromJson(v)) return typeError();
            for (std::size_t k = 0; k < 3; ++k)
                if (huge(v[k], childPointer(ptr, k))) return;
            break;
        case ParamType::Vec4:
            if (!v.is_array() || v.size() != 4 ||
                !std::all_of(v.begin(), v.end(), [](const auto& e) { return e.is_number(); }))
                return typeError();
            for (std::size_t k = 0; k < 4; ++k)
                if (huge(v[k], childPointer(ptr, k))) return;
            break;
        case ParamType::Vec3List:
            if (!v.is_array()) return typeError();
            for (std::size_t i = 0; i < v.size(); ++i) {
                if (!vec3FromJson(v[i])) {
                    diag.error(childPointer(ptr, i), who + " entries must be [x, y, z], got " +
                                                         shortDump(v[i]));
                    continue;
                }
                for (std::size_t k = 0; k < 3; ++k)
                    if (huge(v[i][k], childPointer(childPointer(ptr, i), k))) break;
            }
            break;
        case ParamType::StringList:
            if (!v.is_array()) return typeError();
            for (std::size_t i = 0; i < v.size(); ++i)
                if (!v[i].is_string())
                    diag.error(childPointer(ptr, i),
                               who + " entries must be strings, got " + shortDump(v[i]));
            break;
        case ParamType::RobotName:
        case ParamType::BodyName: {
            if (!v.is_string()) return typeError();
            if (!names) break;
            const auto& pool = s.type == ParamType::RobotName ? names->robots : names->bodies;
            if (std::find(pool.begin(), pool.end(), v.get<std::string>()) == pool.end())
                diag.error(ptr, who + ": no " +
                                    (s.type == ParamType::RobotName ? "robot" : "body") +
                                    " named \"" + v.get<std::string>() + "\"; " +
                                    (s.type == ParamType::RobotName ? "robots" : "bodies") +
                                    " in this study: " + joinNames(pool));
            break;
        }
        case ParamType::Object:
            if (!v.is_object()) typeError();
            break;
        case ParamType::Array:
            if (!v.is_array()) typeError();
            break;
    }
}

}  // namespace

ParamValues resolveParams(const std::vector<ParamSpec>& specs, const nlohmann::json& given,
                          const std::string& pointer, const std::vector<std::string>& reservedKeys,
                          const NameContext* names, const std::string& owner, Diagnostics& diag) {
    nlohmann::json out = nlohmann::json::object();
    if (!given.is_object()) {
        diag.error(pointer, owner + " parameters must be an object, got " + shortDump(given));
        return ParamValues(out);
    }
    std::vector<std::string> valid = reservedKeys;
    for (const auto& s : specs) valid.push_back(s.name);
    for (auto it = given.begin(); it != given.end(); ++it) {
        const std::string& key = it.key();
        if (std::find(reservedKeys.begin(), reservedKeys.end(), key) != reservedKeys.end()) continue;
        auto spec = std::find_if(specs.begin(), specs.end(),
                                 [&](const ParamSpec& s) { return s.name == key; });
        if (spec == specs.end()) {
            diag.error(childPointer(pointer, key), "unknown key \"" + key + "\" in " + owner +
                                                       "; valid keys: " + joinNames(valid));
            continue;
        }
        checkValue(*spec, it.value(), childPointer(pointer, key), names, owner, diag);
        out[key] = it.value();
    }
    for (const auto& s : specs) {
        if (given.contains(s.name)) continue;
        if (s.required())
            diag.error(pointer, owner + " is missing required key \"" + s.name + "\" (" +
                                    typeName(s.type) + ": " + s.doc + ")");
        else if (s.hasDefault())
            out[s.name] = s.defaultValue;
    }
    return ParamValues(std::move(out));
}

nlohmann::json describeParams(const std::vector<ParamSpec>& specs) {
    nlohmann::json arr = nlohmann::json::array();
    for (const auto& s : specs) {
        nlohmann::json p = {{"name", s.name}, {"type", typeName(s.type)}, {"doc", s.doc}};
        p["required"] = s.required();
        if (s.hasDefault()) p["default"] = s.defaultValue;
        if (s.minimum) p[s.exclusiveMinimum ? "exclusive_minimum" : "minimum"] = *s.minimum;
        if (s.maximum) p["maximum"] = *s.maximum;
        if (!s.choices.empty()) p["choices"] = s.choices;
        if (!s.unit.empty()) p["unit"] = s.unit;
        arr.push_back(std::move(p));
    }
    return arr;
}

bool ParamValues::has(const std::string& name) const { return values_.contains(name); }

const nlohmann::json& ParamValues::get(const std::string& name) const {
    auto it = values_.find(name);
    if (it == values_.end()) throw std::logic_error("parameter \"" + name + "\" is not declared");
    return *it;
}

bool ParamValues::getBool(const std::string& name) const {
    const auto& v = get(name);
    if (!v.is_boolean()) throw std::logic_error("parameter \"" + name + "\" is not a boolean");
    return v.get<bool>();
}

std::int64_t ParamValues::getInt(const std::string& name) const {
    const auto& v = get(name);
    if (!v.is_number()) throw std::logic_error("parameter \"" + name + "\" is not a number");
    return v.is_number_integer() ? v.get<std::int64_t>() : std::int64_t(v.get<double>());
}

double ParamValues::getDouble(const std::string& name) const {
    const auto& v = get(name);
    if (!v.is_number()) throw std::logic_error("parameter \"" + name + "\" is not a number");
    return v.get<double>();
}

std::string ParamValues::getString(const std::string& name) const {
    const auto& v = get(name);
    if (!v.is_string()) throw std::logic_error("parameter \"" + name + "\" is not a string");
    return v.get<std::string>();
}

Vec3 ParamValues::getVec3(const std::string& name) const {
    auto v = vec3FromJson(get(name));
    if (!v) throw std::logic_error("parameter \"" + name + "\" is not [x, y, z]");
    return *v;
}

std::vector<Vec3> ParamValues::getVec3List(const std::string& name) const {
    std::vector<Vec3> out;
    for (const auto& e : get(name)) {
        auto v = vec3FromJson(e);
        if (!v) throw std::logic_error("parameter \"" + name + "\" is not a list of [x, y, z]");
        out.push_back(*v);
    }
    return out;
}

std::vector<std::string> ParamValues::getStringList(const std::string& name) const {
    std::vector<std::string> out;
    for (const auto& e : get(name)) out.push_back(e.get<std::string>());
    return out;
}

}  // namespace protoplan::sdk
