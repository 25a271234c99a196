// Articulated-chain forward dynamics (SPEC §3) on the seed's chain of thin cylinders: full DCA vs
// adaptive steps (Redon) with the metrics from a full pass (exact, the reference) or from the
// handle forces (adaptive.h, Rigid refresh), vs the dense O(n^3) reference.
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

// One simulation step per iteration, the chain swinging under gravity with a constant force on its
// tip (h = 1e-4, semi-implicit Euler; the state carries on from iteration to iteration, so the
// selection changes and, for Forces, the cache is exercised). range(0) = n; range(1) = the
// percentage of joints active (FixedCount), or 0 for Threshold (epsilon = 1e-3 of the first
// step's total A; counter "active" = mean active joints). Variant: 0 full DCA, 1 adaptive with
// full-pass metrics, 2 adaptive with force-based metrics.
struct Stepper {
    Setup s;
    AdaptiveDynamics ad;
    Dca full;
    AdaptiveDynamics::Options o;
    std::vector<spatial::Vec6> fext;
    Eigen::VectorXd qdd;
    double active = 0, touched = 0;
    long steps = 0;
    // localized: no gravity, the (bent) chain at rest, pushed at its tip only, and put back to
    // that state every `period` steps, so that the motion stays near the tip and every variant
    // simulates the same stretch of time.
    bool localized = false;
    int period = 200;
    // every: steps between re-selections (the selection kept in between, as the provider's
    // reprioritize_every); lock: leaving joints stopped by Dca::lockedRates (the provider's way)
    // instead of their rates just zeroed.
    int every = 1;
    bool lock = false;
    AdaptiveDynamics::Selection sel;
    Eigen::VectorXd locked;
    Eigen::VectorXd q0;
    Stepper(int n, int pct, bool local = false) : s(n), ad(s.model), full(s.model), fext(n + 1, spatial::Vec6::Zero()), localized(local) {
        s.qd.setZero();
        s.tau.setZero();
        if (localized) s.model.gravity.setZero();
        q0 = s.q;
        fext[n].tail<3>() = Eigen::Vector3d(0.2, 0.1, 0.3);  // N, on the last link
        o.refresh = Dca::MetricRefresh::Rigid;  // the sub-linear refresh (approximate: adaptive.h)
        if (pct > 0) {
            o.k = n * pct / 100;
        } else {
            o.mode = AdaptiveDynamics::Mode::Threshold;
            ad.computeMetrics(s.q, s.qd, s.tau, &fext);
            o.epsilon = 1e-3 * ad.accelerationMetric()[ad.dca().root()];
        }
    }
    void step(int variant) {
        const double h = 1e-4;
        const int n = s.model.dof();
        if (localized && steps % period == 0) s.q = q0, s.qd.setZero();
        if (variant == 0) {
            full.forwardDynamics(s.q, s.qd, s.tau, {}, fext, qdd);
            s.qd += h * qdd;
            s.q += h * s.qd;
            ++steps;
            return;
        }
        if (sel.active.empty() || steps % every == 0) {
            const bool first = sel.active.empty();
            if (variant == 1) {
                ad.computeMetrics(s.q, s.qd, s.tau, &fext);
                sel = ad.select(o);
            } else {
                sel = ad.selectByForces(s.q, s.qd, s.tau, o, &fext);
                touched += ad.dca().metricNodesRecomputed() + ad.dca().metricNodesEvaluated();
            }
            if (lock && !first) {  // the provider's inelastic lock of the leaving joints
                ad.dca().lockedRates(s.q, s.qd, sel.rigid, locked);
                s.qd = locked;
            }
            for (int i = 0; i < n; ++i)
                if (!sel.active[i]) s.qd[i] = 0;
        }
        ad.reducedAccelerations(s.q, s.qd, s.tau, sel, qdd, &fext);
        for (int i = 0; i < n; ++i) {
            if (!sel.active[i]) continue;
            s.qd[i] += h * qdd[i];
            s.q[i] += h * s.qd[i];
        }
        active += sel.numActive;
        ++steps;
    }
};

void stepBenchmark(benchmark::State& st, int variant, bool localized = false, int every = 1, bool lock = false) {
    Stepper t(static_cast<int>(st.range(0)), static_cast<int>(st.range(1)), localized);
    t.every = every;
    t.lock = lock;
    for (int i = 0; i < 3; ++i) t.step(variant);  // warm-up: the caches filled
    t.active = t.touched = 0;
    t.steps = 0;
    for (auto _ : st) {
        t.step(variant);
        benchmark::DoNotOptimize(t.qdd.data());
    }
    if (t.steps > 0 && variant > 0) {
        st.counters["active"] = t.active / double(t.steps);
        if (variant == 2) st.counters["nodes"] = t.touched / double(t.steps);
    }
}
void BM_StepFullDca(benchmark::State& st) { stepBenchmark(st, 0); }
void BM_StepAdaptiveExact(benchmark::State& st) { stepBenchmark(st, 1); }
void BM_StepAdaptiveForces(benchmark::State& st) { stepBenchmark(st, 2); }
// As the provider runs the chain studies: re-selected every 10 steps, the leaving joints locked.
void BM_StepEvery10AdaptiveExact(benchmark::State& st) { stepBenchmark(st, 1, false, 10, true); }
void BM_StepEvery10AdaptiveForces(benchmark::State& st) { stepBenchmark(st, 2, false, 10, true); }
// The same with the motion local (Stepper::localized): a chain at rest in zero gravity pushed at
// its tip, reset every 200 steps. The active joints gather near the tip instead of spreading
// over the chain as under gravity.
void BM_StepLocalFullDca(benchmark::State& st) { stepBenchmark(st, 0, true); }
void BM_StepLocalAdaptiveExact(benchmark::State& st) { stepBenchmark(st, 1, true); }
void BM_StepLocalAdaptiveForces(benchmark::State& st) { stepBenchmark(st, 2, true); }

// The count-mode selection of pct % of the joints for the state (metrics from the full pass).
AdaptiveDynamics::Selection selectPercent(const Setup& s, AdaptiveDynamics& ad, int pct) {
    AdaptiveDynamics::Options o;
    o.k = s.model.dof() * pct / 100;
    ad.computeMetrics(s.q, s.qd, s.tau);
    return ad.select(o);
}

// The reduced pass alone (selection frozen, as between re-selections): k = range(1) % of the
// joints active, the rest rigidified with cached composite inertias.
void BM_AdaptiveReduced(benchmark::State& st) {
    const int n = static_cast<int>(st.range(0));
    Setup s(n);
    AdaptiveDynamics ad(s.model);
    const auto sel = selectPercent(s, ad, static_cast<int>(st.range(1)));
    Eigen::VectorXd qd = s.qd, qdd;
    for (int i = 0; i < n; ++i)
        if (!sel.active[i]) qd[i] = 0;
    for (auto _ : st) {
        ad.reducedAccelerations(s.q, qd, s.tau, sel, qdd);
        benchmark::DoNotOptimize(qdd.data());
    }
    st.counters["active"] = sel.numActive;
}

// The inelastic lock of a re-selection (Dca::lockedRates, the provider's lockJoints): the chain
// moving with every joint, k = range(1) % kept active, the rest stopped with the momentum of the
// free joints kept. One pass whatever the number locked (here 90 % or 85 % of the joints).
void BM_LockedRates(benchmark::State& st) {
    const int n = static_cast<int>(st.range(0));
    Setup s(n);
    AdaptiveDynamics ad(s.model);
    const auto sel = selectPercent(s, ad, static_cast<int>(st.range(1)));
    Eigen::VectorXd out;
    for (auto _ : st) {
        ad.dca().lockedRates(s.q, s.qd, sel.rigid, out);
        benchmark::DoNotOptimize(out.data());
    }
    st.counters["locked"] = n - sel.numActive;
}

void BM_Dense(benchmark::State& st) {
    Setup s(static_cast<int>(st.range(0)));
    for (auto _ : st) benchmark::DoNotOptimize(denseForwardDynamics(s.model, s.q, s.qd, s.tau));
}

BENCHMARK(BM_DcaFull)->Arg(300)->Arg(1000)->Arg(2500)->Unit(benchmark::kMicrosecond);
#define STEP_ARGS ArgsProduct({{300, 600, 1000, 2500}, {10, 15, 0}})->Unit(benchmark::kMicrosecond)
BENCHMARK(BM_StepFullDca)->ArgsProduct({{300, 600, 1000, 2500}, {10}})->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_StepAdaptiveExact)->STEP_ARGS;
BENCHMARK(BM_StepAdaptiveForces)->STEP_ARGS;
BENCHMARK(BM_StepEvery10AdaptiveExact)->ArgsProduct({{300, 2500}, {5, 10, 15}})->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_StepEvery10AdaptiveForces)->ArgsProduct({{300, 2500}, {5, 10, 15}})->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_StepLocalFullDca)->ArgsProduct({{300, 2500}, {10}})->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_StepLocalAdaptiveExact)->ArgsProduct({{300, 2500}, {10, 15}})->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_StepLocalAdaptiveForces)->ArgsProduct({{300, 2500}, {10, 15}})->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_AdaptiveReduced)->ArgsProduct({{300, 1000, 2500}, {5, 10, 15, 25, 50}})->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_LockedRates)->ArgsProduct({{300, 2500}, {10, 15}})->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Dense)->Arg(300)->Arg(1000)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
