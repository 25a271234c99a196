#include "verify/verifier.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace protoplan::app {
namespace {

std::string describePairs(const sdk::SceneModel& model, const std::vector<sdk::BodyPair>& pairs) {
    std::string out;
    for (const auto& [a, b] : pairs)
        out += (out.empty() ? "" : ", ") + ("\"" + model.bodies[a].name + "\" with \"" + model.bodies[b].name + "\"");
    return out;
}

// Bound on vertex motion under interpolate(): translation of the origin plus rotation angle
// times the farthest vertex from the origin.
double vertexMotion(const sdk::Body& body, const sdk::Pose& a, const sdk::Pose& b) {
    double reach = 0;
    for (const auto& v : body.mesh->vertices) reach = std::max(reach, v.norm());
    return (b.position - a.position).norm() + sdk::angleBetween(a.orientation, b.orientation) * reach;
}

// A chain robot's links between two recorded states, moved through the joint positions
// interpolated linearly (the way the chain moves) rather than each link's pose on its own (a
// link gliding round a curved surface would cut the chord into it).
struct ChainInterpolation {
    struct Link {
        int body, joint, column;  // body, its joint in SceneModel::joints, the joint's column in the trajectory
        sdk::Pose rest;           // the body's mesh frame in its joint frame, as at the start
    };
    std::vector<std::vector<Link>> chains;

    ChainInterpolation(const sdk::SceneModel& model, const Trajectory& t) {
        for (const auto& r : model.robots) {
            if (r.type != "chain" || r.joints.size() != r.bodies.size()) continue;
            std::vector<Link> links;
            for (std::size_t i = 0; i < r.bodies.size(); ++i) {
                const auto& name = model.joints[r.joints[i]].name;
                const auto it = std::find(t.joints.begin(), t.joints.end(), name);
                if (it == t.joints.end()) break;
                const sdk::Joint& j = model.joints[r.joints[i]];
                const sdk::Pose parentStart = j.parent >= 0 ? model.bodies[j.parent].initialPose : sdk::Pose{};
                links.push_back({r.bodies[i], r.joints[i], int(it - t.joints.begin()),
                                 (parentStart * j.origin).inverse() * model.bodies[j.child].initialPose});
            }
            if (links.size() == r.bodies.size()) chains.push_back(std::move(links));
        }
    }
    // poses[] of the chains' links at fraction u from a to b (other bodies untouched).
    void apply(const sdk::SceneModel& model, const TrajectoryState& a, const TrajectoryState& b, double u,
               std::vector<sdk::Pose>& poses) const {
        for (const auto& links : chains) {
            sdk::Pose parent;
            for (std::size_t i = 0; i < links.size(); ++i) {
                const sdk::Joint& j = model.joints[links[i].joint];
                double d = b.joints[links[i].column] - a.joints[links[i].column];
                if (j.type == sdk::JointType::Continuous) d = std::remainder(d, 2 * M_PI);
                const double q = a.joints[links[i].column] + u * d - j.initialPosition;
                const sdk::Pose base = j.parent >= 0 ? parent : sdk::Pose{};
                const sdk::Vec3 axis = j.axis.normalized();
                const sdk::Pose motion = j.type == sdk::JointType::Prismatic
                                             ? sdk::Pose{axis * q, sdk::Quat::Identity()}
                                             : sdk::Pose{sdk::Vec3::Zero(), sdk::Quat(Eigen::AngleAxisd(q, axis))};
                poses[links[i].body] = base * j.origin * motion * links[i].rest;
                parent = poses[links[i].body];
            }
        }
    }
};

}  // namespace

VerifyReport verifyTrajectory(const sdk::SceneModel& model, const Trajectory& t,
                              sdk::CollisionWorld& world, const VerifyOptions& options) {
    VerifyReport rep;
    if (t.bodies.size() != model.bodies.size()) {
        rep.errors.push_back("the trajectory has " + std::to_string(t.bodies.size()) + " bodies, the study " +
                             std::to_string(model.bodies.size()));
        return rep;
    }
    for (std::size_t i = 0; i < t.bodies.size(); ++i)
        if (t.bodies[i] != model.bodies[i].name)
            rep.errors.push_back("body " + std::to_string(i) + " is \"" + t.bodies[i] + "\" in the trajectory but \"" +
                                 model.bodies[i].name + "\" in the study");
    if (!rep.errors.empty()) return rep;

    double feature = std::numeric_limits<double>::infinity();
    for (const auto& [a, b] : model.collisionPairs)
        feature = std::min({feature, model.bodies[a].featureSize, model.bodies[b].featureSize});
    rep.resolution = options.resolution > 0 ? options.resolution
                     : std::isfinite(feature) ? options.fraction * feature : 1e-3;
    sdk::CollisionRequest req;
    req.computeContacts = false;
    sdk::CollisionResult res;
    std::vector<sdk::Pose> poses(model.bodies.size());
    for (const auto& j : model.joints) rep.jointsChecked += j.type == sdk::JointType::Revolute && j.limited;
    // Allowed initial contacts are exempt until the first recorded state where they are apart.
    std::vector<sdk::BodyPair> suspended = model.initialContactPairs;
    auto isSuspended = [&](const sdk::BodyPair& p) { return std::find(suspended.begin(), suspended.end(), p) != suspended.end(); };
    std::vector<sdk::BodyPair> bad;
    const ChainInterpolation chains(model, t);
    auto check = [&](const std::vector<sdk::Pose>& p, const std::string& where) {
        ++rep.samples;
        world.update(p);
        world.collide(req, res);
        bad.clear();
        for (const auto& pr : res.collidingPairs)
            if (!isSuspended(pr)) bad.push_back(pr);
        if (!bad.empty()) rep.violations.push_back(where + ": " + describePairs(model, bad) + " collide");
        return !bad.empty();
    };
    auto release = [&] {
        std::erase_if(suspended, [&](const sdk::BodyPair& p) {
            return std::find(res.collidingPairs.begin(), res.collidingPairs.end(), p) == res.collidingPairs.end();
        });
    };
    for (std::size_t k = 0; k < t.states.size(); ++k) {
        const auto& s = t.states[k];
        if (k > 0) {
            // The motion from the previous state, with the allowances that held there.
            const auto& prev = t.states[k - 1];
            ++rep.motions;
            double motion = 0;
            for (std::size_t i = 0; i < model.bodies.size(); ++i)
                motion = std::max(motion, vertexMotion(model.bodies[i], prev.poses[i], s.poses[i]));
            const int n = std::max(1, int(std::ceil(motion / rep.resolution)));
            for (int j = 1; j < n; ++j) {
                const double u = double(j) / n;
                for (std::size_t i = 0; i < poses.size(); ++i) poses[i] = sdk::interpolate(prev.poses[i], s.poses[i], u);
                chains.apply(model, prev, s, u, poses);
                std::ostringstream w;
                w << "between steps " << prev.step << " and " << s.step << " (fraction " << u << ")";
                if (check(poses, w.str())) break;  // one report per motion
            }
        }
        std::ostringstream where;
        where << "step " << s.step << " (t = " << s.time << " s)";
        ++rep.states;
        check(s.poses, where.str());
        release();
        for (const auto& j : model.joints) {
            if (j.type != sdk::JointType::Revolute || !j.limited) continue;
            const double q = model.jointAngle(j, s.poses);
            const double excess = std::max(q - j.upper, j.lower - q);
            rep.worstJointExcess = std::max(rep.worstJointExcess, std::max(0.0, excess));
            if (excess > options.jointTolerance) {
                std::ostringstream v;
                v << where.str() << ": joint \"" << j.name << "\" at " << q << " rad, outside [" << j.lower << ", "
                  << j.upper << "] by " << excess << " rad";
                rep.violations.push_back(v.str());
            }
        }
    }
    return rep;
}

}  // namespace protoplan::app
