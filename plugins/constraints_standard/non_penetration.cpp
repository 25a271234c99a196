#include "non_penetration.h"

#include "motion.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace protoplan::plugins::constraints_standard {
NonPenetration::NonPenetration(const sdk::SceneModel& model, const NonPenetrationOptions& options)
    : model_(model), options_(options) {
    for (const auto& r : model.robots) anyReduced_ = anyReduced_ || (r.properties.reducedCoordinates && r.type == "arm");
    dynamic_.resize(model.bodies.size());
    for (std::size_t i = 0; i < model.bodies.size(); ++i)
        dynamic_[i] = model.bodies[i].role == sdk::BodyRole::Robot;
}

const std::vector<sdk::BodyPair>& NonPenetration::pairs() const {
    if (!anyReduced_) return model_.collisionPairs;
    if (!pairsBuilt_) {
        // An arm in reduced coordinates (dynamics "articulated") has its contacts resolved by its
        // dynamics on the hybrid body: moving one of its links on its own here would tear its
        // joints. Its pairs are left to it. (Chains keep theirs here, as before arms.)
        auto reduced = [&](int b) {
            const int r = model_.bodies[std::size_t(b)].robot;
            return r >= 0 && model_.robots[std::size_t(r)].properties.reducedCoordinates && model_.robots[std::size_t(r)].type == "arm";
        };
        for (const auto& p : model_.collisionPairs)
            if (!reduced(p.first) && !reduced(p.second)) pairs_.push_back(p);
        pairsBuilt_ = true;
    }
    return pairs_;
}

double NonPenetration::substepMotion() const {
    if (maxStep_ > 0) return maxStep_;
    maxStep_ = options_.maxSubstepMotion;
    if (maxStep_ <= 0) {
        double feature = std::numeric_limits<double>::infinity();
        for (const auto& [a, b] : pairs())
            feature = std::min({feature, model_.bodies[a].featureSize, model_.bodies[b].featureSize});
        maxStep_ = std::isfinite(feature) && feature > 0 ? options_.motionFraction * feature : 1e-3;
    }
    return maxStep_;
}

std::string NonPenetration::describe() const {
    std::ostringstream os;
    os << "non_penetration(" << pairs().size() << " pairs, substep " << substepMotion() << " m)";
    return os.str();
}

const std::vector<sdk::BodyPair>& NonPenetration::activePairs(const sdk::ConstraintContext& ctx) {
    if (ctx.state.suspendedPairs.empty()) return pairs();
    active_.clear();
    for (const auto& p : pairs())
        if (std::find(ctx.state.suspendedPairs.begin(), ctx.state.suspendedPairs.end(), p) == ctx.state.suspendedPairs.end())
            active_.push_back(p);
    return active_;
}

int NonPenetration::discreteCollisions(sdk::ConstraintContext& ctx) {
    sdk::CollisionRequest req;
    req.pairs = activePairs(ctx);
    if (req.pairs.empty()) return 0;
    req.computeContacts = false;
    sdk::CollisionResult res;
    ctx.state.copyPoses(a_);
    ctx.collision.update(a_);
    ctx.collision.collide(req, res);
    return int(res.collidingPairs.size());
}

std::string NonPenetration::explainResidual(sdk::ConstraintContext& ctx) {
    sdk::CollisionRequest req;
    req.pairs = activePairs(ctx);
    if (req.pairs.empty()) return {};
    req.computeContacts = false;
    sdk::CollisionResult res;
    ctx.state.copyPoses(a_);
    ctx.collision.update(a_);
    ctx.collision.collide(req, res);
    if (res.collidingPairs.empty()) return {};
    std::ostringstream os;
    os << res.collidingPairs.size() << " colliding pair" << (res.collidingPairs.size() == 1 ? "" : "s") << " (a count, not metres): ";
    const std::size_t shown = std::min<std::size_t>(res.collidingPairs.size(), 4);
    for (std::size_t i = 0; i < shown; ++i) {
        const auto& [a, b] = res.collidingPairs[i];
        os << (i ? ", " : "") << '"' << model_.bodies[std::size_t(a)].name << "\" with \"" << model_.bodies[std::size_t(b)].name << '"';
    }
    if (res.collidingPairs.size() > shown) os << " and " << res.collidingPairs.size() - shown << " more";
    return os.str();
}

double NonPenetration::residual(sdk::ConstraintContext& ctx) {
    if (activePairs(ctx).empty()) return 0;
    if (projectedStep_ == ctx.previous.step) return discreteCollisions(ctx);
    // Not yet projected this step: check the whole motion, not only where it ends.
    ctx.previous.copyPoses(a_);
    ctx.state.copyPoses(b_);
    const FirstContact fc = findFirstContact(ctx.collision, a_, b_, activePairs(ctx), substepMotion(), 0, 0.0, scratch_);
    return double(fc.pairs.size());
}

void NonPenetration::fly(const sdk::ConstraintContext& ctx, const std::vector<sdk::Pose>& from,
                         double dt, std::vector<sdk::Pose>& to) const {
    to = from;
    for (std::size_t i = 0; i < from.size(); ++i) {
        if (!dynamic_[i]) {
            to[i] = ctx.state.bodies[i].pose;  // obstacles follow their script to the step's end
            continue;
        }
        const auto& body = model_.bodies[i];
        const auto& s = ctx.state.bodies[i];
        const sdk::Vec3 com = from[i].transformPoint(body.centerOfMass) + dt * s.linearVelocity;
        to[i].orientation = (sdk::rotationFromAngularVelocity(s.angularVelocity, dt) * from[i].orientation).normalized();
        to[i].position = com - to[i].orientation * body.centerOfMass;
    }
}

void NonPenetration::applyImpulse(sdk::ConstraintContext& ctx, const sdk::BodyPair& pair,
                                  const std::vector<sdk::Pose>& freePoses,
                                  const std::vector<sdk::Pose>& hitPoses) {
    const auto [a, b] = pair;
    // Contact points: FCL's contacts at the first colliding sample (a manifold over a face
    // contact). Normal: from the closest points at the last free sample, which for parallel
    // faces is the face normal; FCL's contact normals where the free poses are too close.
    ctx.collision.update(hitPoses);
    sdk::CollisionRequest creq;
    creq.pairs = {pair};
    creq.maxContactsPerPair = 16;
    sdk::CollisionResult cres;
    ctx.collision.collide(creq, cres);
    ctx.collision.update(freePoses);
    sdk::DistanceRequest dreq;
    dreq.pairs = {pair};
    sdk::DistanceResult dres;
    ctx.collision.distance(dreq, dres);
    const auto& pd = dres.pairs.front();
    sdk::Vec3 normal = sdk::Vec3::Zero();
    std::vector<sdk::Vec3> points;
    for (const auto& c : cres.contacts) points.push_back(c.point);
    if (!pd.penetrating && (pd.pointB - pd.pointA).norm() > 1e-12) {
        normal = (pd.pointB - pd.pointA).normalized();
        if (points.empty()) points.push_back(0.5 * (pd.pointA + pd.pointB));
    } else {
        for (const auto& c : cres.contacts) normal += c.normal;
        if (normal.norm() < 1e-12) normal = hitPoses[b].position - hitPoses[a].position;
        if (normal.norm() < 1e-12) normal = sdk::Vec3::UnitZ();
        normal.normalize();
        if (points.empty()) points.push_back(0.5 * (hitPoses[a].position + hitPoses[b].position));
    }
    auto& sa = ctx.state.bodies[a];
    auto& sb = ctx.state.bodies[b];
    const bool da = dynamic_[a], db = dynamic_[b];
    auto invInertia = [&](int i) -> sdk::Mat3 {
        const sdk::Mat3 r = freePoses[i].orientation.toRotationMatrix();
        return r * model_.bodies[i].inertia.inverse() * r.transpose();
    };
    const sdk::Mat3 ia = da ? invInertia(a) : sdk::Mat3::Zero();
    const sdk::Mat3 ib = db ? invInertia(b) : sdk::Mat3::Zero();
    const double ima = da ? 1.0 / model_.bodies[a].mass : 0, imb = db ? 1.0 / model_.bodies[b].mass : 0;
    const sdk::Vec3 ca = freePoses[a].transformPoint(model_.bodies[a].centerOfMass);
    const sdk::Vec3 cb = freePoses[b].transformPoint(model_.bodies[b].centerOfMass);
    struct Point {
        sdk::Vec3 ra, rb;
        double kn, target, pn = 0;
        sdk::Vec3 pt = sdk::Vec3::Zero();
    };
    auto relVel = [&](const Point& p) {
        return sdk::Vec3((sa.linearVelocity + sa.angularVelocity.cross(p.ra)) -
                         (sb.linearVelocity + sb.angularVelocity.cross(p.rb)));
    };
    auto effective = [&](const Point& p, const sdk::Vec3& dir) {
        return ima + imb + dir.dot((ia * p.ra.cross(dir)).cross(p.ra)) + dir.dot((ib * p.rb.cross(dir)).cross(p.rb));
    };
    auto apply = [&](const Point& p, const sdk::Vec3& impulseOnA) {
        if (da) {
            sa.linearVelocity += ima * impulseOnA;
            sa.angularVelocity += ia * p.ra.cross(impulseOnA);
        }
        if (db) {
            sb.linearVelocity -= imb * impulseOnA;
            sb.angularVelocity -= ib * p.rb.cross(impulseOnA);
        }
    };
    std::vector<Point> pts;
    for (const auto& x : points) {
        Point p;
        p.ra = x - ca;
        p.rb = x - cb;
        p.kn = effective(p, normal);
        // Approaching speed (> 0) becomes a separating speed e times as large.
        p.target = -options_.restitution * std::max(0.0, relVel(p).dot(normal));
        pts.push_back(p);
    }
    // Sequential impulses with accumulated, clamped normal and friction impulses, so that no
    // contact point still approaches when the pass ends.
    for (int pass = 0; pass < 24; ++pass) {
        double change = 0;
        for (auto& p : pts) {
            const double vn = relVel(p).dot(normal);
            const double pn = std::max(0.0, p.pn + (vn - p.target) / p.kn);
            const double dp = pn - p.pn;
            p.pn = pn;
            apply(p, -dp * normal);
            change = std::max(change, std::abs(dp) * p.kn);
            if (options_.friction > 0) {
                const sdk::Vec3 v = relVel(p);
                const sdk::Vec3 vt = v - v.dot(normal) * normal;
                if (vt.norm() > 1e-12) {
                    const sdk::Vec3 t = vt.normalized();
                    sdk::Vec3 pt = p.pt + t * (vt.norm() / effective(p, t));
                    const double limit = options_.friction * p.pn;
                    if (pt.norm() > limit) pt *= limit / pt.norm();
                    apply(p, -(pt - p.pt));
                    p.pt = pt;
                }
            }
        }
        if (change < 1e-12) break;
    }
    for (const auto& p : pts) ctx.state.contacts.push_back({a, b, ca + p.ra, normal, 0.0});
}

void NonPenetration::project(sdk::ConstraintContext& ctx) {
    projectedStep_ = ctx.previous.step;
    const std::vector<sdk::BodyPair> pairs = activePairs(ctx);
    if (pairs.empty()) return;
    ctx.previous.copyPoses(a_);
    ctx.state.copyPoses(b_);
    double elapsed = 0;  // fraction of the step already flown
    for (int event = 0; event < options_.maxEvents; ++event) {
        const FirstContact fc =
            findFirstContact(ctx.collision, a_, b_, pairs, substepMotion(), options_.bisections, options_.contactTolerance, scratch_);
        if (!fc.found) {
            for (std::size_t i = 0; i < b_.size(); ++i)
                if (dynamic_[i]) ctx.state.bodies[i].pose = b_[i];
            return;
        }
        interpolateAll(a_, b_, fc.free, free_);
        interpolateAll(a_, b_, fc.hit, hit_);
        for (const auto& pair : fc.pairs) applyImpulse(ctx, pair, free_, hit_);
        elapsed += fc.free * (1 - elapsed);
        a_ = free_;
        fly(ctx, free_, (1 - elapsed) * ctx.timeStep, b_);
    }
    // Out of contact events: stay at the last free poses.
    for (std::size_t i = 0; i < a_.size(); ++i)
        if (dynamic_[i]) ctx.state.bodies[i].pose = a_[i];
}

sdk::ProviderInfo NonPenetrationProvider::info() const {
    sdk::ProviderInfo i;
    i.name = "non_penetration";
    i.version = PROTOPLAN_PLUGIN_VERSION;
    i.summary = "hard: bodies of every collision pair stay disjoint at the end of each step and "
                "along it; impulse-based response";
    using sdk::ParamType;
    i.parameters = {
        sdk::param("restitution", ParamType::Double, "coefficient of restitution of contacts")
            .withDefault(0.0).range(0, 1),
        sdk::param("friction", ParamType::Double, "Coulomb friction coefficient of contacts")
            .withDefault(0.0).range(0, 10),
        sdk::param("max_substep_motion", ParamType::Double,
                   "largest vertex motion between collision samples; 0 = motion_fraction x the "
                   "smallest bounding-box extent of any body in a collision pair")
            .withDefault(0.0).range(0, 1).inUnit("m"),
        sdk::param("motion_fraction", ParamType::Double,
                   "fraction of the smallest feature a body may move between collision samples")
            .withDefault(0.1).range(1e-6, 1),
        sdk::param("bisections", ParamType::Int, "at most this many halvings locate the time of contact")
            .withDefault(20).range(0, 60),
        sdk::param("contact_tolerance", ParamType::Double,
                   "the time of contact is located until no vertex moves more than this between the last free "
                   "and the first colliding sample")
            .withDefault(2e-6).above(0).inUnit("m"),
        sdk::param("max_events", ParamType::Int, "contacts resolved per step and relaxation pass")
            .withDefault(8).range(1, 1000)};
    i.capabilities = {"hard", "body-level", "continuous"};
    return i;
}

std::unique_ptr<sdk::Constraint> NonPenetrationProvider::create(const sdk::SceneModel& model,
                                                                const sdk::ParamValues& params,
                                                                sdk::Diagnostics&) const {
    NonPenetrationOptions o;
    o.restitution = params.getDouble("restitution");
    o.friction = params.getDouble("friction");
    o.maxSubstepMotion = params.getDouble("max_substep_motion");
    o.motionFraction = params.getDouble("motion_fraction");
    o.bisections = int(params.getInt("bisections"));
    o.contactTolerance = params.getDouble("contact_tolerance");
    o.maxEvents = int(params.getInt("max_events"));
    return std::make_unique<NonPenetration>(model, o);
}

}  // namespace protoplan::plugins::constraints_standard
