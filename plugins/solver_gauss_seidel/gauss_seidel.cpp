#include "gauss_seidel.h"

namespace protoplan::plugins::solver_gauss_seidel {
namespace {

double sumResidual(const std::vector<sdk::HardConstraint*>& cs, sdk::ConstraintContext& ctx) {
    double r = 0;
    for (auto* c : cs) r += c->residual(ctx);
    return r;
}

}  // namespace

sdk::SolverResult GaussSeidel::doRelax(sdk::SolverContext& ctx) {
    point_.clear();
    body_.clear();
    for (auto* c : ctx.hard)
        (c->level() == sdk::ConstraintLevel::Point ? point_ : body_).push_back(c);
    auto& cc = ctx.constraints;
    sdk::PointSystem& points = *cc.points;
    points.setRelaxation(o_.overRelaxation);
    auto pointResidual = [&] { return sumResidual(point_, cc) + points.structureResidual(); };
    sdk::SolverResult result;
    for (int it = 0;; ++it) {
        for (auto* c : ctx.hard) {
            std::string why = c->infeasibility(cc);
            if (!why.empty()) {
                result.status = sdk::SolverStatus::Infeasible;
                result.detail = c->describe() + ": " + why;
                result.iterations = it;
                result.residual = pointResidual() + sumResidual(body_, cc);
                return result;
            }
        }
        if (!points.empty()) points.placeFromBodies(cc.state);
        double pr = pointResidual();
        // Body residuals are evaluated one by one so that only violated ones are projected.
        double bodyResidual = 0;
        violated_.assign(body_.size(), 0);
        for (std::size_t i = 0; i < body_.size(); ++i) {
            const double r = body_[i]->residual(cc);
            violated_[i] = r > o_.tolerance;
            bodyResidual += r;
        }
        result.residual = pr + bodyResidual;
        result.iterations = it;
        if (result.residual <= o_.tolerance) {
            result.status = sdk::SolverStatus::Converged;
            return result;
        }
        if (it >= o_.maxIterations) {
            result.status = sdk::SolverStatus::IterationCap;
            return result;
        }
        if (pr > o_.tolerance) {
            // Sweeps aim below the tolerance: fitting the bodies to the points afterwards gives back
            // part of the correction, and stopping at the tolerance itself would leave every outer
            // iteration just above it.
            const double innerTarget = 0.1 * o_.tolerance;
            for (int inner = 0; inner < o_.innerIterations && pr > innerTarget; ++inner) {
                for (auto* c : point_) c->project(cc);
                points.projectStructures();
                pr = pointResidual();
                ++result.innerSweeps;
            }
            points.updateBodies(cc.state, cc.previous, cc.timeStep);
        }
        for (std::size_t i = 0; i < body_.size(); ++i)
            if (violated_[i]) body_[i]->project(cc);
    }
}

sdk::ProviderInfo GaussSeidelProvider::info() const {
    sdk::ProviderInfo i;
    i.name = "gauss_seidel";
    i.version = PROTOPLAN_PLUGIN_VERSION;
    i.summary = "nonlinear Gauss-Seidel relaxation of hard constraints with an iteration cap "
                "(Garber & Lin, Algorithm 5.1)";
    using sdk::ParamType;
    i.parameters = {
        sdk::param("max_iterations", ParamType::Int, "outer relaxation iterations per step")
            .withDefault(30).range(1, 100000),
        sdk::param("inner_iterations", ParamType::Int, "point-constraint sweeps per outer iteration")
            .withDefault(50).range(1, 100000),
        sdk::param("tolerance", ParamType::Double, "summed residual regarded as satisfied")
            .withDefault(1e-9).range(0, 1),
        sdk::param("over_relaxation", ParamType::Double,
                   "successive over-relaxation of the point sweeps (1: plain Gauss-Seidel; about 1.6 halves an arm's sweeps)")
            .withDefault(1.0).range(1, 1.95)};
    i.capabilities = {"point", "body"};
    return i;
}

std::unique_ptr<sdk::Solver> GaussSeidelProvider::create(const sdk::SceneModel&,
                                                         const sdk::ParamValues& params,
                                                         sdk::Diagnostics&) const {
    GaussSeidelOptions o;
    o.maxIterations = int(params.getInt("max_iterations"));
    o.innerIterations = int(params.getInt("inner_iterations"));
    o.tolerance = params.getDouble("tolerance");
    o.overRelaxation = params.getDouble("over_relaxation");
    return std::make_unique<GaussSeidel>(o);
}

}  // namespace protoplan::plugins::solver_gauss_seidel
