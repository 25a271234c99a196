#pragma once

/// @file
/// Conformance suites for constraint providers (GoogleTest): one for soft constraints, one for
/// hard ones. Every constraint provider, first- or third-party, instantiates the one of its
/// kind with its parameters and a small scene:
///
///     #include "protoplan/testing/constraint_conformance.h"
///     PROTOPLAN_SOFT_CONSTRAINT_CONFORMANCE(MyForce, (protoplan::testing::ConstraintUnderTest{
///         "mine", [] { return std::make_unique<MyForceProvider>(); }, {{"robot", "peg"}},
///         [] { return myScene(); }}));
///
/// A soft constraint's scene gives the state its forces are evaluated at, one where the
/// constraint acts. What the soft suite checks (protoplan/constraint.h, and what the host's
/// force field and dynamics rely on):
///  - the forces are finite and act on robot bodies only (obstacles are kinematic: a wrench on
///    one would be dropped, or worse, integrated), and the case exercises the constraint (some
///    force is not zero);
///  - the study's priority reaches the constraint and scales its forces: priority 0 gives no
///    force at all, 0.5 exactly half the forces of priority 1 (SoftConstraint::addForces scales
///    by the priority given at construction; a provider that passes another, or saturates after
///    scaling, fails). A provider that declares no "priority" parameter has nothing to scale and
///    skips that case.
///
/// A hard constraint's scene gives `previous`, a state that satisfies it (the start of the
/// step), and `state`, a tentative state that violates it a little and that one projection can
/// improve. What the hard suite checks (what the solver relies on):
///  - the residual is finite and non-negative at both states, within 1e-9 of 0 at `previous`
///    and above it at `state`;
///  - the violation is not reported as infeasible, and a projection does not increase the
///    residual (a Gauss-Seidel sweep only converges when no projection makes its own
///    constraint worse).
/// Point-level constraints register their points in a fresh PointSystem first, and their
/// residuals are measured on the points placed from the state's bodies, as the solver does.

#include "protoplan/constraint.h"
#include "protoplan/testing/conformance_support.h"
#include "protoplan/testing/null_world.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace protoplan::testing {

/// A scene for one constraint: the model and the states described above, the step the hard
/// constraint's context carries, and the collision world (empty: a NullCollisionWorld, whose
/// point queries the SDK still answers; pass a real backend for constraints that collide).
struct ConstraintScene {
    sdk::SceneModel model;
    sdk::RunState previous;  ///< hard: satisfies the constraint (unused for soft ones)
    sdk::RunState state;     ///< soft: where forces are evaluated; hard: violates the constraint
    double timeStep = 0.002;
    std::function<std::unique_ptr<sdk::CollisionWorld>(const sdk::SceneModel&)> makeWorld = {};
};

/// One constraint provider to test: its parameters as a study entry gives them (without
/// "type"), and its scene.
struct ConstraintUnderTest {
    std::string name;
    std::function<std::unique_ptr<sdk::ConstraintProvider>()> make;
    nlohmann::json params = nlohmann::json::object();
    std::function<ConstraintScene()> scene;
};

inline void PrintTo(const ConstraintUnderTest& c, std::ostream* os) {
    *os << c.name;
}

/// What both suites set up: the provider, the scene, its world.
class ConstraintFixture : public ::testing::TestWithParam<ConstraintUnderTest> {
protected:
    void setUp(bool hard) {
        provider_ = GetParam().make();
        ASSERT_TRUE(provider_);
        ASSERT_EQ(provider_->hard(), hard)
            << "constraint \"" << GetParam().name << "\" is " << (hard ? "soft" : "hard")
            << ": instantiate the " << (hard ? "soft" : "hard") << " suite";
        scene_ = GetParam().scene();
        ASSERT_EQ(scene_.state.bodies.size(), scene_.model.bodies.size());
        ASSERT_EQ(scene_.state.robots.size(), scene_.model.robots.size());
        if (hard) {
            ASSERT_EQ(scene_.previous.bodies.size(), scene_.model.bodies.size());
            ASSERT_EQ(scene_.previous.robots.size(), scene_.model.robots.size());
        }
        world_ = scene_.makeWorld ? scene_.makeWorld(scene_.model)
                                  : std::make_unique<NullCollisionWorld>(scene_.model);
        ASSERT_TRUE(world_);
    }

    /// A fresh constraint from the parameters with `overrides` applied.
    void create(const nlohmann::json& overrides, std::unique_ptr<sdk::Constraint>& out) {
        nlohmann::json given =
            GetParam().params.is_null() ? nlohmann::json::object() : GetParam().params;
        given.update(overrides);
        const sdk::NameContext names = namesOf(scene_.model);
        sdk::Diagnostics d;
        const sdk::ParamValues params = resolvedParams(*provider_, given, &names, d);
        ASSERT_FALSE(d.hasErrors()) << d.format();
        out = provider_->create(scene_.model, params, d);
        ASSERT_TRUE(out) << "constraint \"" << GetParam().name
                         << "\" refused the scene: " << d.format();
        ASSERT_FALSE(d.hasErrors()) << d.format();
        EXPECT_EQ(out->type(), provider_->info().name);
    }

    bool declares(const std::string& parameter) const {
        for (const auto& p : provider_->info().parameters)
            if (p.name == parameter) return true;
        return false;
    }

    std::unique_ptr<sdk::ConstraintProvider> provider_;
    ConstraintScene scene_;
    std::unique_ptr<sdk::CollisionWorld> world_;
};

// A test file may instantiate one of the two suites only.
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(SoftConstraintConformance);
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(HardConstraintConformance);

class SoftConstraintConformance : public ConstraintFixture {
protected:
    void SetUp() override { ASSERT_NO_FATAL_FAILURE(setUp(false)); }

    /// The forces of a fresh constraint (parameters with `overrides`) at the scene's state.
    void forces(const nlohmann::json& overrides, std::vector<sdk::Wrench>& out,
                double* priority = nullptr) {
        std::unique_ptr<sdk::Constraint> c;
        ASSERT_NO_FATAL_FAILURE(create(overrides, c));
        auto* soft = dynamic_cast<sdk::SoftConstraint*>(c.get());
        ASSERT_TRUE(soft) << "a soft provider created something that is not a SoftConstraint";
        if (priority) *priority = soft->priority();
        world_->update(scene_.state.poses());
        out.assign(scene_.model.bodies.size(), sdk::Wrench{});
        soft->addForces({scene_.model, scene_.state, *world_}, out);
    }
};

TEST_P(SoftConstraintConformance, ForcesAreFiniteAndOnRobotBodiesOnly) {
    std::vector<sdk::Wrench> w;
    ASSERT_NO_FATAL_FAILURE(forces(nlohmann::json::object(), w));
    bool acts = false;
    for (std::size_t i = 0; i < w.size(); ++i) {
        const auto& b = scene_.model.bodies[i];
        EXPECT_TRUE(w[i].force.allFinite() && w[i].torque.allFinite())
            << b.name << ": force (" << w[i].force.transpose() << "), torque ("
            << w[i].torque.transpose() << ")";
        if (b.role == sdk::BodyRole::Obstacle) {
            EXPECT_TRUE(w[i].force.isZero(0) && w[i].torque.isZero(0))
                << "obstacle \"" << b.name << "\" got a wrench";
        } else {
            acts = acts || !w[i].force.isZero(0) || !w[i].torque.isZero(0);
        }
    }
    EXPECT_TRUE(acts) << "the scene's state does not exercise the constraint: every force is zero";
}

TEST_P(SoftConstraintConformance, PriorityScalesTheForcesAndZeroGivesNone) {
    if (!declares("priority")) GTEST_SKIP() << "the provider declares no \"priority\" parameter";
    std::vector<sdk::Wrench> full, half, none;
    double pFull = -1, pHalf = -1, pNone = -1;
    ASSERT_NO_FATAL_FAILURE(forces({{"priority", 1.0}}, full, &pFull));
    ASSERT_NO_FATAL_FAILURE(forces({{"priority", 0.5}}, half, &pHalf));
    ASSERT_NO_FATAL_FAILURE(forces({{"priority", 0.0}}, none, &pNone));
    EXPECT_EQ(pFull, 1.0);
    EXPECT_EQ(pHalf, 0.5);
    EXPECT_EQ(pNone, 0.0);
    for (std::size_t i = 0; i < full.size(); ++i) {
        const std::string& name = scene_.model.bodies[i].name;
        // Halving is exact in floating point: the forces must be bit for bit half.
        EXPECT_EQ(half[i].force, (0.5 * full[i].force).eval()) << name;
        EXPECT_EQ(half[i].torque, (0.5 * full[i].torque).eval()) << name;
        EXPECT_TRUE(none[i].force.isZero(0) && none[i].torque.isZero(0))
            << name << ": priority 0 gave force (" << none[i].force.transpose() << "), torque ("
            << none[i].torque.transpose() << ")";
    }
}

class HardConstraintConformance : public ConstraintFixture {
protected:
    void SetUp() override {
        ASSERT_NO_FATAL_FAILURE(setUp(true));
        ASSERT_NO_FATAL_FAILURE(create(nlohmann::json::object(), constraint_));
        hard_ = dynamic_cast<sdk::HardConstraint*>(constraint_.get());
        ASSERT_TRUE(hard_) << "a hard provider created something that is not a HardConstraint";
        points_ = std::make_unique<sdk::PointSystem>(scene_.model);
        hard_->registerPoints(*points_);
    }

    /// The residual of `tentative`, measured as the solver measures it.
    double residual(sdk::RunState& tentative) {
        if (hard_->level() == sdk::ConstraintLevel::Point) points_->placeFromBodies(tentative);
        sdk::ConstraintContext cc{scene_.model, scene_.previous, tentative,
                                  *world_,      scene_.timeStep, points_.get()};
        return hard_->residual(cc);
    }

    std::unique_ptr<sdk::Constraint> constraint_;
    sdk::HardConstraint* hard_ = nullptr;
    std::unique_ptr<sdk::PointSystem> points_;
};

TEST_P(HardConstraintConformance, ResidualIsFiniteNonNegativeAndZeroWhenSatisfied) {
    sdk::RunState satisfied = scene_.previous;
    const double r0 = residual(satisfied);
    EXPECT_TRUE(std::isfinite(r0));
    EXPECT_GE(r0, 0.0);
    EXPECT_LE(r0, 1e-9) << "the scene's previous state satisfies the constraint";
    const double r1 = residual(scene_.state);
    EXPECT_TRUE(std::isfinite(r1));
    EXPECT_GT(r1, 1e-9) << "the scene's tentative state violates the constraint";
}

TEST_P(HardConstraintConformance, AProjectionDoesNotIncreaseTheResidual) {
    const double before = residual(scene_.state);
    ASSERT_GT(before, 1e-9) << "the scene's tentative state violates the constraint";
    sdk::ConstraintContext cc{scene_.model, scene_.previous, scene_.state,
                              *world_,      scene_.timeStep, points_.get()};
    EXPECT_EQ(hard_->infeasibility(cc), "")
        << "a small violation from a satisfied start can be repaired";
    hard_->project(cc);
    // Point-level: measured on the points the projection moved (the bodies are read back later).
    const double after = hard_->residual(cc);
    EXPECT_TRUE(std::isfinite(after));
    EXPECT_GE(after, 0.0);
    EXPECT_LE(after, before) << "one projection made its own constraint worse";
    for (const auto& b : scene_.state.bodies)
        EXPECT_TRUE(b.pose.position.allFinite() && b.pose.orientation.coeffs().allFinite() &&
                    b.linearVelocity.allFinite() && b.angularVelocity.allFinite());
}

}  // namespace protoplan::testing

/// Instantiates the soft-constraint suite (one or more ConstraintUnderTest values).
#define PROTOPLAN_SOFT_CONSTRAINT_CONFORMANCE(Name, ...)                                      \
    namespace protoplan::testing {                                                            \
    INSTANTIATE_TEST_SUITE_P(Name, SoftConstraintConformance, ::testing::Values(__VA_ARGS__), \
                             PROTOPLAN_CONFORMANCE_TEST_NAME);                                \
    }

/// Instantiates the hard-constraint suite (one or more ConstraintUnderTest values).
#define PROTOPLAN_HARD_CONSTRAINT_CONFORMANCE(Name, ...)                                      \
    namespace protoplan::testing {                                                            \
    INSTANTIATE_TEST_SUITE_P(Name, HardConstraintConformance, ::testing::Values(__VA_ARGS__), \
                             PROTOPLAN_CONFORMANCE_TEST_NAME);                                \
    }
