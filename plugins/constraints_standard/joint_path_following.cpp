#include "joint_path_following.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace protoplan::plugins::constraints_standard {
namespace {

bool movable(const sdk::Joint& j) {
    return j.type == sdk::JointType::Revolute || j.type == sdk::JointType::Continuous || j.type == sdk::JointType::Prismatic;
}

Eigen::Matrix3d skew(const sdk::Vec3& v) {
    Eigen::Matrix3d m;
    m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
    return m;
}

}  // namespace

JointPathFollowing::JointPathFollowing(const sdk::SceneModel& model, double priority, const JointPathFollowingOptions& o)
    : sdk::SoftConstraint(priority), model_(model), o_(o), kin_(model, o.robot) {
    const sdk::Robot& robot = model.robots[std::size_t(o.robot)];
    const auto& dofs = kin_.dofs();
    vmax_.setConstant(Eigen::Index(dofs.size()), std::numeric_limits<double>::infinity());
    for (std::size_t i = 0; i < dofs.size(); ++i) {
        dofJoint_.push_back(robot.joints[std::size_t(dofs[i])]);
        const sdk::Joint& j = model.joints[std::size_t(dofJoint_.back())];
        if (o.velocityLimits && j.maxVelocity > 0) vmax_[Eigen::Index(i)] = j.maxVelocity;
    }
    // Which dof each joint entry moves, and by how much (a mimic: its ratio, chained).
    const std::size_t n = robot.joints.size();
    dofOf_.assign(n, -1);
    factor_.assign(n, 0.0);
    for (std::size_t i = 0; i < dofs.size(); ++i) dofOf_[std::size_t(dofs[i])] = int(i), factor_[std::size_t(dofs[i])] = 1;
    for (std::size_t pass = 0; pass < n; ++pass)
        for (std::size_t k = 0; k < n; ++k) {
            const sdk::Joint& j = model.joints[std::size_t(robot.joints[k])];
            if (j.mimic < 0 || !movable(j)) continue;
            const auto src = std::find(robot.joints.begin(), robot.joints.end(), j.mimic) - robot.joints.begin();
            if (std::size_t(src) < n && dofOf_[std::size_t(src)] >= 0)
                dofOf_[k] = dofOf_[std::size_t(src)], factor_[k] = j.mimicMultiplier * factor_[std::size_t(src)];
        }
    // Each body's joints down from the base.
    std::vector<int> entryOfChild(model.bodies.size(), -1);
    for (std::size_t k = 0; k < n; ++k) entryOfChild[std::size_t(model.joints[std::size_t(robot.joints[k])].child)] = int(k);
    for (int b : robot.bodies) {
        std::vector<int> chain;
        for (int at = b, hops = 0; at >= 0 && entryOfChild[std::size_t(at)] >= 0 && hops <= int(n); ++hops) {
            const int k = entryOfChild[std::size_t(at)];
            chain.push_back(k);
            at = model.joints[std::size_t(robot.joints[std::size_t(k)])].parent;
        }
        chain_.push_back(std::move(chain));
    }
}

std::string JointPathFollowing::describe() const {
    std::ostringstream os;
    os << "joint_path_following(" << model_.robots[std::size_t(o_.robot)].name << ", " << kin_.dofs().size() << " joints)";
    return os.str();
}

Eigen::MatrixXd JointPathFollowing::massMatrix(const std::vector<sdk::Pose>& poses) const {
    const sdk::Robot& robot = model_.robots[std::size_t(o_.robot)];
    const Eigen::Index nd = Eigen::Index(kin_.dofs().size());
    // Motion subspaces at the world origin ([w; v_0]) of every joint entry.
    std::vector<Eigen::Matrix<double, 6, 1>> S(robot.joints.size(), Eigen::Matrix<double, 6, 1>::Zero());
    for (std::size_t k = 0; k < robot.joints.size(); ++k) {
        const sdk::Joint& j = model_.joints[std::size_t(robot.joints[k])];
        if (!movable(j)) continue;
        const sdk::Pose frame = (j.parent >= 0 ? poses[std::size_t(j.parent)] : sdk::Pose{}) * j.origin;
        const sdk::Vec3 a = (frame.orientation * j.axis).normalized();
        if (j.type == sdk::JointType::Prismatic) S[k] << sdk::Vec3::Zero(), a;
        else S[k] << a, frame.position.cross(a);
    }
    Eigen::MatrixXd M = Eigen::MatrixXd::Zero(nd, nd);
    Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, nd);
    for (std::size_t i = 0; i < robot.bodies.size(); ++i) {
        const int b = robot.bodies[i];
        const sdk::Body& body = model_.bodies[std::size_t(b)];
        J.setZero();
        for (int k : chain_[i])
            if (dofOf_[std::size_t(k)] >= 0) J.col(dofOf_[std::size_t(k)]) += factor_[std::size_t(k)] * S[std::size_t(k)];
        const sdk::Mat3 R = poses[std::size_t(b)].orientation.toRotationMatrix();
        const sdk::Vec3 c = poses[std::size_t(b)].transformPoint(body.centerOfMass);
        const Eigen::Matrix3d cx = skew(c);
        Eigen::Matrix<double, 6, 6> I;
        I.topLeftCorner<3, 3>() = R * body.inertia * R.transpose() - body.mass * cx * cx;
        I.topRightCorner<3, 3>() = body.mass * cx;
        I.bottomLeftCorner<3, 3>() = -body.mass * cx;
        I.bottomRightCorner<3, 3>() = body.mass * Eigen::Matrix3d::Identity();
        M.noalias() += J.transpose() * I * J;
    }
    return M;
}

Eigen::VectorXd JointPathFollowing::accelerations(const std::vector<Eigen::VectorXd>& path, int milestone, const Eigen::VectorXd& q,
                                                  const Eigen::VectorXd& qd) const {
    const Eigen::Index nd = q.size();
    if (path.empty()) return -o_.damping * qd;  // nothing to follow: hold still
    // The nearest point of the segments about the milestone pursued (the segment into it, the one
    // before and the one after), its tangent and the path left from there.
    Eigen::VectorXd p = path.back(), t = Eigen::VectorXd::Zero(nd);
    double left = 0;
    if (path.size() > 1) {
        const int last = int(path.size()) - 1;
        const int m = std::clamp(milestone, 0, last);
        const int from = std::max(0, m - 2), to = std::min(last - 1, m);
        double best = std::numeric_limits<double>::infinity();
        int seg = to;
        double u = 1;
        for (int s = from; s <= to; ++s) {
            const Eigen::VectorXd d = path[std::size_t(s) + 1] - path[std::size_t(s)];
            const double len2 = d.squaredNorm();
            const double us = len2 > 0 ? std::clamp((q - path[std::size_t(s)]).dot(d) / len2, 0.0, 1.0) : 1.0;
            const double dist = (path[std::size_t(s)] + us * d - q).squaredNorm();
            if (dist < best - 1e-18) best = dist, seg = s, u = us;
        }
        // Past the milestone's segment's end, the next one takes over (the tracker advances then).
        if (u >= 1 && seg < last - 1) ++seg, u = 0;
        const Eigen::VectorXd d = path[std::size_t(seg) + 1] - path[std::size_t(seg)];
        p = path[std::size_t(seg)] + u * d;
        if (d.norm() > 0) t = d / d.norm();
        left = (1 - u) * d.norm();
        for (int s = seg + 1; s < last; ++s) left += (path[std::size_t(s) + 1] - path[std::size_t(s)]).norm();
    }
    const Eigen::VectorXd e = p - q;
    // Path speed: the fastest joint at `speed`, none above its cap, slowing to stop at the end.
    double v = 0;
    const double tmax = t.cwiseAbs().maxCoeff();
    if (tmax > 0 && left > 0) {
        v = o_.speed / tmax;
        for (Eigen::Index i = 0; i < nd; ++i)
            if (std::abs(t[i]) > 0) v = std::min(v, vmax_[i] / std::abs(t[i]));
        v = std::min(v, std::sqrt(o_.maxAcceleration / tmax * left));  // a/2 along the path, to stop in `left`
        v *= std::clamp(1 - e.cwiseAbs().maxCoeff() / o_.threshold, 0.0, 1.0);
    }
    Eigen::VectorXd a = o_.stiffness * e + o_.damping * (v * t - qd);
    const double amax = a.cwiseAbs().maxCoeff();
    if (amax > o_.maxAcceleration) a *= o_.maxAcceleration / amax;  // the direction kept
    return a;
}

void JointPathFollowing::computeForces(const sdk::ForceContext& ctx, std::span<sdk::Wrench> wrenches) {
    const sdk::Robot& robot = model_.robots[std::size_t(o_.robot)];
    const sdk::RobotState& rs = ctx.state.robots[std::size_t(o_.robot)];
    const auto& dofs = kin_.dofs();
    const Eigen::Index nd = Eigen::Index(dofs.size());
    if (nd == 0) return;
    ctx.state.copyPoses(poses_);
    const std::vector<double> conf = kin_.configuration(ctx.state);
    Eigen::VectorXd q(nd), qd(nd);
    const bool reduced = robot.properties.reducedCoordinates && rs.qd.size() == robot.joints.size();
    for (Eigen::Index i = 0; i < nd; ++i) {
        const std::size_t k = std::size_t(dofs[std::size_t(i)]);
        q[i] = conf[k];
        if (reduced) {
            qd[i] = rs.qd[k];
            continue;
        }
        // Rates from the bodies' motion: about (along) the axis, child relative to parent.
        const sdk::Joint& j = model_.joints[std::size_t(robot.joints[k])];
        const sdk::Pose frame = (j.parent >= 0 ? poses_[std::size_t(j.parent)] : sdk::Pose{}) * j.origin;
        const sdk::Vec3 a = (frame.orientation * j.axis).normalized();
        const sdk::BodyState& c = ctx.state.bodies[std::size_t(j.child)];
        const sdk::Vec3 zero = sdk::Vec3::Zero();
        const sdk::Vec3& wp = j.parent >= 0 ? ctx.state.bodies[std::size_t(j.parent)].angularVelocity : zero;
        if (j.type == sdk::JointType::Prismatic) {
            auto at = [&](int body) -> sdk::Vec3 {
                if (body < 0) return zero;
                const auto& s = ctx.state.bodies[std::size_t(body)];
                const sdk::Vec3 com = poses_[std::size_t(body)].transformPoint(model_.bodies[std::size_t(body)].centerOfMass);
                return s.linearVelocity + s.angularVelocity.cross(frame.position - com);
            };
            qd[i] = a.dot(at(j.child) - at(j.parent));
        } else {
            qd[i] = a.dot(c.angularVelocity - wp);
        }
    }
    // The path in degrees of freedom: the guide's configurations, else the joint goal (joints the
    // goal leaves out stay where they are).
    path_.clear();
    if (rs.guide.configurations.size() == rs.guide.milestones.size() && !rs.guide.configurations.empty()) {
        for (const auto& c : rs.guide.configurations) {
            Eigen::VectorXd v(nd);
            for (Eigen::Index i = 0; i < nd; ++i) v[i] = c[std::size_t(dofs[std::size_t(i)])];
            path_.push_back(std::move(v));
        }
    } else if (!robot.goal.configuration.empty()) {
        // No joint-space path: the straight way from where the joints are to the goal, so the
        // speed, the velocity limits and the stop at the end hold as on a planned path.
        Eigen::VectorXd v = q;
        for (const auto& [joint, x] : robot.goal.configuration)
            for (Eigen::Index i = 0; i < nd; ++i)
                if (dofJoint_[std::size_t(i)] == joint) v[i] = x;
        path_.push_back(q);
        path_.push_back(std::move(v));
    }
    // Continuous joints turn the short way to their target.
    for (auto& c : path_)
        for (Eigen::Index i = 0; i < nd; ++i)
            if (model_.joints[std::size_t(dofJoint_[std::size_t(i)])].type == sdk::JointType::Continuous)
                c[i] = q[i] + std::remainder(c[i] - q[i], 2 * M_PI);
    const Eigen::VectorXd acc = accelerations(path_, rs.milestone, q, qd);
    Eigen::VectorXd tau(nd);
    if (robot.properties.reducedCoordinates) {
        tau = massMatrix(poses_) * acc;
    } else {
        // A point-constraint arm: each joint's child inertia about its axis (joint_attraction's).
        for (Eigen::Index i = 0; i < nd; ++i) {
            const sdk::Joint& j = model_.joints[std::size_t(dofJoint_[std::size_t(i)])];
            const sdk::Body& cb = model_.bodies[std::size_t(j.child)];
            const sdk::Pose frame = (j.parent >= 0 ? poses_[std::size_t(j.parent)] : sdk::Pose{}) * j.origin;
            const sdk::Vec3 a = (frame.orientation * j.axis).normalized();
            if (j.type == sdk::JointType::Prismatic) {
                tau[i] = cb.mass * acc[i];
                continue;
            }
            const sdk::Mat3 r = poses_[std::size_t(j.child)].orientation.toRotationMatrix();
            const sdk::Vec3 d = poses_[std::size_t(j.child)].transformPoint(cb.centerOfMass) - frame.position;
            tau[i] = (a.dot(r * cb.inertia * r.transpose() * a) + cb.mass * (d - a * a.dot(d)).squaredNorm()) * acc[i];
        }
    }
    for (Eigen::Index i = 0; i < nd; ++i) {
        const sdk::Joint& j = model_.joints[std::size_t(dofJoint_[std::size_t(i)])];
        const sdk::Pose frame = (j.parent >= 0 ? poses_[std::size_t(j.parent)] : sdk::Pose{}) * j.origin;
        const sdk::Vec3 a = (frame.orientation * j.axis).normalized();
        if (j.type == sdk::JointType::Prismatic) {
            // A force pair along the axis through the joint frame's origin: no moment on the rest.
            const sdk::Vec3 f = tau[i] * a;
            auto push = [&](int body, const sdk::Vec3& force) {
                if (body < 0) return;
                const sdk::Vec3 com = poses_[std::size_t(body)].transformPoint(model_.bodies[std::size_t(body)].centerOfMass);
                wrenches[std::size_t(body)].force += force;
                wrenches[std::size_t(body)].torque += (frame.position - com).cross(force);
            };
            push(j.child, f);
            push(j.parent, -f);
        } else {
            wrenches[std::size_t(j.child)].torque += tau[i] * a;
            if (j.parent >= 0) wrenches[std::size_t(j.parent)].torque -= tau[i] * a;
        }
    }
}

sdk::ProviderInfo JointPathFollowingProvider::info() const {
    sdk::ProviderInfo i;
    i.name = "joint_path_following";
    i.version = PROTOPLAN_PLUGIN_VERSION;
    i.summary = "soft: an arm tracks its joint-space guiding path (sampler \"ompl\"), else its joint goal: "
                "tau = M sat(k e + d (v t - q'))";
    using sdk::ParamType;
    i.parameters = {
        sdk::param("robot", ParamType::RobotName, "the arm (or chain) whose joints follow the path"),
        sdk::param("priority", ParamType::Double, "scales the torques").withDefault(1.0).range(0, 1),
        sdk::param("speed", ParamType::Double, "speed of the fastest joint along the path").withDefault(1.0).above(0).inUnit("rad/s"),
        sdk::param("stiffness", ParamType::Double, "k: acceleration per radian off the path").withDefault(400.0).range(0, 1e8).inUnit("1/s^2"),
        sdk::param("damping", ParamType::Double, "d: per rad/s of rate error").withDefault(40.0).range(0, 1e6).inUnit("1/s"),
        sdk::param("max_acceleration", ParamType::Double, "a_max, of the fastest joint").withDefault(20.0).above(0).inUnit("rad/s^2"),
        sdk::param("threshold", ParamType::Double, "r: farther than this off the path (largest joint error) it is pulled back "
                                                   "before it goes on").withDefault(0.05).above(0).inUnit("rad"),
        sdk::param("velocity_limits", ParamType::Bool, "no joint faster than its URDF <limit velocity>").withDefault(true)};
    i.capabilities = {"soft"};
    return i;
}

std::unique_ptr<sdk::Constraint> JointPathFollowingProvider::create(const sdk::SceneModel& model, const sdk::ParamValues& params,
                                                                    sdk::Diagnostics& diag) const {
    JointPathFollowingOptions o;
    o.robot = model.findRobot(params.getString("robot"));
    if (sdk::RobotKinematics(model, o.robot).dofs().empty()) {
        diag.error("/robot", "joint_path_following: robot \"" + model.robots[std::size_t(o.robot)].name +
                                 "\" has no movable joints to follow a path with");
        return nullptr;
    }
    o.speed = params.getDouble("speed");
    o.stiffness = params.getDouble("stiffness");
    o.damping = params.getDouble("damping");
    o.maxAcceleration = params.getDouble("max_acceleration");
    o.threshold = params.getDouble("threshold");
    o.velocityLimits = params.getBool("velocity_limits");
    return std::make_unique<JointPathFollowing>(model, params.getDouble("priority"), o);
}

}  // namespace protoplan::plugins::constraints_standard
