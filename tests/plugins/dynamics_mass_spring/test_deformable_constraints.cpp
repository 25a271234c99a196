// The hard constraints of deformable robots (plugin dynamics_mass_spring): volume_preservation,
// surface_tension, material_limits and deformable_non_penetration, run as the host runs them:
// the "mass_spring" dynamics integrates a step, the Gauss-Seidel solver relaxes the constraints
// (point level, in the order given) against a real collision world (the "fcl" backend, which
// follows the deforming mesh). Every property is checked independently of the constraints'
// own functions: penetration with sdk::containsPoint / closestSurfacePoint, the volume with
// sdk::massProperties of the deformed mesh, strains and centroids from the points directly.
#include "mass_spring_test_shapes.h"
#include "deformable_constraints.h"
#include "fcl_provider.h"
#include "gauss_seidel.h"
#include "mass_spring_dynamics.h"

#include "protoplan/testing/null_world.h"
#include "protoplan/mesh.h"
#include "protoplan/testing/scene_builders.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <random>

namespace {

using namespace protoplan;
using namespace protoplan::plugins::dynamics_mass_spring;
using sdk::Vec3;
namespace pt = protoplan::testing;
using pt::depthInside;
using pt::makeWasher;



// Independent exact triangle-triangle test (separating axes: the two face normals, the nine
// edge-edge cross products and the six in-plane edge normals, which decide coplanar pairs); the
// triangles are closed, so touching counts as intersecting. Zero (degenerate) axes are skipped.
using Tri = std::array<Vec3, 3>;
bool trianglesIntersect(const Tri& a, const Tri& b) {
    auto separates = [&](const Vec3& axis) {
        if (axis.squaredNorm() == 0) return false;
        double amin = std::numeric_limits<double>::infinity(), amax = -amin, bmin = amin, bmax = -amin;
        for (const auto& p : a) {
            amin = std::min(amin, axis.dot(p));
            amax = std::max(amax, axis.dot(p));
        }
        for (const auto& p : b) {
            bmin = std::min(bmin, axis.dot(p));
            bmax = std::max(bmax, axis.dot(p));
        }
        return amax < bmin || bmax < amin;
    };
    const Vec3 na = (a[1] - a[0]).cross(a[2] - a[0]), nb = (b[1] - b[0]).cross(b[2] - b[0]);
    if (separates(na) || separates(nb)) return false;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            if (separates((a[(i + 1) % 3] - a[i]).cross(b[(j + 1) % 3] - b[j]))) return false;
    for (int i = 0; i < 3; ++i)
        if (separates(na.cross(a[(i + 1) % 3] - a[i])) || separates(nb.cross(b[(i + 1) % 3] - b[i]))) return false;
    return true;
}

// Number of (robot triangle, obstacle triangle) pairs that intersect: the deformed robot surface
// (the model's triangles over the points) against the obstacle's mesh at `pose`, boxes culling.
int intersectingPairs(const MassSpringModel& m, const std::vector<Vec3>& x, const sdk::Mesh& mesh, const sdk::Pose& pose) {
    std::vector<Tri> obstacle;
    std::vector<sdk::Aabb> boxes;
    for (const auto& t : mesh.triangles) {
        const Tri tri{pose.transformPoint(mesh.vertices[t[0]]), pose.transformPoint(mesh.vertices[t[1]]),
                      pose.transformPoint(mesh.vertices[t[2]])};
        sdk::Aabb b;
        for (const auto& p : tri) b.extend(p);
        obstacle.push_back(tri);
        boxes.push_back(b);
    }
    int count = 0;
    for (const auto& t : m.triangles) {
        const Tri r{x[t[0]], x[t[1]], x[t[2]]};
        sdk::Aabb b;
        for (const auto& p : r) b.extend(p);
        for (std::size_t k = 0; k < obstacle.size(); ++k) count += b.overlaps(boxes[k]) && trianglesIntersect(r, obstacle[k]);
    }
    return count;
}

class Field final : public sdk::ForceField {
public:
    std::function<void(const sdk::RunState&, std::span<sdk::Wrench>)> f;
    void evaluate(const sdk::RunState& s, std::span<sdk::Wrench> w) const override {
        if (f) f(s, w);
    }
};

// Wraps a hard constraint and runs a check after each of its projections.
class Probe final : public sdk::HardConstraint {
public:
    Probe(sdk::HardConstraint& inner, std::function<void(sdk::ConstraintContext&)> after)
        : inner_(inner), after_(std::move(after)) {}
    std::string type() const override { return inner_.type(); }
    sdk::ConstraintLevel level() const override { return inner_.level(); }
    double residual(sdk::ConstraintContext& ctx) override { return inner_.residual(ctx); }
    void project(sdk::ConstraintContext& ctx) override {
        inner_.project(ctx);
        ++projections;
        after_(ctx);
    }
    std::string infeasibility(sdk::ConstraintContext& ctx) override { return inner_.infeasibility(ctx); }
    int projections = 0;

private:
    sdk::HardConstraint& inner_;
    std::function<void(sdk::ConstraintContext&)> after_;
};

// A backend that cannot follow deforming meshes.
using RigidOnlyWorld = protoplan::testing::NullCollisionWorld;

const sdk::ConstraintProvider& providerFor(const std::string& type) {
    static const VolumePreservationProvider volume;
    static const SurfaceTensionProvider tension;
    static const MaterialLimitsProvider material;
    static const DeformableNonPenetrationProvider contact;
    if (type == "volume_preservation") return volume;
    if (type == "surface_tension") return tension;
    if (type == "material_limits") return material;
    if (type == "deformable_non_penetration") return contact;
    throw std::invalid_argument("no provider " + type);
}

// Parameters as the host resolves a study entry (its "type" key is the host's).
sdk::ParamValues resolve(const sdk::Provider& p, nlohmann::json j, sdk::Diagnostics& d) {
    j.erase("type");
    return sdk::resolveParams(p.info().parameters, j, "", {}, nullptr, p.info().name, d);
}

struct ObstacleSpec {
    std::string name;
    sdk::Mesh mesh;
    sdk::Pose pose;
};

// A deformable ball (body 0, robot "ball") and obstacles, a real "fcl" collision world, the
// "mass_spring" dynamics, the constraints of a study's list and the Gauss-Seidel solver, stepped
// the way the engine steps a run.
struct StudyRun {
    sdk::SceneModel model;
    sdk::RunState state, previous;
    std::unique_ptr<sdk::CollisionWorld> world;
    std::unique_ptr<sdk::Dynamics> dynamics;
    std::vector<std::unique_ptr<sdk::Constraint>> owned;
    std::vector<std::unique_ptr<Probe>> probes;
    std::vector<sdk::HardConstraint*> hard;
    std::unique_ptr<sdk::PointSystem> points;
    plugins::solver_gauss_seidel::GaussSeidel solver{{}};
    double h = 5e-4;
    std::vector<sdk::SolverResult> results;

    StudyRun(const sdk::Mesh& ball, nlohmann::json options, const sdk::Pose& start, const std::vector<ObstacleSpec>& obstacles) {
        model.bodies.push_back(pt::makeTestBody("ball", ball, start, true));
        model.bodies[0].robot = 0;
        for (const auto& o : obstacles) model.bodies.push_back(pt::makeTestBody(o.name, o.mesh, o.pose, false));
        sdk::Robot r;
        r.name = "ball";
        r.type = "deformable";
        r.bodies = {0};
        r.referenceBody = 0;
        r.start = start;
        r.options = std::move(options);
        model.robots.push_back(r);
        pt::addAllPairs(model);
    }

    // Creates the components (after the model is final); returns the diagnostics' text.
    std::string setUp(const nlohmann::json& dynamicsParams, const nlohmann::json& constraints) {
        sdk::Diagnostics d;
        const MassSpringDynamicsProvider dp;
        dynamics = dp.create(model, resolve(dp, dynamicsParams, d), d);
        world = plugins::collision_fcl::FclCollisionProvider().createWorld(
            model, sdk::ParamValues(nlohmann::json{{"containment", true}}), d);
        for (const auto& c : constraints) {
            const auto& p = providerFor(c.at("type").get<std::string>());
            auto made = p.create(model, resolve(p, c, d), d);
            if (!made) continue;
            hard.push_back(dynamic_cast<sdk::HardConstraint*>(made.get()));
            owned.push_back(std::move(made));
        }
        points = std::make_unique<sdk::PointSystem>(model);
        state = {};
        state.bodies.resize(model.bodies.size());
        for (std::size_t i = 0; i < model.bodies.size(); ++i) state.bodies[i].pose = model.bodies[i].initialPose;
        state.robots.resize(1);
        if (dynamics) dynamics->initialize(state);
        return d.format();
    }

    template <class T>
    T* constraint() {
        for (auto& c : owned)
            if (auto* t = dynamic_cast<T*>(c.get())) return t;
        return nullptr;
    }

    // Puts a check after every projection of every constraint.
    void probeAll(const std::function<void(sdk::ConstraintContext&)>& after) {
        for (auto& h : hard) {
            probes.push_back(std::make_unique<Probe>(*h, after));
            h = probes.back().get();
        }
    }

    const MassSpringModel& msm() const { return static_cast<const MassSpringDynamics&>(*dynamics).robots()[0].sim.model(); }
    const std::vector<Vec3>& x() const { return state.robots[0].points; }

    sdk::ConstraintContext context() { return {model, previous, state, *world, h, points.get()}; }

    // One engine step: dynamics, obstacles at the new time (static here), relaxation.
    sdk::SolverResult step(const sdk::ForceField& f) {
        previous = state;
        state.contacts.clear();
        dynamics->step(state, f, h);
        state.time = double(previous.step + 1) * h;
        sdk::ConstraintContext cc = context();
        sdk::SolverContext sc{cc, hard};
        const sdk::SolverResult r = solver.relax(sc);
        state.step = previous.step + 1;
        return r;
    }
};

// Mass-weighted centroid and mean velocity of the points, computed here.
std::pair<Vec3, Vec3> centroidOf(const MassSpringModel& m, const sdk::RobotState& rs) {
    Vec3 c = Vec3::Zero(), p = Vec3::Zero();
    double total = 0;
    for (std::size_t i = 0; i < m.mass.size(); ++i) {
        c += m.mass[i] * rs.points[i];
        p += m.mass[i] * Vec3(rs.qd[3 * i], rs.qd[3 * i + 1], rs.qd[3 * i + 2]);
        total += m.mass[i];
    }
    return {c / total, p / total};
}

// The body state is the points' centroid with identity orientation, their mean velocity.
void expectBodyFollowsPoints(const MassSpringModel& m, const sdk::RunState& s, const char* where) {
    const auto [c, v] = centroidOf(m, s.robots[0]);
    const auto& b = s.bodies[0];
    EXPECT_LE((b.pose.position - c).norm(), 1e-14) << where;
    EXPECT_TRUE(b.pose.orientation.coeffs() == sdk::Quat::Identity().coeffs()) << where;
    EXPECT_LE((b.linearVelocity - v).norm(), 1e-12 * (1 + v.norm())) << where;
}

// The deformed mesh: the body's triangles over the first N_s points.
sdk::Mesh deformed(const sdk::Mesh& rest, const std::vector<Vec3>& x) {
    sdk::Mesh m = rest;
    for (std::size_t i = 0; i < m.vertices.size(); ++i) m.vertices[i] = x[i];
    return m;
}

double volumeOf(const sdk::Mesh& m) { return sdk::massProperties(m, 1.0)->volume; }

// Largest strain |l - L| / L over the model's springs, from the points.
double worstStrain(const MassSpringModel& m, const std::vector<Vec3>& x) {
    double w = 0;
    for (const auto& s : m.springs) w = std::max(w, std::abs((x[s.b] - x[s.a]).norm() - s.rest) / s.rest);
    return w;
}

// ---- a ball dropped on a plate --------------------------------------------------------------

struct DropCase {
    const char* model;
};
void PrintTo(const DropCase& c, std::ostream* os) { *os << c.model; }

class SoftSphereOnAPlate : public ::testing::TestWithParam<DropCase> {};

TEST_P(SoftSphereOnAPlate, RestsOnItWithNoPointInside) {
    // A 5 cm ball falls 3 cm onto a plate (top face at z = 0) under gravity, with volume,
    // material-limit and non-penetration constraints and friction. The solver's tolerance is
    // 1e-9 on the summed residuals, one of which is the summed depth (m) of the points in the
    // plate, so at convergence no point is inside by more than 1e-9 m; checked after every step
    // with the SDK's containment test and closest point on the plate's own mesh.
    const std::string layout = GetParam().model;
    nlohmann::json options = {{"model", layout}, {"stiffness", 200}, {"total_mass", 0.1}};
    if (layout == "lattice") options["spacing"] = 0.025;
    const sdk::Mesh plate = sdk::makeBox({1, 1, 0.02});
    const sdk::Pose platePose = pt::at(0, 0, -0.01);
    StudyRun run(sdk::makeIcosphere(0.05, 2), options, pt::at(0, 0, 0.08), {{"plate", plate, platePose}});
    ASSERT_EQ(run.setUp({{"gravity", {0, 0, -9.81}}, {"linear_damping", 10.0}},
                        nlohmann::json::array({{{"type", "material_limits"}, {"robot", "ball"}},
                                               {{"type", "volume_preservation"}, {"robot", "ball"}},
                                               {{"type", "deformable_non_penetration"}, {"robot", "ball"}, {"friction", 0.5}}})),
              "");
    ASSERT_EQ(run.hard.size(), 3u);
    auto* contact = run.constraint<DeformableNonPenetration>();
    ASSERT_TRUE(contact);
    EXPECT_EQ(contact->describe(), "deformable_non_penetration(ball)");
    EXPECT_EQ(contact->obstacleBodies(), std::vector<int>{1});
    const MassSpringModel& m = run.msm();
    int afterProjection = 0;
    run.probeAll([&](sdk::ConstraintContext& ctx) {
        ++afterProjection;
        expectBodyFollowsPoints(m, ctx.state, "after a projection");
    });
    Field none;
    const double tol = 1e-9;
    int contactSteps = 0, notConverged = 0;
    double deepest = 0;
    const int steps = 1600;
    for (int n = 0; n < steps; ++n) {
        const auto r = run.step(none);
        notConverged += r.status != sdk::SolverStatus::Converged;
        for (const auto& p : run.x())
            if (p.z() < 1e-6) deepest = std::max(deepest, depthInside(plate, platePose, p));
        if (!run.state.contacts.empty()) {
            ++contactSteps;
            for (const auto& c : run.state.contacts) {
                EXPECT_EQ(c.bodyA, 0);
                EXPECT_EQ(c.bodyB, 1);
                EXPECT_GT(c.normal.dot(Vec3(0, 0, -1)), 1 - 1e-9);  // from the ball into the plate
                EXPECT_GE(c.depth, 0.0);
            }
        }
        expectBodyFollowsPoints(m, run.state, "after a step");
        if (::testing::Test::HasFailure()) break;
    }
    EXPECT_EQ(notConverged, 0);
    EXPECT_LE(deepest, tol);
    EXPECT_GT(contactSteps, steps / 2);
    EXPECT_GT(afterProjection, 0);
    double lowest = 1, fastest = 0;
    for (const auto& p : run.x()) lowest = std::min(lowest, p.z());
    for (std::size_t i = 0; i < m.size(); ++i)
        fastest = std::max(fastest, Vec3(run.state.robots[0].qd[3 * i], run.state.robots[0].qd[3 * i + 1],
                                         run.state.robots[0].qd[3 * i + 2]).norm());
    EXPECT_GE(lowest, -tol);
    EXPECT_LT(lowest, 1e-6);  // on the plate, not hovering
    EXPECT_LT(fastest, 0.005) << "still moving";
    const double cz = run.state.bodies[0].pose.position.z();
    EXPECT_GT(cz, 0.02);  // resting, not flattened
    EXPECT_LT(cz, 0.05);
    // Phase timing of the dynamics and the constraints.
    const auto* dt = dynamic_cast<const sdk::PhaseTiming*>(run.dynamics.get());
    ASSERT_TRUE(dt);
    ASSERT_EQ(dt->phaseSeconds().size(), 1u);
    EXPECT_EQ(dt->phaseSeconds()[0].first, "integration");
    EXPECT_GT(dt->phaseSeconds()[0].second, 0.0);
    const auto phases = contact->phaseSeconds();
    ASSERT_EQ(phases.size(), 2u);
    EXPECT_EQ(phases[0].first, "detection");
    EXPECT_EQ(phases[1].first, "response");
    EXPECT_GT(phases[0].second, 0.0);
    EXPECT_GT(phases[1].second, 0.0);
    for (auto* c : {static_cast<sdk::Constraint*>(run.constraint<VolumePreservation>()),
                    static_cast<sdk::Constraint*>(run.constraint<MaterialLimits>())}) {
        const auto* t = dynamic_cast<const sdk::PhaseTiming*>(c);
        ASSERT_TRUE(t);
        ASSERT_EQ(t->phaseSeconds().size(), 1u);
        EXPECT_EQ(t->phaseSeconds()[0].first, "projection");
    }
    // Evaluations are reused where nothing moved (the solver asks after every sweep).
    EXPECT_GT(contact->reused(), 0);
}

INSTANTIATE_TEST_SUITE_P(Models, SoftSphereOnAPlate, ::testing::Values(DropCase{"surface"}, DropCase{"lattice"}),
                         [](const auto& info) { return std::string(info.param.model); });

// ---- a ball larger than a hole pulled through it --------------------------------------------

TEST(DeformableConstraints, BallLargerThanAHoleIsPulledThroughWithoutPenetration) {
    // A 10 cm ball (soft springs, volume within 5 %, strain within 0.8) pulled by a force at
    // its centroid (capped goal attraction, as a soft constraint would give it) through an 8 cm
    // hole with a 64-segment rim in a 2 cm plate (it takes about 0.15 s). After every step:
    // every point against the plate's mesh (SDK containment and closest point), no point inside
    // by more than 1e-9 m; and every triangle of the deformed ball against every triangle of
    // the plate (exact test above), none intersecting or touching. That needs no point to
    // travel more than half the plate's thickness per step (checked too).
    const double hole = 0.04, thick = 0.02, tol = 1e-9;
    const sdk::Mesh plate = makeWasher(0.2, hole, thick, 64);
    ASSERT_TRUE(sdk::isClosed(plate));
    const sdk::Pose platePose = sdk::Pose::identity();
    StudyRun run(sdk::makeIcosphere(0.05, 2), {{"stiffness", 3}, {"bending_stiffness", 0.3}, {"total_mass", 0.1}},
            pt::at(0, 0, 0.08), {{"plate", plate, platePose}});
    ASSERT_EQ(run.setUp({{"linear_damping", 1.0}},
                        nlohmann::json::array({{{"type", "material_limits"}, {"robot", "ball"}, {"stress_limit", 0.8}},
                                               {{"type", "volume_preservation"}, {"robot", "ball"}, {"tolerance", 0.05}},
                                               {{"type", "deformable_non_penetration"}, {"robot", "ball"}}})),
              "");
    run.h = 1e-3;  // a point moves at most ~2 mm per step here
    const double mass = run.msm().totalMass();
    Field pull;  // a = sat(40 (g - c), 40) - 6 v, with the goal 2 m below: 40 m/s^2 down throughout
    pull.f = [&](const sdk::RunState& s, std::span<sdk::Wrench> w) {
        Vec3 a = 40 * (Vec3(0, 0, -2) - s.bodies[0].pose.position);
        if (a.norm() > 40) a *= 40 / a.norm();
        w[0].force += mass * (a - 6 * s.bodies[0].linearVelocity);
    };
    double deepest = 0, fastestStep = 0, worstStrainRatio = 0;
    bool through = false;
    int steps = 0, notConverged = 0, crossingSteps = 0, contactSteps = 0;
    for (; steps < 1500 && !through; ++steps) {
        const auto before = run.x();
        notConverged += run.step(pull).status != sdk::SolverStatus::Converged;
        double highest = -1;
        for (std::size_t i = 0; i < before.size(); ++i) {
            const Vec3& p = run.x()[i];
            fastestStep = std::max(fastestStep, (p - before[i]).norm());
            highest = std::max(highest, p.z());
            if (std::abs(p.z()) <= thick / 2 + 1e-6) deepest = std::max(deepest, depthInside(plate, platePose, p));
        }
        worstStrainRatio = std::max(worstStrainRatio, worstStrain(run.msm(), run.x()) / 0.8);
        crossingSteps += intersectingPairs(run.msm(), run.x(), plate, platePose) > 0;
        contactSteps += !run.state.contacts.empty();
        through = highest < -thick / 2;
    }
    EXPECT_TRUE(through) << "centroid at z = " << run.state.bodies[0].pose.position.z() << " after " << steps << " steps";
    EXPECT_LE(deepest, tol);
    EXPECT_LT(fastestStep, thick / 2);
    EXPECT_EQ(notConverged, 0);
    EXPECT_GT(worstStrainRatio, 0.9);  // the squeeze took the springs to their limit
    EXPECT_LE(worstStrainRatio, 1 + 1e-9);
    EXPECT_EQ(crossingSteps, 0);
    EXPECT_GT(contactSteps, 50);
}

// ---- a sharp edge pressed into the middle of a robot triangle --------------------------------

// A coarse soft ball (icosphere subdivision 1, 80 triangles about 3 cm across), turned so that
// one triangle faces straight down with an edge along x, is pulled down onto the top edge of a
// long box turned 45° about x: a 90° ridge along x at z = 0, under the middle of that triangle,
// whose vertices are 20 cm away, far outside the ball (so only the box's edges can act). Returns
// how many steps had a robot triangle intersecting a box triangle (exact test above), how many
// did not converge, the deepest point inside the box, the steps with contacts (each checked as
// it comes) and the lowest centroid.
struct RidgePress {
    int crossingSteps = 0, notConverged = 0, contactSteps = 0;
    double deepest = 0, lowestCentroid = 1;
};
struct Ridge {
    sdk::Mesh mesh;
    sdk::Pose pose;
    std::function<double(const Vec3&)> depth;  // of a world point in the solid, 0 outside
};
// The box: a 40 cm bar of 5 cm square section turned 45° about x, its top edge along x at z = 0.
Ridge boxRidge() {
    Ridge r;
    r.mesh = sdk::makeBox({0.4, 0.05, 0.05});
    r.pose.position = {0, 0, -0.025 * std::sqrt(2.0)};
    r.pose.orientation = sdk::Quat(Eigen::AngleAxisd(M_PI / 4, Vec3::UnitX()));
    r.depth = [m = r.mesh, pose = r.pose](const Vec3& p) { return depthInside(m, pose, p); };
    return r;
}
RidgePress pressOntoARidge(const Ridge& ridge, const nlohmann::json& contact, int steps) {
    // A slab pushes a point that crossed it on out of its far side: its contacts may point up.
    const bool slab = contact.value("sheets", "") == "slab";
    sdk::Mesh ball = sdk::makeIcosphere(0.05, 1);
    {
        // The triangle of the first face's middle, turned to face -z with its first edge along x.
        const auto& t = ball.triangles[3];
        const Vec3 a = ball.vertices[t[0]], b = ball.vertices[t[1]], c = ball.vertices[t[2]];
        const sdk::Quat down = sdk::Quat::FromTwoVectors((a + b + c).normalized(), Vec3(0, 0, -1));
        const Vec3 e = down * (b - a);
        const sdk::Quat spin(Eigen::AngleAxisd(-std::atan2(e.y(), e.x()), Vec3::UnitZ()));
        sdk::Pose turn;
        turn.orientation = (spin * down).normalized();
        ball = sdk::transformed(ball, turn);
    }
    double bottom = 1;
    for (const auto& v : ball.vertices) bottom = std::min(bottom, v.z());
    const sdk::Mesh& box = ridge.mesh;
    const sdk::Pose& boxPose = ridge.pose;
    nlohmann::json nonPenetration = contact;
    nonPenetration["type"] = "deformable_non_penetration";
    nonPenetration["robot"] = "ball";
    StudyRun run(ball, {{"stiffness", 150}, {"bending_stiffness", 15}, {"total_mass", 0.1}}, pt::at(0, 0, -bottom + 0.002),
                 {{"box", box, boxPose}});
    const std::string errors = run.setUp(
        {{"linear_damping", 4.0}},
        nlohmann::json::array({{{"type", "material_limits"}, {"robot", "ball"}, {"stress_limit", 0.6}},
                               {{"type", "volume_preservation"}, {"robot", "ball"}, {"tolerance", 0.05}},
                               nonPenetration}));
    EXPECT_EQ(errors, "");
    const double mass = run.msm().totalMass();
    Field press;  // 30 m/s^2 down at the centroid, damped
    press.f = [&](const sdk::RunState& st, std::span<sdk::Wrench> w) {
        w[0].force += mass * (Vec3(0, 0, -30) - 4 * st.bodies[0].linearVelocity);
    };
    RidgePress out;
    for (int n = 0; n < steps; ++n) {
        SCOPED_TRACE("step " + std::to_string(n) + ", contact " + contact.dump());
        out.notConverged += run.step(press).status != sdk::SolverStatus::Converged;
        out.crossingSteps += intersectingPairs(run.msm(), run.x(), box, boxPose) > 0;
        for (const auto& p : run.x()) out.deepest = std::max(out.deepest, ridge.depth(p));
        out.contactSteps += !run.state.contacts.empty();
        for (const auto& c : run.state.contacts) {
            EXPECT_EQ(c.bodyA, 0);
            EXPECT_EQ(c.bodyB, 1);
            if (!slab) {
                EXPECT_LT(c.normal.z(), 0.0);  // from the ball down into the box
            }
            EXPECT_NEAR(c.normal.norm(), 1.0, 1e-12);
            EXPECT_GE(c.depth, 0.0);
        }
        out.lowestCentroid = std::min(out.lowestCentroid, run.state.bodies[0].pose.position.z());
    }
    return out;
}

TEST(DeformableConstraints, SharpEdgeStaysOutOfTheSurfaceBetweenThePoints) {
    // With the robot's points alone kept out (two_sided false), the ridge pokes through the
    // triangle between its vertices: robot and box triangles intersect while the ball presses.
    const int steps = 150;
    const RidgePress points = pressOntoARidge(boxRidge(), {{"two_sided", false}}, steps);
    EXPECT_EQ(points.notConverged, 0);
    EXPECT_LE(points.deepest, 1e-9);  // no point inside ...
    EXPECT_GT(points.crossingSteps, steps / 2);  // ... yet the surfaces intersect
    // Two-sided (the default): the ridge's edges push the triangle off, and no robot triangle
    // intersects (or touches) a box triangle at any step.
    const RidgePress surface = pressOntoARidge(boxRidge(), nlohmann::json::object(), steps);
    EXPECT_EQ(surface.notConverged, 0);
    EXPECT_LE(surface.deepest, 1e-9);
    EXPECT_EQ(surface.crossingSteps, 0);
    EXPECT_GT(surface.contactSteps, steps / 2);
    // Pressed into it, not held off: the centroid came within 3 cm of the ridge (at rest the
    // bottom triangle's centre is 4.7 cm below it).
    EXPECT_LT(surface.lowestCentroid, 0.03) << surface.lowestCentroid;
    EXPECT_GT(surface.lowestCentroid, points.lowestCentroid);
}

// The box ridge's two upper faces alone, as an open sheet (a tent: 6 vertices, 4 triangles),
// wound with its normals up (out of the box) or down. Behind it is the box's upper part: a
// point under both faces within the tent's span is (z + |y|) / sqrt(2) deep.
Ridge tentRidge(bool normalsUp) {
    const double a = 0.05 / std::sqrt(2.0);
    Ridge r;
    r.mesh.vertices = {{-0.2, 0, 0}, {0.2, 0, 0}, {-0.2, -a, -a}, {0.2, -a, -a}, {-0.2, a, -a}, {0.2, a, -a}};
    r.mesh.triangles = {{0, 2, 3}, {0, 3, 1}, {0, 1, 5}, {0, 5, 4}};
    if (!normalsUp)
        for (auto& t : r.mesh.triangles) std::swap(t[1], t[2]);
    r.depth = [a](const Vec3& p) {
        if (std::abs(p.x()) > 0.2 || std::abs(p.y()) > a || p.z() < -2 * a) return 0.0;
        return std::max(0.0, -(p.z() + std::abs(p.y())) / std::sqrt(2.0));
    };
    return r;
}

TEST(DeformableConstraints, AnOpenSheetFacesTheRobotAndKeepsItsRidgeOutOfTheSurface) {
    const int steps = 150;
    {
        const sdk::Mesh up = tentRidge(true).mesh;
        for (const auto& t : up.triangles)
            ASSERT_GT((up.vertices[t[1]] - up.vertices[t[0]]).cross(up.vertices[t[2]] - up.vertices[t[0]]).z(), 0);
    }
    // Read as a slab, the sheet keeps the points out (none behind it) but its ridge pokes
    // between them, as the box's did with points only.
    const RidgePress slab = pressOntoARidge(tentRidge(true), {{"sheets", "slab"}}, steps);
    EXPECT_GT(slab.crossingSteps, steps / 2);
    // Facing (the default): solid behind the side the ball starts on, its ridge a convex edge
    // of the two-sided test, exactly as the closed box: no triangle pair intersects, no point
    // behind it, and the ball is pressed into it, not held off.
    const RidgePress up = pressOntoARidge(tentRidge(true), nlohmann::json::object(), steps);
    EXPECT_EQ(up.notConverged, 0);
    EXPECT_LE(up.deepest, 1e-9);
    EXPECT_EQ(up.crossingSteps, 0);
    EXPECT_GT(up.contactSteps, steps / 2);
    EXPECT_LT(up.lowestCentroid, 0.03) << up.lowestCentroid;
    // Wound the other way, the sheet is turned to face the ball: the same run, bit for bit.
    const RidgePress down = pressOntoARidge(tentRidge(false), nlohmann::json::object(), steps);
    EXPECT_EQ(down.crossingSteps, up.crossingSteps);
    EXPECT_EQ(down.contactSteps, up.contactSteps);
    EXPECT_EQ(down.lowestCentroid, up.lowestCentroid);
}

TEST(DeformableConstraints, AFacingSheetsOpenEdgeIsAKnifeEdgeOfTheTwoSidedTest) {
    // A 60 x 30 cm sheet in z = 0 whose open edge (y = 0, along x) cuts 3 mm into a 5 cm ball
    // centred beyond it and 2 cm above, between the ball's points (none lies behind the sheet;
    // most are above it, so the sheet faces up). The edge is a convex feature: its deepest point inside
    // the ball is reported, to be pushed out along the sheet's plane, away from the sheet (+y).
    const sdk::Mesh ball = sdk::makeIcosphere(0.05, 2);
    sdk::Mesh sheet;
    sheet.vertices = {{-0.3, -0.3, 0}, {0.3, -0.3, 0}, {0.3, 0, 0}, {-0.3, 0, 0}};
    sheet.triangles = {{0, 1, 2}, {0, 2, 3}};
    const Vec3 centre(0, std::sqrt(0.047 * 0.047 - 0.02 * 0.02), 0.02);
    std::vector<Vec3> x;
    for (const auto& v : ball.vertices) x.push_back(centre + v);
    const sdk::Mesh placed = deformed(ball, x);
    ObstacleSet set;
    set.add(sheet, sdk::Pose::identity(), false);
    ASSERT_FALSE(set.isSolid(0));
    ASSERT_TRUE(set.faceTowards(0, x));
    EXPECT_TRUE(set.isFacing(0));
    EXPECT_EQ(set.convexFeatures(0), (std::pair<std::size_t, std::size_t>{4, 4}));  // its four open edges
    ASSERT_GT(intersectingPairs(buildModel(ball, {}), x, sheet, sdk::Pose::identity()), 0);
    std::vector<ObstacleSet::Hit> hits;
    set.detect(0, x, hits);
    EXPECT_TRUE(hits.empty());
    const MassSpringModel m = buildModel(ball, {});
    RobotSurface surface(m);
    surface.update(x);
    std::vector<ObstacleSet::SurfaceHit> features;
    ObstacleSet::SurfaceScratch scratch;
    set.detectSurface(0, surface, features, scratch);
    ASSERT_FALSE(features.empty());
    for (const auto& h : features) {
        EXPECT_LT(h.signedDistance, 0);
        EXPECT_NEAR(h.point.y(), 0, 1e-12);
        EXPECT_NEAR(h.point.z(), 0, 1e-12);
        EXPECT_NEAR(-h.normal.y(), 1, 1e-12);  // the push: along -normal = +y
        EXPECT_TRUE(sdk::containsPoint(placed, h.point));
    }
    // A sheet whose sides the points do not decide (as many above as below) stays a slab.
    std::vector<Vec3> level;
    for (const auto& v : ball.vertices) {
        level.push_back(Vec3(0, -0.1, 0) + v);
        level.push_back(Vec3(0, -0.1, 0) + Vec3(v.x(), v.y(), -v.z()));
    }
    ObstacleSet split;
    split.add(sheet, sdk::Pose::identity(), false);
    EXPECT_FALSE(split.faceTowards(0, level));
    EXPECT_FALSE(split.isSolid(0));
}

TEST(DeformableConstraints, ObstacleQueriesSkippedByTheDistanceBoundChangeNothing) {
    // detect() skips a point that has moved less than its last distance beyond the margin; with
    // a facing sheet that bound also keeps away from the open boundary, where a point may change
    // side without crossing. Over a random walk near a closed box and a facing tent (boundary
    // included), the hits equal those of a fresh set that has seen nothing, at every step.
    // Two small patches far off make the tent's box hold its surroundings: a point outside an
    // obstacle's box is looked up only within the margin, and the bound matters inside it.
    sdk::Mesh tentMesh = tentRidge(true).mesh;
    for (const Vec3& corner : {Vec3(-0.3, -0.3, -0.3), Vec3(0.3, 0.3, 0.2)}) {
        const auto base = std::int32_t(tentMesh.vertices.size());
        for (const Vec3& d : {Vec3(0, 0, 0), Vec3(0.01, 0, 0), Vec3(0, 0.01, 0)}) tentMesh.vertices.push_back(corner + d);
        tentMesh.triangles.push_back({base, base + 1, base + 2});
    }
    const sdk::Mesh box = sdk::makeBox({0.1, 0.1, 0.1});
    auto build = [&](ObstacleSet& set, const std::vector<Vec3>& start) {
        set.setMargin(0.002);
        set.add(box, pt::at(0.3, 0, 0));
        set.add(tentMesh, sdk::Pose::identity(), false);
        ASSERT_TRUE(set.faceTowards(1, start));
    };
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-1, 1);
    std::vector<Vec3> x;
    for (int k = 0; k < 300; ++k) x.push_back(Vec3(0.35 * u(rng), 0.08 * u(rng), 0.02 + 0.03 * std::abs(u(rng))));
    // and around the tent's lower open edge (y = a, z = -a), where the side changes at the seam
    const double a = 0.05 / std::sqrt(2.0);
    for (int k = 0; k < 300; ++k) x.push_back(Vec3(0.15 * u(rng), a + 0.015 * u(rng), -a + 0.015 * u(rng)));
    const std::vector<Vec3> start = x;  // both sets face the points where they started
    ObstacleSet warm;
    build(warm, start);
    int hitsSeen = 0;
    for (int n = 0; n < 200; ++n) {
        for (std::size_t k = 0; k < x.size(); ++k)
            x[k] += (k < 300 ? 0.004 : 0.002) * Vec3(u(rng), u(rng), u(rng) - (k < 300 ? 0.1 : 0.0));
        ObstacleSet fresh;
        build(fresh, start);
        for (int i = 0; i < 2; ++i) {
            std::vector<ObstacleSet::Hit> a, b;
            warm.detect(i, x, a);
            fresh.detect(i, x, b);
            ASSERT_EQ(a.size(), b.size()) << "step " << n << ", obstacle " << i;
            for (std::size_t k = 0; k < a.size(); ++k) {
                EXPECT_EQ(a[k].point, b[k].point);
                EXPECT_EQ(a[k].signedDistance, b[k].signedDistance);
                EXPECT_EQ(a[k].target, b[k].target);
            }
            hitsSeen += int(a.size());
        }

    }
    EXPECT_GT(hitsSeen, 1000);
}

TEST(DeformableConstraints, RobotSurfaceAndConvexFeaturesAgreeWithTheSdk) {
    // The robot-side queries of the two-sided test on a bumpy ball (radii within ±15 %, not
    // self-intersecting): the signed distance by pseudo-normal against sdk::containsPoint and
    // the brute-force closest point, and a ray's crossings (leaving minus entering) against
    // containment.
    const sdk::Mesh ball = sdk::makeIcosphere(0.05, 2);
    StudyRun run(ball, {{"total_mass", 0.1}}, sdk::Pose::identity(), {});
    ASSERT_EQ(run.setUp(nlohmann::json::object(), nlohmann::json::array()), "");
    const MassSpringModel& m = run.msm();
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-1, 1);
    std::vector<Vec3> x = m.rest;
    for (auto& p : x) p *= 1 + 0.15 * u(rng);
    RobotSurface surface(m);
    surface.update(x);
    const sdk::Mesh bumpy = deformed(ball, x);
    int inside = 0;
    for (int k = 0; k < 2000; ++k) {
        const Vec3 p(0.07 * u(rng), 0.07 * u(rng), 0.07 * u(rng));
        const auto c = surface.closest(p, k % 3 == 0 ? -1 : k % int(m.triangles.size()));
        const bool in = sdk::containsPoint(bumpy, p);
        inside += in;
        EXPECT_NEAR(std::abs(c.signedDistance), (sdk::closestSurfacePoint(bumpy, p) - p).norm(), 1e-12) << k;
        EXPECT_EQ(c.signedDistance < 0, in) << k;
        const Vec3 dir = Vec3(u(rng), u(rng), u(rng)).normalized();
        const auto ray = surface.raycast(p, dir, 1.0);
        EXPECT_EQ(ray.winding, in ? 1 : 0) << k;
        if (in) {
            EXPECT_TRUE(ray.exiting) << k;
        }
    }
    EXPECT_GT(inside, 200);
    // Convex features: a box's 8 corners and 12 edges (not its face diagonals); a washer of n
    // segments: its 4n vertices and the 5n edges of its four rims and outer wall (not the
    // concave hole wall, nor the flat faces' diagonals).
    ObstacleSet set;
    set.add(sdk::makeBox({0.1, 0.2, 0.3}), sdk::Pose::identity());
    set.add(makeWasher(0.2, 0.04, 0.02, 64), sdk::Pose::identity());
    EXPECT_EQ(set.convexFeatures(0), (std::pair<std::size_t, std::size_t>{8, 12}));
    EXPECT_EQ(set.convexFeatures(1), (std::pair<std::size_t, std::size_t>{4 * 64, 5 * 64}));
}

// ---- volume, material limits, surface tension -----------------------------------------------

// A ball of 162 points, no gravity, its top half moving down and its bottom half up at `speed`
// (a squeeze; negative: a pull), with the given constraints; returns the largest |V - V0| / V0
// and the largest strain over `steps` steps.
struct Squeeze {
    double volumeError = 0, strain = 0;
    int notConverged = 0;
};
Squeeze squeeze(double speed, const nlohmann::json& constraints, double stiffness, int steps) {
    const sdk::Mesh ball = sdk::makeIcosphere(0.05, 2);
    StudyRun run(ball, {{"stiffness", stiffness}, {"total_mass", 0.1}}, sdk::Pose::identity(), {});
    const std::string errors = run.setUp({{"linear_damping", 2.0}}, constraints);
    EXPECT_EQ(errors, "");
    auto& qd = run.state.robots[0].qd;
    for (std::size_t i = 0; i < ball.vertices.size(); ++i) qd[3 * i + 2] = ball.vertices[i].z() > 0 ? -speed : speed;
    const double v0 = volumeOf(ball);
    Squeeze out;
    Field none;
    for (int n = 0; n < steps; ++n) {
        out.notConverged += run.step(none).status != sdk::SolverStatus::Converged;
        out.volumeError = std::max(out.volumeError, std::abs(volumeOf(deformed(ball, run.x())) - v0) / v0);
        out.strain = std::max(out.strain, worstStrain(run.msm(), run.x()));
    }
    return out;
}

TEST(DeformableConstraints, VolumeStaysWithinToleranceUnderASqueeze) {
    const double eps = 0.01;
    const auto free = squeeze(1.5, nlohmann::json::array(), 40, 200);
    EXPECT_GT(free.volumeError, 5 * eps);  // the squeeze is real: without the constraint it fails
    const auto held = squeeze(1.5, nlohmann::json::array({{{"type", "volume_preservation"}, {"robot", "ball"}, {"tolerance", eps}}}),
                              40, 200);
    EXPECT_EQ(held.notConverged, 0);
    // Converged: the residual max(0, |V - V0| - eps V0) / V0 is below the solver's 1e-9; the SDK's
    // volume of the deformed mesh agrees to rounding.
    EXPECT_LE(held.volumeError, eps + 1e-9);
}

TEST(DeformableConstraints, NoSpringBeyondItsStressLimitUnderAPull) {
    const double limit = 0.1;
    const auto free = squeeze(-1.5, nlohmann::json::array(), 20, 200);
    EXPECT_GT(free.strain, 1.5 * limit);  // the pull overstretches springs without the constraint
    const auto held = squeeze(-1.5, nlohmann::json::array({{{"type", "material_limits"}, {"robot", "ball"}, {"stress_limit", limit}}}),
                              20, 200);
    EXPECT_EQ(held.notConverged, 0);
    EXPECT_GT(held.strain, 0.9 * limit);  // at the limit...
    EXPECT_LE(held.strain, limit + 1e-9);  // ...and not beyond (the residual sums the excess strain)
}

TEST(DeformableConstraints, SurfaceTensionResidualReachesZero) {
    // Points jittered by up to 2 mm on a 5 cm ball bend its hinges by up to ~0.3 rad; one
    // relaxation puts every hinge within angle_tolerance of its rest angle: the residual is 0.
    const sdk::Mesh ball = sdk::makeIcosphere(0.05, 2);
    StudyRun run(ball, {{"total_mass", 0.1}}, sdk::Pose::identity(), {});
    ASSERT_EQ(run.setUp(nlohmann::json::object(),
                        nlohmann::json::array({{{"type", "surface_tension"}, {"robot", "ball"}, {"angle_tolerance", 0.05}}})),
              "");
    auto* tension = run.constraint<SurfaceTension>();
    ASSERT_TRUE(tension);
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(-0.002, 0.002);
    for (auto& p : run.state.robots[0].points) p += Vec3(u(rng), u(rng), u(rng));
    run.previous = run.state;
    auto cc = run.context();
    const double before = tension->residual(cc);
    EXPECT_GT(before, 1.0);  // rad, summed over 480 hinges
    sdk::SolverContext sc{cc, run.hard};
    const auto r = run.solver.relax(sc);
    EXPECT_EQ(r.status, sdk::SolverStatus::Converged) << r.residual;
    EXPECT_EQ(tension->residual(cc), 0.0);
    // Independently: the angle between the outward normals of the two triangles at every edge.
    auto normalsAngle = [&](const std::vector<Vec3>& x, const Hinge& h) {
        const Vec3 n1 = (x[h.b] - x[h.a]).cross(x[h.c] - x[h.a]).normalized();
        const Vec3 n2 = (x[h.a] - x[h.b]).cross(x[h.d] - x[h.b]).normalized();
        return std::acos(std::clamp(n1.dot(n2), -1.0, 1.0));
    };
    const MassSpringModel& m = tension->model();
    double worst = 0;
    for (const auto& h : m.hinges) worst = std::max(worst, std::abs(normalsAngle(run.x(), h) - normalsAngle(m.rest, h)));
    EXPECT_LE(worst, 0.05 + 1e-9);
    expectBodyFollowsPoints(run.msm(), run.state, "after relaxation");
}

// ---- one projection: velocities, pose, contacts ---------------------------------------------

TEST(DeformableConstraints, ProjectionsSetVelocityFromTheCorrectionAndTheBodyFromThePoints) {
    const sdk::Mesh plate = sdk::makeBox({1, 1, 0.02});
    const sdk::Pose platePose = pt::at(0, 0, -0.01);
    // The ball's lowest point 5 mm inside the plate.
    StudyRun run(sdk::makeIcosphere(0.05, 2), {{"total_mass", 0.1}}, pt::at(0, 0, 0.045), {{"plate", plate, platePose}});
    ASSERT_EQ(run.setUp(nlohmann::json::object(),
                        nlohmann::json::array({{{"type", "volume_preservation"}, {"robot", "ball"}},
                                               {{"type", "material_limits"}, {"robot", "ball"}, {"stress_limit", 0.05}},
                                               {{"type", "deformable_non_penetration"}, {"robot", "ball"}}})),
              "");
    const MassSpringModel& m = run.msm();
    std::mt19937 rng(9);
    std::uniform_real_distribution<double> u(-0.2, 0.2);
    auto& rs = run.state.robots[0];
    // Squash the ball by 20 % along x, moving obliquely down with a random spread.
    const Vec3 centre = run.state.bodies[0].pose.position;
    for (auto& p : rs.points) p.x() = centre.x() + 0.8 * (p.x() - centre.x());
    for (auto& q : rs.qd) q = u(rng);
    for (std::size_t i = 0; i < m.size(); ++i) rs.qd[3 * i + 2] -= 1.0;
    run.previous = run.state;
    run.state.time = run.h;
    auto cc = run.context();
    for (auto* c : run.hard) {
        const auto x0 = rs.points;
        const auto qd0 = rs.qd;
        c->project(cc);
        expectBodyFollowsPoints(m, run.state, c->type().c_str());
        int moved = 0;
        for (std::size_t i = 0; i < m.size(); ++i) {
            const Vec3 dx = rs.points[i] - x0[i];
            const Vec3 dv = Vec3(rs.qd[3 * i], rs.qd[3 * i + 1], rs.qd[3 * i + 2]) - Vec3(qd0[3 * i], qd0[3 * i + 1], qd0[3 * i + 2]);
            moved += dx.norm() > 0;
            if (c->type() != "deformable_non_penetration") {
                EXPECT_LE((dv - dx / run.h).norm(), 1e-9 * (1 + dx.norm() / run.h)) << c->type() << " point " << i;
            } else if (dx.norm() > 0) {
                // Pushed up out of the plate (friction 0): the correction's velocity, then no
                // approach velocity left; the tangential velocity is untouched.
                const Vec3 v(rs.qd[3 * i], rs.qd[3 * i + 1], rs.qd[3 * i + 2]);
                EXPECT_GE(v.z(), -1e-12) << i;
                // (the push is along z; x and y change by the rounding of the plate's frame
                // transforms, a few 1e-16 m, over h)
                EXPECT_NEAR(v.x(), qd0[3 * i], 1e-11) << i;
                EXPECT_NEAR(v.y(), qd0[3 * i + 1], 1e-11) << i;
                EXPECT_LE(depthInside(plate, platePose, rs.points[i]), 1e-12) << i;
            } else {
                EXPECT_EQ(dv.norm(), 0.0) << i;
            }
        }
        EXPECT_GT(moved, 0) << c->type();
    }
    // One contact per point pushed, in pair order (ball = body 0 first), normal from the ball to
    // the plate; projecting again in the same step replaces them rather than adding duplicates.
    const auto contacts = run.state.contacts;
    ASSERT_FALSE(contacts.empty());
    for (const auto& c : contacts) {
        EXPECT_EQ(c.bodyA, 0);
        EXPECT_EQ(c.bodyB, 1);
        EXPECT_NEAR(c.normal.z(), -1.0, 1e-12);
        EXPECT_GT(c.depth, 0.0);
        EXPECT_LE(c.depth, 0.02);
        EXPECT_NEAR(c.point.z(), 1e-7, 1e-12);  // on the plate + contact_skin
    }
    for (auto& p : rs.points) p.z() -= 0.001;
    run.hard.back()->project(cc);
    EXPECT_GE(run.state.contacts.size(), contacts.size());
    for (std::size_t i = 0; i < run.state.contacts.size(); ++i)
        for (std::size_t j = i + 1; j < run.state.contacts.size(); ++j)
            EXPECT_FALSE(run.state.contacts[i].point == run.state.contacts[j].point) << i << " " << j;
}

TEST(DeformableConstraints, NonPenetrationReusesItsEvaluationAndNeedsADeformableBackend) {
    const sdk::Mesh plate = sdk::makeBox({1, 1, 0.02});
    StudyRun run(sdk::makeIcosphere(0.05, 1), {{"total_mass", 0.1}}, pt::at(0, 0, 0.047), {{"plate", plate, pt::at(0, 0, -0.01)}});
    ASSERT_EQ(run.setUp(nlohmann::json::object(),
                        nlohmann::json::array({{{"type", "deformable_non_penetration"}, {"robot", "ball"}}})),
              "");
    auto* c = run.constraint<DeformableNonPenetration>();
    run.previous = run.state;
    auto cc = run.context();
    const auto calls0 = run.world->stats().collideCalls;
    const sdk::Pose platePose = pt::at(0, 0, -0.01);
    auto depthSum = [&] {
        double sum = 0;
        for (const auto& p : run.x()) sum += depthInside(plate, platePose, p);
        return sum;
    };
    const double r = c->residual(cc);
    EXPECT_GT(r, 0.003 - 1e-12);  // the lowest point (a vertex at -z) is 3 mm inside
    EXPECT_NEAR(r, depthSum(), 1e-12);
    EXPECT_EQ(c->residual(cc), r);
    EXPECT_EQ(run.world->stats().collideCalls - calls0, 1);  // the second answer was remembered
    EXPECT_EQ(c->reused(), 1);
    EXPECT_EQ(c->infeasibility(cc), "");
    c->project(cc);
    EXPECT_EQ(run.world->stats().collideCalls - calls0, 1);  // project used it too
    EXPECT_EQ(c->evaluations(), 1);
    EXPECT_EQ(c->residual(cc), 0.0);
    // Points moved: evaluated anew, but the plate was in contact in this step, so it gets the
    // exact test without asking the backend (which would have to prove that surfaces kept
    // contact_skin apart do not touch, its most expensive case) ...
    EXPECT_EQ(c->evaluations(), 2);
    EXPECT_EQ(run.world->stats().collideCalls - calls0, 1);
    // ... in this step and the next; two steps later, without contact since, the backend is
    // asked again.
    run.previous.step += 1;
    for (auto& p : run.state.robots[0].points) p.z() -= 1e-3;
    EXPECT_NEAR(c->residual(cc), depthSum(), 1e-12);
    EXPECT_EQ(run.world->stats().collideCalls - calls0, 1);
    run.previous.step += 2;
    for (auto& p : run.state.robots[0].points) p.z() -= 1e-6;
    EXPECT_NEAR(c->residual(cc), depthSum(), 1e-12);
    EXPECT_EQ(run.world->stats().collideCalls - calls0, 2);
    EXPECT_EQ(c->evaluations(), 4);
    for (auto& p : run.state.robots[0].points) p.z() += 1e-3 + 1e-6;

    // A backend without deformable support: infeasible, with a message that says why; the
    // residual still measures (box culling and the exact test).
    RigidOnlyWorld rigid(run.model);
    for (auto& p : run.state.robots[0].points) p.z() -= 0.002;
    sdk::ConstraintContext rc{run.model, run.previous, run.state, rigid, run.h, run.points.get()};
    const std::string why = c->infeasibility(rc);
    EXPECT_NE(why.find("deformable"), std::string::npos) << why;
    EXPECT_NEAR(c->residual(rc), depthSum(), 1e-12);
    EXPECT_GT(depthSum(), 0.002 - 1e-7 - 1e-12);  // projected to contact_skin outside, then 2 mm down
    sdk::SolverContext sc{rc, run.hard};
    const auto res = run.solver.relax(sc);
    EXPECT_EQ(res.status, sdk::SolverStatus::Infeasible);
    EXPECT_NE(res.detail.find("deformable_non_penetration(ball)"), std::string::npos) << res.detail;
}

// ---- errors ---------------------------------------------------------------------------------

TEST(DeformableConstraints, BadRobotNamesAndTypesAreLocatedErrors) {
    sdk::SceneModel model;
    model.bodies.push_back(pt::makeTestBody("box", sdk::makeBox({0.1, 0.1, 0.1}), sdk::Pose::identity(), true));
    model.bodies[0].robot = 0;
    sdk::Robot r;
    r.name = "box";
    r.type = "rigid";
    r.bodies = {0};
    r.referenceBody = 0;
    model.robots.push_back(r);
    for (const char* type : {"volume_preservation", "surface_tension", "material_limits", "deformable_non_penetration"}) {
        const auto& p = providerFor(type);
        EXPECT_TRUE(p.hard());
        EXPECT_EQ(p.info().name, type);
        const std::vector<std::pair<std::string, std::string>> cases = {
            {"nosuch", "no robot named \"nosuch\"; robots in this study: box"},
            {"box", "robot \"box\" is of type rigid; this constraint acts on robots of type deformable"}};
        for (const auto& [robot, expected] : cases) {
            sdk::Diagnostics d;
            const auto params = resolve(p, {{"robot", robot}}, d);
            ASSERT_FALSE(d.hasErrors()) << d.format();
            EXPECT_FALSE(p.create(model, params, d));
            ASSERT_EQ(d.items().size(), 1u) << d.format();
            EXPECT_EQ(d.items()[0].pointer, "/robot");
            EXPECT_EQ(d.items()[0].message, std::string(type) + ": " + expected);
        }
        // "robot" is required, and no key is unknown.
        sdk::Diagnostics d;
        resolve(p, {{"robots", "box"}}, d);
        EXPECT_NE(d.format().find("robots"), std::string::npos) << d.format();
        EXPECT_NE(d.format().find("robot"), std::string::npos);
    }
    // Bad robot options: at the constraint's "robot".
    model.robots[0].type = "deformable";
    model.robots[0].options = {{"stiffnes", 3}};
    sdk::Diagnostics d;
    const auto& p = providerFor("volume_preservation");
    EXPECT_FALSE(p.create(model, resolve(p, {{"robot", "box"}}, d), d));
    ASSERT_TRUE(d.hasErrors());
    EXPECT_EQ(d.items()[0].pointer, "/robot");
    EXPECT_NE(d.items()[0].message.find("unknown key \"stiffnes\""), std::string::npos) << d.format();
}

}  // namespace
