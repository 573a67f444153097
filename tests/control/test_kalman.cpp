// Properties of the steady-state Kalman filter (core/control/kalman.hpp) with the firmware's
// default gains (kalman_defaults.hpp), and of the measurement-robust barrier margin.
#include "core/control/kalman.hpp"
#include "core/model/paper.hpp"
#include "core/control/kalman_defaults.hpp"
#include "core/control/paper_config.hpp"

#include <Eigen/Cholesky>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

using rwp::control::KalmanEstimator;
using rwp::control::KalmanGains;
using rwp::control::Vec3;
using rwp::control::Vec4;
namespace kd = rwp::control::kalman_defaults;

namespace {

/// The filter's own discrete linear model as the plant (no dead zone), driven by a bounded input.
struct LinearPlant {
    KalmanGains<double> g;
    Vec4<double> z = Vec4<double>::Zero();
    void step(double u) { z = g.Phi * z + g.Gamma * u; }
};

/// A stabilizing input: the paper's LQR on the true state (eq. 30 at 1 ms, eq. 35 at 20 ms),
/// plus an excitation, saturated to |u| <= 1.
double inputAt(const Vec4<double>& z, int k, double Ts) {
    const double t = k * Ts;
    const bool fast = Ts < 0.01;
    const double u = (fast ? 3.906 : 3.3908) * z(0) + (fast ? 0.599 : 0.4475) * z(1) +
                     (fast ? 0.0569 : 0.0351) * z(3) + 0.2 * std::sin(2.0 * t) +
                     0.1 * std::sin(7.0 * t);
    return u > 1.0 ? 1.0 : (u < -1.0 ? -1.0 : u);
}

} // namespace

TEST(Kalman, EstimateConvergesOnTheLinearModel) {
    for (const double Ts : {kd::kPeriod1ms, kd::kPeriod20ms}) {
        KalmanGains<double> g = kd::defaultGains<double>(Ts);
        g.deadZone = 0.0; // the plant below has none
        LinearPlant plant{g, Vec4<double>(0.05, 0.4, 1.0, -8.0)};
        KalmanEstimator<double> kf(g);
        // the first sample initializes with zero velocities: the initial error is large
        Vec3<double> x = kf.update(plant.z(0), plant.z(2));
        double firstErr = std::fabs(x(1) - plant.z(1)) + std::fabs(x(2) - plant.z(3));
        EXPECT_GT(firstErr, 1.0);
        const int n = static_cast<int>(std::lround(10.0 / Ts));
        double lastErr = 0.0;
        for (int k = 0; k < n; ++k) {
            const double u = inputAt(plant.z, k, Ts);
            kf.setAppliedInput(u);
            plant.step(u);
            x = kf.update(plant.z(0), plant.z(2));
            lastErr = std::fabs(x(0) - plant.z(0)) + std::fabs(x(1) - plant.z(1)) +
                      std::fabs(x(2) - plant.z(3));
        }
        // exact measurements and an exact model: the error decays to rounding
        EXPECT_LT(lastErr, 1e-9) << "Ts " << Ts;
        EXPECT_NEAR(kf.state()(2), plant.z(2), 1e-9);
    }
}

TEST(Kalman, FirstSampleAfterResetReportsZeroVelocities) {
    KalmanEstimator<float> kf(kd::defaultGains<float>(0.001));
    auto x = kf.update(0.01f, 3.0f);
    EXPECT_EQ(x(0), 0.01f);
    EXPECT_EQ(x(1), 0.0f);
    EXPECT_EQ(x(2), 0.0f);
    for (int k = 0; k < 50; ++k) {
        x = kf.update(0.01f + 0.001f * static_cast<float>(k), 3.0f + 0.02f * static_cast<float>(k));
    }
    EXPECT_NE(x(1), 0.0f);
    kf.reset();
    EXPECT_FALSE(kf.initialized());
    x = kf.update(-0.02f, 100.0f);
    EXPECT_EQ(x(0), -0.02f);
    EXPECT_EQ(x(1), 0.0f);
    EXPECT_EQ(x(2), 0.0f);
    // a period change: new gains reset the state too
    (void)kf.update(-0.01f, 100.1f);
    kf.setGains(kd::defaultGains<float>(0.02));
    EXPECT_FALSE(kf.initialized());
    EXPECT_FLOAT_EQ(kf.period(), 0.02f);
}

TEST(Kalman, NonFiniteSampleIsPassedThroughThenBridgedByPrediction) {
    KalmanGains<double> g = kd::defaultGains<double>(0.001);
    g.deadZone = 0.0;
    LinearPlant plant{g, Vec4<double>(0.02, 0.1, 0.0, 5.0)};
    KalmanEstimator<double> kf(g);
    (void)kf.update(plant.z(0), plant.z(2));
    for (int k = 0; k < 3000; ++k) { // converge
        const double u = inputAt(plant.z, k, 0.001);
        kf.setAppliedInput(u);
        plant.step(u);
        (void)kf.update(plant.z(0), plant.z(2));
    }
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    // NaN alpha: alpha and alpha_dot are NaN (the safety filter then reports NonFinite)
    plant.step(0.0);
    kf.setAppliedInput(0.0);
    Vec3<double> x = kf.update(nan, plant.z(2));
    EXPECT_TRUE(std::isnan(x(0)));
    EXPECT_TRUE(std::isnan(x(1)));
    // Inf theta only: theta_dot is non-finite, alpha passes
    plant.step(0.0);
    x = kf.update(plant.z(0), inf);
    EXPECT_FALSE(rwp::control::allFinite(x));
    // the NaN command counts as 0 (what the driver gets); the prediction bridged the gap
    kf.setAppliedInput(nan);
    plant.step(0.0);
    x = kf.update(plant.z(0), plant.z(2));
    EXPECT_TRUE(rwp::control::allFinite(x));
    EXPECT_NEAR(x(1), plant.z(1), 1e-6);
    EXPECT_NEAR(x(2), plant.z(3), 1e-6);
    // a long outage drops the state: the next finite sample re-initializes (zero velocities)
    for (int k = 0; k < KalmanEstimator<double>::kMaxPredictOnly; ++k) {
        (void)kf.update(nan, nan);
    }
    EXPECT_FALSE(kf.initialized());
    x = kf.update(0.01, 2.0);
    EXPECT_EQ(x(0), 0.01);
    EXPECT_EQ(x(1), 0.0);
    EXPECT_EQ(x(2), 0.0);
}

TEST(Kalman, AppliedInputIsSaturatedThenPassesTheDeadZone) {
    // Two filters from the same state: one told u = 5 (saturates to 1, dead zone -> 0.87), the
    // other told 0.87 directly; their predictions must agree exactly.
    KalmanGains<double> g = kd::defaultGains<double>(0.001);
    ASSERT_GT(g.deadZone, 0.0);
    KalmanEstimator<double> a(g);
    KalmanEstimator<double> b(g);
    (void)a.update(0.0, 0.0);
    (void)b.update(0.0, 0.0);
    a.setAppliedInput(5.0);
    KalmanGains<double> g0 = g;
    g0.deadZone = 0.0;
    b.setGains(g0);
    (void)b.update(0.0, 0.0);
    b.setAppliedInput(1.0 - g.deadZone);
    EXPECT_EQ(a.update(0.0, 0.0), b.update(0.0, 0.0));
    // inside the dead zone the motor gets nothing: same as u = 0
    KalmanEstimator<double> c(g);
    KalmanEstimator<double> d(g);
    (void)c.update(0.0, 0.0);
    (void)d.update(0.0, 0.0);
    c.setAppliedInput(0.5 * g.deadZone);
    d.setAppliedInput(0.0);
    EXPECT_EQ(c.update(0.0, 0.0), d.update(0.0, 0.0));
}

TEST(Kalman, FloatMatchesDoubleOnALongQuantizedRun) {
    // 60 s at 1 kHz with 2048 / 237.6 count encoders and a wheel angle around 1.2e4 rad (where a
    // float has 1e-3 rad spacing: the filter works on wheel-angle differences). Stated
    // tolerance: float within 5e-5 rad on alpha, 5e-3 rad/s on alpha_dot and 5e-2 rad/s on
    // theta_dot of double, i.e. a few times below the filter's own error standard deviation
    // (kErrorCov1ms: about 3e-4 rad, 0.035 rad/s, 0.19 rad/s).
    const double resP = 2.0 * 3.14159265358979323846 / rwp::model::paper::kPendulumCountsPerRev;
    const double resW = 2.0 * 3.14159265358979323846 / rwp::model::paper::kWheelCountsPerRev;
    KalmanGains<double> g = kd::defaultGains<double>(0.001);
    g.deadZone = 0.0;
    LinearPlant plant{g, Vec4<double>(0.01, 0.0, 1.2e4, 5.0)};
    KalmanEstimator<double> kfd(g);
    KalmanEstimator<float> kff(g.cast<float>());
    double worst[3] = {0.0, 0.0, 0.0};
    for (int k = 0; k < 60000; ++k) {
        const double us = inputAt(plant.z, k, 0.001);
        const double am = resP * std::floor(plant.z(0) / resP);
        const double tm = resW * std::floor(plant.z(2) / resW);
        const Vec3<double> xd = kfd.update(am, tm);
        const Vec3<float> xf = kff.update(static_cast<float>(am), static_cast<float>(tm));
        for (int i = 0; i < 3; ++i) {
            worst[i] = std::max(worst[i], std::fabs(static_cast<double>(xf(i)) - xd(i)));
        }
        kfd.setAppliedInput(us);
        kff.setAppliedInput(static_cast<float>(us));
        plant.step(us);
    }
    EXPECT_GT(std::fabs(plant.z(2)), 1.0e4);
    EXPECT_LT(worst[0], 5e-5);
    EXPECT_LT(worst[1], 5e-3);
    EXPECT_LT(worst[2], 5e-2);
}

// ---------------------------------------------------------------------------------------------
// Robust barrier margin
// ---------------------------------------------------------------------------------------------

namespace {

using rwp::control::FilterConfig;
using rwp::control::Mode;
using rwp::control::SafetyController;

FilterConfig<double> robustConfig(Mode m, double period) {
    FilterConfig<double> c = rwp::control::paperConfig<double>(m);
    c.robust = true;
    kd::setDefaultErrorModel(c, period);
    return c;
}

/// Psi(x, u) = b_cbf - a_cbf u of the nominal (non-robust) row: >= 0 is the barrier condition.
double psi(const SafetyController<double>& nominal, const Vec3<double>& x, double u, bool discrete) {
    const auto row = discrete ? nominal.discreteConstraint(x) : nominal.continuousConstraint(x);
    return row.b - row.a * u;
}

} // namespace

TEST(RobustBarrier, ZeroErrorModelGivesTheNominalRow) {
    for (const Mode m : {Mode::LqrContinuousCbf, Mode::LqrDiscreteCbf}) {
        FilterConfig<double> c = rwp::control::paperConfig<double>(m);
        const SafetyController<double> nominal(c);
        c.robust = true; // estCov = 0, estBias = 0
        const SafetyController<double> robust(c);
        for (const double a : {-0.08, 0.0, 0.03, 0.086}) {
            const Vec3<double> x(a, 0.3, -4.0);
            const bool disc = m == Mode::LqrDiscreteCbf;
            const auto rn = disc ? nominal.discreteConstraint(x) : nominal.continuousConstraint(x);
            const auto rr = disc ? robust.discreteConstraint(x) : robust.continuousConstraint(x);
            EXPECT_DOUBLE_EQ(rn.b, rr.b);
            EXPECT_DOUBLE_EQ(rn.a, rr.a);
            EXPECT_DOUBLE_EQ(rn.barrier, rr.barrier);
        }
    }
}

TEST(RobustBarrier, MarginBoundsTheRowErrorForEveryErrorInTheAssumedSet) {
    // For errors e = +-bias + e_s with e_s on the k-sigma ellipsoid of estCov (the set the margin
    // claims to cover), and every |u| <= u_max: |Psi(x_hat + e, u) - Psi(x_hat, u)| <= margin.
    std::mt19937 rng(7);
    std::normal_distribution<double> n01(0.0, 1.0);
    std::uniform_real_distribution<double> uni(-1.0, 1.0);
    for (const Mode m : {Mode::LqrContinuousCbf, Mode::LqrDiscreteCbf}) {
        const bool disc = m == Mode::LqrDiscreteCbf;
        const FilterConfig<double> rc = robustConfig(m, disc ? 0.02 : 0.001);
        FilterConfig<double> nc = rc;
        nc.robust = false;
        const SafetyController<double> robust(rc);
        const SafetyController<double> nominal(nc);
        const Eigen::LLT<Eigen::Matrix3d> llt(rc.estCov);
        ASSERT_EQ(llt.info(), Eigen::Success);
        const Eigen::Matrix3d L = llt.matrixL();
        double worstRatio = 0.0;
        for (int trial = 0; trial < 20000; ++trial) {
            const Vec3<double> xh(0.09 * uni(rng), 1.5 * uni(rng), 40.0 * uni(rng));
            Vec3<double> w(n01(rng), n01(rng), n01(rng));
            w *= rc.robustK / w.norm(); // on the ellipsoid's surface
            const double sb = uni(rng) < 0.0 ? -1.0 : 1.0;
            const Vec3<double> e = sb * rc.estBias + L * w;
            const double u = uni(rng);
            if (disc && (xh(0) >= 0.0) != (xh(0) + e(0) >= 0.0)) {
                continue; // the eq. (37) row is for the side s = sign(alpha_hat); see docs/model.md
            }
            const double d = std::fabs(psi(nominal, xh + e, u, disc) - psi(nominal, xh, u, disc));
            const double margin = disc ? robust.discreteMargin()
                                       : robust.continuousMargin(xh) +
                                             std::fabs(u) * robust.continuousInputMargin();
            ASSERT_LE(d, margin * (1.0 + 1e-9)) << "mode " << toString(m) << " trial " << trial;
            worstRatio = std::max(worstRatio, d / margin);
        }
        // and the bound is not vacuous: some sampled error comes within 2x of it
        EXPECT_GT(worstRatio, 0.5) << toString(m);
    }
}

TEST(RobustBarrier, TightenedRowIsTheNominalRowMinusTheMargin) {
    const FilterConfig<double> rc = robustConfig(Mode::LqrContinuousCbf, 0.001);
    FilterConfig<double> nc = rc;
    nc.robust = false;
    const SafetyController<double> r(rc);
    const SafetyController<double> n(nc);
    const Vec3<double> x(0.06, 0.2, 3.0);
    EXPECT_GT(r.continuousMargin(x), 0.0);
    EXPECT_DOUBLE_EQ(r.continuousConstraint(x).b, n.continuousConstraint(x).b - r.continuousMargin(x));
    // a larger covariance never shrinks the margin
    FilterConfig<double> big = rc;
    big.estCov *= 4.0;
    EXPECT_GT(SafetyController<double>(big).continuousMargin(x), r.continuousMargin(x));
    // the robust filter admits only inputs the nominal one admits (it is stricter)
    for (double u = -1.0; u <= 1.0; u += 0.05) {
        const auto rr = r.continuousConstraint(x);
        const auto nr = n.continuousConstraint(x);
        EXPECT_GT(rr.aAbs, 0.0);
        EXPECT_EQ(nr.aAbs, 0.0);
        if (rr.a * u + rr.aAbs * std::fabs(u) <= rr.b) {
            EXPECT_LE(nr.a * u, nr.b);
        }
    }
}

TEST(RobustBarrier, InvalidErrorModelIsNamed) {
    FilterConfig<double> c = robustConfig(Mode::LqrContinuousCbf, 0.001);
    EXPECT_EQ(c.firstInvalidField(), nullptr);
    c.estCov(1, 1) = -1.0;
    EXPECT_STREQ(c.firstInvalidField(), "est_cov");
    c = robustConfig(Mode::LqrContinuousCbf, 0.001);
    c.robustK = std::numeric_limits<double>::quiet_NaN();
    EXPECT_STREQ(c.firstInvalidField(), "robust_k");
    c = robustConfig(Mode::LqrContinuousCbf, 0.001);
    c.estBias(0) = std::numeric_limits<double>::infinity();
    EXPECT_STREQ(c.firstInvalidField(), "est_bias");
}
