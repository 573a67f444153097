#pragma once
/// Velocity estimator of Section V: pendulum and wheel velocities "obtained by Euler backward
/// approximations" of the encoder angles, at the controller period:
///     alpha_dot_k = (alpha_k - alpha_{k-1}) / Ts,   theta_dot_k = (theta_k - theta_{k-1}) / Ts.
/// The first sample after reset() reports zero velocities. A non-finite sample is passed through
/// (so the safety filter reports NonFinite) but does not become the previous sample: the next
/// finite sample differentiates over the whole gap.

#include "core/control/types.hpp"

namespace rwp::control {

template <typename S> class BackwardEulerEstimator {
public:
    /// @param period controller period Ts [s], > 0
    explicit BackwardEulerEstimator(S period = static_cast<S>(0.001)) : m_period(period) {}

    void setPeriod(S period) { m_period = period; }
    [[nodiscard]] S period() const { return m_period; }
    /// Forget the previous sample (next update reports zero velocities).
    void reset() {
        m_initialized = false;
        m_gap = 1;
    }

    /// Feed one sample taken every Ts and get the reduced state of eq. (9).
    /// @param alpha measured pendulum angle [rad]
    /// @param theta measured wheel angle relative to the pendulum [rad]
    /// @return [alpha, alpha_dot, theta_dot] ([rad, rad/s, rad/s])
    /// Context: real-time (interrupt) safe; inputs may be NaN.
    [[nodiscard]] Vec3<S> update(S alpha, S theta) {
        Vec3<S> x;
        if (!isFinite(alpha) || !isFinite(theta)) {
            // pass the non-finite value through; keep the previous finite sample
            x << alpha, isFinite(alpha) ? S(0) : alpha, isFinite(theta) ? S(0) : theta;
            m_gap = m_gap < kMaxGap ? m_gap + 1 : kMaxGap;
            return x;
        }
        if (!m_initialized || !(m_period > S(0))) {
            x << alpha, S(0), S(0);
        } else {
            const S dt = m_period * static_cast<S>(m_gap);
            x << alpha, (alpha - m_prevAlpha) / dt, (theta - m_prevTheta) / dt;
        }
        m_prevAlpha = alpha;
        m_prevTheta = theta;
        m_initialized = true;
        m_gap = 1;
        return x;
    }

private:
    static constexpr int kMaxGap = 1 << 20;
    S m_period;
    S m_prevAlpha = S(0);
    S m_prevTheta = S(0);
    int m_gap = 1;
    bool m_initialized = false;
};

} // namespace rwp::control
