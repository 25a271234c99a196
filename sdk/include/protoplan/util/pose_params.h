#pragma once

/// @file
/// Poses in JSON (study files, procedural shapes): {"position": [x, y, z], and at most one of
/// "rpy": [r, p, y] (rad), "rpy_deg": [...] (degrees) or "quaternion_wxyz": [w, x, y, z]}.
/// Roll-pitch-yaw follows URDF: R = Rz(yaw) Ry(pitch) Rx(roll). Problems are diagnostics.

#include "protoplan/diagnostics.h"
#include "protoplan/geometry.h"
#include "protoplan/params.h"

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

namespace protoplan::sdk {

/// The keys a pose object may hold.
std::vector<ParamSpec> poseSpecs();

/// Reads the orientation keys of an already-validated object; nothing if none is present.
std::optional<Quat> orientationFrom(const ParamValues& v, const std::string& pointer,
                                         Diagnostics& diag);

/// Validates `j` (at `pointer`) as a pose object, with `extra` keys allowed beside the pose
/// keys; returns the pose (and the values of all keys through `values`).
Pose parsePose(const nlohmann::json& j, const std::string& pointer, const std::string& owner,
                    const std::vector<ParamSpec>& extra, Diagnostics& diag,
                    ParamValues* values = nullptr);

Quat quatFromRpy(const Vec3& rpy);

}  // namespace protoplan::sdk
