#include "verify/verifier.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

namespace protoplan::app {
namespace {

std::string describePairs(const sdk::SceneModel& model, const std::vector<sdk::BodyPair>& pairs) {
    std::string out;
    for (const auto& [a, b] : pairs)
        out += (out.empty() ? "" : ", ") + ("\"" + model.bodies[a].name + "\" with \"" + model.bodies[b].name + "\"");
    return out;
}

// Where the pairs found colliding touch deepest, re-asked with contacts (only on a violation).
std::string deepestContact(sdk::CollisionWorld& world, const std::vector<sdk::BodyPair>& pairs) {
    sdk::CollisionRequest req;
    req.pairs = pairs;
    req.computeContacts = true;
    req.maxContactsPerPair = 1 << 20;
    sdk::CollisionResult res;
    world.collide(req, res);
    const sdk::Contact* deepest = nullptr;
    for (const auto& c : res.contacts)
        if (!deepest || c.depth > deepest->depth) deepest = &c;
    if (!deepest) return "";
    std::ostringstream out;
    out << " (" << res.contacts.size() << " contact" << (res.contacts.size() == 1 ? "" : "s") << ", deepest "
        << deepest->depth * 1e3 << " mm at (" << deepest->point.x() << ", " << deepest->point.y() << ", "
        << deepest->point.z() << "))";
    return out.str();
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
// link gliding round a curved surface would cut the chord into it). A free-base chain (a cable
// pulled by its head) is not: through its joints, the head's turn in mid-interval would swing
// the whole length about the head (a 0.05 rad turn of the head of a 4 m cable moves its tail by
// millimetres off its true path), so each of its links moves rigidly, as any free body (linear
// position, slerp orientation), erring by its own chord only (s^2 / 8R for a link moving s
// round a curve of radius R).
struct ChainInterpolation {
    struct Link {
        int body, joint, column;  // body, its joint in SceneModel::joints, the joint's column in the trajectory
        sdk::Pose rest;           // the body's mesh frame in its joint frame, as at the start
    };
    struct Chain {
        std::vector<Link> links;  // the jointed links, from the base
    };
    std::vector<Chain> chains;

    ChainInterpolation(const sdk::SceneModel& model, const Trajectory& t) {
        for (const auto& r : model.robots) {
            if (!r.properties.reducedCoordinates || r.bodies.empty()) continue;
            if (r.joints.size() != r.bodies.size()) continue;  // a free base (or no chain of ours): links move rigidly
            Chain c;
            for (std::size_t k = 0; k < r.joints.size(); ++k) {
                const auto& name = model.joints[r.joints[k]].name;
                const auto it = std::find(t.joints.begin(), t.joints.end(), name);
                if (it == t.joints.end()) break;
                const sdk::Joint& j = model.joints[r.joints[k]];
                const sdk::Pose parentStart = j.parent >= 0 ? model.bodies[j.parent].initialPose : sdk::Pose{};
                c.links.push_back({r.bodies[k], r.joints[k], int(it - t.joints.begin()),
                                   (parentStart * j.origin).inverse() * model.bodies[j.child].initialPose});
            }
            if (c.links.size() == r.joints.size()) chains.push_back(std::move(c));
        }
    }
    // poses[] of the chains' links at fraction u from a to b (other bodies untouched).
    void apply(const sdk::SceneModel& model, const TrajectoryState& a, const TrajectoryState& b, double u,
               std::vector<sdk::Pose>& poses) const {
        for (const auto& chain : chains) {
            const auto& links = chain.links;
            for (std::size_t i = 0; i < links.size(); ++i) {
                const sdk::Joint& j = model.joints[links[i].joint];
                double d = b.joints[links[i].column] - a.joints[links[i].column];
                if (j.type == sdk::JointType::Continuous) d = std::remainder(d, 2 * M_PI);
                const double q = a.joints[links[i].column] + u * d - j.initialPosition;
                const sdk::Pose base = j.parent >= 0 ? poses[j.parent] : sdk::Pose{};  // links come parents first
                const sdk::Vec3 axis = j.axis.normalized();
                const sdk::Pose motion = j.type == sdk::JointType::Prismatic
                                             ? sdk::Pose{axis * q, sdk::Quat::Identity()}
                                             : sdk::Pose{sdk::Vec3::Zero(), sdk::Quat(Eigen::AngleAxisd(q, axis))};
                poses[links[i].body] = base * j.origin * motion * links[i].rest;
            }
        }
    }
};

// The deforming bodies of a trajectory: their recorded vertices into the collision world, and
// their mesh edges against the strain limit of a material_limits constraint on their robot.
struct Deformables {
    struct Body {
        int body = -1, column = -1;  // body index, index into Trajectory::deformable / TrajectoryState::vertices
        double strainLimit = 0;  // 0: none
        std::vector<std::pair<int, int>> edges;
        std::vector<double> rest;
    };
    std::vector<Body> bodies;
    std::vector<sdk::Vec3> local;

    Deformables(const sdk::SceneModel& model, const Trajectory& t, std::vector<std::string>& errors) {
        for (std::size_t c = 0; c < t.deformable.size(); ++c) {
            const int b = model.findBody(t.deformable[c]);
            if (b < 0 || !model.bodies[b].mesh || model.bodies[b].robot < 0) {
                errors.push_back("deformable body \"" + t.deformable[c] + "\" of the trajectory is no robot body of the study");
                continue;
            }
            Body d;
            d.body = b;
            d.column = int(c);
            const auto& robot = model.robots[model.bodies[b].robot];
            for (const auto& spec : model.constraints)
                if (spec.type == "material_limits" && spec.params.has("robot") && spec.params.getString("robot") == robot.name &&
                    spec.params.has("stress_limit"))
                    d.strainLimit = spec.params.getDouble("stress_limit");
            const auto& mesh = *model.bodies[b].mesh;
            std::set<std::pair<int, int>> seen;
            for (const auto& tri : mesh.triangles)
                for (int k = 0; k < 3; ++k) {
                    const int u = int(tri[k]), w = int(tri[(k + 1) % 3]);
                    const std::pair<int, int> e{std::min(u, w), std::max(u, w)};
                    if (seen.insert(e).second) {
                        d.edges.push_back(e);
                        d.rest.push_back((mesh.vertices[e.first] - mesh.vertices[e.second]).norm());
                    }
                }
            bodies.push_back(std::move(d));
        }
        for (const auto& d : bodies)
            for (std::size_t i = 0; i < t.states.size(); ++i)
                if (std::size_t(d.column) >= t.states[i].vertices.size() ||
                    t.states[i].vertices[d.column].size() != model.bodies[d.body].mesh->vertices.size()) {
                    errors.push_back("state " + std::to_string(i) + " has no vertices for the " +
                                     std::to_string(model.bodies[d.body].mesh->vertices.size()) + " vertices of \"" +
                                     model.bodies[d.body].name + "\"");
                    break;
                }
    }
    // Vertices at fraction u from state a to b (u = 1: b's own), into the world, with `poses`.
    void apply(sdk::CollisionWorld& world, const TrajectoryState& a, const TrajectoryState& b, double u,
               const std::vector<sdk::Pose>& poses) {
        for (const auto& d : bodies) {
            const auto& va = a.vertices[d.column];
            const auto& vb = b.vertices[d.column];
            local.resize(vb.size());
            for (std::size_t k = 0; k < vb.size(); ++k)
                local[k] = poses[d.body].inverseTransformPoint(u >= 1 ? vb[k] : sdk::Vec3(va[k] + u * (vb[k] - va[k])));
            world.updateVertices(d.body, local);
        }
    }
    double motion(const TrajectoryState& a, const TrajectoryState& b) const {
        double m = 0;
        for (const auto& d : bodies)
            for (std::size_t k = 0; k < a.vertices[d.column].size(); ++k)
                m = std::max(m, (b.vertices[d.column][k] - a.vertices[d.column][k]).norm());
        return m;
    }
    bool deforms(int body) const {
        return std::any_of(bodies.begin(), bodies.end(), [&](const Body& d) { return d.body == body; });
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
    Deformables deformables(model, t, rep.errors);
    if (!deformables.bodies.empty() && !world.capabilities().deformable)
        rep.errors.push_back("the collision backend cannot follow deforming meshes; verify with one that can (fcl)");
    if (!rep.errors.empty()) return rep;
    for (const auto& d : deformables.bodies) rep.edgesChecked += d.strainLimit > 0 ? d.edges.size() : 0;
    auto check = [&](const std::vector<sdk::Pose>& p, const std::string& where) {
        ++rep.samples;
        world.update(p);
        world.collide(req, res);
        bad.clear();
        for (const auto& pr : res.collidingPairs)
            if (!isSuspended(pr)) bad.push_back(pr);
        if (bad.empty()) return false;
        rep.violations.push_back(where + ": " + describePairs(model, bad) + " collide" + deepestContact(world, bad));
        return true;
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
                if (!deformables.deforms(int(i))) motion = std::max(motion, vertexMotion(model.bodies[i], prev.poses[i], s.poses[i]));
            motion = std::max(motion, deformables.motion(prev, s));
            const int n = std::max(1, int(std::ceil(motion / rep.resolution)));
            for (int j = 1; j < n; ++j) {
                const double u = double(j) / n;
                for (std::size_t i = 0; i < poses.size(); ++i) poses[i] = sdk::interpolate(prev.poses[i], s.poses[i], u);
                chains.apply(model, prev, s, u, poses);
                deformables.apply(world, prev, s, u, poses);
                std::ostringstream w;
                w << "between steps " << prev.step << " and " << s.step << " (fraction " << u << ")";
                if (check(poses, w.str())) break;  // one report per motion
            }
        }
        std::ostringstream where;
        where << "step " << s.step << " (t = " << s.time << " s)";
        ++rep.states;
        deformables.apply(world, s, s, 1.0, s.poses);
        check(s.poses, where.str());
        for (const auto& d : deformables.bodies) {
            if (d.strainLimit <= 0) continue;
            const auto& v = s.vertices[d.column];
            double worst = 0;
            std::size_t worstEdge = 0;
            for (std::size_t e = 0; e < d.edges.size(); ++e) {
                const double strain = std::abs((v[d.edges[e].first] - v[d.edges[e].second]).norm() - d.rest[e]) / d.rest[e];
                if (strain > worst) {
                    worst = strain;
                    worstEdge = e;
                }
            }
            rep.worstStrainRatio = std::max(rep.worstStrainRatio, worst / d.strainLimit);
            if (worst > d.strainLimit + options.strainTolerance) {
                std::ostringstream v2;
                v2 << where.str() << ": edge " << d.edges[worstEdge].first << "-" << d.edges[worstEdge].second << " of \""
                   << model.bodies[d.body].name << "\" strained " << worst << ", beyond its material limit " << d.strainLimit;
                rep.violations.push_back(v2.str());
            }
        }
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
