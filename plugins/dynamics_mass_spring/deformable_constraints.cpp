#include "deformable_constraints.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#ifndef PROTOPLAN_PLUGIN_VERSION
#define PROTOPLAN_PLUGIN_VERSION "0.0.0"
#endif

namespace protoplan::plugins::dynamics_mass_spring {
namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

bool samePose(const sdk::Pose& a, const sdk::Pose& b) {
    return a.position == b.position && a.orientation.coeffs() == b.orientation.coeffs();
}

bool sameContact(const sdk::Contact& a, const sdk::Contact& b) {
    return a.bodyA == b.bodyA && a.bodyB == b.bodyB && a.point == b.point && a.normal == b.normal && a.depth == b.depth;
}

sdk::ParamSpec robotParam() {
    return sdk::param("robot", sdk::ParamType::RobotName, "the deformable robot (type \"deformable\") it constrains");
}

}  // namespace

// ---- shared ---------------------------------------------------------------------------------

DeformableConstraint::DeformableConstraint(const sdk::SceneModel& scene, DeformableRobot robot)
    : scene_(scene), robot_(std::move(robot)) {}

std::string DeformableConstraint::describe() const { return type() + "(" + scene_.robots[robot_.robot].name + ")"; }

std::vector<Vec3>* DeformableConstraint::points(sdk::ConstraintContext& ctx) const {
    if (robot_.robot < 0 || std::size_t(robot_.robot) >= ctx.state.robots.size()) return nullptr;
    auto& rs = ctx.state.robots[std::size_t(robot_.robot)];
    const std::size_t n = robot_.model.size();
    if (rs.points.size() != n || rs.qd.size() != 3 * n) return nullptr;
    return &rs.points;
}

std::string DeformableConstraint::infeasibility(sdk::ConstraintContext& ctx) {
    if (points(ctx)) return {};
    const std::size_t n = robot_.model.size();
    const bool known = std::size_t(robot_.robot) < ctx.state.robots.size();
    const auto pts = known ? ctx.state.robots[std::size_t(robot_.robot)].points.size() : 0;
    const auto qd = known ? ctx.state.robots[std::size_t(robot_.robot)].qd.size() : 0;
    return "robot \"" + scene_.robots[robot_.robot].name + "\" has " + std::to_string(pts) + " points and " +
           std::to_string(qd) + " velocity coordinates in the run state, its mass-spring model " + std::to_string(n) +
           " and " + std::to_string(3 * n) + " (is its dynamics \"mass_spring\"?)";
}

void DeformableConstraint::beginProjection(const std::vector<Vec3>& x, const sdk::ConstraintContext& ctx) {
    before_ = x;
    readVelocities(ctx.state.robots[std::size_t(robot_.robot)], v_);
}

bool DeformableConstraint::addCorrectionVelocities(const std::vector<Vec3>& x, const sdk::ConstraintContext& ctx) {
    bool moved = false;
    const double h = ctx.timeStep;
    for (std::size_t i = 0; i < x.size(); ++i)
        if (x[i] != before_[i]) {
            moved = true;
            if (h > 0) v_[i] += (x[i] - before_[i]) / h;
        }
    return moved;
}

void DeformableConstraint::commit(sdk::ConstraintContext& ctx) {
    auto& rs = ctx.state.robots[std::size_t(robot_.robot)];
    writeVelocities(v_, rs);
    deriveBodyState(robot_.model, rs.points, v_, ctx.state.bodies[std::size_t(robot_.body)]);
}

std::optional<DeformableRobot> bindDeformableRobot(const sdk::SceneModel& model, const sdk::ParamValues& params,
                                                   const std::string& type, sdk::Diagnostics& diag) {
    const std::string name = params.getString("robot");
    const int r = model.findRobot(name);
    if (r < 0) {
        std::vector<std::string> names;
        for (const auto& robot : model.robots) names.push_back(robot.name);
        diag.error("/robot", type + ": no robot named \"" + name + "\"; robots in this study: " + sdk::joinNames(names));
        return std::nullopt;
    }
    // The dynamics reports option problems at the robot's options; here they are about "robot".
    sdk::Diagnostics local;
    auto built = buildDeformableRobot(model, r, type + ": robot \"" + name + "\"",
                                      "this constraint acts on robots of type deformable", "/robot", "/robot", local);
    for (auto d : local.items()) {
        if (d.severity != sdk::Severity::Error) continue;
        d.pointer = "/robot";
        diag.add(std::move(d));
    }
    return built;
}

// ---- volume ---------------------------------------------------------------------------------

VolumePreservation::VolumePreservation(const sdk::SceneModel& scene, DeformableRobot robot, double tolerance)
    : DeformableConstraint(scene, std::move(robot)), tolerance_(tolerance) {}

double VolumePreservation::residual(sdk::ConstraintContext& ctx) {
    const auto* x = points(ctx);
    return x ? volumeExcess(model(), *x, tolerance_) : 0.0;
}

void VolumePreservation::project(sdk::ConstraintContext& ctx) {
    auto* x = points(ctx);
    if (!x) return;
    const auto t0 = Clock::now();
    beginProjection(*x, ctx);
    projectVolume(model(), *x, tolerance_);
    addCorrectionVelocities(*x, ctx);
    commit(ctx);
    projection_ += secondsSince(t0);
}

// ---- surface tension ------------------------------------------------------------------------

SurfaceTension::SurfaceTension(const sdk::SceneModel& scene, DeformableRobot robot, double stiffness, double angleTolerance)
    : DeformableConstraint(scene, std::move(robot)), stiffness_(stiffness), angleTolerance_(angleTolerance) {}

double SurfaceTension::residual(sdk::ConstraintContext& ctx) {
    const auto* x = points(ctx);
    return x ? bendingExcess(model(), *x, angleTolerance_) : 0.0;
}

void SurfaceTension::project(sdk::ConstraintContext& ctx) {
    auto* x = points(ctx);
    if (!x) return;
    const auto t0 = Clock::now();
    beginProjection(*x, ctx);
    projectBendingBand(model(), *x, stiffness_, angleTolerance_);
    addCorrectionVelocities(*x, ctx);
    commit(ctx);
    projection_ += secondsSince(t0);
}

// ---- material limits ------------------------------------------------------------------------

MaterialLimits::MaterialLimits(const sdk::SceneModel& scene, DeformableRobot robot, double stressLimit)
    : DeformableConstraint(scene, std::move(robot)), limit_(stressLimit) {
    // This constraint's copy of the model carries the limit on every spring (the dynamics'
    // model has none): projectMaterialLimits() reads it from there.
    for (auto& s : robot_.model.springs) s.stressLimit = limit_;
}

double MaterialLimits::residual(sdk::ConstraintContext& ctx) {
    const auto* x = points(ctx);
    return x ? strainExcess(model(), *x, limit_) : 0.0;
}

void MaterialLimits::project(sdk::ConstraintContext& ctx) {
    auto* x = points(ctx);
    if (!x) return;
    const auto t0 = Clock::now();
    beginProjection(*x, ctx);
    projectMaterialLimits(model(), *x);
    addCorrectionVelocities(*x, ctx);
    commit(ctx);
    projection_ += secondsSince(t0);
}

// ---- non-penetration ------------------------------------------------------------------------

DeformableNonPenetration::DeformableNonPenetration(const sdk::SceneModel& scene, DeformableRobot robot,
                                                   const DeformableNonPenetrationOptions& o, ObstacleSet obstacles,
                                                   std::vector<int> obstacleBodies)
    : DeformableConstraint(scene, std::move(robot)),
      o_(o),
      obstacles_(std::move(obstacles)),
      obstacleBodies_(std::move(obstacleBodies)),
      surface_(model()) {
    obstacles_.setMargin(o_.contactMargin);
    obstacles_.setSheetHalfThickness(o_.sheetHalfThickness);
    obstacles_.setSkin(o_.contactSkin);
    poses_.resize(obstacleBodies_.size());
    lastContact_.assign(obstacleBodies_.size(), kNever);
    active_.assign(obstacleBodies_.size(), 1);
    request_.computeContacts = false;
}

std::string DeformableNonPenetration::infeasibility(sdk::ConstraintContext& ctx) {
    std::string why = DeformableConstraint::infeasibility(ctx);
    if (!why.empty()) return why;
    if (!obstacleBodies_.empty() && !ctx.collision.capabilities().deformable)
        return "the collision backend cannot follow deforming meshes (its capabilities lack \"deformable\"), and robot \"" +
               scene_.robots[robot_.robot].name + "\" deforms; use a backend that can (fcl, overlap25d)";
    return {};
}

void DeformableNonPenetration::placeObstacles(const sdk::ConstraintContext& ctx) {
    for (std::size_t k = 0; k < obstacleBodies_.size(); ++k) {
        const int o = obstacleBodies_[k];
        const auto& bs = ctx.state.bodies[std::size_t(o)];
        poses_[k] = bs.pose;
        obstacles_.setPose(int(k), bs.pose, bs.linearVelocity, bs.angularVelocity, scene_.bodies[std::size_t(o)].centerOfMass);
        const auto pair = std::minmax(robot_.body, o);
        active_[k] = std::find(ctx.state.suspendedPairs.begin(), ctx.state.suspendedPairs.end(),
                               std::pair<int, int>(pair.first, pair.second)) == ctx.state.suspendedPairs.end();
    }
}

void DeformableNonPenetration::findCandidates(sdk::ConstraintContext& ctx, const std::vector<Vec3>& x,
                                              std::vector<int>& out) {
    out.clear();
    sdk::Aabb box;
    for (const auto& p : x) box.extend(p);
    const int n = int(obstacleBodies_.size());
    std::vector<char> colliding(std::size_t(n), 0);
    // The backend culls only where its "separate" can be trusted for every point: it follows
    // the deforming mesh, never misses a contact, and sees a robot wholly inside an obstacle
    // (a point inside an obstacle then implies a reported pair). Otherwise boxes alone cull.
    const sdk::CollisionCapabilities caps = ctx.collision.capabilities();
    const bool backend = caps.deformable && caps.containment && caps.accuracy != sdk::CollisionAccuracy::Approximate;
    // Nothing can touch an obstacle whose box the points' box misses: the backend is asked only
    // when some box is within reach.
    bool near = false;
    std::vector<char> reach(std::size_t(n), 0);
    for (int k = 0; k < n; ++k) {
        reach[std::size_t(k)] = active_[std::size_t(k)] && obstacles_.reachBox(k).overlaps(box);
        near = near || reach[std::size_t(k)];
    }
    if (!near) return;
    // An obstacle found in contact during this step or the one before is tested exactly without
    // asking the backend: surfaces kept apart by the skin are the backend's most expensive case
    // (no intersection to stop at), and its answer would almost surely be "test it" anyway.
    std::vector<char> warm(std::size_t(n), 0);
    bool ask = false;
    const std::int64_t now = ctx.previous.step;
    for (int k = 0; k < n; ++k) {
        const std::int64_t last = lastContact_[std::size_t(k)];
        warm[std::size_t(k)] = reach[std::size_t(k)] && last != kNever && last <= now && now - last <= 1;
        ask = ask || (active_[std::size_t(k)] && !warm[std::size_t(k)]);
    }
    if (backend && ask) {
        const auto t0 = Clock::now();
        const sdk::Pose& pose = ctx.state.bodies[std::size_t(robot_.body)].pose;
        vertices_.resize(std::size_t(model().surfaceCount));
        for (int i = 0; i < model().surfaceCount; ++i) vertices_[std::size_t(i)] = pose.inverseTransformPoint(x[std::size_t(i)]);
        ctx.collision.updateVertices(robot_.body, vertices_);
        ctx.collision.updateBody(robot_.body, pose);
        request_.pairs.clear();
        for (int k = 0; k < n; ++k) {
            if (!active_[std::size_t(k)] || warm[std::size_t(k)]) continue;
            const int o = obstacleBodies_[std::size_t(k)];
            ctx.collision.updateBody(o, poses_[std::size_t(k)]);
            request_.pairs.emplace_back(std::min(robot_.body, o), std::max(robot_.body, o));
        }
        result_.clear();
        if (!request_.pairs.empty()) ctx.collision.collide(request_, result_);
        for (const auto& [a, b] : result_.collidingPairs) {
            const int o = a == robot_.body ? b : a;
            for (int k = 0; k < n; ++k)
                if (obstacleBodies_[std::size_t(k)] == o) colliding[std::size_t(k)] = 1;
        }
        detection_ += secondsSince(t0);
    }
    for (int k = 0; k < n; ++k) {
        if (!active_[std::size_t(k)]) continue;
        // Without the backend, every obstacle within reach; with it, those it reports, plus those
        // within reach of the margin (and sheets, whose thickness the backend does not see).
        const bool byBox = !backend || o_.contactMargin > 0 || !obstacles_.isClosedSolid(k) || warm[std::size_t(k)];
        if (colliding[std::size_t(k)] || (byBox && reach[std::size_t(k)])) out.push_back(k);
    }
}

const DeformableNonPenetration::Evaluation& DeformableNonPenetration::evaluate(sdk::ConstraintContext& ctx,
                                                                                const std::vector<Vec3>& x) {
    Evaluation& e = eval_;
    if (e.valid && e.active == active_ && e.x == x && e.poses.size() == poses_.size() &&
        std::equal(e.poses.begin(), e.poses.end(), poses_.begin(), samePose)) {
        ++reused_;
        return e;
    }
    ++evaluations_;
    e.valid = false;
    e.x = x;
    e.poses = poses_;
    e.active = active_;
    findCandidates(ctx, x, e.candidates);
    e.hits.resize(e.candidates.size());
    e.surface.resize(e.candidates.size());
    e.residual = 0;
    surfaceCurrent_ = false;
    for (std::size_t c = 0; c < e.candidates.size(); ++c) {
        e.hits[c].clear();
        obstacles_.detect(e.candidates[c], x, e.hits[c]);
        for (const auto& h : e.hits[c]) e.residual += std::max(0.0, -h.signedDistance);
        e.surface[c].clear();
        if (twoSided(e.candidates[c])) {
            detectSurface(e.candidates[c], x, e.surface[c]);
            for (const auto& h : e.surface[c]) e.residual += std::max(0.0, -h.signedDistance);
        }
    }
    for (std::size_t c = 0; c < e.candidates.size(); ++c)
        if (!e.hits[c].empty() || !e.surface[c].empty()) lastContact_[std::size_t(e.candidates[c])] = ctx.previous.step;
    e.valid = true;
    return e;
}

void DeformableNonPenetration::detectSurface(int obstacle, const std::vector<Vec3>& x,
                                             std::vector<ObstacleSet::SurfaceHit>& out) {
    if (!surfaceCurrent_) {
        surface_.update(x);
        surfaceCurrent_ = true;
    }
    obstacles_.detectSurface(obstacle, surface_, out, scratch_);
}

double DeformableNonPenetration::residual(sdk::ConstraintContext& ctx) {
    const auto* x = points(ctx);
    if (!x || obstacleBodies_.empty()) return 0.0;
    const auto t0 = Clock::now();
    const double d0 = detection_;
    placeObstacles(ctx);
    const double r = evaluate(ctx, *x).residual;
    response_ += secondsSince(t0) - (detection_ - d0);
    return r;
}

void DeformableNonPenetration::project(sdk::ConstraintContext& ctx) {
    auto* xp = points(ctx);
    if (!xp || obstacleBodies_.empty()) return;
    auto& x = *xp;
    const auto t0 = Clock::now();
    const double d0 = detection_;
    placeObstacles(ctx);
    const Evaluation& e = evaluate(ctx, x);
    beginProjection(x, ctx);
    contacts_.clear();
    surfaceContacts_.clear();
    bool moved = false;
    const double target = o_.contactMargin + o_.contactSkin;
    for (std::size_t c = 0; c < e.candidates.size(); ++c) {
        const int k = e.candidates[c];
        // The evaluation's hits hold until a point moves; then the next test is made anew.
        const std::vector<ObstacleSet::Hit>* hits = &e.hits[c];
        if (moved) {
            hits_.clear();
            obstacles_.detect(k, x, hits_);
            hits = &hits_;
        }
        for (const auto& h : *hits) {
            x[std::size_t(h.point)] = h.target;
            contacts_.push_back({h.point, k, h.normal, std::max(0.0, -h.signedDistance)});
            moved = true;
            surfaceCurrent_ = false;
        }
        if (!twoSided(k)) continue;
        // Then the obstacle's features out of the robot's surface (Gauss-Seidel: each push
        // measures the constraint at the points as the earlier pushes left them).
        const std::vector<ObstacleSet::SurfaceHit>* features = &e.surface[c];
        if (moved) {
            surfaceHits_.clear();
            detectSurface(k, x, surfaceHits_);
            features = &surfaceHits_;
        }
        for (const auto& h : *features) {
            if (pushTriangleOff(model(), x, h.triangle, h.bary, h.normal, h.point, target) > 0) {
                moved = true;
                surfaceCurrent_ = false;
            }
            surfaceContacts_.push_back({h.feature, k, h.triangle, h.bary, Vec3(-h.normal), std::max(0.0, -h.signedDistance)});
        }
    }
    if (moved) {
        eval_.valid = false;
        vEntry_ = v_;
        addCorrectionVelocities(x, ctx);
        // One velocity response per (point, obstacle): a point's own contact, else the pushed
        // triangle where it weighed most (b_i × depth).
        responses_ = contacts_;
        std::map<std::pair<int, int>, std::pair<std::size_t, double>> seen;
        for (std::size_t r = 0; r < responses_.size(); ++r)
            seen[{responses_[r].point, responses_[r].obstacle}] = {r, std::numeric_limits<double>::infinity()};
        for (const auto& sc : surfaceContacts_) {
            const auto& t = model().triangles[std::size_t(sc.triangle)];
            for (int k = 0; k < 3; ++k) {
                if (sc.bary[k] == 0) continue;
                const double weight = sc.bary[k] * sc.depth;
                const auto [it, fresh] = seen.try_emplace({t[k], sc.obstacle}, responses_.size(), weight);
                if (fresh)
                    responses_.push_back({t[k], sc.obstacle, sc.normal, sc.depth});
                else if (weight > it->second.second) {
                    it->second.second = weight;
                    responses_[it->second.first] = {t[k], sc.obstacle, sc.normal, sc.depth};
                }
            }
        }
        respondToContacts(obstacles_, responses_, x, v_, vEntry_, o_.friction);
    }
    commit(ctx);
    if (!contacts_.empty() || !surfaceContacts_.empty()) publishContacts(ctx, x);
    response_ += secondsSince(t0) - (detection_ - d0);
}

void DeformableNonPenetration::publishContacts(sdk::ConstraintContext& ctx, const std::vector<Vec3>& x) {
    auto& out = ctx.state.contacts;
    const std::pair<std::int64_t, double> step{ctx.previous.step, ctx.state.time};
    if (step != contactStep_) {  // a new step: the host cleared state.contacts
        contactStep_ = step;
        stepContacts_.clear();
        written_.clear();
    }
    for (const auto& c : contacts_) {
        const int o = obstacleBodies_[std::size_t(c.obstacle)];
        sdk::Contact sc;
        sc.bodyA = std::min(robot_.body, o);
        sc.bodyB = std::max(robot_.body, o);
        // c.normal points out of the obstacle, towards the robot's point.
        sc.normal = sc.bodyA == o ? c.normal : Vec3(-c.normal);
        sc.point = x[std::size_t(c.point)];
        sc.depth = c.depth;
        stepContacts_[{0, c.point, c.obstacle}] = sc;
    }
    for (const auto& c : surfaceContacts_) {
        const int o = obstacleBodies_[std::size_t(c.obstacle)];
        const auto& t = model().triangles[std::size_t(c.triangle)];
        sdk::Contact sc;
        sc.bodyA = std::min(robot_.body, o);
        sc.bodyB = std::max(robot_.body, o);
        sc.normal = sc.bodyA == o ? c.normal : Vec3(-c.normal);
        sc.point = c.bary[0] * x[std::size_t(t[0])] + c.bary[1] * x[std::size_t(t[1])] + c.bary[2] * x[std::size_t(t[2])];
        sc.depth = c.depth;
        stepContacts_[{1, c.feature, c.obstacle}] = sc;
    }
    // Replace the block written by this step's earlier projections (it is contiguous: others
    // only append), else whatever of it is still there.
    if (!written_.empty()) {
        bool erased = false;
        for (std::size_t i = out.size() >= written_.size() ? out.size() - written_.size() + 1 : 0; i-- > 0;)
            if (std::equal(written_.begin(), written_.end(), out.begin() + std::ptrdiff_t(i), sameContact)) {
                out.erase(out.begin() + std::ptrdiff_t(i), out.begin() + std::ptrdiff_t(i + written_.size()));
                erased = true;
                break;
            }
        if (!erased)
            for (const auto& w : written_) {
                auto it = std::find_if(out.begin(), out.end(), [&](const sdk::Contact& c) { return sameContact(c, w); });
                if (it != out.end()) out.erase(it);
            }
    }
    written_.clear();
    for (const auto& [key, c] : stepContacts_) written_.push_back(c);
    out.insert(out.end(), written_.begin(), written_.end());
}

// ---- providers ------------------------------------------------------------------------------

sdk::ProviderInfo VolumePreservationProvider::info() const {
    sdk::ProviderInfo i;
    i.name = "volume_preservation";
    i.version = PROTOPLAN_PLUGIN_VERSION;
    i.summary = "hard: a deformable robot's enclosed volume within tolerance of its rest volume, |V - V0| <= eps V0 "
                "(residual max(0, |V - V0| - eps V0) / V0)";
    i.parameters = {robotParam(),
                    sdk::param("tolerance", sdk::ParamType::Double, "eps: the allowed |V - V0| / V0").withDefault(0.02).range(0, 1)};
    i.capabilities = {"hard", "point-level", "deformable"};
    return i;
}

std::unique_ptr<sdk::Constraint> VolumePreservationProvider::create(const sdk::SceneModel& model,
                                                                    const sdk::ParamValues& params,
                                                                    sdk::Diagnostics& diag) const {
    auto robot = bindDeformableRobot(model, params, "volume_preservation", diag);
    if (!robot) return nullptr;
    return std::make_unique<VolumePreservation>(model, std::move(*robot), params.getDouble("tolerance"));
}

sdk::ProviderInfo SurfaceTensionProvider::info() const {
    sdk::ProviderInfo i;
    i.name = "surface_tension";
    i.version = PROTOPLAN_PLUGIN_VERSION;
    i.summary = "hard: every surface hinge (the angle between the triangles at a mesh edge) of a deformable robot "
                "within angle_tolerance of its rest angle (residual: summed excess, rad)";
    i.parameters = {robotParam(),
                    sdk::param("stiffness", sdk::ParamType::Double,
                               "fraction of a hinge's excess corrected per projection, (0, 1]")
                        .withDefault(0.5).range(0, 1).above(0),
                    sdk::param("angle_tolerance", sdk::ParamType::Double, "allowed |angle - rest angle| of every hinge")
                        .withDefault(0.1).range(0, M_PI).inUnit("rad")};
    i.capabilities = {"hard", "point-level", "deformable"};
    return i;
}

std::unique_ptr<sdk::Constraint> SurfaceTensionProvider::create(const sdk::SceneModel& model, const sdk::ParamValues& params,
                                                                sdk::Diagnostics& diag) const {
    auto robot = bindDeformableRobot(model, params, "surface_tension", diag);
    if (!robot) return nullptr;
    return std::make_unique<SurfaceTension>(model, std::move(*robot), params.getDouble("stiffness"),
                                            params.getDouble("angle_tolerance"));
}

sdk::ProviderInfo MaterialLimitsProvider::info() const {
    sdk::ProviderInfo i;
    i.name = "material_limits";
    i.version = PROTOPLAN_PLUGIN_VERSION;
    i.summary = "hard: no spring of a deformable robot strained beyond stress_limit, |l - L| / L <= stress_limit "
                "(residual: summed excess strain)";
    i.parameters = {robotParam(),
                    sdk::param("stress_limit", sdk::ParamType::Double,
                               "largest strain |l - L| / L of any spring (the stress of a mass-spring network)")
                        .withDefault(0.5).above(0)};
    i.capabilities = {"hard", "point-level", "deformable"};
    return i;
}

std::unique_ptr<sdk::Constraint> MaterialLimitsProvider::create(const sdk::SceneModel& model, const sdk::ParamValues& params,
                                                                sdk::Diagnostics& diag) const {
    auto robot = bindDeformableRobot(model, params, "material_limits", diag);
    if (!robot) return nullptr;
    return std::make_unique<MaterialLimits>(model, std::move(*robot), params.getDouble("stress_limit"));
}

sdk::ProviderInfo DeformableNonPenetrationProvider::info() const {
    sdk::ProviderInfo i;
    i.name = "deformable_non_penetration";
    i.version = PROTOPLAN_PLUGIN_VERSION;
    i.summary = "hard: a deformable robot's points out of the solid obstacles of its collision pairs, and (two-sided) "
                "the obstacles' convex vertices and edges out of its surface (the collision backend finds the touching "
                "obstacles, exact response with friction; residual: summed depth, m)";
    i.parameters = {robotParam(),
                    sdk::param("contact_margin", sdk::ParamType::Double, "points are kept this far outside obstacles")
                        .withDefault(0.0).range(0, 1).inUnit("m"),
                    sdk::param("friction", sdk::ParamType::Double, "Coulomb friction coefficient at contacts")
                        .withDefault(0.0).range(0, 10),
                    sdk::param("sheets", sdk::ParamType::Enum,
                               "open obstacle meshes: facing (a consistently oriented one is a wall, solid behind "
                               "the side the robot starts on, two-sided like a solid; no side at its open "
                               "boundary) or slab (a slab of sheet_half_thickness either side, robot points only); "
                               "an open mesh that cannot face is a slab")
                        .withDefault("facing")
                        .oneOf({"facing", "slab"}),
                    sdk::param("sheet_half_thickness", sdk::ParamType::Double,
                               "half-thickness of open obstacle meshes read as slabs")
                        .withDefault(1e-3).above(0).inUnit("m"),
                    sdk::param("two_sided", sdk::ParamType::Bool,
                               "also keep the solid obstacles' convex vertices and edges out of the robot's surface "
                               "(false: the robot's points only)")
                        .withDefault(true),
                    sdk::param("contact_skin", sdk::ParamType::Double,
                               "projections aim this far beyond contact_margin, so that surfaces end apart, not "
                               "touching")
                        .withDefault(1e-7).range(0, 1e-3).inUnit("m")};
    i.capabilities = {"hard", "point-level", "deformable"};
    return i;
}

std::unique_ptr<sdk::Constraint> DeformableNonPenetrationProvider::create(const sdk::SceneModel& model,
                                                                          const sdk::ParamValues& params,
                                                                          sdk::Diagnostics& diag) const {
    const std::string type = "deformable_non_penetration";
    auto robot = bindDeformableRobot(model, params, type, diag);
    if (!robot) return nullptr;
    DeformableNonPenetrationOptions o;
    o.contactMargin = params.getDouble("contact_margin");
    o.friction = params.getDouble("friction");
    o.sheetHalfThickness = params.getDouble("sheet_half_thickness");
    o.twoSided = params.getBool("two_sided");
    o.contactSkin = params.getDouble("contact_skin");
    ObstacleSet set;
    std::vector<int> bodies;
    const int before = diag.errorCount();
    for (const auto& [p, q] : model.pairsOf(robot->body)) {
        const int b = p == robot->body ? q : p;
        const sdk::Body& ob = model.bodies[std::size_t(b)];
        if (ob.role != sdk::BodyRole::Obstacle || !ob.solid || !ob.mesh || ob.mesh->empty()) continue;
        try {
            const int k = set.add(*ob.mesh, ob.initialPose, ob.closed);
            if (!set.isSolid(k) && params.getString("sheets") == "facing") {
                const sdk::Pose& start = model.bodies[std::size_t(robot->body)].initialPose;
                std::vector<Vec3> x(robot->model.size());
                for (std::size_t i = 0; i < x.size(); ++i) x[i] = start.transformPoint(robot->model.rest[i]);
                if (!set.faceTowards(k, x))
                    diag.warning("", type + ": open obstacle \"" + ob.name + "\" of robot \"" +
                                         model.robots[robot->robot].name +
                                         "\" cannot face it (its triangles are not consistently oriented, or the "
                                         "robot's start lies on neither side): read as a slab of sheet_half_thickness");
            }
        } catch (const std::invalid_argument& e) {
            diag.error("", type + ": obstacle \"" + ob.name + "\" of robot \"" + model.robots[robot->robot].name +
                               "\": " + e.what());
            continue;
        }
        bodies.push_back(b);
    }
    if (diag.errorCount() != before) return nullptr;
    return std::make_unique<DeformableNonPenetration>(model, std::move(*robot), o, std::move(set), std::move(bodies));
}

}  // namespace protoplan::plugins::dynamics_mass_spring
