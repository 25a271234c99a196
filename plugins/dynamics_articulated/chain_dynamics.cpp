#include "chain_dynamics.h"

#include "protoplan/diagnostics.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>
#include <string>

namespace protoplan::plugins::dynamics_articulated {
namespace {

Eigen::Isometry3d toIso(const sdk::Pose& p) {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear() = p.orientation.toRotationMatrix();
    t.translation() = p.position;
    return t;
}

sdk::Pose toPose(const Eigen::Isometry3d& t) { return {t.translation(), sdk::Quat(t.linear()).normalized()}; }

}  // namespace

sdk::CollisionWorld& ChainDynamics::world() const {
    if (!collisionWorld())
        throw std::logic_error("dynamics \"articulated\": no collision world to ask for the obstacles' surfaces "
                               "(the host sets it with Dynamics::setCollisionWorld before the run)");
    return *collisionWorld();
}

std::vector<ChainRobot> ChainDynamics::buildChains(const sdk::SceneModel& model, sdk::Diagnostics& diag) {
    std::vector<ChainRobot> out;
    for (std::size_t r = 0; r < model.robots.size(); ++r) {
        const auto& robot = model.robots[r];
        if (robot.type == "arm") {  // a URDF arm (arm_contacts.cpp)
            ChainRobot c;
            if (buildArm(model, r, c, diag)) out.push_back(std::move(c));
            continue;
        }
        if (robot.type != "chain") continue;
        const std::string who = "robot \"" + robot.name + "\": ";
        ChainRobot c;
        c.robot = int(r);
        c.bodies = robot.bodies;
        c.joints = robot.joints;
        // A free base (the study's free_base): link 0 is a free body with no joint of its own.
        c.freeBase = robot.options.is_object() && robot.options.value("free_base", false);
        if (c.freeBase && c.bodies.size() < 2) {
            diag.error("", who + "a free-base chain needs at least 2 links (the head and one jointed link)");
            continue;
        }
        if (c.joints.size() + (c.freeBase ? 1 : 0) != c.bodies.size() || c.bodies.empty()) {
            diag.error("", who + (c.freeBase ? "a free-base chain needs one joint per link after the head ("
                                             : "a chain needs one joint per link (") + std::to_string(c.bodies.size()) + " links, " +
                               std::to_string(c.joints.size()) + " joints)");
            continue;
        }
        c.model.links.resize(c.joints.size());
        c.model.freeBase = c.freeBase;
        bool ok = true;
        for (std::size_t i = 0; i < c.bodies.size() && ok; ++i) {
            const sdk::Body& b = model.bodies[c.bodies[i]];
            // The link's axis segment runs from its joint along x to its bounds' end; the shell
            // covers the mesh's cross-section.
            c.length.push_back(std::max(0.0, b.localBounds.max.x()));
            const double radius = std::max({std::abs(b.localBounds.min.y()), std::abs(b.localBounds.max.y()),
                                            std::abs(b.localBounds.min.z()), std::abs(b.localBounds.max.z())});
            // Spheres of radius R every s along the axis cover the cylinder of radius r when
            // R^2 = r^2 + (s/2)^2; with s <= r, R <= 1.118 r.
            const int segments = std::max(1, int(std::ceil(c.length.back() / std::max(radius, 1e-9))));
            const double s = c.length.back() / segments;
            c.samples.push_back(c.length.back() > 0 ? segments + 1 : 1);
            c.shell.push_back(std::sqrt(radius * radius + 0.25 * s * s));
            if (c.freeBase && i == 0) {  // the head: the model's free base, its frame the link's
                c.model.baseMass = b.mass;
                c.model.baseCom = b.centerOfMass;
                c.model.baseInertia = b.inertia;
                continue;
            }
            const std::size_t dof = c.freeBase ? i - 1 : i;
            const sdk::Joint& j = model.joints[c.joints[dof]];
            // The parent: the world for link 0, else an earlier link (the previous one in a serial
            // chain; any, for a branch of a tree).
            const int parentLink = i == 0 ? -1
                                   : j.parent == c.bodies[i - 1]
                                       ? int(i) - 1
                                       : int(std::find(c.bodies.begin(), c.bodies.begin() + std::ptrdiff_t(i), j.parent) - c.bodies.begin());
            if (j.child != c.bodies[i] || (i == 0 ? j.parent != -1 : parentLink == int(i))) {
                diag.error("", who + "joint \"" + j.name + "\" does not join link " + std::to_string(i) +
                                   (i == 0 ? " to the world" : " to an earlier link (links are listed parents first)"));
                ok = false;
                break;
            }
            if (j.type != sdk::JointType::Revolute && j.type != sdk::JointType::Continuous &&
                j.type != sdk::JointType::Prismatic) {
                diag.error("", who + "joint \"" + j.name + "\": chains have revolute, continuous or prismatic joints");
                ok = false;
                break;
            }
            Link& l = c.model.links[dof];
            l.parent = c.dofOf(parentLink);  // -1: the base (the world, or the free head)
            // A rotated joint origin after the first (a branch leaving at an angle): its rotation
            // is the link's rest rotation. The first joint's is the model frame's.
            if (i > 0 && sdk::angleBetween(j.origin.orientation, sdk::Quat::Identity()) > 1e-12) {
                l.rotated = true;
                l.rest = j.origin.orientation.toRotationMatrix();
            }
            l.joint = j.type == sdk::JointType::Prismatic ? JointType::Prismatic : JointType::Revolute;
            l.axis = i == 0 ? j.axis : sdk::Vec3(j.origin.orientation * j.axis);
            l.offset = i == 0 ? sdk::Vec3::Zero() : j.origin.position;
            l.mass = b.mass;
            l.com = b.centerOfMass;
            l.inertia = b.inertia;
        }
        if (!ok) continue;
        // The model frame: joint 0's origin (fixed base) or the head's starting pose (free base).
        c.base = c.freeBase ? model.bodies[c.bodies[0]].initialPose : model.joints[c.joints[0]].origin;
        try {
            c.model.validate();
        } catch (const std::exception& e) {
            diag.error("", who + e.what());
            continue;
        }
        out.push_back(std::move(c));
    }
    return out;
}

ChainDynamics::ChainDynamics(const sdk::SceneModel& model, const ChainDynamicsOptions& options,
                             std::vector<ChainRobot> chains)
    : sdk::Dynamics(model), model_(model), o_(options), chains_(std::move(chains)) {
    wrenches_.resize(model.bodies.size());
    probeWrenches_.resize(model.bodies.size());
    std::vector<int> index(model.bodies.size(), -1);
    for (auto& c : chains_) {
        c.model.gravity = c.base.orientation.conjugate() * o_.gravity;
        for (double& s : c.shell) s += o_.contactSkin;
        c.adaptive = std::make_unique<AdaptiveDynamics>(c.model);
        const int n = c.model.dof();
        c.q.setZero(n), c.qd.setZero(n), c.qdd.setZero(n), c.dqd.setZero(n), c.tau.setZero(n);
        if (c.q0.size() != n) c.q0.setZero(n);  // a chain's joints start at 0; an arm's were set by buildArm
        const int nl = c.links();  // n + 1 bodies of the DCA either way (the world or the head first)
        c.fext.assign(n + 1, spatial::Vec6::Zero());
        c.impulses.assign(n + 1, spatial::Vec6::Zero());
        c.w.assign(nl, Eigen::Vector3d::Zero());
        c.damping.assign(n + 1, 0.0), c.angularDamping.assign(n + 1, 0.0);
        c.addedMass.assign(n + 1, 0.0), c.addedRot.assign(n + 1, 0.0);
        c.frames.assign(nl, Eigen::Isometry3d::Identity());
        c.turn.assign(n, Eigen::Matrix3d::Identity());
        c.qTurn.assign(n, std::numeric_limits<double>::quiet_NaN());
        c.v.assign(nl, Eigen::Vector3d::Zero());
        c.obstacles.assign(nl, {});
        std::set<int> links(c.bodies.begin(), c.bodies.end());
        std::vector<int> linkOf(model.bodies.size(), -1);
        for (int i = 0; i < nl; ++i) linkOf[c.bodies[i]] = i;
        for (const auto& [a, b] : c.arm ? std::vector<std::pair<int, int>>{} : model.collisionPairs) {  // an arm has its partners
            const bool la = links.count(a) > 0, lb = links.count(b) > 0;
            if (la == lb) continue;  // self-collision of chains is not handled (see the README)
            const int link = la ? linkOf[a] : linkOf[b];
            const int obstacle = la ? b : a;
            if (model.bodies[obstacle].role != sdk::BodyRole::Obstacle || !model.bodies[obstacle].mesh) continue;
            if (index[obstacle] < 0) {
                index[obstacle] = int(obstacles_.size());
                obstacles_.push_back({obstacle});
            }
            c.obstacles[link].push_back(index[obstacle]);
        }
        // The assembly tree's nodes, children before parents (for the boxes, bottom-up).
        const auto& nodes = c.adaptive->dca().nodes();
        std::vector<int> stack = {c.adaptive->dca().root()};
        while (!stack.empty()) {
            const int k = stack.back();
            stack.pop_back();
            c.nodesUp.push_back(k);
            if (!nodes[k].leaf()) stack.push_back(nodes[k].left), stack.push_back(nodes[k].right);
        }
        std::reverse(c.nodesUp.begin(), c.nodesUp.end());
        c.nodeBox.assign(nodes.size(), sdk::Aabb{});
        // A point link (a cable's knuckle) inside the shell of its parent link, whose axis
        // ends at its joint, needs no test of its own.
        for (int i = 1; i < nl && !c.arm; ++i) {
            const int p = c.parentLink(i);
            const sdk::Vec3& at = model.joints[c.joints[c.dofOf(i)]].origin.position;
            if (p >= 0 && c.length[i] == 0 && c.shell[i] <= c.shell[p] && std::abs(at.x() - c.length[p]) < 1e-12 &&
                at.tail<2>().norm() < 1e-12)
                c.obstacles[i].clear();
        }
        for (const auto& list : c.obstacles) c.touchable.insert(c.touchable.end(), list.begin(), list.end());
        std::sort(c.touchable.begin(), c.touchable.end());
        c.touchable.erase(std::unique(c.touchable.begin(), c.touchable.end()), c.touchable.end());
        c.near.assign(std::size_t(nl) * obstacles_.size(), 0);
    }
    // obstacles_ grew while the chains were built: size every chain's table to the final count.
    for (auto& c : chains_) c.near.assign(std::size_t(c.links()) * obstacles_.size(), 0);
}

void ChainDynamics::nearLinks(ChainRobot& c, const sdk::RunState& state, const std::vector<double>& reach) {
    constexpr int kGroup = 8;  // bodies of the smallest subassembly tested as a box
    // Stage 1: each link's swept-sphere box grown by its reach at its leaf, the union up the
    // assembly tree; stage 2: from the root down, a node whose box (in the obstacle's frame)
    // meets no triangle box of the obstacle's BVH is skipped with all its links.
    const Eigen::Isometry3d base = toIso(c.base);
    const auto& dca = c.adaptive->dca();
    const auto& nodes = dca.nodes();
    for (int k : c.nodesUp) {
        sdk::Aabb& box = c.nodeBox[std::size_t(k)];
        box = sdk::Aabb{};
        if (!nodes[k].leaf()) {
            box.extend(c.nodeBox[std::size_t(nodes[k].left)]);
            box.extend(c.nodeBox[std::size_t(nodes[k].right)]);
            continue;
        }
        const int b = dca.bodyOrder()[std::size_t(nodes[k].lo)];
        const int link = c.freeBase ? b : b - 1;  // body 0 of a fixed base is the world
        if (link < 0 || c.obstacles[link].empty()) continue;
        const Eigen::Isometry3d f = base * c.frames[link];
        box.extend(sdk::Vec3(f.translation()));
        box.extend(sdk::Vec3(f * sdk::Vec3(c.length[link], 0, 0)));
        box = box.grown(reach[link]);
    }
    std::fill(c.near.begin(), c.near.end(), 0);
    const std::size_t K = obstacles_.size();
    std::vector<int> stack;
    for (int o : c.touchable) {
        const Obstacle& ob = obstacles_[o];
        const sdk::Pose& pose = state.bodies[ob.body].pose;
        stack.assign(1, dca.root());
        while (!stack.empty()) {
            const int k = stack.back();
            stack.pop_back();
            const sdk::Aabb& box = c.nodeBox[std::size_t(k)];
            if (box.empty() || !world().surfaceMayMeet(ob.body, pose, box)) continue;
            // A subassembly of a few links that meets the obstacle is handed to the point tests
            // whole: finer boxes would cost more box tests than the point tests they save.
            if (!nodes[k].leaf() && nodes[k].hi - nodes[k].lo >= kGroup) {
                stack.push_back(nodes[k].right), stack.push_back(nodes[k].left);
                continue;
            }
            for (int p = nodes[k].lo; p <= nodes[k].hi; ++p) {
                const int b = dca.bodyOrder()[std::size_t(p)];
                const int link = c.freeBase ? b : b - 1;
                if (link >= 0) c.near[std::size_t(link) * K + std::size_t(o)] = 1;
            }
        }
    }
}

void ChainDynamics::doInitialize(sdk::RunState& state) {
    for (auto& c : chains_) {
        c.q.setZero(), c.qd.setZero();
        c.baseState = BaseState{};  // the head at the model frame (its starting pose), at rest
        c.steps = 0;
        c.selection = {};
        positions(c);
        velocities(c, c.qd);
        writeState(c, state);
    }
}

void ChainDynamics::positions(ChainRobot& c) {
    const int nl = c.links();
    for (int i = 0; i < nl; ++i) {
        if (c.freeBase && i == 0) {
            c.frames[0] = c.baseState.pose;
            continue;
        }
        const int j = c.dofOf(i);
        const Link& l = c.model.links[j];
        Eigen::Isometry3d local = Eigen::Isometry3d::Identity();
        if (l.joint == JointType::Revolute) {
            if (!(c.qTurn[j] == c.q[j])) {  // locked joints keep their rotation
                c.turn[j] = Eigen::AngleAxisd(c.q[j], l.axis).toRotationMatrix();
                c.qTurn[j] = c.q[j];
            }
            local.translation() = l.offset;
            local.linear() = c.turn[j];
        } else {
            local.translation() = l.offset + l.axis * c.q[j];
        }
        if (l.rotated) local.linear() = local.linear() * l.rest;  // the rotation is not cached: locked joints are rare on branches
        const int parent = c.parentLink(i);
        c.frames[i] = parent < 0 ? local : c.frames[parent] * local;
    }
}

void ChainDynamics::velocities(ChainRobot& c, const Eigen::VectorXd& qd) {
    // Each link's motion from its parent's (the world is at rest): w, and v at the link origin.
    for (int i = 0; i < c.links(); ++i) {
        if (c.freeBase && i == 0) {  // the head moves with the base twist [w; v_o]
            c.w[0] = c.baseState.twist.head<3>();
            c.v[0] = c.baseState.twist.tail<3>();
            continue;
        }
        const int j = c.dofOf(i), parent = c.parentLink(i);
        const Link& l = c.model.links[j];
        Eigen::Vector3d w = Eigen::Vector3d::Zero(), v = Eigen::Vector3d::Zero(), z = l.axis;
        if (parent >= 0) {
            w = c.w[parent];
            v = c.v[parent] + w.cross(Eigen::Vector3d(c.frames[i].translation() - c.frames[parent].translation()));
            z = c.frames[parent].linear() * l.axis;
        }
        if (l.joint == JointType::Revolute) w += z * qd[j];
        else v += z * qd[j];
        c.w[i] = w;
        c.v[i] = v;
    }
}

void ChainDynamics::writeState(ChainRobot& c, sdk::RunState& state) const {
    const Eigen::Isometry3d base = toIso(c.base);
    const Eigen::Matrix3d R = base.linear();
    for (int i = 0; i < c.links(); ++i) {
        auto& s = state.bodies[c.bodies[i]];
        s.pose = toPose(base * c.frames[i]);
        const Eigen::Vector3d com = c.frames[i].linear() * c.com(i);  // from the link origin
        s.angularVelocity = R * c.w[i];
        s.linearVelocity = R * (c.v[i] + c.w[i].cross(com));
    }
    auto& rs = state.robots[c.robot];
    if (c.arm) {  // one entry per Robot::joints entry (the fixed base's and any fixed joint's 0); the base at rest
        rs.q.assign(std::size_t(c.robotJoints), 0.0);
        rs.qd.assign(std::size_t(c.robotJoints), 0.0);
        for (int j = 0; j < c.model.dof(); ++j) rs.q[std::size_t(c.slot[j])] = c.q[j], rs.qd[std::size_t(c.slot[j])] = c.qd[j];
        if (c.baseBody >= 0) state.bodies[c.baseBody] = sdk::BodyState{c.base, sdk::Vec3::Zero(), sdk::Vec3::Zero()};
        return;
    }
    rs.q.assign(c.q.data(), c.q.data() + c.q.size());
    rs.qd.assign(c.qd.data(), c.qd.data() + c.qd.size());
}

void ChainDynamics::selectJoints(ChainRobot& c) {
    const int n = c.model.dof();
    if (o_.adaptive == ChainDynamicsOptions::Adaptive::Off) {
        if (c.selection.active.empty()) {
            c.selection.active.assign(n, 1);
            c.selection.rigid.assign(c.adaptive->dca().nodes().size(), 0);
            c.selection.numActive = n;
        }
        return;
    }
    if (!c.selection.active.empty() && c.steps % o_.reprioritizeEvery != 0) return;
    AdaptiveDynamics::Options ao;
    ao.mode = o_.adaptive == ChainDynamicsOptions::Adaptive::Threshold ? AdaptiveDynamics::Mode::Threshold
                                                                        : AdaptiveDynamics::Mode::FixedCount;
    ao.epsilon = o_.epsilon;
    ao.k = o_.activeJoints;
    ao.metric = o_.metric;
    if (o_.feedAlwaysActive)
        for (int j = 0; j < n; ++j)
            if (c.model.links[j].joint == JointType::Prismatic) ao.alwaysActive.push_back(j);
    for (const auto& m : c.mimics) ao.alwaysActive.push_back(m.dof), ao.alwaysActive.push_back(m.source);  // held together
    if (o_.metrics == AdaptiveDynamics::Metrics::Forces) {
        ao.metrics = o_.metrics;
        ao.refresh = o_.refresh;
        c.selection = c.adaptive->selectByForces(c.q, c.qd, c.tau, ao, &c.fext, c.freeBase ? &c.baseState : nullptr);
        return;
    }
    c.adaptive->computeMetrics(c.q, c.qd, c.tau, &c.fext, c.freeBase ? &c.baseState : nullptr);
    c.selection = c.adaptive->select(ao);
}

void ChainDynamics::findContacts(ChainRobot& c, const sdk::RunState& state, double h, double extra) {
    c.sideNext.clear();
    const Eigen::Isometry3d base = toIso(c.base);
    const Eigen::Matrix3d Rt = base.linear().transpose();
    reach_.resize(std::size_t(c.links()));
    for (int i = 0; i < c.links(); ++i) reach_[i] = c.shell[i] + (o_.contactMargin > 0 ? o_.contactMargin : c.shell[i]) + extra;
    nearLinks(c, state, reach_);
    const std::size_t K = obstacles_.size();
    for (int i = 0; i < c.links(); ++i) {
        if (c.obstacles[i].empty()) continue;
        const Eigen::Isometry3d f = base * c.frames[i];
        const sdk::Vec3 a = f.translation(), b = f * sdk::Vec3(c.length[i], 0, 0);
        const double reach = reach_[i];
        for (int k : c.obstacles[i]) {
            if (!c.near[std::size_t(i) * K + std::size_t(k)]) continue;  // no triangle box meets the link's
            const Obstacle& ob = obstacles_[k];
            const sdk::Body& body = model_.bodies[ob.body];
            const sdk::BodyState& os = state.bodies[ob.body];
            for (int s = 0; s < c.samples[i]; ++s) {
                const double t = c.samples[i] == 1 ? 0.0 : double(s) / double(c.samples[i] - 1);
                const sdk::Vec3 p = a + t * (b - a);
                sdk::PointResult cl;
                world().closestPoint({ob.body, os.pose, p, reach}, cl);
                if (!std::isfinite(cl.distance) || cl.distance < 1e-12) continue;
                const sdk::Vec3& surface = cl.point;
                // The side of the surface the point is on, kept from step to step (obstacle frame):
                // a point whose nearest-surface direction has turned against the side it was last
                // on, having moved against that side's normal by more than its distance then, has
                // gone through the surface (a triangle soup has no inside to tell it); it is pushed
                // back out the side it came from, as deep as it went, until it is out. A turn with
                // no such move (the point crossed the middle of a slot, the nearest wall changed)
                // is no crossing.
                sdk::Vec3 out = (p - surface) / cl.distance;
                double gap = cl.distance - c.shell[i];
                const std::uint64_t key = (std::uint64_t(i) << 32) | (std::uint64_t(k) << 8) | std::uint64_t(s);
                const sdk::Vec3 local = os.pose.orientation.conjugate() * out;
                const sdk::Vec3 localPoint = os.pose.inverseTransformPoint(p);
                SampleSide next{local, localPoint, cl.distance, false};
                if (const auto was = c.side.find(key); was != c.side.end() && local.dot(was->second.out) < 0) {
                    const SampleSide& w = was->second;
                    const bool through = w.crossed || (localPoint - w.point).dot(w.out) < -w.distance;
                    if (through) {
                        out = os.pose.orientation * w.out;
                        gap = -cl.distance - c.shell[i];
                        next = {w.out, localPoint, -cl.distance, true};
                        ++crossings_;
                    }
                }
                c.sideNext[key] = next;
                ContactPoint cp;
                cp.link = i;
                cp.obstacle = ob.body;
                cp.normal = Rt * out;
                cp.lever = Rt * (p - a) - c.shell[i] * cp.normal;  // the shell's point nearest the surface
                cp.gap = gap;
                cp.target = cp.gap >= 0 ? -cp.gap / h : -o_.pushOut * cp.gap / h;
                cp.worldPoint = surface;
                const sdk::Vec3 com = os.pose.transformPoint(body.centerOfMass);
                cp.obstacleVelocity = Rt * (os.linearVelocity + os.angularVelocity.cross(surface - com));
                contacts_.push_back(cp);
            }
        }
    }
    std::swap(c.side, c.sideNext);  // sides of the points near a surface now; the others are forgotten
}

void ChainDynamics::penaltyForces(ChainRobot& c) {
    for (const auto& cp : contacts_) {
        const double d = o_.penaltyDistance - cp.gap;
        if (!(d > 0)) continue;
        const double vn = cp.normal.dot(c.v[cp.link] + c.w[cp.link].cross(cp.lever) - cp.obstacleVelocity);
        // Per link, not per sample: each of its samples carries its share of k and c.
        const double share = 1.0 / c.samples[cp.link];
        const double f = share * std::max(0.0, o_.penaltyStiffness * d - o_.penaltyDamping * vn);
        if (f == 0) continue;
        auto& F = c.fext[c.body(cp.link)];  // at the link origin, model frame
        F.head<3>() += cp.lever.cross(cp.normal * f);
        F.tail<3>() += cp.normal * f;
    }
}

void ChainDynamics::lockJoints(ChainRobot& c) {
    // Joints leaving the active set stop as in a perfectly inelastic joint collision: impulses on
    // them alone, the rest of the chain keeping its generalized momentum (Dca::lockedRates, one
    // pass whatever the number leaving). Zeroing a rate alone would jolt everything that hangs on
    // the joint (it can raise the kinetic energy); the projection can only lower it.
    const int n = c.model.dof();
    bool leaving = false;
    for (int j = 0; j < n && !leaving; ++j) leaving = !c.selection.active[j] && c.qd[j] != 0;
    if (leaving && !c.wasActive.empty()) {
        if (c.freeBase)
            c.adaptive->dca().lockedRates(c.baseState, c.q, c.qd, c.selection.rigid, c.dqd, c.dTwist);
        else
            c.adaptive->dca().lockedRates(c.q, c.qd, c.selection.rigid, c.dqd);
        if (c.dqd.allFinite() && c.dTwist.allFinite()) {
            c.qd = c.dqd;
            if (c.freeBase) c.baseState.twist = c.dTwist;  // the head takes its share of the momentum
        }
    }
    for (int j = 0; j < n; ++j)
        if (!c.selection.active[j]) c.qd[j] = 0;
    c.wasActive = c.selection.active;
}

void ChainDynamics::findLimits(ChainRobot& c, double h) {
    // A limited joint within reach of a limit this step (at its current rate, or one limit-band)
    // gets a unilateral joint constraint s qdot >= s (limit - q) / h, s = +1 at the lower limit.
    limits_.clear();
    for (int j = 0; j < c.model.dof(); ++j) {
        if (!c.selection.active[j]) continue;
        const sdk::Joint& jt = model_.joints[c.joints[j]];
        if (!jt.limited || jt.type == sdk::JointType::Continuous) continue;
        const double reach = std::abs(c.qd[j]) * h * 2 + 1e-9;
        for (int s : {1, -1}) {
            const double limit = (s > 0 ? jt.lower : jt.upper) - c.q0[j];  // in q, which starts at 0
            if (s * (c.q[j] - limit) > reach) continue;
            JointLimit l;
            l.joint = j;
            l.sign = s;
            l.target = s * (limit - c.q[j]) / h;
            limits_.push_back(l);
        }
    }
}

void ChainDynamics::addJointImpulse(ChainRobot& c, int j, double mu) {
    // +mu along the axis on the child, -mu on the parent: pure moments for a hinge; for a slider
    // forces along one line through the child's point J(j), the parent's share moved to its own
    // point J(j-1). A fixed base (parent of joint 0) takes none; a free one (the head) does.
    const Link& k = c.model.links[j];
    const int child = c.childLink(j), parent = c.parentLink(child);  // links; -1: the world
    const Eigen::Vector3d z = parent < 0 ? k.axis : Eigen::Vector3d(c.frames[parent].linear() * k.axis);
    if (k.joint == JointType::Revolute) {
        c.impulses[c.body(child)].head<3>() += mu * z;
        if (parent >= 0) c.impulses[c.body(parent)].head<3>() -= mu * z;
    } else {
        c.impulses[c.body(child)].tail<3>() += mu * z;
        if (parent >= 0) {
            c.impulses[c.body(parent)].tail<3>() -= mu * z;
            c.impulses[c.body(parent)].head<3>() -= (c.frames[child].translation() - c.frames[parent].translation()).cross(mu * z);
        }
    }
}

void ChainDynamics::impulseResponse(ChainRobot& c) {
    if (c.freeBase)
        c.adaptive->dca().impulseResponse(c.baseState.pose, c.q, c.impulses, c.selection.rigid, c.dqd, c.dTwist);
    else
        c.adaptive->dca().impulseResponse(c.q, c.impulses, c.selection.rigid, c.dqd);
}

void ChainDynamics::solveContacts(ChainRobot& c, double h) {
    // Each contact's first guess: the free compliance of the rigid piece of the hybrid body its
    // link belongs to (the link, or its rigidified subassembly), at its point along its normal.
    // A piece welded to the base (compliance 0) cannot be moved: its contacts are left out.
    for (auto& cp : contacts_) {
        const Eigen::Vector3d point = c.frames[cp.link].translation() + cp.lever;
        cp.invMass = cp.compliance = c.adaptive->dca().freeCompliance(c.body(cp.link), point, cp.normal, c.selection.rigid);
        if (cp.link2 >= 0)  // an arm's self-contact: both links' compliances
            cp.invMass = cp.compliance += c.adaptive->dca().freeCompliance(
                c.body(cp.link2), Eigen::Vector3d(c.frames[cp.link2].translation() + cp.lever2), -cp.normal, c.selection.rigid);
    }
    std::erase_if(contacts_, [](const ContactPoint& cp) { return !(cp.invMass > 0); });
    if (contacts_.empty() && limits_.empty()) return;
    // Jacobi: the contacts on one rigid piece of the hybrid body (a link, or a rigidified
    // subassembly) share its correction, or together they would push it several times too far.
    std::vector<int> perPiece(c.adaptive->dca().nodes().size(), 0);
    for (auto& cp : contacts_) ++perPiece[cp.piece = c.adaptive->dca().pieceOf(c.body(cp.link), c.selection.rigid)];
    for (auto& cp : contacts_)
        if (cp.link2 >= 0) ++perPiece[c.adaptive->dca().pieceOf(c.body(cp.link2), c.selection.rigid)];
    const double tolerance = 1e-6 / h;  // normal velocity, m/s: 1 um per step
    auto normalVelocity = [&](const ContactPoint& cp) {
        if (cp.link2 < 0) return cp.normal.dot(c.v[cp.link] + c.w[cp.link].cross(cp.lever) - cp.obstacleVelocity);
        // An arm's self-contact: relative to the other link's point.
        return cp.normal.dot(c.v[cp.link] + c.w[cp.link].cross(cp.lever) - (c.v[cp.link2] + c.w[cp.link2].cross(cp.lever2)));
    };
    // A limit's rate (s qdot), or a mimic's (qdot - ratio qdot_other), and its joint impulse.
    auto limitRate = [&](const JointLimit& l) {
        return l.equality() ? c.qd[l.joint] - l.ratio * c.qd[l.other] : l.sign * c.qd[l.joint];
    };
    auto limitImpulse = [&](const JointLimit& l, double mu) {
        addJointImpulse(c, l.joint, l.sign * mu);
        if (l.equality()) addJointImpulse(c, l.other, -l.ratio * mu);
    };
    // A joint's compliance (M^-1)_jj on the hybrid body, exactly: one impulse pass per limit
    // (a free-link guess can be orders of magnitude off: the joint turns all that hangs on it).
    for (auto& l : limits_) {
        std::fill(c.impulses.begin(), c.impulses.end(), spatial::Vec6::Zero());
        limitImpulse(l, 1.0);
        impulseResponse(c);
        // The response along the constraint's own direction (the impulse went in as sign x 1).
        l.invMass = l.compliance = l.equality() ? c.dqd[l.joint] - l.ratio * c.dqd[l.other] : l.sign * c.dqd[l.joint];
    }
    velocities(c, c.qd);
    // A limit's violation in the contacts' units: the speed it gives the far end of what the joint
    // turns next (its child link, or the one after a point link such as a cable's knuckle), or
    // a slider's own speed.
    auto limitScale = [&](const JointLimit& l) {
        if (c.model.links[l.joint].joint != JointType::Revolute) return 1.0;
        const int child = c.childLink(l.joint);
        return c.length[child] > 0 || child + 1 >= c.links() || c.parentLink(child + 1) != child ? c.length[child]
                                                                                                 : c.length[child + 1];
    };
    for (int it = 0; it < o_.contactIterations; ++it) {
        std::fill(c.impulses.begin(), c.impulses.end(), spatial::Vec6::Zero());
        double worst = 0;
        bool any = false;
        for (auto& cp : contacts_) {
            cp.vn = normalVelocity(cp);
            const double viol = cp.target - cp.vn;
            if (viol > worst) worst = viol;
            cp.delta = std::max(-cp.lambda, viol / (cp.compliance * perPiece[cp.piece]));
            if (cp.delta == 0) continue;
            cp.lambda += cp.delta;
            auto& J = c.impulses[c.body(cp.link)];  // at the link origin
            J.head<3>() += cp.lever.cross(cp.normal * cp.delta);
            J.tail<3>() += cp.normal * cp.delta;
            if (cp.link2 >= 0) {  // the other link of a self-contact, pushed back
                auto& K = c.impulses[c.body(cp.link2)];
                K.head<3>() -= cp.lever2.cross(cp.normal * cp.delta);
                K.tail<3>() -= cp.normal * cp.delta;
            }
            any = true;
        }
        for (auto& l : limits_) {
            if (!(l.compliance > 0)) continue;  // cannot move (welded to the base)
            l.v = limitRate(l);
            const double viol = l.target - l.v;
            worst = std::max(worst, (l.equality() ? std::abs(viol) : viol) * limitScale(l));
            l.delta = l.equality() ? viol / l.compliance : std::max(-l.lambda, viol / l.compliance);
            if (l.delta == 0) continue;
            l.lambda += l.delta;
            limitImpulse(l, l.delta);
            any = true;
        }
        if (worst <= tolerance || !any) break;
        impulseResponse(c);
        for (int j = 0; j < c.model.dof(); ++j)
            if (c.selection.active[j]) c.qd[j] += c.dqd[j];
        if (c.freeBase) c.baseState.twist += c.dTwist;
        velocities(c, c.qd);
        // A Jacobi sweep over many coupled contacts (a cable pressed along a wall: a push on one
        // link moves its neighbours as much) overshoots by about their number, and repeated
        // overshoots diverge. The sweep's response r is scaled by the alpha in [0, 1] that
        // minimises the violations left, |viol - alpha r|^2 over the contacts and limits it
        // pushed or that still violate (exact line search on the sweep's direction).
        double num = 0, den = 0;
        for (auto& cp : contacts_) {
            const double viol = cp.target - cp.vn, r = normalVelocity(cp) - cp.vn;
            if (cp.delta == 0 && viol <= 0) continue;
            num += viol * r, den += r * r;
        }
        for (auto& l : limits_) {
            if (!(l.compliance > 0)) continue;
            const double scale = limitScale(l), viol = (l.target - l.v) * scale, r = (limitRate(l) - l.v) * scale;
            if (l.delta == 0 && viol <= 0 && !l.equality()) continue;
            num += viol * r, den += r * r;
        }
        const double alpha = den > 0 ? std::clamp(num / den, 0.0, 1.0) : 1.0;
        if (alpha < 1) {
            for (int j = 0; j < c.model.dof(); ++j)
                if (c.selection.active[j]) c.qd[j] -= (1 - alpha) * c.dqd[j];
            if (c.freeBase) c.baseState.twist -= (1 - alpha) * c.dTwist;
            velocities(c, c.qd);
        }
        // Secant estimate of each contact's compliance, from the response just measured (it
        // includes its neighbours' pushes, so it errs on the side of smaller steps), never above
        // the free link's, which bounds the true one.
        for (auto& cp : contacts_) {
            if (cp.delta == 0) continue;
            if (alpha < 1) cp.lambda -= (1 - alpha) * cp.delta;
            const double measured = (normalVelocity(cp) - cp.vn) / (alpha * cp.delta);
            if (alpha > 0 && measured > 0) cp.compliance = std::clamp(measured, 0.02 * cp.invMass, cp.invMass);
        }
        for (auto& l : limits_) {
            if (l.delta == 0) continue;
            if (alpha < 1) l.lambda -= (1 - alpha) * l.delta;
            const double measured = (limitRate(l) - l.v) / (alpha * l.delta);
            if (alpha > 0 && measured > 0) l.compliance = std::clamp(measured, 0.1 * l.invMass, 10 * l.invMass);
        }
        if (alpha == 0) break;  // no descent along this sweep
    }
}

void ChainDynamics::estimateDamping(const sdk::RunState& state, const sdk::ForceField& forces) {
    // -dF/dv and -dT/dw of every link along one direction, by a forward difference in its
    // velocity and angular velocity together (one more evaluation): the soft forces' damping,
    // taken implicitly below. Moving both at once leaves each estimate unchanged for a damping
    // force at an offset point r: the linear probe adds no torque along e, (r x e) . e = 0.
    const double delta = 1e-4;  // m/s, rad/s: inside any saturation a damping law has
    const sdk::Vec3 e = sdk::Vec3::Ones().normalized();
    probe_ = state;
    for (const auto& c : chains_)
        for (int b : c.bodies) {
            probe_.bodies[b].linearVelocity += delta * e;
            probe_.bodies[b].angularVelocity += delta * e;
        }
    std::fill(probeWrenches_.begin(), probeWrenches_.end(), sdk::Wrench{});
    forces.evaluate(probe_, probeWrenches_);
    for (auto& c : chains_)
        for (int i = 0; i < c.links(); ++i) {
            const int b = c.bodies[i];
            c.damping[c.body(i)] = std::max(0.0, -(probeWrenches_[b].force - wrenches_[b].force).dot(e) / delta);
            c.angularDamping[c.body(i)] = std::max(0.0, -(probeWrenches_[b].torque - wrenches_[b].torque).dot(e) / delta);
        }
}

std::vector<std::pair<std::string, double>> ChainDynamics::phaseSeconds() const {
    return {{"forces", tForces_}, {"selection", tSelect_}, {"accelerations", tAccel_}, {"contact_detection", tDetect_},
            {"contact_response", tSolve_}, {"integration", tIntegrate_}};
}

void ChainDynamics::doStep(sdk::RunState& state, const sdk::ForceField& forces, double h) {
    using Clock = std::chrono::steady_clock;
    auto mark = Clock::now();
    auto lap = [&](double& total) {
        const auto now = Clock::now();
        total += std::chrono::duration<double>(now - mark).count();
        mark = now;
    };
    std::fill(wrenches_.begin(), wrenches_.end(), sdk::Wrench{});
    forces.evaluate(state, wrenches_);
    if (o_.implicitDamping) estimateDamping(state, forces);
    lap(tForces_);
    for (auto& c : chains_) {
        if (o_.implicitDamping || o_.linkDrag > 0) {  // backward Euler in the damping: added inertia h D
            if (o_.implicitDamping)  // the soft forces'
                for (std::size_t b = c.freeBase ? 0 : 1; b < c.damping.size(); ++b) c.addedMass[b] = h * c.damping[b], c.addedRot[b] = h * c.angularDamping[b];
            if (o_.linkDrag > 0)  // the link drag's, c m
                for (int i = 0; i < c.links(); ++i)
                    c.addedMass[c.body(i)] = (o_.implicitDamping ? c.addedMass[c.body(i)] : 0.0) + h * o_.linkDrag * model_.bodies[c.bodies[i]].mass;
            c.adaptive->dca().setAddedInertia(c.addedMass, c.addedRot);
        }
        const int n = c.model.dof();
        const Eigen::Matrix3d Rt = c.base.orientation.conjugate().toRotationMatrix();
        // Link wrenches (world, at the com) as spatial forces at the link origins (model frame);
        // a free head's at the base origin (fext[0]).
        for (int i = 0; i < c.links(); ++i) {
            const sdk::Wrench& w = wrenches_[c.bodies[i]];
            const Eigen::Vector3d f = Rt * (o_.linkDrag > 0 ? sdk::Vec3(w.force - o_.linkDrag * model_.bodies[c.bodies[i]].mass *
                                                                                      state.bodies[c.bodies[i]].linearVelocity)
                                                             : w.force);
            const Eigen::Vector3d com = c.frames[i].linear() * c.com(i);
            c.fext[c.body(i)].head<3>() = Rt * w.torque + com.cross(f);
            c.fext[c.body(i)].tail<3>() = f;
        }
        // Joint damping, implicit: armature h c with tau = -c qdot (see Dca::setArmature).
        c.tau = -o_.jointDamping * c.qd;
        if (c.steps == 0 || h != c.armatureStep) {
            c.adaptive->dca().setArmature(Eigen::VectorXd::Constant(n, h * o_.jointDamping));
            c.armatureStep = h;
        }
        lap(tForces_);
        const bool penalty = o_.penaltyStiffness > 0;
        if (penalty) {  // contacts depend on positions only: found once, before the accelerations
            contacts_.clear();
            const double margin = o_.contactMargin;
            findContacts(c, state, h, std::max(0.0, o_.penaltyDistance - margin));
            penaltyForces(c);
            std::erase_if(contacts_, [&](const ContactPoint& cp) { return cp.gap > (margin > 0 ? margin : c.shell[cp.link]); });
            lap(tDetect_);
        }
        selectJoints(c);
        lockJoints(c);
        lap(tSelect_);
        if (c.freeBase) {
            // Semi-implicit Euler for the base too: w += h dw/dt, v_o += h (classical
            // acceleration of the origin = baseAcc.tail + w x v_o, Dca::forwardDynamics).
            c.adaptive->dca().forwardDynamics(c.baseState, c.q, c.qd, c.tau, c.selection.rigid, c.fext, c.qdd, c.baseAcc);
            auto& t = c.baseState.twist;
            const Eigen::Vector3d vdot = c.baseAcc.tail<3>() + t.head<3>().cross(t.tail<3>());
            t.head<3>() += h * c.baseAcc.head<3>();
            t.tail<3>() += h * vdot;
        } else {
            c.adaptive->reducedAccelerations(c.q, c.qd, c.tau, c.selection, c.qdd, &c.fext);
        }
        for (int j = 0; j < n; ++j)
            if (c.selection.active[j]) c.qd[j] += h * c.qdd[j];
        lap(tAccel_);
        if (!penalty) {
            contacts_.clear();
            if (c.arm) findArmContacts(c, state, h);
            else findContacts(c, state, h);
        }
        findLimits(c, h);
        if (!c.mimics.empty()) findMimics(c, h);
        lap(tDetect_);
        solveContacts(c, h);
        lap(tSolve_);
        for (int j = 0; j < n; ++j) {
            if (!c.selection.active[j]) continue;
            c.q[j] += h * c.qd[j];
            const sdk::Joint& jt = model_.joints[c.joints[j]];
            if (!jt.limited || jt.type == sdk::JointType::Continuous) continue;
            // Position only: zeroing the rate here would jolt everything hanging on the joint.
            c.q[j] = std::clamp(c.q[j], jt.lower - c.q0[j], jt.upper - c.q0[j]);
        }
        for (const auto& m : c.mimics)  // a mimic is put where its source says (its rate was held by findMimics)
            c.q[m.dof] = m.ratio * (c.q0[m.source] + c.q[m.source]) + m.offset - c.q0[m.dof];
        if (c.freeBase) {  // origin += h v_o; orientation by the exponential map of h w, renormalised
            auto& b = c.baseState;
            b.pose.translation() += h * b.twist.tail<3>();
            const Eigen::Vector3d turn = h * b.twist.head<3>();
            const double angle = turn.norm();
            if (angle > 0) {
                const Eigen::Quaterniond r = Eigen::Quaterniond(Eigen::AngleAxisd(angle, turn / angle)) *
                                             Eigen::Quaterniond(b.pose.linear());
                b.pose.linear() = r.normalized().toRotationMatrix();
            }
        }
        positions(c);
        velocities(c, c.qd);
        writeState(c, state);
        for (const auto& cp : contacts_) {
            if (cp.lambda <= 0) continue;
            sdk::Contact ct;  // normal from A to B, A the lower index
            const int link = c.bodies[cp.link];
            ct.bodyA = std::min(link, cp.obstacle);
            ct.bodyB = std::max(link, cp.obstacle);
            ct.point = cp.worldPoint;
            ct.normal = (cp.obstacle < link ? 1.0 : -1.0) * (c.base.orientation * cp.normal);
            ct.depth = std::max(0.0, -cp.gap);
            state.contacts.push_back(ct);
        }
        ++c.steps;
        lap(tIntegrate_);
    }
}

sdk::ProviderInfo ChainDynamicsProvider::info() const {
    sdk::ProviderInfo i;
    i.name = "articulated";
    i.version = PROTOPLAN_PLUGIN_VERSION;
    i.summary = "chains and trees of links in reduced coordinates: Featherstone's divide-and-conquer dynamics, full or "
                "adaptive (Redon), impulse contacts on the hybrid body, joint limits";
    using sdk::ParamType;
    i.parameters = {
        sdk::param("gravity", ParamType::Vec3, "gravitational acceleration").withDefault({0, 0, 0}).inUnit("m/s^2"),
        sdk::param("joint_damping", ParamType::Double, "viscous joint damping, tau = -c qdot")
            .withDefault(0.0).range(0, 1e6).inUnit("N m s/rad"),
        sdk::param("adaptive", ParamType::Enum, "off: full DCA; threshold: joints until the remaining motion <= "
                                                "epsilon; count: the active_joints joints with most motion")
            .withDefault("off").oneOf({"off", "threshold", "count"}),
        sdk::param("epsilon", ParamType::Double, "threshold mode: motion left unsimulated")
            .withDefault(0.0).range(0, 1e12).inUnit("(rad/s^2)^2"),
        sdk::param("active_joints", ParamType::Int, "count mode: number of active joints").withDefault(-1).range(-1, 1000000),
        sdk::param("metric", ParamType::Enum, "what ranks the joints: acceleration, velocity or their sum")
            .withDefault("acceleration").oneOf({"acceleration", "velocity", "sum"}),
        sdk::param("metrics", ParamType::Enum, "how the motion metrics are computed: full_pass (one full DCA pass, exact) or "
                                               "forces (Redon's quadratic forms in the handle forces, evaluated where the "
                                               "selection descends)")
            .withDefault("full_pass").oneOf({"full_pass", "forces"}),
        sdk::param("metric_refresh", ParamType::Enum, "metrics forces: which cached forms are recomputed: changed (every node "
                                                      "above a changed input; exact) or rigid (Redon's: a rigidified subtree "
                                                      "keeps its forms, turned with it; its velocity-product forces go stale)")
            .withDefault("changed").oneOf({"changed", "rigid"}),
        sdk::param("reprioritize_every", ParamType::Int, "steps between re-selections of the active joints")
            .withDefault(1).range(1, 100000),
        sdk::param("contact_iterations", ParamType::Int, "impulse sweeps per step, at most").withDefault(30).range(1, 1000),
        sdk::param("contact_margin", ParamType::Double, "speculative contact distance; 0 = the link's shell radius")
            .withDefault(0.0).range(0, 10).inUnit("m"),
        sdk::param("contact_skin", ParamType::Double, "clearance kept between each link's shell and the obstacles (a planning "
                                                    "margin; it also absorbs the chord of motions between recorded states)")
            .withDefault(0.0).range(0, 1).inUnit("m"),
        sdk::param("push_out", ParamType::Double, "fraction of a penetration removed per step").withDefault(0.2).range(0, 1),
        sdk::param("link_drag", ParamType::Double, "viscous drag on every link's centre of mass, F = -c m v (friction and air, "
                                                 "taken implicitly)").withDefault(0.0).range(0, 1e6).inUnit("1/s"),
        sdk::param("penalty_stiffness", ParamType::Double, "k of penalty contacts (SPEC 2's k N d) within penalty_distance of "
                                                         "each link's shell; 0 = none (impulses alone)")
            .withDefault(0.0).range(0, 1e9).inUnit("N/m"),
        sdk::param("penalty_damping", ParamType::Double, "damping of penalty contacts on the approach speed")
            .withDefault(0.0).range(0, 1e9).inUnit("N s/m"),
        sdk::param("penalty_distance", ParamType::Double, "band beyond the shell (and its contact_skin) where penalty forces act")
            .withDefault(0.0).range(0, 1).inUnit("m"),
        sdk::param("implicit_damping", ParamType::Bool, "take the soft forces' damping (-dF/dv, estimated per link by a "
                                                        "difference) implicitly, so that stiff pulls on light links stay stable")
            .withDefault(true),
        sdk::param("feed_always_active", ParamType::Bool, "adaptive modes keep prismatic joints (a chain's feed) active")
            .withDefault(true)};
    i.capabilities = {"chain", "contacts", "joint_limits"};
    return i;
}

std::unique_ptr<sdk::Dynamics> ChainDynamicsProvider::create(const sdk::SceneModel& model, const sdk::ParamValues& params,
                                                             sdk::Diagnostics& diag) const {
    for (const auto& r : model.robots)
        if (r.type != "chain" && r.type != "arm") {
            diag.error("", "dynamics \"articulated\" simulates robots of type chain and arm (a URDF arm in reduced coordinates); "
                           "robot \"" + r.name + "\" is of type " + r.type +
                           (r.type == "articulated" ? " (give it \"coordinates\": \"reduced\", or use dynamics \"rigid\")" : ""));
            return nullptr;
        }
    ChainDynamicsOptions o;
    o.gravity = params.getVec3("gravity");
    o.jointDamping = params.getDouble("joint_damping");
    const std::string a = params.getString("adaptive");
    o.adaptive = a == "threshold" ? ChainDynamicsOptions::Adaptive::Threshold
               : a == "count"     ? ChainDynamicsOptions::Adaptive::Count
                                  : ChainDynamicsOptions::Adaptive::Off;
    o.epsilon = params.getDouble("epsilon");
    o.activeJoints = int(params.getInt("active_joints"));
    if (o.adaptive == ChainDynamicsOptions::Adaptive::Count && o.activeJoints < 0) {
        diag.error("/active_joints", "adaptive \"count\" needs active_joints (a number of joints >= 0)");
        return nullptr;
    }
    const std::string m = params.getString("metric");
    o.metric = m == "velocity" ? AdaptiveDynamics::Metric::Velocity
             : m == "sum"      ? AdaptiveDynamics::Metric::Sum
                               : AdaptiveDynamics::Metric::Acceleration;
    o.metrics = params.getString("metrics") == "forces" ? AdaptiveDynamics::Metrics::Forces : AdaptiveDynamics::Metrics::FullPass;
    o.refresh = params.getString("metric_refresh") == "rigid" ? Dca::MetricRefresh::Rigid : Dca::MetricRefresh::Changed;
    o.reprioritizeEvery = int(params.getInt("reprioritize_every"));
    o.contactIterations = int(params.getInt("contact_iterations"));
    o.contactMargin = params.getDouble("contact_margin");
    o.pushOut = params.getDouble("push_out");
    o.contactSkin = params.getDouble("contact_skin");
    o.implicitDamping = params.getBool("implicit_damping");
    o.linkDrag = params.getDouble("link_drag");
    o.penaltyStiffness = params.getDouble("penalty_stiffness");
    o.penaltyDamping = params.getDouble("penalty_damping");
    o.penaltyDistance = params.getDouble("penalty_distance");
    if (o.penaltyStiffness > 0 && !(o.penaltyDistance > 0)) {
        diag.error("/penalty_distance", "penalty_stiffness needs penalty_distance > 0 (the band where the penalty acts, m)");
        return nullptr;
    }
    o.feedAlwaysActive = params.getBool("feed_always_active");
    if (o.penaltyStiffness > 0)
        for (const auto& r : model.robots)
            if (r.type == "arm") {
                diag.error("/penalty_stiffness", "penalty contacts are for chains and cables; arm \"" + r.name +
                                                     "\" takes its contacts by impulses only (leave penalty_stiffness at 0)");
                return nullptr;
            }
    auto chains = ChainDynamics::buildChains(model, diag);
    if (diag.hasErrors()) return nullptr;
    return std::make_unique<ChainDynamics>(model, o, std::move(chains));
}

}  // namespace protoplan::plugins::dynamics_articulated
