// Articulated-chain forward dynamics (SPEC §3): full DCA vs adaptive step (k = 10 % of joints)
// vs dense O(n^3) reference, on a chain of thin cylinders. Adaptive still runs one full DCA pass
// for its metrics (see adaptive.h), so it is not faster than DCA yet.
#include "adaptive.h"
#include "dca.h"
#include "dense_reference.h"

#include <benchmark/benchmark.h>

#include <random>

namespace {

using namespace protoplan::plugins::dynamics_articulated;

struct Setup {
    ChainModel model;
    Eigen::VectorXd q, qd, tau;
    explicit Setup(int n) : model(makeCylinderChain(n, 0.1, 0.01, 0.1)), q(n), qd(n), tau(n) {
        std::mt19937 rng(1);
        std::uniform_real_distribution<double> u(-0.3, 0.3);
        for (int i = 0; i < n; ++i) q[i] = u(rng), qd[i] = u(rng), tau[i] = 0.01 * u(rng);
    }
};

void BM_DcaFull(benchmark::State& st) {
    Setup s(static_cast<int>(st.range(0)));
    Dca dca(s.model);
    for (auto _ : st) benchmark::DoNotOptimize(dca.forwardDynamics(s.q, s.qd, s.tau));
}

void BM_AdaptiveStep10pct(benchmark::State& st) {
    Setup s(static_cast<int>(st.range(0)));
    AdaptiveDynamics ad(s.model);
    AdaptiveDynamics::Options o;
    o.k = static_cast<int>(st.range(0)) / 10;
    for (auto _ : st) {
        Eigen::VectorXd q = s.q, qd = s.qd;
        benchmark::DoNotOptimize(ad.step(q, qd, s.tau, 1e-4, o));
    }
}

// The reduced pass alone (selection frozen, as between re-selections): k = range(1) % of the
// joints active, the rest rigidified with cached composite inertias.
void BM_AdaptiveReduced(benchmark::State& st) {
    const int n = static_cast<int>(st.range(0));
    Setup s(n);
    AdaptiveDynamics ad(s.model);
    AdaptiveDynamics::Options o;
    o.k = n * static_cast<int>(st.range(1)) / 100;
    ad.computeMetrics(s.q, s.qd, s.tau);
    const auto sel = ad.select(o);
    Eigen::VectorXd qd = s.qd, qdd;
    for (int i = 0; i < n; ++i)
        if (!sel.active[i]) qd[i] = 0;
    for (auto _ : st) {
        ad.reducedAccelerations(s.q, qd, s.tau, sel, qdd);
        benchmark::DoNotOptimize(qdd.data());
    }
    st.counters["active"] = sel.numActive;
}

void BM_Dense(benchmark::State& st) {
    Setup s(static_cast<int>(st.range(0)));
    for (auto _ : st) benchmark::DoNotOptimize(denseForwardDynamics(s.model, s.q, s.qd, s.tau));
}

BENCHMARK(BM_DcaFull)->Arg(300)->Arg(1000)->Arg(2500)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_AdaptiveStep10pct)->Arg(300)->Arg(1000)->Arg(2500)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_AdaptiveReduced)->ArgsProduct({{300, 1000, 2500}, {5, 10, 15, 25, 50}})->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Dense)->Arg(300)->Arg(1000)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
