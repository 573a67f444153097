// Closed-loop properties of the Kalman filter and the measurement-robust barrier on the
// nonlinear simulated plant (beyond the paper; docs/model.md, docs/reproduction.md).
#include "core/sim/simulator.hpp"

#include <Eigen/Cholesky>
#include <gtest/gtest.h>

#include <cmath>

using rwp::sim::RunResult;
using rwp::sim::Scenario;

namespace {

const std::vector<std::string> kDirs = {std::string(RWP_SOURCE_DIR) + "/resources/scenarios"};

Scenario load(const char* name) { return rwp::sim::loadScenario(name, kDirs); }

/// Controller ticks of a log (the first plant step of every controller period).
std::vector<const rwp::sim::Sample*> ticks(const Scenario& s, const RunResult& r) {
    const int nSub = rwp::sim::substepsFor(s.controllerPeriodS, s.maxPlantStepS);
    std::vector<const rwp::sim::Sample*> out;
    for (std::size_t i = 0; i + 1 < r.log.size(); i += static_cast<std::size_t>(nSub)) {
        out.push_back(&r.log[i]);
    }
    return out;
}

} // namespace

TEST(Estimation, ScenarioKeysSelectTheEstimatorAndTheRobustBarrier) {
    Scenario s = load("paper-fig6");
    EXPECT_EQ(s.velocity, rwp::sim::VelocitySource::BackwardEuler); // the paper's figures
    EXPECT_FALSE(s.cbfRobust);
    rwp::sim::setOption(s, "sensors.velocity", "kalman");
    rwp::sim::setOption(s, "cbf.robust", "true");
    EXPECT_EQ(s.velocity, rwp::sim::VelocitySource::Kalman);
    EXPECT_STREQ(rwp::sim::toString(s.velocity), "kalman");
    EXPECT_TRUE(s.cbfRobust);
    const auto cfg = rwp::sim::buildFilterConfig(s);
    EXPECT_TRUE(cfg.robust);
    EXPECT_GT(cfg.estCov(1, 1), 0.0);
    EXPECT_THROW(rwp::sim::setOption(s, "sensors.velocity", "magic"), rwp::sim::ScenarioError);
    EXPECT_THROW(rwp::sim::setOption(s, "cbf.robust", "maybe"), rwp::sim::ScenarioError);
    rwp::sim::setOption(s, "kalman.input_noise_density", "-1");
    EXPECT_THROW(rwp::sim::validate(s), rwp::sim::ScenarioError);
}

TEST(Estimation, MeanAbsDuIsTheMeanInputStepAfterStart) {
    for (const char* name : {"paper-fig6", "paper-fig10"}) {
        Scenario s = load(name);
        rwp::sim::setOption(s, "sensors.velocity", "kalman");
        const RunResult r = rwp::sim::simulate(s);
        double sum = 0.0;
        long long n = 0;
        double prev = 0.0;
        for (const auto* t : ticks(s, r)) {
            if (t->t >= s.cbfStartS) {
                sum += std::fabs(t->u - prev);
                ++n;
            }
            prev = t->u;
        }
        ASSERT_GT(n, 0);
        EXPECT_NEAR(r.metrics.meanAbsDu, sum / static_cast<double>(n), 1e-12) << name;
    }
    // a controller that never moves has no input steps
    Scenario still = load("paper-fig5");
    rwp::sim::makeIdeal(still);
    rwp::sim::setOption(still, "initial_state.alpha", "0");
    rwp::sim::setOption(still, "reference.type", "none");
    EXPECT_EQ(rwp::sim::simulate(still).metrics.meanAbsDu, 0.0);
}

TEST(Estimation, KalmanRemovesTheBackwardEulerChatter) {
    // Quantized encoders at 1 kHz: backward Euler turns one count into +-3 rad/s of alpha_dot
    // and u jumps between the bounds; the filter keeps u smooth (docs/reproduction.md).
    Scenario s = load("paper-fig6");
    rwp::sim::setOption(s, "sensors.model", "quantize");
    const RunResult be = rwp::sim::simulate(s);
    rwp::sim::setOption(s, "sensors.velocity", "kalman");
    const RunResult kf = rwp::sim::simulate(s);
    EXPECT_GT(be.metrics.meanAbsDu, 0.2);
    EXPECT_LT(kf.metrics.meanAbsDu, 0.05);
    EXPECT_LT(kf.metrics.meanAbsDu * 10.0, be.metrics.meanAbsDu);
}

TEST(Estimation, RobustBarrierKeepsTheTrueStateSafeWhereTheNominalOneFails) {
    // gamma = 55 with quantized encoders: the nominal barrier acts on x_hat and lets the true
    // alpha out of the safe set; the measurement-robust barrier does not.
    for (const char* sensors : {"quantize", "uniform_noise"}) {
        Scenario s = load("paper-fig6");
        rwp::sim::setOption(s, "sensors.model", sensors);
        rwp::sim::setOption(s, "sensors.velocity", "kalman");
        const RunResult nominal = rwp::sim::simulate(s);
        rwp::sim::setOption(s, "cbf.robust", "true");
        const RunResult robust = rwp::sim::simulate(s);
        EXPECT_GT(nominal.metrics.safetyViolations, 0) << sensors;
        EXPECT_EQ(robust.metrics.safetyViolations, 0) << sensors;
        // not by braking far from the barrier (gamma = 1 peaks at 0.067 rad)
        EXPECT_GT(robust.metrics.maxAbsAlpha, 0.080) << sensors;
    }
    // the discrete barrier of eq. (37), gamma_d = 0.25
    Scenario d = load("paper-fig10");
    rwp::sim::setOption(d, "sensors.model", "quantize");
    rwp::sim::setOption(d, "sensors.velocity", "kalman");
    rwp::sim::setOption(d, "cbf.robust", "true");
    const RunResult rd = rwp::sim::simulate(d);
    EXPECT_EQ(rd.metrics.safetyViolations, 0);
    EXPECT_GT(rd.metrics.maxAbsAlpha, 0.075);
}

TEST(Estimation, ErrorStaysInsideTheBoundTheMarginAssumes) {
    // 60 s, quantized encoders, periodic pulses, the nominal plant. What the margin bounds is the
    // change of the barrier row, |Psi(x, u) - Psi(x_hat, u)| (docs/model.md, "Beyond the
    // paper"); it is derived for e = +-bias + e_s with each scalar projection of e_s within k
    // sigma. We require, at the controller ticks after a 1 s start-up:
    //  - the row change exceeds the margin on at most 0.3 % of ticks (3 sigma: 0.27 %);
    //  - each velocity error |e_i -+ bias_i| exceeds k sigma_i on at most 5 % of ticks. Gaussian
    //    theory says 0.27 %; a quantized encoder's error is not white (it drifts slowly with
    //    the angle), so the filter's covariance is optimistic (docs/reproduction.md reports the
    //    measured fractions). The angle error is dominated by that coloured part and is not
    //    checked alone; its effect on the barrier is inside the row check.
    for (const char* name : {"paper-fig6", "paper-fig10"}) {
        Scenario s = load(name);
        rwp::sim::setOption(s, "sensors.model", "quantize");
        rwp::sim::setOption(s, "sensors.velocity", "kalman");
        rwp::sim::setOption(s, "cbf.robust", "true");
        rwp::sim::setOption(s, "duration_s", "60");
        rwp::sim::setOption(s, "reference.type", "periodic");
        const auto cfg = rwp::sim::buildFilterConfig(s);
        const RunResult r = rwp::sim::simulate(s);
        const rwp::control::SafetyController<double> robust(cfg);
        auto nominalCfg = cfg;
        nominalCfg.robust = false;
        const rwp::control::SafetyController<double> nominal(nominalCfg);
        const bool disc = s.mode == rwp::control::Mode::LqrDiscreteCbf;
        long long outside[3] = {0, 0, 0};
        long long rowExceed = 0;
        long long n = 0;
        for (const auto* t : ticks(s, r)) {
            if (t->t < 1.0) {
                continue; // the filter's start-up transient
            }
            const Eigen::Vector3d x(t->alpha, t->alphaDot, t->thetaDot);
            const Eigen::Vector3d xh(t->alphaHat, t->alphaDotHat, t->thetaDotHat);
            const Eigen::Vector3d e = x - xh;
            for (int i = 0; i < 3; ++i) {
                const double lim = cfg.robustK * std::sqrt(cfg.estCov(i, i));
                const double b = std::fabs(cfg.estBias(i));
                outside[i] += std::min(std::fabs(e(i) - b), std::fabs(e(i) + b)) > lim ? 1 : 0;
            }
            ++n;
            if (disc && (x(0) >= 0.0) != (xh(0) >= 0.0)) {
                continue; // the eq. (37) row is for s = sign(alpha_hat)
            }
            auto psi = [&](const Eigen::Vector3d& v) {
                const auto row = disc ? nominal.discreteConstraint(v) : nominal.continuousConstraint(v);
                return row.b - row.a * t->u;
            };
            const double margin = disc ? robust.discreteMargin()
                                       : robust.continuousMargin(xh) +
                                             std::fabs(t->u) * robust.continuousInputMargin();
            rowExceed += std::fabs(psi(x) - psi(xh)) > margin ? 1 : 0;
        }
        ASSERT_GT(n, 1000);
        const double dn = static_cast<double>(n);
        const double fRow = static_cast<double>(rowExceed) / dn;
        std::printf("%s: row change above the margin on %.3f %% of %lld ticks; outside k sigma: "
                    "alpha %.3f %%, alpha_dot %.3f %%, theta_dot %.3f %%\n",
                    name, 100.0 * fRow, n, 100.0 * static_cast<double>(outside[0]) / dn,
                    100.0 * static_cast<double>(outside[1]) / dn,
                    100.0 * static_cast<double>(outside[2]) / dn);
        EXPECT_LE(fRow, 0.003) << name;
        EXPECT_LE(static_cast<double>(outside[1]) / dn, 0.05) << name;
        EXPECT_LE(static_cast<double>(outside[2]) / dn, 0.05) << name;
    }
}
