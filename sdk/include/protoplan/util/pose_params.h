#pragma once

/// @file
/// Poses in JSON (study files, procedural shapes): {"position": [x, y, z], and at most one of
/// "rpy": [r, p, y] (rad), "rpy_deg": [...] (degrees) or "quaternion_wxyz": [w, x, y, z]}.
/// Roll-pitch-yaw follows URDF: R = Rz(yaw) Ry(pitch) Rx(roll). Problems are diagnostics.
/// Used by the host (obstacle poses, scene joints) and by plugins that read poses (robot
/// builders, procedural shapes); pure functions, thread-safe.

#include "protoplan/diagnostics.h"
#include "protoplan/geometry.h"
#include "protoplan/params.h"

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

namespace protoplan::sdk {

/// The keys a pose object may hold: "position" (Vec3, default [0, 0, 0]), "rpy", "rpy_deg"
/// (Vec3) and "quaternion_wxyz" (Vec4), each optional.
std::vector<ParamSpec> poseSpecs();

/// Reads the orientation keys of an already-validated object; nothing if none is present.
/// More than one of them is an error at `pointer`; a quaternion of (near) zero norm an error
/// at `<pointer>/quaternion_wxyz`; one whose norm is off 1 by more than 1e-3 a warning there
/// (it is normalised either way). Nothing on an error.
std::optional<Quat> orientationFrom(const ParamValues& v, const std::string& pointer,
                                         Diagnostics& diag);

/// Validates `j` (at `pointer`) as a pose object, with `extra` keys allowed beside the pose
/// keys; returns the pose (and the values of all keys through `values`). Messages name
/// `owner`. On an error the pose is the identity (or has the identity orientation) and the
/// error is in `diag`: compare diag.errorCount() before and after.
Pose parsePose(const nlohmann::json& j, const std::string& pointer, const std::string& owner,
                    const std::vector<ParamSpec>& extra, Diagnostics& diag,
                    ParamValues* values = nullptr);

/// The rotation Rz(rpy.z) Ry(rpy.y) Rx(rpy.x) (roll, pitch, yaw in rad; URDF's convention).
Quat quatFromRpy(const Vec3& rpy);

}  // namespace protoplan::sdk
