#include "gauss_seidel.h"
#include "protoplan/testing/null_world.h"

#include <gtest/gtest.h>

namespace {

using namespace protoplan;

// A hard constraint whose residual falls by `rate` with every projection (or never).
class Shrinking final : public sdk::HardConstraint {
public:
    Shrinking(sdk::ConstraintLevel level, double start, double rate) : level_(level), r_(start), rate_(rate) {}
    std::string type() const override { return "shrinking"; }
    sdk::ConstraintLevel level() const override { return level_; }
    double residual(sdk::ConstraintContext&) override { return r_; }
    void project(sdk::ConstraintContext&) override {
        r_ *= rate_;
        ++projections;
    }
    std::string infeasibility(sdk::ConstraintContext&) override { return infeasible; }
    int projections = 0;
    std::string infeasible;

private:
    sdk::ConstraintLevel level_;
    double r_, rate_;
};

// The constraints here never query collisions; the world only has to exist.
using EmptyWorld = protoplan::testing::NullCollisionWorld;

struct Fixture {
    sdk::SceneModel model;
    sdk::RunState a, b;
    EmptyWorld world{model};
    sdk::PointSystem points{model};
};

sdk::SolverResult relax(std::vector<sdk::HardConstraint*> cs, plugins::solver_gauss_seidel::GaussSeidelOptions o) {
    Fixture f;
    sdk::ConstraintContext cc{f.model, f.a, f.b, f.world, 0.01, &f.points};
    sdk::SolverContext sc{cc, cs};
    plugins::solver_gauss_seidel::GaussSeidel gs(o);
    return gs.relax(sc);
}

TEST(GaussSeidel, ConvergesOnAConsistentSystem) {
    Shrinking point(sdk::ConstraintLevel::Point, 1.0, 0.5), body(sdk::ConstraintLevel::Body, 1.0, 0.0);
    const auto r = relax({&point, &body}, {30, 100, 1e-9});
    EXPECT_EQ(r.status, sdk::SolverStatus::Converged);
    EXPECT_LE(r.residual, 1e-9);
    // The inner loop drives the point residual below a tenth of the tolerance at once.
    EXPECT_EQ(r.iterations, 1);
    EXPECT_EQ(point.projections, 34);  // 0.5^34 < 1e-10 <= 0.5^33
    EXPECT_EQ(r.innerSweeps, 34);
    EXPECT_EQ(body.projections, 1);
}

TEST(GaussSeidel, ReportsTheIterationCapOnAnInconsistentSystem) {
    Shrinking stuck(sdk::ConstraintLevel::Body, 1.0, 1.0);
    const auto r = relax({&stuck}, {7, 10, 1e-9});
    EXPECT_EQ(r.status, sdk::SolverStatus::IterationCap);
    EXPECT_EQ(r.iterations, 7);
    EXPECT_EQ(r.residual, 1.0);
    EXPECT_EQ(stuck.projections, 7);
}

TEST(GaussSeidel, InfeasibleSaysWhy) {
    Shrinking c(sdk::ConstraintLevel::Body, 1.0, 0.0);
    c.infeasible = "started in collision";
    const auto r = relax({&c}, {});
    EXPECT_EQ(r.status, sdk::SolverStatus::Infeasible);
    EXPECT_EQ(r.detail, "shrinking: started in collision");
}

TEST(GaussSeidel, NothingToDoIsConvergedAtOnce) {
    Shrinking ok(sdk::ConstraintLevel::Body, 0.0, 0.0);
    const auto r = relax({&ok}, {});
    EXPECT_EQ(r.status, sdk::SolverStatus::Converged);
    EXPECT_EQ(r.iterations, 0);
    EXPECT_EQ(ok.projections, 0);
}

}  // namespace
