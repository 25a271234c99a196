#include "protoplan/util/robot_kinematics.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace protoplan::sdk {
namespace {

Pose motion(const Joint& j, double q) {
    const Vec3 axis = j.axis.normalized();
    switch (j.type) {
        case JointType::Prismatic: return Pose{axis * q, Quat::Identity()};
        case JointType::Revolute:
        case JointType::Continuous: return Pose{Vec3::Zero(), Quat(Eigen::AngleAxisd(q, axis))};
        default: return Pose{};
    }
}

bool movable(const Joint& j) {
    return j.type == JointType::Revolute || j.type == JointType::Continuous || j.type == JointType::Prismatic;
}

}  // namespace

RobotKinematics::RobotKinematics(const SceneModel& model, int robot) : model_(model), robot_(robot) {
    const Robot& r = model.robots.at(std::size_t(robot));
    joints_ = r.joints;
    const std::size_t n = joints_.size();
    mimicSource_.assign(n, -1);
    rest_.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
        const Joint& j = model.joints[std::size_t(joints_[k])];
        if (j.mimic >= 0) {
            const auto it = std::find(joints_.begin(), joints_.end(), j.mimic);
            if (it != joints_.end()) mimicSource_[k] = int(it - joints_.begin());
        }
        if (movable(j) && mimicSource_[k] < 0) dofs_.push_back(int(k));
        const Pose parentStart = j.parent >= 0 ? model.bodies[std::size_t(j.parent)].initialPose : Pose{};
        rest_[k] = (parentStart * j.origin * motion(j, j.initialPosition)).inverse() * model.bodies[std::size_t(j.child)].initialPose;
    }
    // Parents first: a joint whose parent is a body of the robot comes after the joint that
    // moves that body.
    std::vector<char> placed(n, 0);
    std::vector<int> childOf(model.bodies.size(), -1);
    for (std::size_t k = 0; k < n; ++k) childOf[std::size_t(model.joints[std::size_t(joints_[k])].child)] = int(k);
    for (bool progress = true; progress && order_.size() < n;) {
        progress = false;
        for (std::size_t k = 0; k < n; ++k) {
            if (placed[k]) continue;
            const int parent = model.joints[std::size_t(joints_[k])].parent;
            const int via = parent >= 0 ? childOf[std::size_t(parent)] : -1;
            if (via >= 0 && !placed[std::size_t(via)]) continue;
            placed[k] = 1;
            order_.push_back(int(k));
            progress = true;
        }
    }
    if (order_.size() != n) throw std::invalid_argument("RobotKinematics: the joints of robot \"" + r.name + "\" form a cycle");
}

void RobotKinematics::applyMimics(std::vector<double>& q) const {
    // A mimic of a mimic follows the chain: sources first (at most n passes).
    for (std::size_t pass = 0; pass < joints_.size(); ++pass) {
        bool changed = false;
        for (std::size_t k = 0; k < joints_.size(); ++k) {
            const int s = mimicSource_[k];
            if (s < 0) continue;
            const Joint& j = joint(int(k));
            const double v = j.mimicMultiplier * q[std::size_t(s)] + j.mimicOffset;
            if (v != q[k]) q[k] = v, changed = true;
        }
        if (!changed) break;
    }
}

std::vector<double> RobotKinematics::expand(std::span<const double> values) const {
    if (values.size() != dofs_.size())
        throw std::invalid_argument("RobotKinematics::expand: " + std::to_string(values.size()) + " values for " +
                                    std::to_string(dofs_.size()) + " degrees of freedom");
    std::vector<double> q(joints_.size(), 0.0);
    for (std::size_t i = 0; i < dofs_.size(); ++i) q[std::size_t(dofs_[i])] = values[i];
    applyMimics(q);
    return q;
}

std::vector<double> RobotKinematics::reduce(std::span<const double> configuration) const {
    std::vector<double> out;
    out.reserve(dofs_.size());
    for (int k : dofs_) out.push_back(configuration[std::size_t(k)]);
    return out;
}

std::vector<double> RobotKinematics::initial() const {
    std::vector<double> q(joints_.size(), 0.0);
    for (std::size_t k = 0; k < joints_.size(); ++k)
        if (movable(joint(int(k)))) q[k] = joint(int(k)).initialPosition;
    applyMimics(q);
    return q;
}

void RobotKinematics::poses(std::span<const double> configuration, std::vector<Pose>& poses) const {
    if (configuration.size() != joints_.size())
        throw std::invalid_argument("RobotKinematics::poses: a configuration of " + std::to_string(configuration.size()) +
                                    " positions for " + std::to_string(joints_.size()) + " joints");
    if (poses.size() != model_.bodies.size()) throw std::invalid_argument("RobotKinematics::poses: one pose per body of the model");
    for (int k : order_) {
        const Joint& j = joint(k);
        double q = configuration[std::size_t(k)];
        if (const int s = mimicSource_[std::size_t(k)]; s >= 0) q = j.mimicMultiplier * configuration[std::size_t(s)] + j.mimicOffset;
        const Pose parent = j.parent >= 0 ? poses[std::size_t(j.parent)] : Pose{};
        poses[std::size_t(j.child)] = parent * j.origin * motion(j, movable(j) ? q : 0.0) * rest_[std::size_t(k)];
    }
}

std::vector<double> RobotKinematics::configuration(const RunState& state) const {
    const Robot& r = model_.robots[std::size_t(robot_)];
    const RobotState& rs = state.robots[std::size_t(robot_)];
    std::vector<double> q(joints_.size(), 0.0);
    if (r.properties.reducedCoordinates && rs.q.size() == joints_.size()) {
        for (std::size_t k = 0; k < joints_.size(); ++k)
            if (movable(joint(int(k)))) q[k] = joint(int(k)).initialPosition + rs.q[k];
        return q;
    }
    const std::vector<Pose> poses = state.poses();
    for (std::size_t k = 0; k < joints_.size(); ++k) q[k] = model_.jointPosition(joint(int(k)), poses);
    return q;
}

Pose RobotKinematics::referencePose(std::span<const double> configuration, std::vector<Pose>& p) const {
    poses(configuration, p);
    const Robot& r = model_.robots[std::size_t(robot_)];
    return r.reference(p[std::size_t(r.referenceBody)]);
}

std::string RobotKinematics::checkConfiguration(std::span<const double> q, double tolerance) const {
    if (q.size() != joints_.size())
        return std::to_string(q.size()) + " joint positions for the " + std::to_string(joints_.size()) + " joints of robot \"" +
               model_.robots[std::size_t(robot_)].name + "\"";
    std::ostringstream os;
    for (std::size_t k = 0; k < joints_.size(); ++k) {
        const Joint& j = joint(int(k));
        if (!movable(j)) continue;
        if (!std::isfinite(q[k])) {
            os << "joint \"" << j.name << "\" is at a non-finite position";
            return os.str();
        }
        if (const int s = mimicSource_[k]; s >= 0) {
            const double want = j.mimicMultiplier * q[std::size_t(s)] + j.mimicOffset;
            if (std::abs(q[k] - want) > tolerance) {
                os << "joint \"" << j.name << "\" mimics \"" << joint(s).name << "\" and must be at " << want << ", not " << q[k];
                return os.str();
            }
        }
        if (j.limited && j.type != JointType::Continuous && (q[k] < j.lower - tolerance || q[k] > j.upper + tolerance)) {
            os << "joint \"" << j.name << "\" at " << q[k] << (j.type == JointType::Prismatic ? " m" : " rad") << " is outside its limits ["
               << j.lower << ", " << j.upper << "]";
            return os.str();
        }
    }
    return {};
}

}  // namespace protoplan::sdk
