// Gauss-Seidel throughput: point-constraint projections per second on a chain of 667 links
// joined by ball joints — 10,001 point constraints (6 structure distances per link, 4
// attachment distances per joint point, 1 joint distance per joint). Each iteration is one
// relaxation of 10 sweeps from a perturbed state (gravity has pulled the chain for one step).
//
//   build/release/bin/bench_relaxation --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include "point_constraints.h"
#include "sim_harness.h"

#include <benchmark/benchmark.h>

namespace {

using namespace protoplan;

void BM_GaussSeidelChain(benchmark::State& state) {
    const int n = 667;
    const double L = 0.05;
    tests::Harness h;
    for (int i = 0; i < n; ++i) h.addRobot("l" + std::to_string(i), sdk::makeBox({L, 0.01, 0.01}), protoplan::testing::at(L * (i + 0.5)));
    h.model.joints.push_back(tests::makeJoint(sdk::JointType::Ball, -1, 0, {0, 0, 0}, sdk::Vec3::UnitZ(), h.model));
    for (int i = 1; i < n; ++i)
        h.model.joints.push_back(tests::makeJoint(sdk::JointType::Ball, i - 1, i, {L * i, 0, 0}, sdk::Vec3::UnitZ(), h.model));
    h.hard.push_back(std::make_unique<plugins::constraints_standard::Joints>(h.model, 0.0));
    h.dynamicsOptions.gravity = {0, 0, -9.81};
    h.solverOptions = {1, int(state.range(0)), 0.0};  // never converged: one pass of range(0) sweeps
    h.finish(false);
    const std::size_t constraints = h.points->structureConstraintCount() + h.model.joints.size();
    const sdk::RunState start = h.state;
    std::int64_t projections = 0;
    for (auto _ : state) {
        state.PauseTiming();
        h.state = start;
        state.ResumeTiming();
        const auto r = h.step();
        projections += std::int64_t(r.innerSweeps) * std::int64_t(constraints);
    }
    state.counters["constraints"] = double(constraints);
    state.counters["projections_per_s"] = benchmark::Counter(double(projections), benchmark::Counter::kIsRate);
}

BENCHMARK(BM_GaussSeidelChain)->Arg(10)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
