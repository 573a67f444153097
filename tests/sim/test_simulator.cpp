// Closed-loop properties of the paper's scenarios and of the simulator itself.
#include "core/sim/simulator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

using rwp::sim::RunResult;
using rwp::sim::Scenario;

namespace {

const std::vector<std::string> kDirs = {std::string(RWP_SOURCE_DIR) + "/resources/scenarios"};

Scenario load(const char* name, bool ideal) {
    Scenario s = rwp::sim::loadScenario(name, kDirs);
    if (ideal) {
        rwp::sim::makeIdeal(s);
    }
    return s;
}

/// Number of samples after cbf.start_s with |alpha| > alpha_max, counted from the log.
long long violationsFromLog(const Scenario& s, const RunResult& r) {
    long long n = 0;
    for (const auto& smp : r.log) {
        if (smp.t >= s.cbfStartS && std::fabs(smp.alpha) > s.alphaMax) {
            ++n;
        }
    }
    return n;
}

/// True if every violating sample lies within `after` seconds of a pulse start.
bool violationsOnlyDuringPulses(const Scenario& s, const RunResult& r, double after) {
    for (const auto& smp : r.log) {
        if (smp.t < s.cbfStartS || std::fabs(smp.alpha) <= s.alphaMax) {
            continue;
        }
        bool inPulse = false;
        for (const auto& p : s.pulses) {
            inPulse = inPulse || (smp.t >= p.startS && smp.t <= p.startS + after);
        }
        if (!inPulse) {
            return false;
        }
    }
    return true;
}

} // namespace

TEST(Simulator, IdealCbfScenariosNeverLeaveTheSafeSet) {
    for (const char* name : {"paper-fig6", "paper-fig10"}) {
        const Scenario s = load(name, true);
        const RunResult r = rwp::sim::simulate(s);
        EXPECT_EQ(r.metrics.safetyViolations, 0) << name;
        EXPECT_EQ(violationsFromLog(s, r), 0) << name;
        EXPECT_LE(r.metrics.maxAbsAlpha, s.alphaMax) << name;
        EXPECT_GE(r.metrics.minBarrier, 0.0) << name;
        EXPECT_GT(r.metrics.qpActiveFraction, 0.0) << name; // the filter really had to act
        EXPECT_EQ(r.metrics.fallbacks, 0) << name;
        EXPECT_LT(std::fabs(r.metrics.finalAlpha), 1e-3) << name; // and the LQR still stabilizes
        for (const auto& smp : r.log) {
            ASSERT_LE(std::fabs(smp.u), s.uMax);
            ASSERT_EQ(smp.status, rwp::control::QpStatus::Solved);
        }
    }
}

TEST(Simulator, IdealLqrScenariosLeaveTheSafeSetDuringThePulses) {
    for (const char* name : {"paper-fig5", "paper-fig9"}) {
        const Scenario s = load(name, true);
        const RunResult r = rwp::sim::simulate(s);
        EXPECT_GT(r.metrics.safetyViolations, 0) << name;
        EXPECT_EQ(violationsFromLog(s, r), r.metrics.safetyViolations) << name;
        EXPECT_GT(r.metrics.maxAbsAlpha, s.alphaMax) << name;
        EXPECT_TRUE(violationsOnlyDuringPulses(s, r, 1.0)) << name;
        EXPECT_EQ(r.metrics.qpActiveFraction, 0.0) << name;
        EXPECT_LT(std::fabs(r.metrics.finalAlpha), 1e-3) << name;
    }
}

TEST(Simulator, RealisticRunsStayFiniteAndStable) {
    for (const char* name : {"paper-fig5", "paper-fig6", "paper-fig9", "paper-fig10"}) {
        const Scenario s = load(name, false);
        const RunResult r = rwp::sim::simulate(s);
        const long long expectedSteps = std::llround(s.durationS / s.controllerPeriodS);
        EXPECT_EQ(r.metrics.steps, expectedSteps) << name;
        EXPECT_EQ(r.metrics.samples, static_cast<long long>(r.log.size())) << name;
        EXPECT_EQ(r.log.size(), static_cast<std::size_t>(std::llround(s.durationS / 0.001)) + 1U);
        for (const auto& smp : r.log) {
            ASSERT_TRUE(std::isfinite(smp.alpha) && std::isfinite(smp.u)) << name << " " << smp.t;
            ASSERT_LE(std::fabs(smp.uApplied), s.uMax - s.deadZone + 1e-12);
        }
        EXPECT_LT(std::fabs(r.metrics.finalAlpha), 0.02) << name;
    }
}

TEST(Simulator, SameSeedIsBitIdenticalAndSeedMatters) {
    const Scenario s = load("paper-fig6", false);
    const RunResult a = rwp::sim::simulate(s);
    const RunResult b = rwp::sim::simulate(s);
    ASSERT_EQ(a.log.size(), b.log.size());
    for (std::size_t i = 0; i < a.log.size(); ++i) {
        ASSERT_EQ(std::memcmp(&a.log[i].alpha, &b.log[i].alpha, sizeof(double)), 0) << i;
        ASSERT_EQ(std::memcmp(&a.log[i].u, &b.log[i].u, sizeof(double)), 0) << i;
        ASSERT_EQ(std::memcmp(&a.log[i].alphaHat, &b.log[i].alphaHat, sizeof(double)), 0) << i;
    }
    EXPECT_EQ(std::memcmp(&a.metrics.maxAbsAlpha, &b.metrics.maxAbsAlpha, sizeof(double)), 0);
    Scenario s2 = s;
    s2.seed = s.seed + 1;
    const RunResult c = rwp::sim::simulate(s2);
    EXPECT_NE(c.metrics.maxAbsAlpha, a.metrics.maxAbsAlpha);
}

TEST(Simulator, ZeroOrderHoldBetweenControllerSteps) {
    const Scenario s = load("paper-fig10", true);
    const RunResult r = rwp::sim::simulate(s);
    // 20 plant steps per 20 ms controller period; the command changes only at multiples of Ts.
    for (std::size_t i = 1; i + 1 < r.log.size(); ++i) {
        if (i % 20 != 0) {
            ASSERT_EQ(r.log[i].u, r.log[i - 1].u) << i;
        }
    }
}

TEST(Simulator, DesignedGainsAlsoWork) {
    Scenario s = load("paper-fig6", true);
    rwp::sim::setOption(s, "gains", "designed");
    const auto cfg = rwp::sim::buildFilterConfig(s);
    EXPECT_NEAR(cfg.K(0), -3.9076, 2e-3);
    EXPECT_NEAR(cfg.K(2), -0.0370, 2e-3);
    EXPECT_EQ(cfg.k1, cfg.K(0));
    const RunResult r = rwp::sim::simulate(s);
    EXPECT_EQ(r.metrics.safetyViolations, 0);
}

TEST(Simulator, MetricsOnlyRunMatchesFullRun) {
    const Scenario s = load("paper-fig6", false);
    rwp::sim::RunOptions noLog;
    noLog.keepLog = false;
    const RunResult a = rwp::sim::simulate(s);
    const RunResult b = rwp::sim::simulate(s, noLog);
    EXPECT_TRUE(b.log.empty());
    EXPECT_EQ(a.metrics.maxAbsAlpha, b.metrics.maxAbsAlpha);
    EXPECT_EQ(a.metrics.safetyViolations, b.metrics.safetyViolations);
    EXPECT_EQ(a.metrics.qpActiveFraction, b.metrics.qpActiveFraction);
}
