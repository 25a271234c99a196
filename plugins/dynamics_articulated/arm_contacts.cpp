// URDF arms in reduced coordinates (robot type "arm"): the chain model of an arm's joint tree,
// its contacts from the collision world's distance queries on the links' meshes, and its mimic
// joints as equality constraints. The rest of the step is the chains' (chain_dynamics.cpp).

#include "chain_dynamics.h"

#include "protoplan/diagnostics.h"

#include <algorithm>
#include <cmath>
#include <set>

namespace protoplan::plugins::dynamics_articulated {
namespace {

// Speculative contacts are taken within this distance of a link (contact_margin 0): at 1 m/s
// and h = 4 ms a link point moves 4 mm a step, so 2 cm leaves several steps to slow down.
constexpr double kArmMargin = 0.02;  // m
// The least clearance an arm's contacts keep (contact_skin, when larger, replaces it): a link
// stopped this short of a surface stays separated, where the distance queries' nearest points
// and normals are exact; once meshes overlap, the backend's contact points and depths are far
// less reliable (FCL's mesh-mesh contacts). A turning link's contact point moves on an arc, so
// one step's first-order stop can overshoot by (w h)^2 r / 2, well under this at arm speeds.
constexpr double kArmSkin = 1e-3;  // m

Eigen::Isometry3d toIso(const sdk::Pose& p) {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear() = p.orientation.toRotationMatrix();
    t.translation() = p.position;
    return t;
}

}  // namespace

bool ChainDynamics::buildArm(const sdk::SceneModel& model, std::size_t r, ChainRobot& c, sdk::Diagnostics& diag) {
    const auto& robot = model.robots[r];
    const std::string who = "robot \"" + robot.name + "\": ";
    c.robot = int(r);
    c.arm = true;
    c.robotJoints = int(robot.joints.size());
    if (robot.joints.empty()) {
        diag.error("", who + "an arm needs a base joint");
        return false;
    }
    // The base joint (Robot::joints[0]) welds the base body to the world or to a carrier that
    // must stay put: the DCA's base is immovable.
    const sdk::Joint& baseJoint = model.joints[std::size_t(robot.joints.front())];
    if (baseJoint.type != sdk::JointType::Fixed) {
        diag.error("", who + "an arm's first joint fixes its base; \"" + baseJoint.name + "\" is not fixed");
        return false;
    }
    if (baseJoint.parent >= 0 && !model.bodies[std::size_t(baseJoint.parent)].motion.isStatic()) {
        diag.error("", who + "its base is attached to \"" + model.bodies[std::size_t(baseJoint.parent)].name +
                           "\", which moves; dynamics \"articulated\" holds an arm's base still (give the arm \"coordinates\": "
                           "\"points\" with dynamics \"rigid\" to carry it)");
        return false;
    }
    c.baseBody = baseJoint.child;
    c.base = model.bodies[std::size_t(c.baseBody)].initialPose;  // the model frame: the base body's
    // The movable joints, parents first (a URDF need not list them so): each is one dof, its
    // child one link.
    std::vector<int> order;
    std::vector<char> placed(robot.joints.size(), 0);
    std::vector<int> dofOfBody(model.bodies.size(), -1);
    for (bool progress = true; progress;) {
        progress = false;
        for (std::size_t k = 1; k < robot.joints.size(); ++k) {
            if (placed[k]) continue;
            const sdk::Joint& j = model.joints[std::size_t(robot.joints[k])];
            if (j.parent != c.baseBody && (j.parent < 0 || dofOfBody[std::size_t(j.parent)] < 0)) continue;
            if (j.type == sdk::JointType::Fixed) {
                diag.error("", who + "joint \"" + j.name + "\" is fixed; an arm's builder lumps fixed joints (only the base's stays)");
                return false;
            }
            if (j.type == sdk::JointType::Ball) {
                diag.error("", who + "joint \"" + j.name + "\" is a ball joint; arms have revolute, continuous or prismatic joints");
                return false;
            }
            placed[k] = 1;
            dofOfBody[std::size_t(j.child)] = int(order.size());
            order.push_back(int(k));
            progress = true;
        }
    }
    if (order.size() + 1 != robot.joints.size()) {
        diag.error("", who + "not every joint hangs from the base (" + std::to_string(order.size()) + " of " +
                           std::to_string(robot.joints.size() - 1) + " reached)");
        return false;
    }
    const int n = int(order.size());
    c.model.links.resize(std::size_t(n));
    c.q0.setZero(n);
    c.linkOfBody.assign(model.bodies.size(), -1);
    for (int i = 0; i < n; ++i) {
        const int k = order[std::size_t(i)];
        const sdk::Joint& j = model.joints[std::size_t(robot.joints[std::size_t(k)])];
        const sdk::Body& b = model.bodies[std::size_t(j.child)];
        c.bodies.push_back(j.child);
        c.joints.push_back(robot.joints[std::size_t(k)]);
        c.slot.push_back(k);
        c.linkOfBody[std::size_t(j.child)] = i;
        Link& l = c.model.links[std::size_t(i)];
        l.parent = j.parent == c.baseBody ? -1 : dofOfBody[std::size_t(j.parent)];
        // Body frame = parent * origin * motion(q0 + q): with origin (p, R0) and axis a, a
        // revolute joint is offset p, axis R0 a, rest Rot(R0 a, q0) R0; a prismatic one offset
        // p + R0 a q0, axis R0 a, rest R0 (chain_model.h).
        const sdk::Vec3 axis = (j.origin.orientation * j.axis).normalized();
        l.axis = axis;
        c.q0[i] = j.initialPosition;
        Eigen::Matrix3d rest = j.origin.orientation.toRotationMatrix();
        if (j.type == sdk::JointType::Prismatic) {
            l.joint = JointType::Prismatic;
            l.offset = j.origin.position + axis * j.initialPosition;
        } else {
            l.joint = JointType::Revolute;
            l.offset = j.origin.position;
            rest = Eigen::AngleAxisd(j.initialPosition, axis).toRotationMatrix() * rest;
        }
        if ((rest - Eigen::Matrix3d::Identity()).norm() > 1e-15) {
            l.rotated = true;
            l.rest = rest;
        }
        l.mass = b.mass;
        l.com = b.centerOfMass;
        l.inertia = b.inertia;
        // No swept spheres: an arm's link is its mesh. `length` scales a limit's rate into the
        // contacts' units (the speed of the link's far end).
        c.length.push_back(std::max(b.boundingRadius + b.centerOfMass.norm(), 1e-3));
        c.shell.push_back(0);
        c.samples.push_back(0);
    }
    for (int i = 0; i < n; ++i) {
        const sdk::Joint& j = model.joints[std::size_t(c.joints[std::size_t(i)])];
        if (j.mimic < 0) continue;
        const auto src = std::find(c.joints.begin(), c.joints.end(), j.mimic);
        if (src == c.joints.end()) {
            diag.error("", who + "joint \"" + j.name + "\" mimics a joint that is not one of the arm's movable joints");
            return false;
        }
        c.mimics.push_back({i, int(src - c.joints.begin()), j.mimicMultiplier, j.mimicOffset});
    }
    // What each link may touch: the other body of each of its collision pairs (obstacles, the
    // base body, other robots' bodies, its own links when the arm checks self-collision).
    c.partners.assign(std::size_t(n), {});
    for (const auto& [a, b] : model.collisionPairs)
        for (const auto& [mine, other] : {std::pair{a, b}, std::pair{b, a}}) {
            const int link = c.linkOfBody[std::size_t(mine)];
            if (link < 0) continue;
            const int otherLink = c.linkOfBody[std::size_t(other)];
            if (otherLink >= 0 && otherLink < link) continue;  // a self pair once, from its lower link
            if (!model.bodies[std::size_t(other)].mesh || model.bodies[std::size_t(other)].mesh->empty()) continue;
            c.partners[std::size_t(link)].push_back(other);
        }
    try {
        c.model.validate();
    } catch (const std::exception& e) {
        diag.error("", who + e.what());
        return false;
    }
    return true;
}

void ChainDynamics::findArmContacts(ChainRobot& c, const sdk::RunState& state, double h) {
    const double skin = std::max(o_.contactSkin, kArmSkin);
    const double margin = (o_.contactMargin > 0 ? o_.contactMargin : kArmMargin) + skin;
    const Eigen::Isometry3d base = toIso(c.base);
    const Eigen::Isometry3d toModel = base.inverse();
    const Eigen::Matrix3d Rt = base.linear().transpose();
    auto& w = world();
    // Broad phase: the links' world boxes grown by the margin against their partners' boxes.
    armPairs_.clear();
    armPairLinks_.clear();
    for (int i = 0; i < c.links(); ++i) {
        const int b = c.bodies[std::size_t(i)];
        const sdk::Aabb box = model_.bodies[std::size_t(b)].localBounds.transformed(state.bodies[std::size_t(b)].pose);
        for (int p : c.partners[std::size_t(i)]) {
            const sdk::Aabb other = model_.bodies[std::size_t(p)].localBounds.transformed(state.bodies[std::size_t(p)].pose);
            if (box.distance(other) > margin) continue;
            armPairs_.emplace_back(std::min(b, p), std::max(b, p));
            armPairLinks_.emplace_back(i, p);
        }
    }
    if (armPairs_.empty()) return;
    // The world at this state's poses (the soft forces may have left it at a probe's).
    for (std::size_t k = 0; k < armPairs_.size(); ++k)
        for (int b : {armPairs_[k].first, armPairs_[k].second}) w.updateBody(b, state.bodies[std::size_t(b)].pose);
    armDistance_.pairs = armPairs_;
    armDistance_.nearestPoints = true;
    w.distance(armDistance_, armDistances_);
    auto add = [&](int link, int partner, const sdk::Vec3& onLink, const sdk::Vec3& onPartner, const sdk::Vec3& normal, double gap) {
        ContactPoint cp;
        cp.link = link;
        cp.obstacle = partner;
        cp.link2 = c.linkOfBody[std::size_t(partner)];
        cp.normal = Rt * normal;  // from the partner towards the link, model frame
        cp.lever = toModel * onLink - c.frames[std::size_t(link)].translation();
        if (cp.link2 >= 0) cp.lever2 = toModel * onPartner - c.frames[std::size_t(cp.link2)].translation();
        cp.gap = gap;
        cp.target = cp.gap >= 0 ? -cp.gap / h : -o_.pushOut * cp.gap / h;
        cp.worldPoint = onPartner;
        cp.obstacleVelocity = Eigen::Vector3d::Zero();
        if (cp.link2 < 0) {  // a body the dynamics does not move: its velocity at the point (model axes)
            const sdk::Body& pb = model_.bodies[std::size_t(partner)];
            const sdk::BodyState& ps = state.bodies[std::size_t(partner)];
            const sdk::Vec3 com = ps.pose.transformPoint(pb.centerOfMass);
            cp.obstacleVelocity = Rt * (ps.linearVelocity + ps.angularVelocity.cross(onPartner - com));
        }
        contacts_.push_back(cp);
    };
    for (std::size_t k = 0; k < armDistances_.pairs.size(); ++k) {
        const sdk::PairDistance& d = armDistances_.pairs[k];
        const auto [link, partner] = armPairLinks_[k];
        const bool linkFirst = d.pair.first == c.bodies[std::size_t(link)];
        if (!d.penetrating && d.distance > 1e-9) {
            if (d.distance - skin > margin) continue;
            const sdk::Vec3 onLink = linkFirst ? d.pointA : d.pointB, onPartner = linkFirst ? d.pointB : d.pointA;
            add(link, partner, onLink, onPartner, (onLink - onPartner) / d.distance, d.distance - skin);
            continue;
        }
        // In contact: the backend's contact points and depths (normals from the pair's first body
        // to its second).
        armCollide_.pairs.assign(1, d.pair);
        armCollide_.computeContacts = true;
        armCollide_.maxContactsPerPair = 4;
        w.collide(armCollide_, armCollisions_);
        for (const auto& ct : armCollisions_.contacts) {
            const sdk::Vec3 normal = linkFirst ? sdk::Vec3(-ct.normal) : ct.normal;  // towards the link
            add(link, partner, ct.point, ct.point, normal, -ct.depth - skin);
        }
    }
}

void ChainDynamics::findMimics(ChainRobot& c, double h) {
    // qdot_m - ratio qdot_s = -(error) / h: the rates agree, and a drift is taken out in one step.
    for (const auto& m : c.mimics) {
        JointLimit l;
        l.joint = m.dof;
        l.other = m.source;
        l.ratio = m.ratio;
        l.sign = 1;
        const double error = (c.q0[m.dof] + c.q[m.dof]) - (m.ratio * (c.q0[m.source] + c.q[m.source]) + m.offset);
        l.target = -error / h;
        limits_.push_back(l);
    }
}

}  // namespace protoplan::plugins::dynamics_articulated
