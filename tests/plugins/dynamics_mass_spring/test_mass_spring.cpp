// Mass-spring dynamics core (SPEC §4): model building, the symplectic integrator against the
// analytic spring period and energy conservation, constraints (volume, material limits,
// non-penetration) in the core's reference simulator, a soft sphere dropped on a plane and
// squeezed through a hole, and the "mass_spring" provider's RunState contract. The constraint
// plugins, with the provider, the solver and a collision world: test_deformable_constraints.cpp.
#include "mass_spring_test_shapes.h"
#include "mass_spring_constraints.h"
#include "mass_spring_dynamics.h"
#include "mass_spring_model.h"
#include "mass_spring_simulator.h"

#include "protoplan/mesh.h"
#include "protoplan/testing/scene_builders.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>

namespace {

using namespace protoplan;
using namespace protoplan::plugins::dynamics_mass_spring;
using sdk::Vec3;
namespace pt = protoplan::testing;
using pt::depthInside;
using pt::makeWasher;


// Two unit-free point masses joined by one spring along x.
MassSpringModel twoMasses(double m, double k, double L) {
    MassSpringModel model;
    model.rest = {Vec3::Zero(), Vec3(L, 0, 0)};
    model.mass = {m, m};
    Spring s;
    s.a = 0;
    s.b = 1;
    s.rest = L;
    s.stiffness = k;
    s.damping = 0;
    s.stressLimit = 0;
    model.springs = {s};
    return model;
}

// Gershgorin bound on the highest angular frequency of the spring network, rad/s:
// omega^2 <= max_i sum_j 2 k_ij / min(m_i, m_j).
double omegaMax(const MassSpringModel& m) {
    std::vector<double> row(m.size(), 0.0);
    for (const auto& s : m.springs) {
        const double w = 2 * s.stiffness / std::min(m.mass[s.a], m.mass[s.b]);
        row[s.a] += w;
        row[s.b] += w;
    }
    return std::sqrt(*std::max_element(row.begin(), row.end()));
}


// ---- model building -------------------------------------------------------------------------

TEST(MassSpringModel, SurfaceModelOfAnIcosphere) {
    const sdk::Mesh mesh = sdk::makeIcosphere(0.05, 2);
    ModelOptions o;
    o.totalMass = 0.3;
    const MassSpringModel m = buildModel(mesh, o);
    ASSERT_EQ(m.size(), mesh.vertices.size());
    EXPECT_EQ(m.surfaceCount, int(mesh.vertices.size()));
    for (std::size_t i = 0; i < mesh.vertices.size(); ++i) EXPECT_EQ(m.rest[i], mesh.vertices[i]);
    const std::size_t edges = 3 * mesh.triangles.size() / 2;
    EXPECT_EQ(m.countSprings(SpringKind::Edge), edges);
    EXPECT_EQ(m.countSprings(SpringKind::Bending), edges);  // one across every edge
    EXPECT_EQ(m.hinges.size(), edges);
    EXPECT_NEAR(m.totalMass(), 0.3, 1e-12);
    const auto mp = sdk::massProperties(mesh, 1.0);
    ASSERT_TRUE(mp);
    EXPECT_NEAR(m.restVolume, mp->volume, 1e-12 * mp->volume);
    EXPECT_NEAR(enclosedVolume(m, m.rest), m.restVolume, 1e-15);
    EXPECT_DOUBLE_EQ(elasticEnergy(m, m.rest), 0.0);
    // Voronoi shares: the icosahedron's 12 original vertices (valence 5) carry less area.
    EXPECT_LT(m.mass[0], m.mass[50]);
    for (const auto& h : m.hinges) {
        EXPECT_GT(h.restAngle, 0.0);  // convex: every hinge angle is positive
        EXPECT_NEAR(dihedralAngle(m.rest[h.a], m.rest[h.b], m.rest[h.c], m.rest[h.d]), h.restAngle, 1e-15);
    }
}

TEST(MassSpringModel, LatticeNeighbourhoodsInACube) {
    // A 0.1 m cube with spacing 0.025: a 5x5x5 grid whose outer layer lies on the surface, so
    // 3x3x3 = 27 interior lattice points; springs in a 3x3x3 grid: 54 face (6-neighbourhood),
    // + 72 edge diagonals (18), + 32 body diagonals (26).
    const sdk::Mesh cube = sdk::makeBox({0.1, 0.1, 0.1});
    const std::pair<int, std::size_t> expected[] = {{6, 54}, {18, 126}, {26, 158}};
    for (const auto& [nb, springs] : expected) {
        ModelOptions o;
        o.layout = ModelLayout::Lattice;
        o.spacing = 0.025;
        o.neighbourhood = nb;
        o.attachCount = 3;
        o.masses = MassDistribution::Equal;
        o.totalMass = 3.5;
        const MassSpringModel m = buildModel(cube, o);
        EXPECT_EQ(m.size(), 8u + 27u) << nb;
        EXPECT_EQ(m.countSprings(SpringKind::Lattice), springs) << nb;
        EXPECT_EQ(m.countSprings(SpringKind::Attachment), 8u * 3u) << nb;
        for (std::size_t i = 8; i < m.size(); ++i) {
            EXPECT_TRUE(sdk::containsPoint(cube, m.rest[i]));
            EXPECT_NEAR(m.mass[i], 0.1, 1e-12);
        }
        // Each corner is tied to the nearest lattice point, the one at (+-0.025)^3.
        for (const auto& s : m.springs)
            if (s.kind == SpringKind::Attachment) {
                EXPECT_GE(s.rest, std::sqrt(3.0) * 0.025 - 1e-12);
            }
        EXPECT_NEAR(m.totalMass(), 3.5, 1e-12);
    }
}

TEST(MassSpringModel, LatticeSphereVoronoiMasses) {
    ModelOptions o;
    o.layout = ModelLayout::Lattice;
    o.spacing = 0.02;
    o.totalMass = 1;
    const sdk::Mesh mesh = sdk::makeIcosphere(0.05, 2);
    const MassSpringModel m = buildModel(mesh, o);
    const std::size_t lattice = m.size() - mesh.vertices.size();
    // The ball's volume / s^3 = 65 cells; points within a quarter cell of the surface are left out.
    EXPECT_GT(lattice, 20u);
    EXPECT_LT(lattice, 70u);
    EXPECT_EQ(m.countSprings(SpringKind::Attachment), mesh.vertices.size() * 4);
    EXPECT_NEAR(m.totalMass(), 1.0, 1e-12);
    // A lattice point represents s^3; a surface vertex its area share times s/2.
    double area0 = 0;
    for (const auto& t : mesh.triangles)
        if (t[0] == 0 || t[1] == 0 || t[2] == 0)
            area0 += 0.5 * (mesh.vertices[t[1]] - mesh.vertices[t[0]]).cross(mesh.vertices[t[2]] - mesh.vertices[t[0]]).norm() / 3;
    EXPECT_NEAR(m.mass.back() / m.mass[0], std::pow(0.02, 3) / (area0 * 0.5 * 0.02), 1e-9);
}

TEST(MassSpringModel, RejectsWhatItCannotModel) {
    sdk::Mesh open = sdk::makeIcosphere(0.05, 1);
    open.triangles.pop_back();
    try {
        buildModel(open, {});
        FAIL() << "an open mesh was accepted";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("closed"), std::string::npos) << e.what();
    }
    sdk::Mesh inward = sdk::makeIcosphere(0.05, 1);
    for (auto& t : inward.triangles) std::swap(t[1], t[2]);
    EXPECT_THROW(buildModel(inward, {}), std::invalid_argument);
    ModelOptions lattice;
    lattice.layout = ModelLayout::Lattice;
    lattice.spacing = 1.0;  // no lattice point inside a 5 cm ball
    try {
        buildModel(sdk::makeIcosphere(0.05, 1), lattice);
        FAIL() << "an empty lattice was accepted";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("spacing"), std::string::npos) << e.what();
    }
    ModelOptions bad;
    bad.stiffness = -1;
    EXPECT_THROW(buildModel(sdk::makeIcosphere(0.05, 1), bad), std::invalid_argument);
}

TEST(MassSpringModel, DihedralGradientMatchesFiniteDifferences) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int trial = 0; trial < 20; ++trial) {
        std::array<Vec3, 4> p = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0.5, 1, 0), Vec3(0.5, -1, 0)};
        for (auto& q : p) q += 0.3 * Vec3(u(rng), u(rng), u(rng));
        std::array<Vec3, 4> g;
        dihedralGradient(p[0], p[1], p[2], p[3], g);
        const double eps = 1e-6;
        for (int k = 0; k < 4; ++k)
            for (int c = 0; c < 3; ++c) {
                auto plus = p, minus = p;
                plus[k][c] += eps;
                minus[k][c] -= eps;
                const double fd = (dihedralAngle(plus[0], plus[1], plus[2], plus[3]) -
                                   dihedralAngle(minus[0], minus[1], minus[2], minus[3])) /
                                  (2 * eps);
                EXPECT_NEAR(g[k][c], fd, 1e-6 * std::max(1.0, std::abs(fd))) << trial << " " << k << " " << c;
            }
    }
}

// ---- integrator -----------------------------------------------------------------------------

TEST(MassSpringIntegrator, SingleSpringOscillatesWithTheAnalyticPeriod) {
    // Two masses m joined by a spring k: the stretch oscillates with omega = sqrt(k / mu),
    // mu = m / 2. Störmer-Verlet's positions are an exact sinusoid of frequency omega_h with
    // cos(omega_h h) = 1 - (omega h)^2 / 2, so T_h / T = 1 + (omega h)^2 / 24 + O(h^4): the
    // tolerance is twice that leading term, plus the zero-crossing interpolation error
    // (O((omega h)^3) per crossing, averaged over many periods).
    const double m = 0.5, k = 100, L = 0.1, h = 1e-3;
    const double omega = std::sqrt(k / (m / 2));
    const double period = 2 * M_PI / omega;
    SimulationOptions so;
    so.materialLimits = false;
    MassSpringSimulator sim(twoMasses(m, k, L), so);
    sim.state().x[1].x() = L + 0.01;
    double prev = 0.01, firstCrossing = -1, lastCrossing = -1;
    int crossings = 0;
    const int steps = int(20 * period / h);
    for (int n = 1; n <= steps; ++n) {
        sim.step({}, h);
        const double e = (sim.state().x[1] - sim.state().x[0]).norm() - L;
        if (prev > 0 && e <= 0) {  // downward zero crossing, linearly interpolated
            const double t = (n - 1 + prev / (prev - e)) * h;
            if (firstCrossing < 0) firstCrossing = t;
            lastCrossing = t;
            ++crossings;
        }
        prev = e;
    }
    ASSERT_GE(crossings, 15);
    const double measured = (lastCrossing - firstCrossing) / (crossings - 1);
    const double tol = 2 * std::pow(omega * h, 2) / 24 + 1e-6;
    EXPECT_NEAR(measured / period, 1.0, tol) << "measured " << measured << " s, analytic " << period << " s";
    // The centre of mass stays put (momentum is conserved exactly).
    EXPECT_NEAR((0.5 * (sim.state().x[0] + sim.state().x[1])).x(), 0.5 * (L + 0.01), 1e-12);
}

TEST(MassSpringIntegrator, EnergyOfAnUndampedSphereStaysBounded) {
    ModelOptions o;
    o.stiffness = 50;
    o.bendingStiffness = 5;
    o.damping = 0;
    o.totalMass = 0.1;
    SimulationOptions so;
    so.materialLimits = false;
    MassSpringSimulator sim(buildModel(sdk::makeIcosphere(0.05, 1), o), so);
    std::mt19937 rng(3);
    std::normal_distribution<double> gauss(0, 0.05);
    for (auto& v : sim.state().v) v = Vec3(gauss(rng), gauss(rng), gauss(rng));
    const double wmax = omegaMax(sim.model());
    const double h = 0.05 / wmax;
    // Symplectic Euler conserves a modified energy within O(h omega) of E for these small
    // deformations; E itself oscillates by at most about (h omega_max) E and does not drift.
    const double e0 = sim.kineticEnergy() + sim.elasticEnergy();
    const int steps = 20000, window = 2000;
    double maxDev = 0, first = 0, last = 0;
    for (int n = 0; n < steps; ++n) {
        sim.step({}, h);
        const double e = sim.kineticEnergy() + sim.elasticEnergy();
        maxDev = std::max(maxDev, std::abs(e - e0));
        if (n < window) first += e / window;
        if (n >= steps - window) last += e / window;
    }
    EXPECT_LE(maxDev, h * wmax * e0) << "h omega_max = " << h * wmax;
    EXPECT_LE(std::abs(last - first), 0.2 * h * wmax * e0);
}

// ---- constraints and contact ----------------------------------------------------------------

TEST(MassSpringConstraints, SignedDistanceToANonConvexObstacle) {
    const sdk::Mesh washer = makeWasher(0.1, 0.04, 0.03, 24);
    ASSERT_TRUE(sdk::isClosed(washer));
    ObstacleSet set;
    const sdk::Pose pose = pt::at(0.3, -0.2, 0.1, 0.7);
    set.add(washer, pose, true);
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-0.12, 0.12);
    int inside = 0;
    for (int k = 0; k < 2000; ++k) {
        const Vec3 local(u(rng), u(rng), 0.3 * u(rng));
        const Vec3 p = pose.transformPoint(local);
        Vec3 n;
        const double sd = set.signedDistance(0, p, &n);
        const double d = (sdk::closestSurfacePoint(washer, local) - local).norm();
        const bool in = sdk::containsPoint(washer, local);
        inside += in;
        EXPECT_NEAR(std::abs(sd), d, 1e-12);
        if (d > 1e-9) {
            EXPECT_EQ(sd < 0, in) << local.transpose();
        }
    }
    EXPECT_GT(inside, 100);
}

TEST(MassSpringConstraints, VolumeIsKeptUnderASqueezingForce) {
    // Points above the equator pushed down, below it pushed up: without the constraint the
    // ball flattens and loses far more than eps of its volume.
    const double eps = 0.01, h = 5e-4;
    auto run = [&](bool preserve) {
        ModelOptions o;
        o.stiffness = 40;
        o.totalMass = 0.1;
        SimulationOptions so;
        so.volumeTolerance = preserve ? eps : -1;
        so.linearDamping = 2;
        MassSpringSimulator sim(buildModel(sdk::makeIcosphere(0.05, 2), o), so);
        std::vector<Vec3> f(sim.model().size());
        double worst = 0;
        for (int n = 0; n < 1000; ++n) {
            const Vec3 c = centroid(sim.model(), sim.state().x);
            for (std::size_t i = 0; i < f.size(); ++i)
                f[i] = Vec3(0, 0, sim.state().x[i].z() > c.z() ? -30.0 : 30.0) * sim.model().mass[i];
            const StepReport r = sim.step(f, h);
            const double dv = std::abs(enclosedVolume(sim.model(), sim.state().x) - sim.model().restVolume) /
                              sim.model().restVolume;
            EXPECT_NEAR(r.volumeError, dv, 1e-12);
            worst = std::max(worst, dv);
        }
        return worst;
    };
    EXPECT_GT(run(false), 5 * eps);  // the squeeze is real
    // The projection is the last position change without obstacles; it aims just inside the band.
    EXPECT_LE(run(true), eps * (1 + 1e-9));
}

TEST(MassSpringConstraints, MaterialLimitKeepsEverySpringWithinItsThreshold) {
    const double limit = 0.1, h = 5e-4;
    auto run = [&](bool limits) {
        ModelOptions o;
        o.stiffness = 20;
        o.stressLimit = limit;
        o.totalMass = 0.1;
        SimulationOptions so;
        so.materialLimits = limits;
        so.materialSweeps = 500;
        so.linearDamping = 2;
        MassSpringSimulator sim(buildModel(sdk::makeIcosphere(0.05, 2), o), so);
        std::vector<Vec3> f(sim.model().size());
        double worst = 0;
        for (int n = 0; n < 1000; ++n) {
            const Vec3 c = centroid(sim.model(), sim.state().x);
            for (std::size_t i = 0; i < f.size(); ++i)  // pull the two halves apart
                f[i] = Vec3(0, 0, sim.state().x[i].z() > c.z() ? 40.0 : -40.0) * sim.model().mass[i];
            sim.step(f, h);
            for (const auto& s : sim.model().springs)
                worst = std::max(worst, springStress(s, sim.state().x) / s.stressLimit);
        }
        return worst;
    };
    EXPECT_GT(run(false), 1.5);  // the pull overstretches springs without the limit
    EXPECT_LE(run(true), 1.0);
}

struct DropCase {
    ModelLayout layout;
    const char* name;
};

void PrintTo(const DropCase& c, std::ostream* os) { *os << c.name; }

class SoftSphereDrop : public ::testing::TestWithParam<DropCase> {};

TEST_P(SoftSphereDrop, ComesToRestOnAPlaneWithoutSinkingIn) {
    // A 5 cm ball falls 3 cm onto a plane (the top face of a large thin box at z = 0). Contact
    // projection is the last position change of every step and puts points on the face to
    // rounding, so the tolerance is rounding-level (1e-9 m, 2e-8 of the radius).
    ModelOptions o;
    o.layout = GetParam().layout;
    o.spacing = 0.025;
    o.stiffness = 200;
    o.totalMass = 0.1;
    SimulationOptions so;
    so.gravity = {0, 0, -9.81};
    so.volumeTolerance = 0.02;
    so.friction = 0.5;
    so.linearDamping = 5;  // air drag: damps the elastic bounce and vibrations
    MassSpringSimulator sim(buildModel(sdk::makeIcosphere(0.05, 2), o), so);
    const sdk::Mesh plane = sdk::makeBox({1, 1, 0.02});
    const sdk::Pose planePose = pt::at(0, 0, -0.01);
    sim.obstacles().add(plane, planePose, true);
    sim.place(pt::at(0, 0, 0.08));
    const double h = 5e-4, tol = 1e-9;
    int touched = 0;
    for (int n = 0; n < 4000; ++n) {
        const StepReport r = sim.step({}, h);
        touched = std::max(touched, r.contacts);
        double lowest = 1;
        for (const auto& x : sim.state().x) lowest = std::min(lowest, x.z());
        ASSERT_GE(lowest, -tol) << "step " << n;
    }
    EXPECT_GT(touched, 0);
    double fastest = 0;
    for (const auto& v : sim.state().v) fastest = std::max(fastest, v.norm());
    EXPECT_LT(fastest, 1e-3) << "still moving after 2 s";
    const Vec3 c = centroid(sim.model(), sim.state().x);
    EXPECT_GT(c.z(), 0.02);  // resting on the plane, not flattened
    EXPECT_LT(c.z(), 0.05);
    // Gauss-Seidel order and tie-breaks make the model slightly asymmetric: it may roll a little.
    EXPECT_LT(std::abs(c.x()) + std::abs(c.y()), 0.01);
    EXPECT_LE(sim.obstacles().penetration(sim.state().x), tol);
}

INSTANTIATE_TEST_SUITE_P(Models, SoftSphereDrop,
                         ::testing::Values(DropCase{ModelLayout::Surface, "surface"},
                                           DropCase{ModelLayout::Lattice, "lattice"}),
                         [](const auto& info) { return std::string(info.param.name); });

TEST(MassSpringContact, SphereLargerThanAHoleIsPulledThroughItWithoutPenetration) {
    // A 10 cm ball (surface model with volume preservation) pulled by goal seeking through a
    // 7 cm hole in a 2 cm plate. Points are checked against the plate independently (SDK
    // containment and closest point) after every step; the contact projection is the last
    // position change of a step, so the tolerance is rounding-level: 1e-9 m. That needs the
    // per-step travel of a point below half the plate thickness (checked too).
    const double R = 0.05, hole = 0.035, thick = 0.02, h = 5e-4, tol = 1e-9;
    const sdk::Mesh plate = makeWasher(0.2, hole, thick, 32);
    ASSERT_TRUE(sdk::isClosed(plate));
    ModelOptions o;
    o.stiffness = 3;
    o.bendingStiffness = 0.3;
    o.totalMass = 0.1;
    o.stressLimit = 0.8;
    SimulationOptions so;
    so.volumeTolerance = 0.05;
    so.linearDamping = 1;
    MassSpringSimulator sim(buildModel(sdk::makeIcosphere(R, 2), o), so);
    const sdk::Pose platePose = sdk::Pose::identity();
    sim.obstacles().add(plate, platePose, true);
    sim.place(pt::at(0, 0, 0.08));
    const Vec3 goal(0, 0, -2.0);  // far: the pull is the capped 40 m/s^2 throughout
    CentroidGains g{40, 6, 40};
    std::vector<Vec3> f(sim.model().size());
    double deepest = 0, fastestStep = 0, minCentroidZ = 1, worstStress = 0;
    bool through = false;
    int steps = 0;
    for (; steps < 16000 && !through; ++steps) {
        std::fill(f.begin(), f.end(), Vec3::Zero());
        addGoalSeeking(sim.model(), sim.state().x, sim.state().v, goal, g, f);
        const auto before = sim.state().x;
        worstStress = std::max(worstStress, sim.step(f, h).maxStressRatio);
        double highest = -1;
        for (std::size_t i = 0; i < f.size(); ++i) {
            const Vec3& x = sim.state().x[i];
            fastestStep = std::max(fastestStep, (x - before[i]).norm());
            highest = std::max(highest, x.z());
            if (std::abs(x.z()) <= thick / 2 + 1e-6) deepest = std::max(deepest, depthInside(plate, platePose, x));
        }
        minCentroidZ = std::min(minCentroidZ, centroid(sim.model(), sim.state().x).z());
        through = highest < -thick / 2;
    }
    EXPECT_TRUE(through) << "centroid reached z = " << minCentroidZ << " in " << steps << " steps";
    EXPECT_LE(deepest, tol);
    EXPECT_LT(fastestStep, thick / 2);
    EXPECT_GT(worstStress, 0.9);  // the squeeze takes the springs to their limit...
    // ...and barely beyond: volume and contact projections follow the material limits in a
    // step and may stretch a spring a little again (the limit alone holds exactly, see above).
    EXPECT_LE(worstStress, 1.02);
}

// ---- forces ---------------------------------------------------------------------------------

TEST(MassSpringForces, WrenchIsSpreadAsOnARigidBody) {
    const MassSpringModel m = buildModel(sdk::makeIcosphere(0.05, 1), {});
    std::vector<Vec3> x = m.rest;
    for (auto& p : x) p = Vec3(1.2 * p.x(), p.y(), 0.7 * p.z()) + Vec3(1, 2, 3);
    sdk::Wrench w{Vec3(0.3, -0.1, 2.0), Vec3(0.01, 0.02, -0.03)};
    std::vector<Vec3> f(m.size(), Vec3::Zero());
    addWrench(m, x, w, f);
    const Vec3 c = centroid(m, x);
    Vec3 force = Vec3::Zero(), torque = Vec3::Zero();
    for (std::size_t i = 0; i < m.size(); ++i) {
        force += f[i];
        torque += (x[i] - c).cross(f[i]);
    }
    EXPECT_TRUE(force.isApprox(w.force, 1e-12));
    EXPECT_TRUE(torque.isApprox(w.torque, 1e-10));
    // A pure force is a uniform acceleration.
    std::fill(f.begin(), f.end(), Vec3::Zero());
    addWrench(m, x, {Vec3(0, 0, 1), Vec3::Zero()}, f);
    for (std::size_t i = 0; i < m.size(); ++i) EXPECT_TRUE((f[i] / m.mass[i]).isApprox(Vec3(0, 0, 1 / m.totalMass()), 1e-12));
}

TEST(MassSpringForces, GoalSeekingAndPathFollowingMoveTheCentroid) {
    ModelOptions o;
    o.totalMass = 0.2;
    MassSpringSimulator sim(buildModel(sdk::makeIcosphere(0.05, 1), o));
    std::vector<Vec3> f(sim.model().size());
    const std::vector<Vec3> path = {Vec3(0, 0, 0), Vec3(0.2, 0, 0), Vec3(0.2, 0.2, 0)};
    for (int n = 0; n < 6000; ++n) {
        std::fill(f.begin(), f.end(), Vec3::Zero());
        addPathFollowing(sim.model(), sim.state().x, sim.state().v, path, 0.2, {20, 8, 5}, f);
        sim.step(f, 1e-3);
    }
    EXPECT_LT((centroid(sim.model(), sim.state().x) - path.back()).norm(), 2e-3);
    // Obstacle avoidance pushes points away from a nearby obstacle.
    ObstacleSet set;
    set.add(sdk::makeBox({0.1, 0.1, 0.1}), pt::at(0.2 + 0.05 + 0.06, 0.2, 0), true);
    std::fill(f.begin(), f.end(), Vec3::Zero());
    addObstacleAvoidance(sim.model(), sim.state().x, set, 0.03, 5.0, f);
    Vec3 total = Vec3::Zero();
    for (const auto& v : f) total += v;
    EXPECT_LT(total.x(), 0.0);
}

// ---- provider -------------------------------------------------------------------------------

class ConstantWrench final : public sdk::ForceField {
public:
    std::function<void(const sdk::RunState&, std::span<sdk::Wrench>)> f;
    void evaluate(const sdk::RunState& s, std::span<sdk::Wrench> w) const override { f(s, w); }
};

struct DeformableScene {
    sdk::SceneModel model;
    sdk::RunState state;
    explicit DeformableScene(nlohmann::json options, const sdk::Pose& start = pt::at(0, 0, 0.1)) {
        model.bodies.push_back(pt::makeTestBody("ball", sdk::makeIcosphere(0.05, 2), start, true));
        model.bodies[0].robot = 0;
        model.bodies.push_back(pt::makeTestBody("floor", sdk::makeBox({1, 1, 0.02}), pt::at(0, 0, -0.01), false));
        sdk::Robot r;
        r.name = "ball";
        r.type = "deformable";
        r.bodies = {0};
        r.referenceBody = 0;
        r.start = start;
        r.options = std::move(options);
        model.robots.push_back(r);
        pt::addAllPairs(model);
        state.bodies.resize(model.bodies.size());
        state.robots.resize(1);
        state.bodies[1].pose = model.bodies[1].initialPose;
    }
};

sdk::ParamValues params(const MassSpringDynamicsProvider& p, nlohmann::json j) {
    sdk::Diagnostics d;
    auto v = sdk::resolveParams(p.info().parameters, j, "/dynamics", {"name"}, nullptr, "dynamics", d);
    EXPECT_FALSE(d.hasErrors()) << d.format();
    return v;
}

TEST(MassSpringProvider, WritesPointsVelocitiesAndTheCentroidPose) {
    MassSpringDynamicsProvider provider;
    EXPECT_EQ(provider.info().name, "mass_spring");
    EXPECT_EQ(provider.robotTypes(), std::vector<std::string>{"deformable"});
    DeformableScene s({{"model", "surface"}, {"stiffness", 200}, {"total_mass", 0.1}});
    sdk::Diagnostics diag;
    auto dyn = provider.create(s.model, params(provider, {{"gravity", {0, 0, -9.81}}}), diag);
    ASSERT_TRUE(dyn) << diag.format();
    dyn->initialize(s.state);
    const sdk::Mesh& mesh = *s.model.bodies[0].mesh;
    const auto& rs = s.state.robots[0];
    ASSERT_EQ(rs.points.size(), mesh.vertices.size());
    ASSERT_EQ(rs.qd.size(), 3 * mesh.vertices.size());
    for (std::size_t i = 0; i < mesh.vertices.size(); ++i)
        EXPECT_TRUE(rs.points[i].isApprox(s.model.bodies[0].initialPose.transformPoint(mesh.vertices[i]), 1e-15));
    EXPECT_TRUE(s.state.bodies[0].pose.position.isApprox(Vec3(0, 0, 0.1), 1e-12));
    // A force field pushing +x with 0.1 N: the centroid accelerates at 1 m/s^2 sideways.
    ConstantWrench field;
    int calls = 0;
    field.f = [&](const sdk::RunState&, std::span<sdk::Wrench> w) {
        ++calls;
        w[0].force += Vec3(0.1, 0, 0);
    };
    const double h = 1e-3;
    for (int n = 0; n < 100; ++n) dyn->step(s.state, field, h);
    EXPECT_EQ(calls, 100);
    const auto* msd = dynamic_cast<MassSpringDynamics*>(dyn.get());
    ASSERT_TRUE(msd);
    const Vec3 c = centroid(msd->robots()[0].sim.model(), s.state.robots[0].points);
    EXPECT_TRUE(s.state.bodies[0].pose.position.isApprox(c, 1e-15));
    EXPECT_TRUE(s.state.bodies[0].pose.orientation.isApprox(sdk::Quat::Identity()));
    // Semi-implicit Euler under constant acceleration: x_n = a h^2 n (n + 1) / 2.
    EXPECT_NEAR(c.x(), 1.0 * h * h * 100 * 101 / 2, 1e-12);
    EXPECT_NEAR(s.state.bodies[0].linearVelocity.x(), 0.1, 1e-12);
    EXPECT_NEAR(s.state.bodies[0].linearVelocity.z(), -9.81 * 0.1, 1e-9);
    // The points are the state: a copied RunState continues identically.
    sdk::RunState copy = s.state;
    dyn->step(s.state, field, h);
    dyn->step(copy, field, h);
    EXPECT_EQ(copy.robots[0].points, s.state.robots[0].points);
}

TEST(MassSpringProvider, RefusesWhatItCannotSimulateWithClearErrors) {
    MassSpringDynamicsProvider provider;
    const auto defaults = params(provider, nlohmann::json::object());
    auto errorsFor = [&](nlohmann::json options, const std::string& type = "deformable") {
        DeformableScene s(std::move(options));
        s.model.robots[0].type = type;
        sdk::Diagnostics diag;
        auto dyn = provider.create(s.model, defaults, diag);
        EXPECT_EQ(dyn == nullptr, diag.hasErrors());
        return diag.format();
    };
    EXPECT_NE(errorsFor(nlohmann::json::object(), "rigid").find("type deformable"), std::string::npos);
    EXPECT_NE(errorsFor({{"model", "tetrahedral"}}).find("model"), std::string::npos);
    EXPECT_NE(errorsFor({{"model", "lattice"}}).find("spacing"), std::string::npos);
    EXPECT_NE(errorsFor({{"model", "lattice"}, {"spacing", 0.02}, {"neighbourhood", 8}}).find("6, 18 or 26"),
              std::string::npos);
    EXPECT_NE(errorsFor({{"stiffnes", 3}}).find("unknown key \"stiffnes\""), std::string::npos);
    EXPECT_NE(errorsFor({{"stiffness", -3}}).find("stiffness"), std::string::npos);
    EXPECT_NE(errorsFor({{"model", "lattice"}, {"spacing", 2.0}}).find("no lattice point"), std::string::npos);
    EXPECT_EQ(errorsFor({{"model", "lattice"}, {"spacing", 0.02}}), "");
    // The constraints' settings are the constraint providers' now: unknown robot options...
    for (const char* key : {"volume_preservation", "volume_tolerance", "surface_tension", "material_limits", "stress_limit"})
        EXPECT_NE(errorsFor({{key, 0.1}}).find("unknown key \"" + std::string(key) + "\""), std::string::npos) << key;
    // ...and unknown dynamics parameters.
    for (const char* key : {"iterations", "friction", "contact_margin", "sheet_half_thickness", "contacts"}) {
        sdk::Diagnostics d;
        sdk::resolveParams(provider.info().parameters, {{key, 1}}, "/dynamics", {"name"}, nullptr, "dynamics", d);
        EXPECT_NE(d.format().find("unknown key \"" + std::string(key) + "\""), std::string::npos) << key << ": " << d.format();
    }
}

TEST(MassSpringProvider, ConstraintsAndDynamicsBuildTheSameModel) {
    // One function (buildDeformableRobot) builds the model for the dynamics and the constraints.
    DeformableScene s({{"model", "lattice"}, {"spacing", 0.025}, {"stiffness", 150}, {"masses", "voronoi"}, {"total_mass", 0.2}});
    MassSpringDynamicsProvider provider;
    sdk::Diagnostics diag;
    auto dyn = provider.create(s.model, params(provider, nlohmann::json::object()), diag);
    ASSERT_TRUE(dyn) << diag.format();
    const MassSpringModel& a = static_cast<MassSpringDynamics&>(*dyn).robots()[0].sim.model();
    auto built = buildDeformableRobot(s.model, 0, "robot", "", "", "", diag);
    ASSERT_TRUE(built) << diag.format();
    const MassSpringModel& b = built->model;
    EXPECT_EQ(a.rest, b.rest);
    EXPECT_EQ(a.mass, b.mass);
    ASSERT_EQ(a.springs.size(), b.springs.size());
    for (std::size_t k = 0; k < a.springs.size(); ++k) {
        EXPECT_EQ(a.springs[k].a, b.springs[k].a);
        EXPECT_EQ(a.springs[k].b, b.springs[k].b);
        EXPECT_EQ(a.springs[k].rest, b.springs[k].rest);
        EXPECT_EQ(a.springs[k].stiffness, b.springs[k].stiffness);
        EXPECT_EQ(a.springs[k].stressLimit, 0.0);  // limits are the material_limits constraint's
    }
    EXPECT_EQ(a.hinges.size(), b.hinges.size());
    EXPECT_EQ(a.restVolume, b.restVolume);
    EXPECT_EQ(built->body, 0);
}

}  // namespace
