#pragma once
/// Batch simulator (host only): runs one Scenario closed loop and reports a sample log and the
/// metrics of docs/scenarios.md. The controller is the real-time core/control code instantiated
/// with rwp::Real (double on the host, float in the float preset); the plant is core/sim/plant.hpp.
///
/// Loop, per controller period Ts (k = 0 .. N-1, N = round(duration / Ts)):
///   1. read the encoders (sensor model; pendulum then wheel, one random draw each in
///      uniform_noise mode, redrawn every sensors.noise_hold_s or every sample) at t_k = k Ts;
///   2. state estimate: backward-Euler velocities (Section V), the exact state, or the
///      steady-state Kalman filter (predicting with the previous tick's saturated command);
///   3. the barrier constraint is enabled iff t_k >= cbf.start_s;
///   4. result = SafetyController::step(x_hat, alpha_ref(t_k));
///   5. the command is held (ZOH) for Ts; the actuator saturates it and applies the dead zone;
///      the plant advances with n RK4 steps of h = Ts / n <= max_plant_step_s.
/// One log sample is written per plant step (t = t_k + j h, j = 0..n-1) plus the final state at
/// t = N Ts; the controller fields of a sample are those held at that time.

#include "core/control/safety_filter.hpp"
#include "core/model/real.hpp"
#include "core/sim/scenario.hpp"

#include <cstdint>
#include <vector>

namespace rwp::sim {

/// One row of the log (also the CSV columns, in this order).
struct Sample {
    double t = 0.0;         ///< [s]
    double alpha = 0.0;     ///< true pendulum angle [rad]
    double alphaDot = 0.0;  ///< [rad/s]
    double theta = 0.0;     ///< true wheel angle relative to the pendulum [rad]
    double thetaDot = 0.0;  ///< [rad/s]
    double alphaHat = 0.0;  ///< controller's estimate [rad]
    double alphaDotHat = 0.0;
    double thetaDotHat = 0.0;
    double alphaRef = 0.0;  ///< [rad]
    double u = 0.0;         ///< filtered command [duty]
    double uNom = 0.0;      ///< nominal LQR command [duty]
    double uApplied = 0.0;  ///< after saturation and dead zone [duty]
    double barrier = 0.0;   ///< barrier of the true state, h(x) or B_d [-]
    double barrierHat = 0.0; ///< barrier the controller saw
    int iterations = 0;
    control::QpStatus status = control::QpStatus::Solved;
    control::Mode mode = control::Mode::LqrOnly;
    bool cbfOn = false;
    bool active = false;
    bool fallback = false;
};

/// Summary of one run; all "after start" quantities are over samples with t >= cbf.start_s.
struct Metrics {
    double maxAbsAlpha = 0.0;      ///< max |alpha| after start [rad]
    long long safetyViolations = 0; ///< samples with |alpha| > alpha_max after start
    double minBarrier = 0.0;       ///< min barrier of the true state after start
    double maxAbsU = 0.0;          ///< max |u| over the run [duty]
    double meanAbsDu = 0.0;        ///< mean |u_k - u_{k-1}| over the controller ticks after start [duty]
    /// u steps while the filter acts: the steps |u_k - u_{k-1}| after start with tick k or tick
    /// k-1 active (the barrier row bound u: the active ticks plus one either side) [duty]
    long long duActiveCount = 0;   ///< number of such steps
    double duActiveMean = 0.0;     ///< their mean (0 when none)
    double duActiveP99 = 0.0;      ///< their 99th percentile (nearest rank; 0 when none)
    double duActiveMax = 0.0;      ///< the largest
    long long duActiveOver = 0;    ///< those > kLargeDuStep
    /// Step size counted as "large" by duActiveOver (a 12 V swing of 6 V per tick) [duty].
    static constexpr double kLargeDuStep = 0.5;
    /// The steps themselves (only with RunOptions::keepDuSteps), for pooled statistics.
    std::vector<double> duActiveSteps;
    double finalAlpha = 0.0;       ///< alpha at the end [rad]
    double qpActiveFraction = 0.0; ///< controller steps with the barrier active / steps after start
    int maxQpIterations = 0;       ///< over the run
    long long steps = 0;           ///< controller steps
    long long samples = 0;         ///< log samples (plant steps + 1)
    long long fallbacks = 0;       ///< controller steps that used the fallback
    double alphaMax = 0.0;         ///< the scenario's alpha_max [rad]
    double cbfStartS = 0.0;        ///< [s]
    [[nodiscard]] bool safe() const { return safetyViolations == 0; }
    /// alpha_max - max|alpha| after start [rad]; negative when the safe set was left.
    [[nodiscard]] double margin() const { return alphaMax - maxAbsAlpha; }
};

struct RunResult {
    Metrics metrics;
    std::vector<Sample> log; ///< empty unless RunOptions::keepLog
};

struct RunOptions {
    bool keepLog = true;
    bool keepDuSteps = false; ///< fill Metrics::duActiveSteps
};

/// Statistics of u steps (mean, nearest-rank 99th percentile, max, count above a threshold) of a
/// list of steps; the list is reordered.
void summarizeSteps(std::vector<double>& steps, double large, double& mean, double& p99,
                    double& max, long long& over);

/// The filter configuration the scenario implies, in double: model A, B from linearizing
/// modelPlant (eq. 9), G, H by ZOH at the controller period (eq. 21), gains as printed
/// (eqs. 30, 35) or designed by LQR/DLQR from the paper's Q, R (eqs. 12-13, 24-25).
/// Throws design::DesignError or ScenarioError.
[[nodiscard]] control::FilterConfig<double> buildFilterConfig(const Scenario& s);

/// The Kalman filter design the scenario implies (modelPlant linearized, the scenario's encoder
/// resolutions and kalman.* noise, at the controller period). Throws design::DesignError.
[[nodiscard]] design::KalmanDesign buildKalmanDesign(const Scenario& s);

/// Cast a configuration to another scalar.
template <typename T> [[nodiscard]] control::FilterConfig<T> castConfig(const control::FilterConfig<double>& c) {
    control::FilterConfig<T> o;
    o.mode = c.mode;
    o.nominal = c.nominal;
    o.cbfEnabled = c.cbfEnabled;
    o.gamma = static_cast<T>(c.gamma);
    o.c1 = static_cast<T>(c.c1);
    o.c2 = static_cast<T>(c.c2);
    o.alphaMax = static_cast<T>(c.alphaMax);
    o.gammaD = static_cast<T>(c.gammaD);
    o.uMax = static_cast<T>(c.uMax);
    o.K = c.K.cast<T>();
    o.k1 = static_cast<T>(c.k1);
    o.Kd = c.Kd.cast<T>();
    o.kd1 = static_cast<T>(c.kd1);
    o.A = c.A.cast<T>();
    o.B = c.B.cast<T>();
    o.G = c.G.cast<T>();
    o.H = c.H.cast<T>();
    o.maxIterations = c.maxIterations;
    o.tolerance = static_cast<T>(c.tolerance);
    o.robust = c.robust;
    o.robustK = static_cast<T>(c.robustK);
    o.estCov = c.estCov.cast<T>();
    o.estBias = c.estBias.cast<T>();
    o.stepNoiseVar = static_cast<T>(c.stepNoiseVar);
    o.form = c.form;
    o.p1 = static_cast<T>(c.p1);
    o.deadZone = static_cast<T>(c.deadZone);
    o.aErr = static_cast<T>(c.aErr);
    o.betaLo = static_cast<T>(c.betaLo);
    o.betaHi = static_cast<T>(c.betaHi);
    o.rhoErr = static_cast<T>(c.rhoErr);
    o.meanError = c.meanError.cast<T>();
    return o;
}

/// Run the scenario with a prepared configuration (validate(s) first). Deterministic: the same
/// scenario (including seed) gives bit-identical results.
[[nodiscard]] RunResult simulate(const Scenario& s, const control::FilterConfig<double>& cfg,
                                 const RunOptions& opt = {});

/// validate(), buildFilterConfig() and simulate() in one call.
[[nodiscard]] RunResult simulate(const Scenario& s, const RunOptions& opt = {});

/// Names of the Sample fields, comma-separated (the CSV header).
[[nodiscard]] const char* csvHeader();

} // namespace rwp::sim
