// Closed-loop properties of the exponential CBF (cbf.form = ecbf) on the bench scenarios
// (resources/scenarios/bench-fig6.json, bench-fig10.json: the paper's pulses with the firmware's
// defaults and realistic encoders): the safe set holds on every seed, sensor model and a small
// sample of +-10 % plants; inside the windows where the filter acts u never steps by more than
// 0.5; the paper's barrier on the same rig does (the contrast the issue is about); and the
// u-step metrics equal a count made independently from the log.
#include "core/sim/simulator.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

using rwp::sim::RunResult;
using rwp::sim::Scenario;

namespace {

const std::vector<std::string> kDirs = {std::string(RWP_SOURCE_DIR) + "/resources/scenarios"};

Scenario bench(const char* name, const char* sensors, std::uint64_t seed) {
    Scenario s = rwp::sim::loadScenario(name, kDirs);
    rwp::sim::setOption(s, "sensors.model", sensors);
    s.seed = seed;
    return s;
}

/// The u steps of the controller ticks after start whose tick or previous tick was active,
/// counted from the log (one sample per plant step; a tick starts where t is a multiple of Ts).
std::vector<double> activeStepsFromLog(const Scenario& s, const RunResult& r) {
    const auto perTick = static_cast<std::size_t>(std::llround(s.controllerPeriodS / 0.001));
    std::vector<double> out;
    for (std::size_t i = perTick; i + 1 < r.log.size(); i += perTick) {
        const auto& cur = r.log[i];
        const auto& prev = r.log[i - perTick];
        if (cur.t + 1e-12 < s.cbfStartS) {
            continue;
        }
        if (cur.active || prev.active) {
            out.push_back(std::fabs(cur.u - prev.u));
        }
    }
    return out;
}

/// A plant with every parameter but g and V_supply scaled by U(1 - e, 1 + e) (as rwpsim
/// montecarlo draws them), and a random initial state.
Scenario perturbed(const Scenario& base, std::uint64_t seed, double e) {
    Scenario s = base;
    std::uint64_t st = seed;
    rwp::sim::Rng rng(rwp::sim::splitMix64(st));
    s.x0(0) = rng.uniform(-0.069, 0.069);
    s.x0(1) = rng.uniform(-0.1, 0.1);
    s.x0(3) = rng.uniform(-5.0, 5.0);
    for (const char* name : rwp::model::kPlantParamNames) {
        const std::string k = name;
        if (k == "g" || k == "V_supply") {
            continue;
        }
        const double scale = rng.uniform(1.0 - e, 1.0 + e);
        if (double* p = rwp::model::paramByName(s.plant, name)) {
            *p *= scale;
        }
    }
    s.seed = rng.next();
    return s;
}

} // namespace

TEST(EcbfClosedLoop, BenchScenariosAreSafeAndSmoothOnEverySeedAndSensorModel) {
    for (const char* name : {"bench-fig6", "bench-fig10"}) {
        for (const char* sensors : {"uniform_noise", "quantize"}) {
            for (const std::uint64_t seed : {1ULL, 7ULL, 12345ULL, 20261216ULL}) {
                const Scenario s = bench(name, sensors, seed);
                ASSERT_EQ(s.cbfForm, rwp::control::CbfForm::Ecbf) << name;
                const RunResult r = rwp::sim::simulate(s);
                const std::string what = std::string(name) + " " + sensors + " seed " + std::to_string(seed);
                EXPECT_EQ(r.metrics.safetyViolations, 0) << what;
                EXPECT_GT(r.metrics.qpActiveFraction, 0.0) << what << ": the filter must act";
                EXPECT_EQ(r.metrics.fallbacks, 0) << what;
                EXPECT_EQ(r.metrics.duActiveOver, 0) << what << ": a step > 0.5 while the filter acts";
                EXPECT_LE(r.metrics.duActiveMax, 0.5) << what;
            }
        }
    }
}

TEST(EcbfClosedLoop, SafeOnASampleOfPlantsWithinTheCoveredError) {
    // A small Monte Carlo (the 10,000-run evidence is in docs/reproduction.md): 12 plants per
    // scenario and sensor model, +-10 % on every parameter.
    for (const char* name : {"bench-fig6", "bench-fig10"}) {
        for (const char* sensors : {"uniform_noise", "quantize"}) {
            const Scenario base = bench(name, sensors, 1);
            const auto cfg = rwp::sim::buildRuntimeConfig(base);
            rwp::sim::RunOptions ro;
            ro.keepLog = false;
            for (std::uint64_t i = 0; i < 12; ++i) {
                const Scenario s = perturbed(base, 0x2100 + i, 0.1);
                const RunResult r = rwp::sim::simulate(s, cfg, ro);
                EXPECT_EQ(r.metrics.safetyViolations, 0) << name << " " << sensors << " plant " << i;
                EXPECT_EQ(r.metrics.duActiveOver, 0) << name << " " << sensors << " plant " << i;
            }
        }
    }
}

TEST(EcbfClosedLoop, ThePapersBarrierOnTheSameRigStepsByMoreThanHalfTheRange) {
    // The contrast of issue 21: eq. (32) at gamma = 55 with the same estimator and margin.
    Scenario s = bench("bench-fig6", "quantize", 1);
    rwp::sim::setOption(s, "cbf.form", "paper");
    const RunResult r = rwp::sim::simulate(s);
    EXPECT_GT(r.metrics.duActiveOver, 10) << "the paper form chatters while it acts";
    Scenario e = bench("bench-fig6", "quantize", 1);
    const RunResult re = rwp::sim::simulate(e);
    EXPECT_LT(re.metrics.duActiveP99, r.metrics.duActiveP99 / 5.0);
}

TEST(EcbfClosedLoop, UStepMetricsEqualACountFromTheLog) {
    for (const char* name : {"bench-fig6", "bench-fig10"}) {
        const Scenario s = bench(name, "uniform_noise", 3);
        const RunResult r = rwp::sim::simulate(s);
        std::vector<double> steps = activeStepsFromLog(s, r);
        ASSERT_FALSE(steps.empty()) << name;
        EXPECT_EQ(r.metrics.duActiveCount, static_cast<long long>(steps.size())) << name;
        double sum = 0.0;
        long long over = 0;
        for (const double d : steps) {
            sum += d;
            over += d > 0.5 ? 1 : 0;
        }
        EXPECT_NEAR(r.metrics.duActiveMean, sum / static_cast<double>(steps.size()), 1e-12) << name;
        EXPECT_EQ(r.metrics.duActiveOver, over) << name;
        std::sort(steps.begin(), steps.end());
        EXPECT_EQ(r.metrics.duActiveMax, steps.back()) << name;
        // nearest rank: at least 99 % of the steps are <= p99, and fewer than 99 % are below it
        const auto atOrBelow = std::upper_bound(steps.begin(), steps.end(), r.metrics.duActiveP99) - steps.begin();
        const auto below = std::lower_bound(steps.begin(), steps.end(), r.metrics.duActiveP99) - steps.begin();
        EXPECT_GE(static_cast<double>(atOrBelow), 0.99 * static_cast<double>(steps.size())) << name;
        EXPECT_LT(static_cast<double>(below), 0.99 * static_cast<double>(steps.size())) << name;
    }
}

TEST(EcbfClosedLoop, IdealRunsNeverLeaveTheSafeSetAndKeepTheBarrierNonNegative) {
    for (const char* name : {"bench-fig6", "bench-fig10"}) {
        Scenario s = rwp::sim::loadScenario(name, kDirs);
        rwp::sim::makeIdeal(s);
        const RunResult r = rwp::sim::simulate(s);
        EXPECT_EQ(r.metrics.safetyViolations, 0) << name;
        EXPECT_GE(r.metrics.minBarrier, 0.0) << name;
        EXPECT_EQ(r.metrics.duActiveOver, 0) << name;
        EXPECT_LT(std::fabs(r.metrics.finalAlpha), 1e-3) << name;
    }
}
