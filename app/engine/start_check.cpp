#include "engine/start_check.h"

#include "protoplan/mesh.h"
#include "protoplan/util/robot_kinematics.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

namespace protoplan::app {
namespace {

std::string mm(double m) {
    std::ostringstream os;
    os.precision(3);
    os << m * 1e3 << " mm";
    return os.str();
}

// The deepest contact of `pairs` at the world's poses, and how many contacts.
sdk::Contact deepest(sdk::CollisionWorld& world, const std::vector<sdk::BodyPair>& pairs, std::size_t& count) {
    sdk::CollisionRequest req;
    req.pairs = pairs;
    req.maxContactsPerPair = 1 << 16;
    sdk::CollisionResult res;
    world.collide(req, res);
    count = res.contacts.size();
    sdk::Contact best;
    best.depth = 0;
    for (const auto& c : res.contacts)
        if (c.depth >= best.depth) best = c;
    return best;
}

// Whether body `inner` (at `innerPose`) lies wholly inside the closed, solid body `outer`.
bool inside(const sdk::SceneModel& model, int inner, const sdk::Pose& innerPose, int outer, const sdk::Pose& outerPose) {
    const auto& o = model.bodies[std::size_t(outer)];
    const auto& i = model.bodies[std::size_t(inner)];
    if (!o.closed || o.hollow || !o.mesh || !i.mesh || i.mesh->vertices.empty()) return false;
    return sdk::containsPoint(*o.mesh, outerPose.inverseTransformPoint(innerPose.transformPoint(i.mesh->vertices.front())));
}

}  // namespace

bool checkStart(const sdk::SceneModel& model, sdk::CollisionWorld& world, const sdk::RunState& state, sdk::Diagnostics& diag,
                std::vector<std::string>& log) {
    const int before = diag.errorCount();
    world.update(state.poses());
    sdk::CollisionRequest req;
    req.computeContacts = false;
    sdk::CollisionResult res;
    world.collide(req, res);
    for (const auto& [a, b] : model.initialContactPairs) {
        const bool touching = std::find(res.collidingPairs.begin(), res.collidingPairs.end(), std::pair{a, b}) != res.collidingPairs.end();
        log.push_back("engine: \"" + model.bodies[a].name + "\" and \"" + model.bodies[b].name + "\" " +
                      (touching ? "start in contact (allowed: they may separate, never deepen)"
                                : "start apart; their contact allowance is not needed"));
    }
    // One error per robot and obstacle, naming the robot's bodies in collision (a chain's links).
    std::map<std::pair<int, int>, std::vector<int>> starts;
    for (const auto& [a, b] : res.collidingPairs) {
        if (std::find(model.initialContactPairs.begin(), model.initialContactPairs.end(), std::pair{a, b}) != model.initialContactPairs.end())
            continue;
        const int robotBody = model.bodies[a].role == sdk::BodyRole::Robot ? a : b;
        const int other = robotBody == a ? b : a;
        starts[{model.bodies[robotBody].robot, other}].push_back(robotBody);
    }
    for (auto& [key, bodies] : starts) {
        const auto [r, other] = key;
        std::sort(bodies.begin(), bodies.end());
        std::string which;
        if (model.robots[r].bodies.size() > 1) {
            which = bodies.size() > 1 ? " (bodies " : " (body ";
            for (std::size_t i = 0; i < bodies.size() && i < 5; ++i) which += (i ? ", \"" : "\"") + model.bodies[bodies[i]].name + "\"";
            if (bodies.size() > 5) which += " and " + std::to_string(bodies.size() - 5) + " more";
            which += ")";
        }
        std::vector<sdk::BodyPair> pairs;
        for (int b : bodies) pairs.emplace_back(std::min(b, other), std::max(b, other));
        std::size_t n = 0;
        const sdk::Contact c = deepest(world, pairs, n);
        std::ostringstream why;
        if (model.bodies[std::size_t(other)].robot == r)
            why << "robot \"" << model.robots[r].name << "\" starts in self-collision: its link \"" << model.bodies[other].name
                << "\" with its own";
        else
            why << "robot \"" << model.robots[r].name << "\" starts in collision with \"" << model.bodies[other].name << "\"";
        why << which
            << ": " << n << " contact" << (n == 1 ? "" : "s") << ", the deepest " << mm(c.depth) << " at (" << c.point.x() << ", "
            << c.point.y() << ", " << c.point.z() << ")";
        const bool self = model.bodies[std::size_t(other)].robot == r;
        for (int b : bodies)
            if (!self && inside(model, b, state.bodies[std::size_t(b)].pose, other, state.bodies[std::size_t(other)].pose)) {
                why << "; \"" << model.bodies[b].name << "\" lies wholly inside the closed surface of \"" << model.bodies[other].name
                    << "\", and a closed mesh is solid (if its inside is free space, a vessel or a room, give the obstacle \"hollow\": true)";
                break;
            }
        if (self) {
            // The SRDF names links as the URDF does, without the robot's "<name>/" prefix.
            const std::string prefix = model.robots[r].name + "/";  // (a structured binding: not captured, for clang 14)
            auto link = [&](int body) {
                const std::string& n = model.bodies[std::size_t(body)].name;
                return n.rfind(prefix, 0) == 0 ? n.substr(prefix.size()) : n;
            };
            why << ". Change its start (a start_configuration whose links are apart), or, where the two links may touch, "
                << "disable the pair in the SRDF (<disable_collisions link1=\"" << link(bodies.front()) << "\" link2=\"" << link(other)
                << "\" reason=\"...\"/>) or set the robot's \"self_collision\": false";
        }
        else
            why << ". Move its start pose, or allow it: \"allow_initial_contact\": [[\"" << model.bodies[bodies.front()].name << "\", \""
            << model.bodies[other].name << "\"]] (they may then separate, never deepen beyond scene.initial_contact_tolerance), or "
            << "\"allow_contact\" (they may overlap throughout)";
        diag.error("/scene/robots/" + std::to_string(r) + "/start", why.str());
    }
    return diag.errorCount() == before;
}

// The collisions of `pairs` at the world's current poses, the allowed initial contacts left out.
static sdk::CollisionResult collideBeyondAllowed(const sdk::SceneModel& model, sdk::CollisionWorld& world, std::vector<sdk::BodyPair> pairs) {
    const auto& allowed = model.initialContactPairs;
    std::erase_if(pairs, [&](const sdk::BodyPair& p) { return std::find(allowed.begin(), allowed.end(), p) != allowed.end(); });
    sdk::CollisionResult res;
    if (pairs.empty()) return res;
    sdk::CollisionRequest req;
    req.pairs = std::move(pairs);
    req.computeContacts = false;
    world.collide(req, res);
    return res;
}

bool checkGoals(const sdk::SceneModel& model, sdk::CollisionWorld& world, const sdk::RunState& state, sdk::Diagnostics& diag) {
    const int before = diag.errorCount();
    std::vector<sdk::Pose> poses = state.poses();
    for (std::size_t r = 0; r < model.robots.size(); ++r) {
        const auto& robot = model.robots[r];
        const std::string gptr = "/scene/robots/" + std::to_string(r) + "/goal";
        if (!robot.goal.configuration.empty()) {
            // A joint goal: the robot placed in that configuration must be free of its obstacles
            // and of itself, or no run can end there.
            const sdk::RobotKinematics kin(model, int(r));
            std::vector<double> q = kin.initial();
            for (const auto& [joint, x] : robot.goal.configuration)
                for (std::size_t k = 0; k < robot.joints.size(); ++k)
                    if (robot.joints[k] == joint) q[k] = x;
            kin.applyMimics(q);
            kin.poses(q, poses);
            world.update(poses);
            std::vector<sdk::BodyPair> pairs;
            for (const auto& p : model.collisionPairs)
                if (model.bodies[std::size_t(p.first)].robot == int(r) || model.bodies[std::size_t(p.second)].robot == int(r)) pairs.push_back(p);
            const sdk::CollisionResult res = collideBeyondAllowed(model, world, std::move(pairs));
            if (res.colliding()) {
                std::size_t n = 0;
                const sdk::Contact c = deepest(world, res.collidingPairs, n);
                std::string which;
                for (std::size_t i = 0; i < res.collidingPairs.size() && i < 4; ++i)
                    which += std::string(i ? ", \"" : "\"") + model.bodies[std::size_t(res.collidingPairs[i].first)].name + "\" with \"" +
                             model.bodies[std::size_t(res.collidingPairs[i].second)].name + "\"";
                if (res.collidingPairs.size() > 4) which += " and " + std::to_string(res.collidingPairs.size() - 4) + " more pairs";
                diag.error(gptr, "the goal configuration of robot \"" + robot.name + "\" is in collision (" + which + "; " +
                                     std::to_string(n) + " contacts, the deepest " + mm(c.depth) +
                                     "): no run can end there; choose another configuration (or allow the pair: scene.allow_contact)");
            }
            poses = state.poses();
            continue;
        }
        if (robot.goal.endOfPath || robot.goal.attachedTo >= 0) continue;
        // A rigid part's goal pose: the body placed there must not be in collision.
        if (robot.bodies.size() == 1 && robot.joints.empty() && !robot.properties.deformable) {
            const int b = robot.bodies.front();
            const sdk::Pose goal{robot.goal.position, robot.goal.hasOrientation ? robot.goal.orientation : robot.start.orientation};
            poses[std::size_t(b)] = goal * robot.referenceFrame.inverse();
            world.update(poses);
            const sdk::CollisionResult res = collideBeyondAllowed(model, world, model.pairsOf(b));
            if (res.colliding()) {
                std::size_t n = 0;
                const sdk::Contact c = deepest(world, res.collidingPairs, n);
                const auto& p = res.collidingPairs.front();
                const int other = p.first == b ? p.second : p.first;
                diag.error(gptr, "the goal pose of robot \"" + robot.name + "\" is in collision with \"" + model.bodies[std::size_t(other)].name +
                                     "\" (" + std::to_string(n) + " contacts, the deepest " + mm(c.depth) +
                                     "): no run can reach it; move the goal (its position is that of the mesh-frame origin)");
            }
            poses[std::size_t(b)] = state.bodies[std::size_t(b)].pose;
            continue;
        }
        // An arm's (or chain's) goal beyond the reach of its links: the sum of the distances
        // between consecutive joints from the base to the reference frame (and prismatic travel).
        if (robot.joints.empty()) continue;
        std::map<int, int> jointOf;  // child body -> joint
        for (int j : robot.joints) jointOf[model.joints[std::size_t(j)].child] = j;
        double reach = 0;
        sdk::Vec3 from = robot.reference(state.bodies[std::size_t(robot.referenceBody)].pose).position, base = from;
        int body = robot.referenceBody;
        bool based = false;  // the walk ends at a joint to the world or a carrier (a free head has none)
        for (std::size_t hops = 0; hops <= robot.joints.size(); ++hops) {
            const auto it = jointOf.find(body);
            if (it == jointOf.end()) break;
            const sdk::Joint& j = model.joints[std::size_t(it->second)];
            const sdk::Pose parent = j.parent >= 0 ? state.bodies[std::size_t(j.parent)].pose : sdk::Pose{};
            const sdk::Vec3 p = (parent * j.origin).position;
            reach += (from - p).norm();
            if (j.type == sdk::JointType::Prismatic) reach += j.limited ? std::max(std::abs(j.lower), std::abs(j.upper)) : 1e30;
            from = base = p;
            if (j.parent < 0 || model.bodies[std::size_t(j.parent)].robot != int(r)) {
                based = true;
                break;
            }
            body = j.parent;
        }
        if (!based) continue;
        const double far = (robot.goal.position - base).norm();
        if (far > reach + robot.goal.positionTolerance + 1e-9) {
            std::ostringstream os;
            os << "the goal of robot \"" << robot.name << "\" is " << far << " m from its base, and its links reach at most " << reach
               << " m (the sum of the distances between its joints out to the reference frame): out of reach; move the goal or the base";
            diag.error(gptr + "/position", os.str());
        }
    }
    world.update(state.poses());
    return diag.errorCount() == before;
}

}  // namespace protoplan::app
