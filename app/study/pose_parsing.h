#pragma once

// Poses in study files: {"position": [x, y, z], and at most one of "rpy": [r, p, y] (rad),
// "rpy_deg": [...] (degrees) or "quaternion_wxyz": [w, x, y, z]}. Roll-pitch-yaw follows URDF:
// R = Rz(yaw) Ry(pitch) Rx(roll).

#include "protoplan/diagnostics.h"
#include "protoplan/geometry.h"
#include "protoplan/params.h"

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

namespace protoplan::app {

/// The keys a pose object may hold.
std::vector<sdk::ParamSpec> poseSpecs();

/// Reads the orientation keys of an already-validated object; nothing if none is present.
std::optional<sdk::Quat> orientationFrom(const sdk::ParamValues& v, const std::string& pointer,
                                         sdk::Diagnostics& diag);

/// Validates `j` (at `pointer`) as a pose object, with `extra` keys allowed beside the pose
/// keys; returns the pose (and the values of all keys through `values`).
sdk::Pose parsePose(const nlohmann::json& j, const std::string& pointer, const std::string& owner,
                    const std::vector<sdk::ParamSpec>& extra, sdk::Diagnostics& diag,
                    sdk::ParamValues* values = nullptr);

sdk::Quat quatFromRpy(const sdk::Vec3& rpy);

}  // namespace protoplan::app
