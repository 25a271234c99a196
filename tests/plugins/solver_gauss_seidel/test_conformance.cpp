// The SDK's solver conformance suite on the "gauss_seidel" solver: converging with room to spare,
// and capped at one outer iteration of one sweep (too few for the structure to settle).
#include "gauss_seidel.h"

#include "protoplan/testing/solver_conformance.h"

namespace {

protoplan::testing::SolverUnderTest gaussSeidel() {
    return {
        "gauss_seidel",
        [] {
            return std::make_unique<protoplan::plugins::solver_gauss_seidel::GaussSeidelProvider>();
        },
        {{"max_iterations", 100}, {"inner_iterations", 200}, {"tolerance", 1e-9}},
        1e-9,
        {{"max_iterations", 1}, {"inner_iterations", 1}, {"tolerance", 1e-9}}};
}

}  // namespace

PROTOPLAN_SOLVER_CONFORMANCE(GaussSeidel, gaussSeidel())
