// Whole-run benchmarks: the 10 s paper-fig6 scenario (10,000 controller steps) and 1000 Monte
// Carlo runs on all cores.
#include "core/sim/simulator.hpp"

#include <benchmark/benchmark.h>

#include <atomic>
#include <thread>
#include <vector>

namespace {

rwp::sim::Scenario fig6() {
    return rwp::sim::loadScenario("paper-fig6", {std::string(RWP_SOURCE_DIR) + "/resources/scenarios"});
}

void BM_RunFig6(benchmark::State& state) {
    const rwp::sim::Scenario s = fig6();
    const auto cfg = rwp::sim::buildRuntimeConfig(s);
    rwp::sim::RunOptions ro;
    ro.keepLog = state.range(0) != 0;
    for (auto _ : state) {
        const auto r = rwp::sim::simulate(s, cfg, ro);
        benchmark::DoNotOptimize(r.metrics.maxAbsAlpha);
    }
    state.counters["steps_per_s"] =
        benchmark::Counter(10000.0, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_RunFig6)->Arg(0)->Arg(1)->ArgName("log")->Unit(benchmark::kMillisecond);

void BM_DesignAndRunFig6(benchmark::State& state) {
    const rwp::sim::Scenario s = fig6();
    rwp::sim::RunOptions ro;
    ro.keepLog = false;
    for (auto _ : state) {
        const auto r = rwp::sim::simulate(s, ro);
        benchmark::DoNotOptimize(r.metrics.maxAbsAlpha);
    }
}
BENCHMARK(BM_DesignAndRunFig6)->Unit(benchmark::kMillisecond);

void BM_MonteCarlo1000(benchmark::State& state) {
    const rwp::sim::Scenario base = fig6();
    const auto cfg = rwp::sim::buildRuntimeConfig(base);
    const unsigned threads = std::max(1U, std::thread::hardware_concurrency());
    rwp::sim::RunOptions ro;
    ro.keepLog = false;
    for (auto _ : state) {
        std::atomic<int> next{0};
        std::atomic<int> safe{0};
        auto worker = [&]() {
            for (int i = next++; i < 1000; i = next++) {
                rwp::sim::Scenario s = base;
                rwp::sim::Rng rng(static_cast<std::uint64_t>(i) + 1U);
                s.x0(0) = rng.uniform(-0.069, 0.069);
                s.plant.m_p *= rng.uniform(0.9, 1.1);
                s.plant.J_r *= rng.uniform(0.9, 1.1);
                s.seed = rng.next();
                safe += rwp::sim::simulate(s, cfg, ro).metrics.safe() ? 1 : 0;
            }
        };
        std::vector<std::thread> pool;
        for (unsigned t = 0; t < threads; ++t) {
            pool.emplace_back(worker);
        }
        for (auto& t : pool) {
            t.join();
        }
        benchmark::DoNotOptimize(safe.load());
    }
    state.counters["threads"] = threads;
}
BENCHMARK(BM_MonteCarlo1000)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

} // namespace
