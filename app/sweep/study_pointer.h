#pragma once

// JSON pointers into a study for sweeps and margins: whether a pointer names a value (or a new
// key of an existing object); the message says where it stops naming anything. Whether a value
// is valid there is the study validator's to say (a key may take a boolean or an object).

#include <nlohmann/json.hpp>

#include <string>

namespace protoplan::app::sweep {

/// Where a pointer lands in a study.
struct PointerTarget {
    std::string problem;                    ///< empty when the pointer is usable
    const nlohmann::ordered_json* base = nullptr;  ///< the value there; null for a new key of an object
};

/// Resolves `pointer` in `study`: an existing value, or a key the object above does not have
/// yet (the study's validator then checks that the key is valid there). Otherwise `problem`
/// says where the pointer stops naming anything ("/scene/robots has 1 entry (0)", "/seed is
/// a number, not an object or array").
PointerTarget resolvePointer(const nlohmann::ordered_json& study, const std::string& pointer);

/// The JSON type name of a value in messages ("a number", "an integer", "a string", ...).
std::string kindOf(const nlohmann::json& v);
std::string kindOf(const nlohmann::ordered_json& v);

}  // namespace protoplan::app::sweep
