#include "verify/verifier.h"
#include "engine/thread_cpu_clock.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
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

std::string mm(double metres) {
    std::ostringstream os;
    os << metres * 1e3 << " mm";
    return os.str();
}

std::string at(const sdk::Vec3& p) {
    std::ostringstream os;
    os << "(" << p.x() << ", " << p.y() << ", " << p.z() << ")";
    return os.str();
}

// Bound on vertex motion under interpolate(): translation of the origin plus rotation angle
// times the farthest vertex from the origin (`reach`).
double vertexMotion(double reach, const sdk::Pose& a, const sdk::Pose& b) {
    return (b.position - a.position).norm() + sdk::angleBetween(a.orientation, b.orientation) * reach;
}

// The same bound for the shortcut's proofs, with the angle from atan2 (acos loses small angles:
// a turn of 1e-8 rad reads as 0). Every point of the convex hull of a body's vertices moves at
// most this far from pose a to pose b: |dx + (Rb - Ra) r| <= |dx| + 2 sin(theta/2) |r|.
double displacement(double reach, const sdk::Pose& a, const sdk::Pose& b) {
    const sdk::Quat r = a.orientation.conjugate() * b.orientation;
    const double turn = 2 * std::atan2(r.vec().norm(), std::abs(r.w()));
    return (b.position - a.position).norm() + turn * reach;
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
            // Parents first (an arm's URDF need not list its joints so); a fixed joint (an arm's
            // base) has no column and holds its child where its parent puts it.
            std::vector<std::size_t> order;
            std::vector<char> placed(r.joints.size(), 0);
            for (bool progress = true; progress;) {
                progress = false;
                for (std::size_t k = 0; k < r.joints.size(); ++k) {
                    if (placed[k]) continue;
                    const int parent = model.joints[r.joints[k]].parent;
                    bool ready = parent < 0 || model.bodies[parent].robot != model.bodies[model.joints[r.joints[k]].child].robot;
                    for (std::size_t i = 0; i < order.size() && !ready; ++i) ready = model.joints[r.joints[order[i]]].child == parent;
                    if (!ready) continue;
                    placed[k] = 1, progress = true;
                    order.push_back(k);
                }
            }
            for (std::size_t k : order) {
                const sdk::Joint& j = model.joints[r.joints[k]];
                const auto it = std::find(t.joints.begin(), t.joints.end(), j.name);
                if (it == t.joints.end() && j.type != sdk::JointType::Fixed) break;
                const sdk::Pose parentStart = j.parent >= 0 ? model.bodies[j.parent].initialPose : sdk::Pose{};
                c.links.push_back({j.child, r.joints[k], it == t.joints.end() ? -1 : int(it - t.joints.begin()),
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
                const int col = links[i].column;
                double d = col >= 0 ? b.joints[col] - a.joints[col] : 0.0;
                if (j.type == sdk::JointType::Continuous) d = std::remainder(d, 2 * M_PI);
                const double q = col >= 0 ? a.joints[col] + u * d - j.initialPosition : 0.0;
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

struct TrajectoryVerifier::Impl {
    const sdk::SceneModel& model;
    sdk::CollisionWorld& world;
    VerifyOptions options;
    VerifyReport rep;
    std::unique_ptr<ChainInterpolation> chains;
    std::unique_ptr<Deformables> deformables;
    std::vector<double> reach;  ///< per body: its farthest vertex from the mesh-frame origin
    struct Exempt {
        sdk::BodyPair pair;
        double initialDepth = 0;
        bool released = false;
    };
    std::vector<Exempt> exempt;
    double tolerance = 1e-5;  ///< growth an exempt pair may show
    bool started = false;
    TrajectoryState previous;
    std::vector<sdk::Pose> poses;
    sdk::CollisionResult res;
    std::chrono::steady_clock::duration spent{};

    Impl(const sdk::SceneModel& m, const Trajectory& t, sdk::CollisionWorld& w, const VerifyOptions& o)
        : model(m), world(w), options(o) {
        if (t.bodies.size() != model.bodies.size()) {
            rep.errors.push_back("the trajectory has " + std::to_string(t.bodies.size()) + " bodies, the study " +
                                 std::to_string(model.bodies.size()));
            return;
        }
        for (std::size_t i = 0; i < t.bodies.size(); ++i)
            if (t.bodies[i] != model.bodies[i].name)
                rep.errors.push_back("body " + std::to_string(i) + " is \"" + t.bodies[i] + "\" in the trajectory but \"" +
                                     model.bodies[i].name + "\" in the study");
        if (!rep.errors.empty()) return;
        chains = std::make_unique<ChainInterpolation>(model, t);
        deformables = std::make_unique<Deformables>(model, t, rep.errors);
        if (!deformables->bodies.empty() && !world.capabilities().deformable)
            rep.errors.push_back("the collision backend cannot follow deforming meshes; verify with one that can (fcl)");
        for (const auto& d : deformables->bodies) rep.edgesChecked += d.strainLimit > 0 ? d.edges.size() : 0;
        for (const auto& j : model.joints) rep.jointsChecked += j.type == sdk::JointType::Revolute && j.limited;
        reach.assign(model.bodies.size(), 0.0);
        for (std::size_t i = 0; i < model.bodies.size(); ++i)
            if (model.bodies[i].mesh)
                for (const auto& v : model.bodies[i].mesh->vertices) reach[i] = std::max(reach[i], v.norm());
        tolerance = model.initialContactTolerance;
        poses.resize(model.bodies.size());
        // PROTOPLAN_VERIFY_EXHAUSTIVE (undocumented): every pair at every sample, to compare.
        shortcut = options.shortcut && std::getenv("PROTOPLAN_VERIFY_EXHAUSTIVE") == nullptr;
        setUpShortcut();
    }

    bool ready() const { return rep.errors.empty(); }

    static std::string between(const TrajectoryState& prev, const TrajectoryState& s, double u) {
        std::ostringstream w;
        w << "between steps " << prev.step << " and " << s.step << " (fraction " << u << ")";
        return w.str();
    }

    // The motion's sub-samples, every pair tested at every one (VerifyOptions::shortcut false).
    void motionExhaustive(const TrajectoryState& prev, const TrajectoryState& s, int n) {
        for (int j = 1; j < n; ++j) {
            const double u = double(j) / n;
            for (std::size_t i = 0; i < poses.size(); ++i) poses[i] = sdk::interpolate(prev.poses[i], s.poses[i], u);
            chains->apply(model, prev, s, u, poses);
            deformables->apply(world, prev, s, u, poses);
            world.update(poses);
            if (check(between(prev, s, u), s.step, prev.time + u * (s.time - prev.time), u)) break;  // one report per motion
        }
    }

    // ---- The shortcut (conservative advancement over the same samples) ----
    //
    // The samples stay those of the exhaustive check (j / n, n from the fastest point); what
    // changes is which pairs are tested at each. A pair is left out at a sample when it is
    // proven apart there. Every point of a rigid body moves at most |dx| + angle * reach (its
    // farthest vertex from its mesh-frame origin) from one pose to another, so a pair is apart
    // at a sample when, at some pose of the motion where the pair was at least L apart (its
    // start, its end, or an earlier sample), the two bodies' points move less than L between that
    // pose and the sample's. The lower bounds L, cheapest first:
    //  - the bodies' world boxes, grown by how far each can have moved, do not meet;
    //  - no triangle's box of one body (the SDK's hierarchy of its mesh) meets the other's box
    //    grown by L (then every point of the one is more than L from every point of the other);
    //  - the backend's exact distance (FCL's mesh-mesh distance), where those do not suffice.
    // A pair with a deforming body, an exempt pair still in contact, or one at distance 0 (or
    // within the floating-point margin) is tested at every sample, as before. The first sample
    // at which any pair collides is therefore the same, with the same pairs and contacts: the
    // verdict and the violations do not change, only the count of collision checks (a sample at
    // which every pair is proven apart needs none; one that needs some tests only those).
    bool shortcut = true;
    std::vector<sdk::BodyPair> pairs;       ///< model.collisionPairs, sorted (the broad phase's order)
    std::vector<char> pairRigid;            ///< per pair: neither body deforms, both have meshes
    std::vector<double> pairMargin;         ///< per pair: m, floating-point allowance of its proofs
    std::vector<int> pairMesh;              ///< per pair: the body whose triangles are asked (the larger mesh)
    std::vector<sdk::Aabb> localBox;        ///< per body: its vertices' box, mesh frame
    std::vector<char> jointInterpolated;    ///< per body: a link of a chain moved through its joints
    // What is known of a pair at a recorded state: apart by at least `lower` (m); `exact`: that is
    // the backend's distance; `failed`: the triangle test could not show this much; `free`: the
    // caller's collision test found it free there (KnownPair), so the state's test leaves it out.
    struct Bound {
        double lower = 0;
        bool exact = false;
        bool free = false;
        double failed = std::numeric_limits<double>::infinity();
    };
    std::vector<Bound> boundPrev, boundNext;  ///< per pair, at the previous state / at this one
    std::vector<std::vector<sdk::Pose>> samplePoses;
    std::vector<double> fromStart, toEnd;   ///< [j * bodies + i]: bound of body i's motion from sample 0 to j / j to n
    std::vector<double> sweep;              ///< per body: most it moves from the start over the motion
    std::vector<sdk::Aabb> boxStart, boxEnd;
    std::vector<char> due;                  ///< [c * (n + 1) + j]: candidate c must be tested at sample j
    std::vector<int> candidates;            ///< pairs whose swept boxes meet
    std::vector<int> remaining;             ///< per candidate: samples still due
    std::vector<char> tight;                ///< per candidate: an exact distance did not pay off in this motion
    std::vector<char> moving;               ///< per body: not still over the motion

    void setUpShortcut() {
        const std::size_t nb = model.bodies.size();
        localBox.assign(nb, sdk::Aabb{});
        for (std::size_t i = 0; i < nb; ++i)
            if (model.bodies[i].mesh)
                for (const auto& v : model.bodies[i].mesh->vertices) localBox[i].extend(v);
        jointInterpolated.assign(nb, 0);
        for (const auto& c : chains->chains)
            for (const auto& l : c.links) jointInterpolated[std::size_t(l.body)] = 1;
        pairs = model.collisionPairs;
        std::sort(pairs.begin(), pairs.end());
        pairRigid.clear();
        pairMargin.clear();
        pairMesh.clear();
        for (const auto& [a, b] : pairs) {
            pairRigid.push_back(!deformables->deforms(a) && !deformables->deforms(b) && !localBox[a].empty() &&
                                !localBox[b].empty() && !model.bodies[a].mesh->triangles.empty() &&
                                !model.bodies[b].mesh->triangles.empty());
            pairMargin.push_back(1e-9 * (1 + reach[a] + reach[b]));
            pairMesh.push_back(pairRigid.back() && model.bodies[a].mesh->triangles.size() > model.bodies[b].mesh->triangles.size() ? a : b);
        }
        boundPrev.assign(pairs.size(), Bound{});
        boundNext.assign(pairs.size(), Bound{});
        if (!world.capabilities().distance) shortcut = false;
    }

    bool exemptNow(const sdk::BodyPair& p) const {
        for (const auto& e : exempt)
            if (e.pair == p && !e.released) return true;
        return false;
    }

    // Whether pair k is at least T apart at the poses `at` (the bodies' world boxes `box` there):
    // what `bound` knows, else the boxes' gap, else the triangles of one body against the other's
    // box grown by T. Improves `bound`.
    bool apartBy(std::size_t k, double T, const std::vector<sdk::Pose>& at, const std::vector<sdk::Aabb>& box, Bound& bound) {
        if (bound.lower >= T) return true;
        if (bound.exact || T >= bound.failed) return false;
        const auto [a, b] = pairs[k];
        const double gap = box[std::size_t(a)].distance(box[std::size_t(b)]);
        bound.lower = std::max(bound.lower, gap);
        if (gap >= T) return true;
        const int mesh = pairMesh[k], other = mesh == a ? b : a;
        ++rep.boxQueries;
        if (!world.surfaceMayMeet(mesh, at[std::size_t(mesh)], box[std::size_t(other)].grown(T))) {
            bound.lower = T;
            return true;
        }
        bound.failed = T;
        return false;
    }

    // Exact distances of pairs `which` (indices into `pairs`) at the world's current poses.
    sdk::DistanceResult dres;
    void measure(const std::vector<int>& which, std::vector<Bound>* bounds, std::vector<double>* out) {
        if (which.empty()) return;
        sdk::DistanceRequest req;
        req.nearestPoints = false;
        for (int k : which) req.pairs.push_back(pairs[std::size_t(k)]);
        world.distance(req, dres);
        rep.distances += which.size();
        for (std::size_t q = 0; q < which.size(); ++q) {
            const auto& d = dres.pairs[q];
            const double x = d.penetrating ? 0.0 : d.distance;
            if (bounds) {
                Bound& bd = (*bounds)[std::size_t(which[q])];
                bd.lower = std::max(bd.lower, x);
                bd.exact = true;
            }
            if (out) (*out)[std::size_t(which[q])] = x;
        }
    }

    // Whether pair k is more than T apart at sample poses `at`, from the triangles of its larger
    // mesh against the other body's box there.
    bool apartAt(std::size_t k, double T, const std::vector<sdk::Pose>& at, const sdk::Aabb& otherBox) {
        ++rep.boxQueries;
        return !world.surfaceMayMeet(pairMesh[k], at[std::size_t(pairMesh[k])], otherBox.grown(T));
    }

    static constexpr int kExactWorth = 6;  ///< due samples a pair must have left to be worth an exact distance

    // The motion from `prev` to `s` in n steps (n > 1). Leaves in stateTest the pairs to test at
    // `s` (stateKnown), those not proven apart there.
    std::vector<sdk::BodyPair> stateTest;
    bool stateKnown = false;
    void motionShortcut(const TrajectoryState& prev, const TrajectoryState& s, int n) {
        const std::size_t nb = model.bodies.size();
        const std::size_t ns = std::size_t(n) + 1;
        // The sample poses, as the exhaustive check computes them.
        samplePoses.resize(std::max(samplePoses.size(), ns));
        samplePoses[0] = prev.poses;
        samplePoses[std::size_t(n)] = s.poses;
        for (int j = 1; j < n; ++j) {
            auto& p = samplePoses[std::size_t(j)];
            p.resize(nb);
            const double u = double(j) / n;
            for (std::size_t i = 0; i < nb; ++i) p[i] = sdk::interpolate(prev.poses[i], s.poses[i], u);
            chains->apply(model, prev, s, u, p);
        }
        fromStart.assign(ns * nb, 0.0);
        toEnd.assign(ns * nb, 0.0);
        sweep.assign(nb, 0.0);
        boxStart.resize(nb);
        boxEnd.resize(nb);
        moving.assign(nb, 0);
        for (std::size_t i = 0; i < nb; ++i) {
            if (localBox[i].empty()) continue;
            boxStart[i] = localBox[i].transformed(prev.poses[i]);
            boxEnd[i] = localBox[i].transformed(s.poses[i]);
            if (!jointInterpolated[i] && prev.poses[i].position == s.poses[i].position &&
                prev.poses[i].orientation.coeffs() == s.poses[i].orientation.coeffs())
                continue;  // still: its samples are its pose up to rounding (the pair margin covers it)
            moving[i] = 1;
            for (std::size_t j = 1; j < ns; ++j) {
                fromStart[j * nb + i] = displacement(reach[i], prev.poses[i], samplePoses[j][i]);
                toEnd[(j - 1) * nb + i] = displacement(reach[i], samplePoses[j - 1][i], s.poses[i]);
                sweep[i] = std::max(sweep[i], fromStart[j * nb + i]);
            }
        }
        // Candidates: rigid pairs whose boxes can meet at some sample; the others need nothing.
        std::vector<int> always;  // pairs tested at every sample
        candidates.clear();
        for (std::size_t k = 0; k < pairs.size(); ++k) {
            const auto [a, b] = pairs[k];
            if (!pairRigid[k] || exemptNow(pairs[k])) {
                always.push_back(int(k));
                continue;
            }
            const double m = pairMargin[k];
            if (!boxStart[std::size_t(a)].grown(sweep[std::size_t(a)] + m).overlaps(boxStart[std::size_t(b)].grown(sweep[std::size_t(b)] + m)))
                continue;
            candidates.push_back(int(k));
        }
        const std::size_t nc = candidates.size();
        due.assign(nc * ns, 0);
        remaining.assign(nc, 0);
        std::vector<double> fs(ns), te(ns), head(ns), tail(ns + 1);
        std::vector<int> needStart, needEnd;
        auto pairMotion = [&](std::size_t k) {
            const auto [a, b] = pairs[k];
            const double m = pairMargin[k];
            for (std::size_t j = 1; j < ns - 1; ++j) {
                fs[j] = fromStart[j * nb + std::size_t(a)] + fromStart[j * nb + std::size_t(b)] + m;
                te[j] = toEnd[j * nb + std::size_t(a)] + toEnd[j * nb + std::size_t(b)] + m;
            }
        };
        auto clearBy = [&](std::size_t c, double l0, double l1) {
            int left = 0;
            for (std::size_t j = 1; j < ns - 1; ++j) {
                char& x = due[c * ns + j];
                if (x && (fs[j] < l0 || te[j] < l1)) x = 0;
                left += x;
            }
            return remaining[c] = left;
        };
        for (std::size_t c = 0; c < nc; ++c) {
            const std::size_t k = std::size_t(candidates[c]);
            const auto [a, b] = pairs[k];
            pairMotion(k);
            // Samples where the boxes, grown by the motion from an end, do not meet.
            double maxFs = 0, maxTe = 0;
            int left = 0;
            for (std::size_t j = 1; j < ns - 1; ++j) {
                const bool apartFromStart = !boxStart[std::size_t(a)].grown(fs[j]).overlaps(boxStart[std::size_t(b)]);
                const bool apartFromEnd = !boxEnd[std::size_t(a)].grown(te[j]).overlaps(boxEnd[std::size_t(b)]);
                if (apartFromStart || apartFromEnd) continue;
                due[c * ns + j] = 1, ++left;
                maxFs = std::max(maxFs, fs[j]);
                maxTe = std::max(maxTe, te[j]);
            }
            remaining[c] = left;
            if (!left) continue;
            Bound& b0 = boundPrev[k];
            Bound& b1 = boundNext[k];
            // The whole motion from one end, else split between the ends where the larger of
            // the two needs is least.
            if (apartBy(k, std::nextafter(maxFs, 1.0), prev.poses, boxStart, b0) ||
                apartBy(k, std::nextafter(maxTe, 1.0), s.poses, boxEnd, b1)) {
                remaining[c] = 0;
                std::fill(due.begin() + std::ptrdiff_t(c * ns), due.begin() + std::ptrdiff_t((c + 1) * ns), 0);
                continue;
            }
            head[0] = 0;
            for (std::size_t j = 1; j < ns - 1; ++j) head[j] = std::max(head[j - 1], due[c * ns + j] ? fs[j] : 0.0);
            tail[ns - 1] = 0;
            for (std::size_t j = ns - 1; j-- > 1;) tail[j] = std::max(tail[j + 1], due[c * ns + j] ? te[j] : 0.0);
            double best = std::numeric_limits<double>::infinity(), t0 = 0, t1 = 0;
            for (std::size_t split = 0; split < ns - 1; ++split) {  // samples 1..split from the start, the rest from the end
                const double need0 = head[split], need1 = tail[split + 1];
                if (std::max(need0, need1) < best) best = std::max(need0, need1), t0 = need0, t1 = need1;
            }
            if (t0 > 0) apartBy(k, std::nextafter(t0, 1.0), prev.poses, boxStart, b0);
            if (t1 > 0) apartBy(k, std::nextafter(t1, 1.0), s.poses, boxEnd, b1);
            if (clearBy(c, b0.lower, b1.lower) < kExactWorth) continue;
            if (!b0.exact) needStart.push_back(int(k));
            if (!b1.exact) needEnd.push_back(int(k));
        }
        // Exact distances where the bounds fall short by many samples: at the start (the world
        // still stands there, as the last state's check left it) and at the end.
        measure(needStart, &boundPrev, nullptr);
        if (!needEnd.empty()) {
            world.update(s.poses);
            measure(needEnd, &boundNext, nullptr);
        }
        if (!needStart.empty() || !needEnd.empty())
            for (std::size_t c = 0; c < nc; ++c) {
                const std::size_t k = std::size_t(candidates[c]);
                if (!remaining[c] || (!boundPrev[k].exact && !boundNext[k].exact)) continue;
                pairMotion(k);
                clearBy(c, boundPrev[k].lower, boundNext[k].lower);
            }
        // The samples, in order. At each, a pair still due is first shown apart by its
        // triangles' boxes if it can be, with the largest margin that helps (clearing the
        // samples after it that it moves less than that from here); else by an exact distance,
        // where that promises to clear several samples; else it is tested.
        std::vector<int> exact, ks;
        std::vector<sdk::BodyPair> test;
        std::vector<double> dist(pairs.size(), -1);
        std::vector<double> mv(ns);
        std::vector<char> tested;
        tight.assign(nc, 0);
        for (int j = 1; j < n; ++j) {
            const auto& pj = samplePoses[std::size_t(j)];
            tested.assign(nc, 0);
            exact.clear();
            bool anyTest = false;
            for (std::size_t c = 0; c < nc; ++c) {
                if (!due[c * ns + std::size_t(j)]) continue;
                const std::size_t k = std::size_t(candidates[c]);
                const auto [a, b] = pairs[k];
                const int other = pairMesh[k] == a ? b : a;
                const double m = pairMargin[k];
                double full = 0;
                for (std::size_t q = std::size_t(j); q < ns - 1; ++q) {
                    if (!due[c * ns + q]) continue;
                    const auto& pq = samplePoses[q];
                    mv[q] = (moving[std::size_t(a)] ? displacement(reach[std::size_t(a)], pj[std::size_t(a)], pq[std::size_t(a)]) : 0.0) +
                            (moving[std::size_t(b)] ? displacement(reach[std::size_t(b)], pj[std::size_t(b)], pq[std::size_t(b)]) : 0.0) + m;
                    full = std::max(full, mv[q]);
                }
                const sdk::Aabb box = localBox[std::size_t(other)].transformed(pj[std::size_t(other)]);
                double proven = 0;
                for (double T = std::nextafter(full, 1.0);; T *= 0.25) {
                    if (T < 4 * m) T = 4 * m;
                    if (apartAt(k, T, pj, box)) {
                        proven = T;
                        break;
                    }
                    if (T <= 4 * m) break;
                }
                if (proven > 0) {
                    for (std::size_t q = std::size_t(j); q < ns - 1; ++q)
                        if (due[c * ns + q] && mv[q] < proven) due[c * ns + q] = 0, --remaining[c];
                    continue;
                }
                if (!tight[c] && remaining[c] >= kExactWorth) exact.push_back(int(c));
                else tested[c] = 1, anyTest = true;
            }
            if (!exact.empty() || anyTest || !always.empty()) {
                const double u = double(j) / n;
                if (!always.empty()) deformables->apply(world, prev, s, u, pj);
                world.update(pj);
            }
            if (!exact.empty()) {
                std::vector<int> which;
                for (int c : exact) which.push_back(candidates[std::size_t(c)]);
                measure(which, nullptr, &dist);
                for (int c : exact) {
                    const std::size_t k = std::size_t(candidates[std::size_t(c)]);
                    const auto [a, b] = pairs[k];
                    const double d = dist[k], m = pairMargin[k];
                    if (!(d > m)) {
                        tested[std::size_t(c)] = 1;
                        tight[std::size_t(c)] = 1;
                        continue;
                    }
                    int cleared = 0;
                    for (std::size_t q = std::size_t(j); q < ns - 1; ++q) {
                        char& x = due[std::size_t(c) * ns + q];
                        if (!x) continue;
                        const auto& pq = samplePoses[q];
                        const double move = (moving[std::size_t(a)] ? displacement(reach[std::size_t(a)], pj[std::size_t(a)], pq[std::size_t(a)]) : 0.0) +
                                            (moving[std::size_t(b)] ? displacement(reach[std::size_t(b)], pj[std::size_t(b)], pq[std::size_t(b)]) : 0.0);
                        if (move + m >= d) break;
                        x = 0, --remaining[std::size_t(c)], ++cleared;
                    }
                    if (cleared < kExactWorth / 2) tight[std::size_t(c)] = 1;
                }
            }
            ks = always;
            for (std::size_t c = 0; c < nc; ++c)
                if (tested[c]) ks.push_back(candidates[c]), due[c * ns + std::size_t(j)] = 0, --remaining[c];
            if (ks.empty()) continue;
            std::sort(ks.begin(), ks.end());
            test.clear();
            for (int k : ks) test.push_back(pairs[std::size_t(k)]);
            const double u = double(j) / n;
            if (check(between(prev, s, u), s.step, prev.time + u * (s.time - prev.time), u, &test)) break;  // one report per motion
        }
        // The state at the end: the pairs not shown apart there are tested. Those outside the
        // candidates are apart (their boxes over the whole motion do not meet).
        ks = always;
        for (std::size_t c = 0; c < nc; ++c) {
            const std::size_t k = std::size_t(candidates[c]);
            Bound& b1 = boundNext[k];
            if (b1.lower > pairMargin[k] || b1.free) continue;
            const auto [a, b] = pairs[k];
            const double toHere = fromStart[std::size_t(n) * nb + std::size_t(a)] + fromStart[std::size_t(n) * nb + std::size_t(b)] + pairMargin[k];
            if (boundPrev[k].lower > toHere) {
                b1.lower = boundPrev[k].lower - toHere;  // still this far apart
                continue;
            }
            const double guess = std::nextafter(2 * sweep[std::size_t(pairs[k].first)] + 2 * sweep[std::size_t(pairs[k].second)], 1.0);
            if (apartBy(k, guess, s.poses, boxEnd, b1) || apartBy(k, 4 * pairMargin[k], s.poses, boxEnd, b1)) continue;
            ks.push_back(int(k));
        }
        std::sort(ks.begin(), ks.end());
        stateTest.clear();
        for (int k : ks) stateTest.push_back(pairs[std::size_t(k)]);
        stateKnown = true;
    }

    bool containmentAtSamples = true;

    Exempt* exemption(const sdk::BodyPair& p) {
        for (auto& e : exempt)
            if (e.pair == p && !e.released) return &e;
        return nullptr;
    }

    // The deepest contact of the pairs at the world's current poses (computed only on a
    // violation or for an exempt pair): its depth, point and pair.
    sdk::Contact deepest(const std::vector<sdk::BodyPair>& pairs, std::size_t& count) {
        sdk::CollisionRequest req;
        req.pairs = pairs;
        req.computeContacts = true;
        req.maxContactsPerPair = 1 << 20;
        sdk::CollisionResult r;
        world.collide(req, r);
        count = r.contacts.size();
        sdk::Contact best;
        best.depth = -1;
        for (const auto& c : r.contacts)
            if (c.depth > best.depth) best = c;
        if (best.depth < 0) best.depth = 0;
        return best;
    }

    // One collision check at the world's poses (placed by the caller); a violation is recorded
    // with `where`. True when there was one. Containment is tested at the first state only: after
    // it, samples are finer than any body, so a body getting inside another meets its surface at
    // a sample first.
    //
    // `pairs`: the pairs to test (sorted, as the broad phase reports them); null: every
    // collision pair through the backend's broad phase. The shortcut passes the pairs it could
    // not prove apart: the others cannot collide at these poses, so what is found (the pairs,
    // the deepest contact) is what a test of every pair finds.
    bool check(const std::string& where, std::int64_t step, double time, double fraction,
               const std::vector<sdk::BodyPair>* pairs = nullptr) {
        if (pairs && pairs->empty()) {  // every pair proven apart (an empty request would mean all pairs)
            res.clear();
            return false;
        }
        ++rep.samples;
        sdk::CollisionRequest req;
        req.computeContacts = false;
        req.containment = rep.samples == 1 || containmentAtSamples;
        if (pairs) req.pairs = *pairs;
        world.collide(req, res);
        std::vector<sdk::BodyPair> bad;
        bool found = false;
        for (const auto& p : res.collidingPairs) {
            Exempt* e = exemption(p);
            if (!e) {
                bad.push_back(p);
                continue;
            }
            // May separate, never deepen.
            std::size_t n = 0;
            const sdk::Contact c = deepest({p}, n);
            const double growth = c.depth - e->initialDepth;
            auto& out = rep.exemptions[std::size_t(e - exempt.data())];
            out.largestGrowth = std::max(out.largestGrowth, growth);
            if (growth > tolerance) {
                Violation v;
                v.kind = Violation::Kind::Exemption;
                v.step = step, v.time = time, v.fraction = fraction;
                v.bodyA = model.bodies[p.first].name, v.bodyB = model.bodies[p.second].name;
                v.depth = growth, v.point = c.point;
                v.text = where + ": \"" + v.bodyA + "\" with \"" + v.bodyB + "\", allowed to start in contact, interpenetrate " +
                         mm(c.depth) + " deep at " + at(c.point) + ", " + mm(growth) + " more than at the start (" +
                         mm(e->initialDepth) + "; tolerance " + mm(tolerance) + ")";
                record(v);
                found = true;
            }
        }
        if (bad.empty()) return found;
        std::size_t n = 0;
        const sdk::Contact c = deepest(bad, n);
        Violation v;
        v.step = step, v.time = time, v.fraction = fraction;
        const sdk::BodyPair named = c.bodyA >= 0 ? sdk::BodyPair{std::min(c.bodyA, c.bodyB), std::max(c.bodyA, c.bodyB)} : bad.front();
        v.bodyA = model.bodies[named.first].name, v.bodyB = model.bodies[named.second].name;
        v.depth = c.depth, v.point = c.point;
        std::ostringstream os;
        os << where << ": " << describePairs(model, bad) << " collide";
        if (n > 0)
            os << " (" << n << " contact" << (n == 1 ? "" : "s") << ", deepest " << c.depth * 1e3 << " mm at (" << c.point.x() << ", "
               << c.point.y() << ", " << c.point.z() << "))";
        v.text = os.str();
        rep.maxPenetration = std::max(rep.maxPenetration, c.depth);
        record(v);
        return true;
    }

    void record(Violation v) {
        rep.violations.push_back(v.text);
        rep.details.push_back(std::move(v));
    }

    // The first state: the exempt pairs' initial depths and the resolution.
    void start(const TrajectoryState& s) {
        world.update(s.poses);
        deformables->apply(world, s, s, 1.0, s.poses);
        for (const auto& p : model.initialContactPairs) {
            std::size_t n = 0;
            Exempt e;
            e.pair = p;
            e.initialDepth = deepest({p}, n).depth;
            if (n == 0) e.initialDepth = 0;
            exempt.push_back(e);
            rep.exemptions.push_back({model.bodies[p.first].name, model.bodies[p.second].name, e.initialDepth, -1, 0});
        }
        double feature = std::numeric_limits<double>::infinity();
        int featureBody = -1;
        for (const auto& [a, b] : model.collisionPairs)
            for (int x : {a, b})
                if (model.bodies[x].featureSize < feature) feature = model.bodies[x].featureSize, featureBody = x;
        std::ostringstream rule;
        if (options.resolution > 0) {
            rep.resolution = options.resolution;
            rule << "as given";
        } else if (!std::isfinite(feature)) {
            rep.resolution = 1e-3;
            rule << "1 mm: the study has no collision pairs";
        } else {
            rep.resolution = options.fraction * feature;
            rule << options.fraction << " of the smallest feature (" << feature << " m, \"" << model.bodies[featureBody].name << "\")";
            // The smallest clearance at the start, where it is less: a part with 0.1 mm of play.
            if (world.capabilities().distance) {
                sdk::CollisionRequest creq;
                creq.computeContacts = false;
                world.collide(creq, res);
                sdk::DistanceRequest dreq;
                dreq.nearestPoints = false;
                for (const auto& p : model.collisionPairs)
                    if (std::find(res.collidingPairs.begin(), res.collidingPairs.end(), p) == res.collidingPairs.end() &&
                        std::find(model.initialContactPairs.begin(), model.initialContactPairs.end(), p) == model.initialContactPairs.end())
                        dreq.pairs.push_back(p);
                sdk::DistanceResult dres;
                if (!dreq.pairs.empty()) world.distance(dreq, dres);
                if (dres.closest >= 0 && dres.pairs[std::size_t(dres.closest)].distance < rep.resolution) {
                    const auto& c = dres.pairs[std::size_t(dres.closest)];
                    const double floor = 0.01 * feature;
                    rep.resolution = std::max(c.distance, floor);
                    rule.str("");
                    rule << "the smallest clearance at the start (" << c.distance << " m, \"" << model.bodies[c.pair.first].name
                         << "\" to \"" << model.bodies[c.pair.second].name << "\")";
                    if (c.distance < floor) rule << ", floored at a hundredth of the smallest feature";
                }
            }
        }
        rep.resolutionRule = rule.str();
        // A resolution given coarser than half the smallest feature could step a body wholly
        // into another between samples: test containment at every sample then.
        containmentAtSamples = !(rep.resolution <= 0.5 * feature);
    }

    // What the caller's queries showed at this state, into the bounds of its pairs there.
    void useKnown(const std::vector<KnownPair>& known) {
        for (const auto& d : known) {
            const auto it = std::lower_bound(pairs.begin(), pairs.end(), d.pair);
            if (it == pairs.end() || *it != d.pair) continue;
            const std::size_t k = std::size_t(it - pairs.begin());
            if (!pairRigid[k] || exemptNow(d.pair)) continue;
            bool used = false;
            if (d.lower > pairMargin[k]) {
                Bound& b = boundNext[k];
                if (d.lower > b.lower) b.lower = d.lower;
                b.exact = b.exact || d.exact;
                used = true;
            }
            if (d.free && (d.containment || !containmentAtSamples)) boundNext[k].free = true, used = true;
            rep.reused += used;
        }
    }

    void add(const TrajectoryState& s, const std::vector<KnownPair>* known) {
        if (!ready()) return;
        const auto t0 = std::chrono::steady_clock::now();
        const double cpu0 = threadCpuSeconds();
        if (started && shortcut && known) useKnown(*known);
        if (!started) {
            start(s);
            started = true;
        } else {
            // The motion from the previous state, with the allowances that held there.
            const auto& prev = previous;
            ++rep.motions;
            double motion = 0;
            for (std::size_t i = 0; i < model.bodies.size(); ++i)
                if (!deformables->deforms(int(i))) motion = std::max(motion, vertexMotion(reach[i], prev.poses[i], s.poses[i]));
            motion = std::max(motion, deformables->motion(prev, s));
            // Bounded: a motion that needs more than kMaxMotionSamples samples at the resolution
            // (a state far away, a jump through a wall) cannot be checked, and is a violation,
            // never a motion skipped (nor an int overflowed into no samples at all).
            const double needed = std::ceil(motion / rep.resolution);
            int n = 1;
            if (!(needed <= double(kMaxMotionSamples))) {
                Violation x;
                x.kind = Violation::Kind::Unsampled;
                x.step = s.step, x.time = s.time, x.fraction = 0;
                std::ostringstream w;
                w << "between steps " << prev.step << " and " << s.step << ": a vertex moves " << motion << " m, more than "
                  << kMaxMotionSamples << " samples at the resolution " << rep.resolution << " m; the motion cannot be checked";
                x.text = w.str();
                record(std::move(x));
            } else {
                n = std::max(1, int(needed));
            }
            if (shortcut) motionShortcut(prev, s, n);  // for n = 1 too: it finds the pairs to test at s
            else motionExhaustive(prev, s, n);
        }
        std::ostringstream where;
        where << "step " << s.step << " (t = " << s.time << " s)";
        ++rep.states;
        deformables->apply(world, s, s, 1.0, s.poses);
        world.update(s.poses);
        check(where.str(), s.step, s.time, 1.0, stateKnown ? &stateTest : nullptr);
        stateKnown = false;
        // An exempt pair apart at a recorded state is enforced from then on.
        for (std::size_t k = 0; k < exempt.size(); ++k) {
            auto& e = exempt[k];
            if (e.released || std::find(res.collidingPairs.begin(), res.collidingPairs.end(), e.pair) != res.collidingPairs.end()) continue;
            e.released = true;
            rep.exemptions[k].releasedAt = s.step;
        }
        for (const auto& d : deformables->bodies) {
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
                Violation x;
                x.kind = Violation::Kind::Strain;
                x.step = s.step, x.time = s.time;
                x.bodyA = model.bodies[d.body].name;
                x.depth = worst;
                std::ostringstream v2;
                v2 << where.str() << ": edge " << d.edges[worstEdge].first << "-" << d.edges[worstEdge].second << " of \""
                   << model.bodies[d.body].name << "\" strained " << worst << ", beyond its material limit " << d.strainLimit;
                x.text = v2.str();
                record(std::move(x));
            }
        }
        for (const auto& j : model.joints) {
            if (j.type != sdk::JointType::Revolute || !j.limited) continue;
            const double q = model.jointAngle(j, s.poses);
            const double excess = std::max(q - j.upper, j.lower - q);
            rep.worstJointExcess = std::max(rep.worstJointExcess, std::max(0.0, excess));
            if (excess > options.jointTolerance) {
                Violation x;
                x.kind = Violation::Kind::JointLimit;
                x.step = s.step, x.time = s.time;
                x.bodyA = j.name;
                x.depth = excess;
                std::ostringstream v;
                v << where.str() << ": joint \"" << j.name << "\" at " << q << " rad, outside [" << j.lower << ", " << j.upper << "] by "
                  << excess << " rad";
                x.text = v.str();
                record(std::move(x));
            }
        }
        previous = s;
        boundPrev.swap(boundNext);
        std::fill(boundNext.begin(), boundNext.end(), Bound{});
        spent += std::chrono::steady_clock::now() - t0;
        rep.seconds = std::chrono::duration<double>(spent).count();
        rep.cpuSeconds += threadCpuSeconds() - cpu0;
    }
};

TrajectoryVerifier::TrajectoryVerifier(const sdk::SceneModel& model, const Trajectory& trajectory, sdk::CollisionWorld& world,
                                       const VerifyOptions& options)
    : impl_(std::make_unique<Impl>(model, trajectory, world, options)) {}
TrajectoryVerifier::~TrajectoryVerifier() = default;
bool TrajectoryVerifier::ready() const { return impl_->ready(); }
void TrajectoryVerifier::add(const TrajectoryState& state, const std::vector<KnownPair>* known) { impl_->add(state, known); }
const VerifyReport& TrajectoryVerifier::report() const { return impl_->rep; }

VerifyReport verifyTrajectory(const sdk::SceneModel& model, const Trajectory& t, sdk::CollisionWorld& world,
                              const VerifyOptions& options) {
    TrajectoryVerifier v(model, t, world, options);
    for (const auto& s : t.states) {
        if (!v.ready()) break;
        v.add(s);
    }
    return v.report();
}

}  // namespace protoplan::app
