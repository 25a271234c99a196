#include "study/pose_parsing.h"

#include <cmath>

namespace protoplan::app {

std::vector<sdk::ParamSpec> poseSpecs() {
    using sdk::ParamType;
    return {sdk::param("position", ParamType::Vec3, "origin of the mesh frame, m").withDefault({0, 0, 0}),
            sdk::param("rpy", ParamType::Vec3, "roll, pitch, yaw in radians (URDF convention)").optional(),
            sdk::param("rpy_deg", ParamType::Vec3, "roll, pitch, yaw in degrees").optional(),
            sdk::param("quaternion_wxyz", ParamType::Vec4, "unit quaternion w, x, y, z").optional()};
}

sdk::Quat quatFromRpy(const sdk::Vec3& rpy) {
    return (Eigen::AngleAxisd(rpy.z(), sdk::Vec3::UnitZ()) *
            Eigen::AngleAxisd(rpy.y(), sdk::Vec3::UnitY()) *
            Eigen::AngleAxisd(rpy.x(), sdk::Vec3::UnitX()))
        .normalized();
}

std::optional<sdk::Quat> orientationFrom(const sdk::ParamValues& v, const std::string& pointer,
                                         sdk::Diagnostics& diag) {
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
        sdk::Quat out(q[0].get<double>(), q[1].get<double>(), q[2].get<double>(), q[3].get<double>());
        const double n = out.norm();
        if (!(n > 1e-9) || !std::isfinite(n)) {
            diag.error(sdk::childPointer(pointer, "quaternion_wxyz"),
                       "quaternion must have a non-zero norm (it is normalised), got " + q.dump());
            return std::nullopt;
        }
        if (std::abs(n - 1) > 1e-3)
            diag.warning(sdk::childPointer(pointer, "quaternion_wxyz"),
                         "quaternion norm is " + std::to_string(n) + "; it was normalised");
        return out.normalized();
    }
    return std::nullopt;
}

sdk::Pose parsePose(const nlohmann::json& j, const std::string& pointer, const std::string& owner,
                    const std::vector<sdk::ParamSpec>& extra, sdk::Diagnostics& diag,
                    sdk::ParamValues* values) {
    std::vector<sdk::ParamSpec> specs = poseSpecs();
    specs.insert(specs.end(), extra.begin(), extra.end());
    const int before = diag.errorCount();
    sdk::ParamValues v = sdk::resolveParams(specs, j, pointer, {}, nullptr, owner, diag);
    sdk::Pose pose;
    if (diag.errorCount() == before) {
        pose.position = v.getVec3("position");
        if (auto q = orientationFrom(v, pointer, diag)) pose.orientation = *q;
    }
    if (values) *values = std::move(v);
    return pose;
}

}  // namespace protoplan::app
