#pragma once

// Nonlinear Gauss-Seidel relaxation of the hard constraints (SPEC §1, Algorithm 5.1):
//   while sum residual(point) + sum residual(body) > tol and iterations < cap:
//       while sum residual(point) > tol (at most inner_iterations): project each point constraint
//       update body states from points
//       project each violated body-level constraint (non-penetration)
// Past the cap the step proceeds as if converged and reports IterationCap with the residual.

#include "protoplan/solver.h"

namespace protoplan::plugins::solver_gauss_seidel {

struct GaussSeidelOptions {
    int maxIterations = 30;
    int innerIterations = 50;
    double tolerance = 1e-9;
    double overRelaxation = 1.0;  ///< omega of the point sweeps
};

class GaussSeidel final : public sdk::Solver {
public:
    explicit GaussSeidel(const GaussSeidelOptions& o) : o_(o) {}
protected:
    sdk::SolverResult doRelax(sdk::SolverContext& ctx) override;

private:
    GaussSeidelOptions o_;
    std::vector<sdk::HardConstraint*> point_, body_;
    std::vector<char> violated_;
};

class GaussSeidelProvider final : public sdk::SolverProvider {
public:
    sdk::ProviderInfo info() const override;
    std::unique_ptr<sdk::Solver> create(const sdk::SceneModel& model, const sdk::ParamValues& params,
                                        sdk::Diagnostics& diag) const override;
};

}  // namespace protoplan::plugins::solver_gauss_seidel
