#pragma once
/// Batch simulator (host only): runs one Scenario closed loop and reports a sample log and the
/// metrics of docs/scenarios.md. The controller is the firmware's own per-tick control step
/// (core/runtime/control_step.hpp, float, as on the Teensy), configured through the one settings
/// path: scenarioToParams() -> protocol::ParamSet -> runtime::ConfigBuilder (with the scenario's
/// model.* plant) -> runtime::RuntimeConfig. The simulation adds only the plant
/// (core/sim/plant.hpp), the sensor models, noise, the truth and the metrics.
///
/// Loop, per control period Ts (k = 0 .. N-1, N = round(duration / Ts), Ts = the period in
/// force in whole microseconds, as on the board):
///   1. the reference clock advances (the program starts at t = 0, the board's ARM tick);
///   2. read the encoders at t_k = k Ts: "quantize" gives the control step raw counts (like the
///      virtual rig's encoders), "uniform_noise" (one draw per encoder, redrawn every
///      sensors.noise_hold_s or every sample) and "exact" give it angles; the step's estimator
///      (parameter estimator: backward Euler or the Kalman filter) makes the state estimate;
///      sensors.velocity = exact then replaces the velocities with the true ones;
///   3. the CBF schedule of the board (cbf_start_delay after ARM, ARM at t = 0), the
///      safety-filtered law and dead-zone compensation: ControlStep::control();
///   4. the command (0 if non-finite, as the supervisor would) is held (ZOH) for Ts; the
///      actuator saturates it and applies the dead zone; the plant advances with n RK4 steps of
///      h = Ts / n <= max_plant_step_s; the Kalman filter is told the duty.
/// One log sample is written per plant step (t = t_k + j h, j = 0..n-1) plus the final state at
/// t = N Ts; the controller fields of a sample are those held at that time.

#include "core/control/safety_filter.hpp"
#include "core/runtime/runtime_config.hpp"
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

/// The board configuration the scenario implies: scenarioToParams() (the firmware's parameter
/// table, defaults where the scenario says nothing) built by runtime::ConfigBuilder with the
/// scenario's model plant (eq. 9 linearized, ZOH at Ts, eq. 21). Throws ScenarioError when the
/// board would refuse the set (the reason and the parameter named) or design::DesignError.
[[nodiscard]] runtime::RuntimeConfig buildRuntimeConfig(const Scenario& s);

/// The safety filter's configuration of buildRuntimeConfig(), in double (for inspection and
/// for the true barrier h(x) of the metrics).
[[nodiscard]] control::FilterConfig<double> buildFilterConfig(const Scenario& s);

/// The Kalman filter design the scenario implies (modelPlant linearized, the scenario's encoder
/// resolutions and kalman.* noise, at the controller period). Throws design::DesignError.
[[nodiscard]] design::KalmanDesign buildKalmanDesign(const Scenario& s);

/// Cast a configuration to another scalar.
template <typename T, typename S>
[[nodiscard]] control::FilterConfig<T> castConfig(const control::FilterConfig<S>& c) {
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
    o.K = c.K.template cast<T>();
    o.k1 = static_cast<T>(c.k1);
    o.Kd = c.Kd.template cast<T>();
    o.kd1 = static_cast<T>(c.kd1);
    o.A = c.A.template cast<T>();
    o.B = c.B.template cast<T>();
    o.G = c.G.template cast<T>();
    o.H = c.H.template cast<T>();
    o.maxIterations = c.maxIterations;
    o.tolerance = static_cast<T>(c.tolerance);
    o.robust = c.robust;
    o.robustK = static_cast<T>(c.robustK);
    o.estCov = c.estCov.template cast<T>();
    o.estBias = c.estBias.template cast<T>();
    o.stepNoiseVar = static_cast<T>(c.stepNoiseVar);
    o.form = c.form;
    o.p1 = static_cast<T>(c.p1);
    o.deadZone = static_cast<T>(c.deadZone);
    o.aErr = static_cast<T>(c.aErr);
    o.betaLo = static_cast<T>(c.betaLo);
    o.betaHi = static_cast<T>(c.betaHi);
    o.rhoErr = static_cast<T>(c.rhoErr);
    o.meanError = c.meanError.template cast<T>();
    return o;
}

/// Run the scenario with a prepared board configuration (validate(s) first; the Monte Carlo
/// builds it once for the nominal model and varies only the plant). Deterministic: the same
/// scenario (including seed) gives bit-identical results.
[[nodiscard]] RunResult simulate(const Scenario& s, const runtime::RuntimeConfig& cfg,
                                 const RunOptions& opt = {});

/// validate(), buildRuntimeConfig() and simulate() in one call.
[[nodiscard]] RunResult simulate(const Scenario& s, const RunOptions& opt = {});

/// Names of the Sample fields, comma-separated (the CSV header).
[[nodiscard]] const char* csvHeader();

} // namespace rwp::sim
