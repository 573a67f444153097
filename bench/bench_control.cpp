// Micro-benchmarks of the real-time control law (double and float on the host).
#include "core/control/control.hpp"

#include <benchmark/benchmark.h>

#include <array>
#include <cstdint>

namespace {

using rwp::control::Mode;

/// 1024 states spread over and around the safe set, so that a good share of the steps has an
/// active barrier (the expensive path).
template <typename S> std::array<rwp::control::Vec3<S>, 1024> makeStates() {
    std::array<rwp::control::Vec3<S>, 1024> xs{};
    std::uint64_t z = 12345;
    auto next = [&z]() {
        z = z * 6364136223846793005ULL + 1442695040888963407ULL;
        return static_cast<double>(z >> 11) * 0x1.0p-53 * 2.0 - 1.0;
    };
    for (auto& x : xs) {
        x << static_cast<S>(0.09 * next()), static_cast<S>(1.0 * next()),
            static_cast<S>(40.0 * next());
    }
    return xs;
}

template <typename S> void stepBench(benchmark::State& state, Mode mode) {
    const rwp::control::SafetyController<S> ctrl(rwp::control::paperConfig<S>(mode));
    const auto xs = makeStates<S>();
    std::size_t i = 0;
    long long active = 0;
    for (auto _ : state) {
        const auto r = ctrl.step(xs[i & 1023U], static_cast<S>(0.14)); // inside the paper's first pulse
        benchmark::DoNotOptimize(r);
        active += r.active ? 1 : 0;
        ++i;
    }
    state.counters["active_fraction"] =
        static_cast<double>(active) / static_cast<double>(state.iterations());
}

void BM_StepLqrOnly(benchmark::State& s) { stepBench<double>(s, Mode::LqrOnly); }
void BM_StepContinuousCbf(benchmark::State& s) { stepBench<double>(s, Mode::LqrContinuousCbf); }
void BM_StepDiscreteCbf(benchmark::State& s) { stepBench<double>(s, Mode::LqrDiscreteCbf); }
void BM_StepContinuousCbfFloat(benchmark::State& s) { stepBench<float>(s, Mode::LqrContinuousCbf); }
void BM_StepDiscreteCbfFloat(benchmark::State& s) { stepBench<float>(s, Mode::LqrDiscreteCbf); }

BENCHMARK(BM_StepLqrOnly);
BENCHMARK(BM_StepContinuousCbf);
BENCHMARK(BM_StepDiscreteCbf);
BENCHMARK(BM_StepContinuousCbfFloat);
BENCHMARK(BM_StepDiscreteCbfFloat);

/// One Hildreth solve of the filter's shape (barrier row + 2 bounds) with the barrier active.
void BM_HildrethActive(benchmark::State& state) {
    Eigen::Matrix<double, 3, 1> a(0.07, 1.0, -1.0);
    Eigen::Matrix<double, 3, 1> b(0.03, 1.0, 1.0);
    double uNom = 0.8;
    for (auto _ : state) {
        benchmark::DoNotOptimize(uNom);
        const auto r = rwp::control::solveHildreth<double, 3>(uNom, a, b, 50, 1e-6);
        benchmark::DoNotOptimize(r);
    }
}
BENCHMARK(BM_HildrethActive);

/// Two inputs, five rows (general version): the multi-sweep case.
void BM_Hildreth2x5(benchmark::State& state) {
    Eigen::Matrix<double, 5, 2> A;
    A << 1.0, 0.2, 1.0, -0.2, -1.0, 0.0, 0.0, 1.0, 0.0, -1.0;
    Eigen::Matrix<double, 5, 1> b(0.1, 0.1, 1.0, 1.0, 1.0);
    Eigen::Vector2d uNom(1.0, 0.3);
    for (auto _ : state) {
        benchmark::DoNotOptimize(uNom);
        const auto r = rwp::control::solveHildrethN<double, 2, 5>(uNom, A, b, 1000, 1e-9);
        benchmark::DoNotOptimize(r);
    }
}
BENCHMARK(BM_Hildreth2x5);

} // namespace
