#pragma once

/// @file
/// Conformance suite for hard-constraint solvers (GoogleTest). Every solver provider, first- or
/// third-party, instantiates it with parameters under which it converges, the tolerance those
/// parameters set, and parameters whose iteration cap is too low for one relaxation:
///
///     #include "protoplan/testing/solver_conformance.h"
///     PROTOPLAN_SOLVER_CONFORMANCE(MySolver, (protoplan::testing::SolverUnderTest{
///         "mine", [] { return std::make_unique<MySolverProvider>(); },
///         {{"tolerance", 1e-9}}, 1e-9, {{"max_iterations", 1}}}));
///
/// What it checks is the solver kind's contract (protoplan/solver.h), on constraints of its own
/// (test doubles, so that only the solver is under test):
///  - a satisfiable point constraint (a point of a robot body held at a distance from a world
///    point, the body displaced from it) is Converged with a residual within the tolerance, and
///    the state it leaves satisfies the constraint to that tolerance when measured afresh;
///  - with the cap too low the same case is IterationCap, its residual above the tolerance —
///    never Converged with a violation left, never a silent success;
///  - a constraint that says it cannot be satisfied makes the result Infeasible with a detail
///    that carries its reason;
///  - a state that already satisfies everything is Converged and left where it is;
///  - every residual reported is finite and non-negative (Solver::relax checks this too), and
///    relax() refuses a context without a point system, with a non-positive step, or with
///    states not sized to the model, with std::logic_error saying so.

#include "protoplan/mesh.h"
#include "protoplan/solver.h"
#include "protoplan/testing/conformance_support.h"
#include "protoplan/testing/null_world.h"
#include "protoplan/testing/scene_builders.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace protoplan::testing {

/// One solver to test.
struct SolverUnderTest {
    std::string name;
    std::function<std::unique_ptr<sdk::SolverProvider>()> make;
    nlohmann::json params = nlohmann::json::object();  ///< it converges with these
    double tolerance = 1e-9;  ///< the summed residual `params` regard as satisfied
    nlohmann::json cappedParams =
        nlohmann::json::object();  ///< an iteration cap too low for one relaxation
};

inline void PrintTo(const SolverUnderTest& s, std::ostream* os) {
    *os << s.name;
}

/// A point-level test constraint: the point `local` of `body` (mesh frame) held at `distance`
/// from the world point `anchor`.
class HeldAtDistance final : public sdk::HardConstraint {
public:
    HeldAtDistance(int body, const sdk::Vec3& local, const sdk::Vec3& anchor, double distance)
        : body_(body), local_(local), anchor_(anchor), distance_(distance) {}
    std::string type() const override { return "held_at_distance"; }
    sdk::ConstraintLevel level() const override { return sdk::ConstraintLevel::Point; }
    void registerPoints(sdk::PointSystem& points) override {
        point_ = points.addPoint({body_, local_});
        world_ = points.addPoint({-1, anchor_});
    }
    double residual(sdk::ConstraintContext& ctx) override {
        return ctx.points->distanceResidual(point_, world_, distance_);
    }
    void project(sdk::ConstraintContext& ctx) override {
        ctx.points->projectDistance(point_, world_, distance_);
    }
    /// The distance error measured on the bodies of `state`, not on the points.
    double measured(const sdk::RunState& state) const {
        return std::abs(
            (state.bodies[std::size_t(body_)].pose.transformPoint(local_) - anchor_).norm() -
            distance_);
    }

private:
    int body_;
    sdk::Vec3 local_, anchor_;
    double distance_;
    int point_ = -1, world_ = -1;
};

/// A body-level test constraint that says it cannot be satisfied.
class NeverSatisfiable final : public sdk::HardConstraint {
public:
    std::string type() const override { return "never_satisfiable"; }
    sdk::ConstraintLevel level() const override { return sdk::ConstraintLevel::Body; }
    double residual(sdk::ConstraintContext&) override { return 1; }
    void project(sdk::ConstraintContext&) override {}
    std::string infeasibility(sdk::ConstraintContext&) override {
        return "the test double cannot be satisfied";
    }
};

class SolverConformance : public ::testing::TestWithParam<SolverUnderTest> {
protected:
    void SetUp() override {
        provider_ = GetParam().make();
        ASSERT_TRUE(provider_);
        model_.bodies.push_back(
            makeTestBody("box", sdk::makeBox({0.2, 0.1, 0.05}), at(0.3, 0.1, 0), true));
        model_.bodies[0].robot = 0;
        sdk::Robot r;
        r.name = "box";
        r.type = "rigid";
        r.bodies = {0};
        r.referenceBody = 0;
        r.start = model_.bodies[0].initialPose;
        model_.robots.push_back(r);
        previous_.bodies.resize(1);
        previous_.robots.resize(1);
        previous_.bodies[0].pose = model_.bodies[0].initialPose;
        state_ = previous_;
        world_ = std::make_unique<NullCollisionWorld>(model_);
        points_ = std::make_unique<sdk::PointSystem>(model_);
    }

    void create(const nlohmann::json& given, std::unique_ptr<sdk::Solver>& out) {
        sdk::Diagnostics d;
        const sdk::ParamValues params = resolvedParams(*provider_, given, nullptr, d);
        ASSERT_FALSE(d.hasErrors()) << d.format();
        out = provider_->create(model_, params, d);
        ASSERT_TRUE(out) << "solver \"" << GetParam().name
                         << "\" refused the model: " << d.format();
    }

    /// The held point: the box's corner (0.1, 0.05, 0.025), 0.3 m from the world origin at the
    /// start of the step; the tentative state moved it 4 cm further out.
    HeldAtDistance heldPoint() const {
        const sdk::Vec3 corner(0.1, 0.05, 0.025);
        return HeldAtDistance(0, corner, sdk::Vec3::Zero(),
                              model_.bodies[0].initialPose.transformPoint(corner).norm());
    }
    void displace() { state_.bodies[0].pose.position += sdk::Vec3(0.04, 0, 0); }

    sdk::SolverResult relax(sdk::Solver& s, std::vector<sdk::HardConstraint*> hard) {
        for (auto* c : hard) c->registerPoints(*points_);
        sdk::ConstraintContext cc{model_, previous_, state_, *world_, 0.002, points_.get()};
        sdk::SolverContext sc{cc, hard};
        return s.relax(sc);
    }

    std::unique_ptr<sdk::SolverProvider> provider_;
    sdk::SceneModel model_;
    sdk::RunState previous_, state_;
    std::unique_ptr<sdk::CollisionWorld> world_;
    std::unique_ptr<sdk::PointSystem> points_;
};

TEST_P(SolverConformance, ASatisfiablePointConstraintConvergesWithinTheTolerance) {
    std::unique_ptr<sdk::Solver> s;
    ASSERT_NO_FATAL_FAILURE(create(GetParam().params, s));
    HeldAtDistance held = heldPoint();
    displace();
    ASSERT_GT(held.measured(state_), 0.01);
    const auto r = relax(*s, {&held});
    ASSERT_EQ(r.status, sdk::SolverStatus::Converged)
        << "residual " << r.residual << " after " << r.iterations << " iterations";
    EXPECT_TRUE(std::isfinite(r.residual));
    EXPECT_GE(r.residual, 0.0);
    EXPECT_LE(r.residual, GetParam().tolerance);
    EXPECT_GE(r.iterations, 1) << "there was something to do";
    // Measured afresh on the bodies it left, the constraint holds to the tolerance.
    EXPECT_LE(held.measured(state_), GetParam().tolerance);
    EXPECT_TRUE(state_.bodies[0].pose.position.allFinite() &&
                state_.bodies[0].pose.orientation.coeffs().allFinite());
}

TEST_P(SolverConformance, ACapTooLowIsReportedAsIterationCap) {
    std::unique_ptr<sdk::Solver> s;
    ASSERT_NO_FATAL_FAILURE(create(GetParam().cappedParams, s));
    HeldAtDistance held = heldPoint();
    displace();
    const auto r = relax(*s, {&held});
    EXPECT_EQ(r.status, sdk::SolverStatus::IterationCap)
        << "residual " << r.residual << " after " << r.iterations << " iterations";
    EXPECT_TRUE(std::isfinite(r.residual));
    EXPECT_GT(r.residual, GetParam().tolerance)
        << "a capped relaxation that reports no violation is no cap";
}

TEST_P(SolverConformance, AnUnsatisfiableConstraintIsInfeasibleAndSaysWhy) {
    std::unique_ptr<sdk::Solver> s;
    ASSERT_NO_FATAL_FAILURE(create(GetParam().params, s));
    NeverSatisfiable never;
    const auto r = relax(*s, {&never});
    EXPECT_EQ(r.status, sdk::SolverStatus::Infeasible);
    EXPECT_NE(r.detail.find("the test double cannot be satisfied"), std::string::npos)
        << "detail: " << r.detail;
    EXPECT_TRUE(std::isfinite(r.residual));
    EXPECT_GE(r.residual, 0.0);
}

TEST_P(SolverConformance, ASatisfiedStateIsConvergedAndLeftWhereItIs) {
    std::unique_ptr<sdk::Solver> s;
    ASSERT_NO_FATAL_FAILURE(create(GetParam().params, s));
    HeldAtDistance held = heldPoint();
    const sdk::Pose before = state_.bodies[0].pose;
    const auto r = relax(*s, {&held});
    EXPECT_EQ(r.status, sdk::SolverStatus::Converged);
    EXPECT_LE(r.residual, GetParam().tolerance);
    EXPECT_LE((state_.bodies[0].pose.position - before.position).norm(), 1e-12);
    EXPECT_LE(sdk::angleBetween(state_.bodies[0].pose.orientation, before.orientation), 1e-12);
}

TEST_P(SolverConformance, RelaxRefusesABrokenContext) {
    std::unique_ptr<sdk::Solver> s;
    ASSERT_NO_FATAL_FAILURE(create(GetParam().params, s));
    std::vector<sdk::HardConstraint*> none;
    {
        sdk::ConstraintContext cc{model_, previous_, state_, *world_, 0.002, nullptr};
        sdk::SolverContext sc{cc, none};
        PROTOPLAN_EXPECT_THROW_MESSAGE(s->relax(sc), std::logic_error, "no point system");
    }
    {
        sdk::ConstraintContext cc{model_, previous_, state_, *world_, 0.0, points_.get()};
        sdk::SolverContext sc{cc, none};
        PROTOPLAN_EXPECT_THROW_MESSAGE(s->relax(sc), std::logic_error,
                                       "the time step must be positive and finite");
    }
    {
        sdk::RunState empty;
        sdk::ConstraintContext cc{model_, previous_, empty, *world_, 0.002, points_.get()};
        sdk::SolverContext sc{cc, none};
        PROTOPLAN_EXPECT_THROW_MESSAGE(s->relax(sc), std::logic_error,
                                       "not sized to the model's 1 bodies");
    }
}

}  // namespace protoplan::testing

/// Instantiates the suite for one solver (or several: more SolverUnderTest values).
#define PROTOPLAN_SOLVER_CONFORMANCE(Name, ...)                                       \
    namespace protoplan::testing {                                                    \
    INSTANTIATE_TEST_SUITE_P(Name, SolverConformance, ::testing::Values(__VA_ARGS__), \
                             PROTOPLAN_CONFORMANCE_TEST_NAME);                        \
    }
