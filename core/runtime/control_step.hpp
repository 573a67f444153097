#pragma once
/// The firmware's per-tick control step (issue 18): everything FirmwareApp::tick does between
/// reading the encoders and handing a command to the supervisor, in the firmware's float
/// arithmetic, and the one place where it is written. The board (firmware/app), the in-process
/// demo and the batch simulator (core/sim) all run it; what a simulation adds (the plant, the
/// sensor models, noise, truth, metrics) stays outside.
///
/// One tick, in the order the firmware runs it:
///   1. advanceReference(interval)   the reference clock runs on the nominal tick interval;
///   2. sense(counts, interval, cfg, rec) encoder counts -> state estimate: the backward-Euler
///                                   difference of the raw counts (Section V, modulo 2^32, one
///                                   division per period change), replaced by the steady-state
///                                   Kalman filter when `estimator` = kalman;
///      (the firmware applies a pending parameter request here: it may change cfg)
///   3. control(cfg, cbfOn, rec)     the reference value, the CBF schedule decided by
///                                   cbfScheduled(), the safety-filtered control law (or the
///                                   saturated LQR alone in mode 0), dead-zone compensation;
///      (the supervisor gates the command; the motor gets the result)
///   4. applied(output)              what the motor got, for the Kalman filter's prediction.
///
/// No heap, no exceptions, no virtuals: safe in the control interrupt.

#include "core/control/kalman.hpp"
#include "core/control/safety_filter.hpp"
#include "core/control/saturation.hpp"
#include "core/protocol/reference_schedule.hpp"
#include "core/protocol/wire.hpp"
#include "core/runtime/encoder_counts.hpp"
#include "core/runtime/runtime_config.hpp"

#include <cstdint>

namespace rwp::runtime {

/// One tick of the control step: the state estimate, the measurements behind it and the
/// command. Filled in place (sense(), then control()) from a default-constructed record each
/// tick: no copies in the interrupt.
struct StepRecord {
    float alpha = 0.0f, alphaDot = 0.0f, theta = 0.0f, thetaDot = 0.0f; ///< estimate [rad, rad/s]
    float alphaRef = 0.0f; ///< [rad]
    float output = 0.0f;   ///< duty written to the motor (set by the board after the supervisor) [duty]
    /// The pendulum encoder's angle and its backward-Euler difference, whichever estimator is
    /// in force (TELEMETRY alpha_measured / alpha_dot_measured) [rad, rad/s].
    float alphaMeasured = 0.0f, alphaDotMeasured = 0.0f;
    control::FilterResult<float> result{};
};

/// What the supervisor judges: the measured angle and the wheel speed as a count difference,
/// never a model-based estimate that could lag or hide a fault (alpha NaN when the Kalman
/// estimate went non-finite).
struct Supervised {
    float alpha = 0.0f;    ///< [rad]
    float thetaDot = 0.0f; ///< [rad/s]
};

/// Dead-zone compensation: push a non-zero command out of the actuator's dead zone
/// (parameter deadzone_comp), within +-u_max. NaN stays NaN.
[[nodiscard]] inline float compensateDeadZone(float u, float comp, float uMax) {
    if (!(comp > 0.0f) || u == 0.0f) {
        return u;
    }
    const float v = u > 0.0f ? u + comp : u - comp;
    return v > uMax ? uMax : (v < -uMax ? -uMax : v);
}

class ControlStep {
public:
    static constexpr float kTwoPi = 6.28318530717958647692f;

    /// @param pendulumCountsPerRev, wheelCountsPerRev the encoders the board is built for
    ControlStep(float pendulumCountsPerRev, float wheelCountsPerRev)
        : m_pendulumRadPerCount(kTwoPi / pendulumCountsPerRev),
          m_wheelRadPerCount(kTwoPi / wheelCountsPerRev) {}

    // ---- the estimator -------------------------------------------------------------------
    /// Start the Kalman filter afresh with these gains (boot, a new gain set or estimator).
    void setKalmanGains(const control::KalmanGains<float>& g) { m_kf.setGains(g); }
    /// The same estimator at another period: the estimate carries over.
    void changeKalmanGainsKeepingState(const control::KalmanGains<float>& g) {
        m_kf.changeGainsKeepingState(g);
    }
    /// The estimate starts from the next sample (ARM).
    void resetKalman() { m_kf.reset(); }
    /// The plant jumped (a virtual plant's reset): no difference across the jump, and the
    /// filter starts again.
    void restartEstimation() {
        m_havePrevSample = false;
        m_haveAngles = false;
        m_kf.reset();
    }

    // ---- the reference -------------------------------------------------------------------
    /// A program takes effect at this tick: t = 0 now.
    void startReference(const protocol::ReferenceSchedule& program) {
        m_reference = program;
        m_referenceActive = program.kind() != protocol::ReferenceSchedule::Kind::Zero;
        m_refElapsedUs = 0;
    }
    /// Step 1: the reference clock runs on the nominal tick interval.
    void advanceReference(std::uint32_t intervalUs) {
        if (m_referenceActive) {
            m_refElapsedUs += intervalUs;
        }
    }
    /// A program is running (TELEMETRY flag reference_active).
    [[nodiscard]] bool referenceActive() const { return m_referenceActive; }

    /// The CBF schedule: in a CBF mode the barrier acts while disarmed (nothing reaches the
    /// motor) and from cbf_start_delay after ARM.
    [[nodiscard]] static bool cbfScheduled(const RuntimeConfig& cfg, bool armed,
                                           std::uint64_t sinceArmUs) {
        return cfg.mode != protocol::ControlMode::LqrOnly &&
               (!armed || sinceArmUs >= cfg.cbfStartDelayUs);
    }

    // ---- the step ------------------------------------------------------------------------
    /// Step 2: sensors -> reduced state [alpha, alpha_dot, theta_dot]. Differences are taken
    /// on the raw counts modulo 2^32, so the wheel angle never loses precision however long it
    /// turns; theta itself is only reported. With estimator = kalman: predict with the duty
    /// applied last tick, correct with both angles (it works on wheel-angle differences
    /// internally; theta in float is exact to one count up to 2^24 counts, about 70,000 wheel
    /// turns). Unreadable encoders give a non-finite state; the next valid sample restarts the
    /// differences.
    /// @return what the supervisor judges this tick
    [[gnu::always_inline]] inline Supervised sense(const EncoderCounts& enc, std::uint32_t intervalUs,
                                                   const RuntimeConfig& cfg, StepRecord& s) {
        if (enc.valid) {
            s.alpha = static_cast<float>(enc.pendulum) * m_pendulumRadPerCount;
            s.theta = static_cast<float>(enc.wheel) * m_wheelRadPerCount;
            if (m_havePrevSample && intervalUs > 0U) {
                if (intervalUs != m_invDtForUs) { // one division per period change, not per tick
                    m_invDtForUs = intervalUs;
                    const float invDt = 1.0e6f / static_cast<float>(intervalUs);
                    m_pendulumRatePerCount = m_pendulumRadPerCount * invDt;
                    m_wheelRatePerCount = m_wheelRadPerCount * invDt;
                }
                const auto dw = static_cast<std::int32_t>(static_cast<std::uint32_t>(enc.wheel) -
                                                          static_cast<std::uint32_t>(m_prevWheel));
                s.thetaDot = static_cast<float>(dw) * m_wheelRatePerCount;
                const auto dp = static_cast<std::int32_t>(static_cast<std::uint32_t>(enc.pendulum) -
                                                          static_cast<std::uint32_t>(m_prevPendulum));
                s.alphaDot = static_cast<float>(dp) * m_pendulumRatePerCount;
            }
            s.alphaMeasured = s.alpha;
            s.alphaDotMeasured = s.alphaDot;
            m_prevPendulum = enc.pendulum;
            m_prevWheel = enc.wheel;
            m_havePrevSample = true;
        } else {
            s.alpha = s.alphaDot = s.theta = s.thetaDot = __builtin_nanf("");
            s.alphaMeasured = s.alphaDotMeasured = s.alpha;
            m_havePrevSample = false;
        }
        return estimate(cfg, s);
    }

    /// Step 2 on angles instead of counts, for a simulation's sensor models that do not
    /// quantize (the paper's uniform noise, exact angles): the backward difference of the
    /// angles over the interval, then the same estimator. A board never calls it.
    Supervised senseAngles(float alpha, float theta, std::uint32_t intervalUs,
                           const RuntimeConfig& cfg, StepRecord& s) {
        s.alpha = alpha;
        s.theta = theta;
        const bool finite = protocol::isFiniteFloat(alpha) && protocol::isFiniteFloat(theta);
        if (finite && m_haveAngles && intervalUs > 0U) {
            const float invDt = 1.0e6f / static_cast<float>(intervalUs);
            s.alphaDot = (alpha - m_prevAlpha) * invDt;
            s.thetaDot = (theta - m_prevTheta) * invDt;
        }
        s.alphaMeasured = s.alpha;
        s.alphaDotMeasured = s.alphaDot;
        if (finite) {
            m_prevAlpha = alpha;
            m_prevTheta = theta;
        }
        m_haveAngles = finite;
        return estimate(cfg, s);
    }

    /// Step 3: the reference, the CBF schedule and the control law on the estimate.
    /// (Inlined into the caller: the board calls it once per tick, and a call with the record
    /// in memory costs the discrete mode's interrupt 80 instructions it does not have.)
    /// @return the filtered, saturated, dead-zone compensated duty, before the supervisor
    [[gnu::always_inline]] inline float control(RuntimeConfig& cfg, bool cbfOn, StepRecord& c) {
        if (m_referenceActive) {
            c.alphaRef = m_reference.value(m_refElapsedUs);
            if (m_reference.finished(m_refElapsedUs)) {
                m_referenceActive = false; // a finite program is over: the flag clears
            }
        }
        if (cbfOn != cfg.controller.config().cbfEnabled) {
            cfg.controller.setCbfEnabled(cbfOn);
        }
        control::Vec3<float> x;
        x << c.alpha, c.alphaDot, c.thetaDot;
        if (cfg.mode != protocol::ControlMode::LqrOnly) {
            c.result = cfg.controller.step(x, c.alphaRef);
        } else {
            // LQR only: the nominal law and the saturation of core/control, without evaluating
            // the (unused) barrier row, which costs as much as the LQR itself in soft float;
            // the barrier value alone (a few products) is reported so a student sees h(x) go
            // negative.
            const bool finite = protocol::isFiniteFloat(c.alpha) && protocol::isFiniteFloat(c.alphaDot) &&
                                protocol::isFiniteFloat(c.thetaDot) && protocol::isFiniteFloat(c.alphaRef);
            if (finite) {
                c.result.uNom = cfg.controller.nominal(x, c.alphaRef); // eq. (31)
                c.result.u = control::saturate(c.result.uNom, cfg.filter.uMax);
                c.result.saturated = c.result.u != c.result.uNom;
                const float h = cfg.controller.barrier(x);
                c.result.barrier = protocol::isFiniteFloat(h) ? h : 0.0f;
            } else {
                c.result.status = control::QpStatus::NonFinite;
                c.result.fallback = true;
            }
        }
        return compensateDeadZone(c.result.u, cfg.deadZoneComp, cfg.filter.uMax);
    }

    /// Step 4: the duty the motor got (0 unless armed) until the next tick.
    void applied(float output) { m_kf.setAppliedInput(output); }

private:
    /// The estimator in force on the measurement in s (backward Euler already there).
    [[gnu::always_inline]] inline Supervised estimate(const RuntimeConfig& cfg, StepRecord& s) {
        Supervised sup{s.alpha, s.thetaDot};
        if (cfg.estimator == control::Estimator::Kalman) {
            const control::Vec3<float> xk = m_kf.update(s.alpha, s.theta); // NaN in: NaN out
            s.alpha = xk(0);
            s.alphaDot = xk(1);
            s.thetaDot = xk(2);
            if (!protocol::isFiniteFloat(s.alpha) || !protocol::isFiniteFloat(s.thetaDot)) {
                sup.alpha = __builtin_nanf(""); // the supervisor reports non_finite_state
            }
        }
        return sup;
    }

    float m_pendulumRadPerCount;
    float m_wheelRadPerCount;
    control::KalmanEstimator<float> m_kf{};
    std::int32_t m_prevPendulum = 0;
    std::int32_t m_prevWheel = 0;
    bool m_havePrevSample = false;
    std::uint32_t m_invDtForUs = 0;      ///< interval the rate factors are for [us]
    float m_pendulumRatePerCount = 0.0f; ///< rad/count / interval [rad/s per count]
    float m_wheelRatePerCount = 0.0f;    ///< the same for the wheel
    protocol::ReferenceSchedule m_reference{};
    bool m_referenceActive = false;
    std::uint64_t m_refElapsedUs = 0; ///< nominal time since the program took effect [us]
    float m_prevAlpha = 0.0f; ///< senseAngles(): the previous finite angles [rad]
    float m_prevTheta = 0.0f;
    bool m_haveAngles = false;
};

} // namespace rwp::runtime
