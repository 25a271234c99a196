#include "protoplan/util/pose_params.h"

#include <cmath>

namespace protoplan::sdk {

std::vector<ParamSpec> poseSpecs() {
    return {param("position", ParamType::Vec3, "origin of the mesh frame, m").withDefault({0, 0, 0}),
            param("rpy", ParamType::Vec3, "roll, pitch, yaw in radians (URDF convention)").optional(),
            param("rpy_deg", ParamType::Vec3, "roll, pitch, yaw in degrees").optional(),
            param("quaternion_wxyz", ParamType::Vec4, "unit quaternion w, x, y, z").optional()};
}

Quat quatFromRpy(const Vec3& rpy) {
    return (Eigen::AngleAxisd(rpy.z(), Vec3::UnitZ()) *
            Eigen::AngleAxisd(rpy.y(), Vec3::UnitY()) *
            Eigen::AngleAxisd(rpy.x(), Vec3::UnitX()))
        .normalized();
}

std::optional<Quat> orientationFrom(const ParamValues& v, const std::string& pointer,
                                         Diagnostics& diag) {
    const int given = int(v.has("rpy")) + int(v.has("rpy_deg")) + int(v.has("quaternion_wxyz"));
    if (given > 1) {
        diag.error(pointer, "give at most one orientation: rpy, rpy_deg or quaternion_wxyz");
        return std::nullopt;
    }
    if (v.has("rpy")) return quatFromRpy(v.getVec3("rpy"));
    if (v.has("rpy_deg")) return quatFromRpy(v.getVec3("rpy_deg") * (M_PI / 180.0));
    if (v.has("quaternion_wxyz")) {
        const auto& q = v.get("quaternion_wxyz");
        if (!q.is_array() || q.size() != 4) return std::nullopt;  // type error already reported
        Quat out(q[0].get<double>(), q[1].get<double>(), q[2].get<double>(), q[3].get<double>());
        const double n = out.norm();
        if (!(n > 1e-9) || !std::isfinite(n)) {
            diag.error(childPointer(pointer, "quaternion_wxyz"),
                       "quaternion must have a non-zero norm (it is normalised), got " + q.dump());
            return std::nullopt;
        }
        if (std::abs(n - 1) > 1e-3)
            diag.warning(childPointer(pointer, "quaternion_wxyz"),
                         "quaternion norm is " + std::to_string(n) + "; it was normalised");
        return out.normalized();
    }
    return std::nullopt;
}

Pose parsePose(const nlohmann::json& j, const std::string& pointer, const std::string& owner,
                    const std::vector<ParamSpec>& extra, Diagnostics& diag,
                    ParamValues* values) {
    std::vector<ParamSpec> specs = poseSpecs();
    specs.insert(specs.end(), extra.begin(), extra.end());
    const int before = diag.errorCount();
    ParamValues v = resolveParams(specs, j, pointer, {}, nullptr, owner, diag);
    Pose pose;
    if (diag.errorCount() == before) {
        pose.position = v.getVec3("position");
        if (auto q = orientationFrom(v, pointer, diag)) pose.orientation = *q;
    }
    if (values) *values = std::move(v);
    return pose;
}

}  // namespace protoplan::sdk
