#include "sweep/study_pointer.h"

#include "protoplan/diagnostics.h"
#include "protoplan/params.h"

#include <cmath>

namespace protoplan::app::sweep {
namespace {

template <class J>
std::string kind(const J& v) {
    if (v.is_number_integer()) return "an integer";
    if (v.is_number()) return "a number";
    if (v.is_string()) return "a string";
    if (v.is_boolean()) return "a boolean";
    if (v.is_array()) return "an array";
    if (v.is_object()) return "an object";
    return "null";
}

// RFC 6901 reference tokens of `pointer`; false when it is not a pointer.
bool tokens(const std::string& pointer, std::vector<std::string>& out) {
    if (pointer.empty()) return true;
    if (pointer[0] != '/') return false;
    std::string t;
    for (std::size_t i = 1; i <= pointer.size(); ++i) {
        if (i == pointer.size() || pointer[i] == '/') {
            out.push_back(t);
            t.clear();
        } else if (pointer[i] == '~') {
            if (i + 1 >= pointer.size() || (pointer[i + 1] != '0' && pointer[i + 1] != '1')) return false;
            t += pointer[i + 1] == '0' ? '~' : '/';
            ++i;
        } else {
            t += pointer[i];
        }
    }
    return true;
}

bool isIndex(const std::string& t) {
    if (t.empty() || t.size() > 9 || (t.size() > 1 && t[0] == '0')) return false;
    for (char c : t)
        if (c < '0' || c > '9') return false;
    return true;
}

}  // namespace

std::string kindOf(const nlohmann::json& v) { return kind(v); }
std::string kindOf(const nlohmann::ordered_json& v) { return kind(v); }

PointerTarget resolvePointer(const nlohmann::ordered_json& study, const std::string& pointer) {
    PointerTarget out;
    std::vector<std::string> ts;
    if (!tokens(pointer, ts)) {
        out.problem = "\"" + pointer + "\" is not a JSON pointer (RFC 6901: \"/key/0/key\", \"~0\" for ~ and \"~1\" for /)";
        return out;
    }
    if (ts.empty()) {
        out.problem = "the empty pointer names the whole study; name a value inside it";
        return out;
    }
    const nlohmann::ordered_json* at = &study;
    std::string here;
    for (std::size_t i = 0; i < ts.size(); ++i) {
        const std::string& t = ts[i];
        const bool last = i + 1 == ts.size();
        const std::string where = here.empty() ? "the study" : here;
        if (at->is_object()) {
            const auto it = at->find(t);
            if (it == at->end()) {
                if (last) return out;  // a new key of an existing object
                std::vector<std::string> keys;
                for (const auto& [k, v] : at->items()) keys.push_back(k);
                out.problem = where + " has no key \"" + t + "\"; its keys: " + sdk::joinNames(keys);
                return out;
            }
            at = &*it;
        } else if (at->is_array()) {
            const std::string range = at->empty() ? "no entries" : std::to_string(at->size()) + (at->size() == 1 ? " entry (0)" : " entries (0-" + std::to_string(at->size() - 1) + ")");
            if (!isIndex(t) || std::stoul(t) >= at->size()) {
                out.problem = where + " is an array of " + range + "; \"" + t + "\" is not one of its indices";
                return out;
            }
            at = &(*at)[std::stoul(t)];
        } else {
            out.problem = where + " is " + kind(*at) + " (" + at->dump() + "), not an object or array: \"" + t +
                          "\" names nothing inside it";
            return out;
        }
        here = sdk::childPointer(here, t);
    }
    out.base = at;
    return out;
}

}  // namespace protoplan::app::sweep

#include "sweep/sweep_file.h"

namespace protoplan::app::sweep {
namespace {

nlohmann::ordered_json combine(const nlohmann::ordered_json& base, double v, AxisMode mode) {
    if (mode == AxisMode::Add && base.is_number_integer() && v == std::floor(v)) return base.get<std::int64_t>() + std::int64_t(v);
    return mode == AxisMode::Add ? base.get<double>() + v : base.get<double>() * v;
}

}  // namespace

void applyValue(nlohmann::ordered_json& study, const std::string& pointer, const nlohmann::json& value, AxisMode mode) {
    const nlohmann::ordered_json::json_pointer p(pointer);
    if (mode == AxisMode::Set) {
        study[p] = nlohmann::ordered_json::parse(value.dump());
        return;
    }
    if (!study.contains(p)) throw std::logic_error("applyValue: " + pointer + " names nothing");
    nlohmann::ordered_json& base = study[p];
    if (base.is_number()) {
        if (!value.is_number()) throw std::logic_error("applyValue: a number meets " + value.dump());
        base = combine(base, value.get<double>(), mode);
        return;
    }
    for (std::size_t i = 0; i < base.size(); ++i) {
        const double v = value.is_array() ? value.at(i).get<double>() : value.get<double>();
        base[i] = combine(base[i], v, mode);
    }
}

}  // namespace protoplan::app::sweep
