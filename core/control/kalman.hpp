#pragma once
/// Steady-state Kalman filter for the reaction wheel pendulum (beyond the paper; docs/model.md,
/// "Beyond the paper"). State z = [alpha, alpha_dot, theta, theta_dot] ([rad, rad/s, rad, rad/s]):
/// the linear model of eq. (9) plus theta_dot = d theta / dt, discretized by ZOH at the controller
/// period Ts. Both encoder angles are measured, y = [alpha, theta].
///
/// Per controller tick k (the firmware's and the simulator's order):
///     x_hat = kf.update(alpha_k, theta_k);   // predict with u_{k-1}, correct with y_k
///     u_k   = controller.step(x_hat, ...).u;
///     kf.setAppliedInput(u_k);               // what the actuator gets over [k Ts, (k+1) Ts)
/// with
///     predict:  z-_k  = Phi z_{k-1} + Gamma dz(sat(u_{k-1}))   (saturation, dead zone)
///     correct:  z_k   = z-_k + L (y_k - C z-_k)
/// Phi, Gamma and the gain L (4x2) come from rwp::design::designKalman() for the period in force
/// (or the precomputed defaults of kalman_defaults.hpp). The filter is header-only, fixed-size,
/// allocation- and exception-free, and safe in interrupt context.
///
/// The wheel angle state is kept relative to the last finite wheel reading (theta enters no other
/// state's dynamics, so the shift is exact): the innovation is a difference of two readings, and
/// the filter adds no precision loss of its own however far the wheel has turned.
///
/// Contract with non-finite input (the same as the backward-Euler path of core/runtime/control_step.hpp): a sample with a NaN/Inf
/// angle is passed through (the returned alpha, resp. the velocities, are the non-finite value,
/// so the safety filter reports NonFinite and falls back to u = 0) and is not used; the filter
/// then only predicts. After kMaxPredictOnly consecutive bad samples (or if its state ever becomes
/// non-finite) it forgets the state: the next finite sample re-initializes it like after reset().
/// A non-finite applied input counts as u = 0 (what saturate() gives the driver).
/// The first sample after reset() initializes z = [alpha, 0, theta, 0] and reports zero
/// velocities.

#include "core/control/saturation.hpp"
#include "core/control/types.hpp"

namespace rwp::control {

template <typename S> using Vec4 = Eigen::Matrix<S, 4, 1>;
template <typename S> using Mat4 = Eigen::Matrix<S, 4, 4>;
template <typename S> using Mat42 = Eigen::Matrix<S, 4, 2>;

/// Everything the filter needs, for one controller period (designed on the host).
template <typename S> struct KalmanGains {
    Mat4<S> Phi = Mat4<S>::Identity();  ///< ZOH state transition at the period
    Vec4<S> Gamma = Vec4<S>::Zero();    ///< ZOH input matrix at the period [state/duty]
    Mat42<S> L = Mat42<S>::Zero();      ///< steady-state Kalman gain (measurement update)
    S period = static_cast<S>(0.001);   ///< Ts the gains were designed for [s]
    S uMax = S(1);                      ///< the input is saturated to |u| <= uMax before use
    /// Actuator dead zone the prediction applies after the saturation [duty] (0.13 identified in
    /// Section V; 0 = the linear model alone): the input the motor actually gets.
    S deadZone = S(0);

    /// Name of the first invalid field, or nullptr.
    [[nodiscard]] const char* firstInvalidField() const {
        if (!allFinite(Phi)) return "Phi";
        // theta feeds back into no state (eq. 9): update() relies on Phi's column 2 being e_2
        if (Phi(0, 2) != S(0) || Phi(1, 2) != S(0) || Phi(3, 2) != S(0) ||
            !(std::fabs(Phi(2, 2) - S(1)) <= static_cast<S>(1e-6))) return "Phi";
        if (!allFinite(Gamma)) return "Gamma";
        if (!allFinite(L)) return "L";
        if (!(period > S(0)) || !isFinite(period)) return "period";
        if (!(uMax > S(0)) || !isFinite(uMax)) return "u_max";
        if (!(deadZone >= S(0)) || !(deadZone < uMax)) return "dead_zone";
        return nullptr;
    }

    template <typename T> [[nodiscard]] KalmanGains<T> cast() const {
        KalmanGains<T> o;
        o.Phi = Phi.template cast<T>();
        o.Gamma = Gamma.template cast<T>();
        o.L = L.template cast<T>();
        o.period = static_cast<T>(period);
        o.uMax = static_cast<T>(uMax);
        o.deadZone = static_cast<T>(deadZone);
        return o;
    }
};

/// Which velocity estimator feeds the controller (for the firmware's parameter and the GUI).
enum class Estimator : std::uint8_t {
    BackwardEuler = 0, ///< Section V, differences of the encoder angles
    Kalman = 1,        ///< this steady-state Kalman filter
};

[[nodiscard]] constexpr const char* toString(Estimator e) {
    return e == Estimator::Kalman ? "kalman" : "backward_euler";
}

template <typename S> class KalmanEstimator {
public:
    /// Consecutive non-finite samples bridged by prediction alone before the state is dropped.
    static constexpr int kMaxPredictOnly = 100;

    KalmanEstimator() = default;
    explicit KalmanEstimator(const KalmanGains<S>& g) : m_g(g) {}

    /// New gains (e.g. after a period change); also resets the state (call at a tick boundary).
    void setGains(const KalmanGains<S>& g) {
        m_g = g;
        reset();
    }
    /// New gains for the same plant, keeping the estimate (e.g. an armed switch between the 1 ms
    /// and the 20 ms period: the state [alpha, alpha_dot, theta, theta_dot] is physical and does
    /// not depend on the period; only Phi, Gamma and L do). Call at a tick boundary.
    void changeGainsKeepingState(const KalmanGains<S>& g) { m_g = g; }
    [[nodiscard]] const KalmanGains<S>& gains() const { return m_g; }
    [[nodiscard]] S period() const { return m_g.period; }

    /// Forget the state (on arm): the next finite sample re-initializes it, velocities zero.
    void reset() {
        m_initialized = false;
        m_bad = 0;
        m_u = S(0);
        m_z.setZero();
        m_thetaLast = S(0);
    }

    /// The command sent to the actuator until the next update() [duty]. The prediction uses what
    /// the motor gets: saturated to uMax, then the dead zone (NaN counts as 0).
    void setAppliedInput(S u) { m_u = control::deadZone(saturate(u, m_g.uMax), m_g.deadZone); }

    /// One sample: predict with the last applied input, correct with the two angles.
    /// @param alpha measured pendulum angle [rad]
    /// @param theta measured wheel angle relative to the pendulum [rad]
    /// @return the reduced state of eq. (9) [alpha, alpha_dot, theta_dot]
    /// Context: real-time (interrupt) safe; inputs may be NaN.
    [[nodiscard]] Vec3<S> update(S alpha, S theta) {
        Vec3<S> x;
        if (!isFinite(alpha) || !isFinite(theta)) {
            if (m_initialized) {
                m_z = predicted();
                if (++m_bad >= kMaxPredictOnly || !allFinite(m_z)) {
                    m_initialized = false;
                }
            }
            x << alpha, isFinite(alpha) ? S(0) : alpha, isFinite(theta) ? S(0) : theta;
            return x;
        }
        if (!m_initialized) {
            m_z << alpha, S(0), S(0), S(0);
        } else {
            // Written out for the structure (every flop counts in soft float): Phi's column 2 is
            // e_2 (theta feeds back into nothing), so the prediction of the three dynamic states
            // skips it, and z(2) only carries itself forward.
            const Mat4<S>& P = m_g.Phi;
            const Vec4<S>& G = m_g.Gamma;
            const Mat42<S>& L = m_g.L;
            const S z0 = m_z(0);
            const S z1 = m_z(1);
            const S z3 = m_z(3);
            const S u = m_u;
            const S p0 = P(0, 0) * z0 + P(0, 1) * z1 + P(0, 3) * z3 + G(0) * u;
            const S p1 = P(1, 0) * z0 + P(1, 1) * z1 + P(1, 3) * z3 + G(1) * u;
            const S p3 = P(3, 0) * z0 + P(3, 1) * z1 + P(3, 3) * z3 + G(3) * u;
            const S p2 = m_z(2) + P(2, 0) * z0 + P(2, 1) * z1 + P(2, 3) * z3 + G(2) * u;
            // innovation; the wheel angle relative to the last finite reading
            const S dTheta = theta - m_thetaLast;
            const S innA = alpha - p0;
            const S innT = dTheta - p2;
            m_z(0) = p0 + L(0, 0) * innA + L(0, 1) * innT;
            m_z(1) = p1 + L(1, 0) * innA + L(1, 1) * innT;
            // re-referenced to this reading: p2 + L20 innA + L21 innT - dTheta
            m_z(2) = L(2, 0) * innA + (L(2, 1) - S(1)) * innT;
            m_z(3) = p3 + L(3, 0) * innA + L(3, 1) * innT;
            if (!isFinite(m_z(0)) || !isFinite(m_z(1)) || !isFinite(m_z(2)) || !isFinite(m_z(3))) {
                m_z << alpha, S(0), S(0), S(0);
            }
        }
        m_thetaLast = theta;
        m_initialized = true;
        m_bad = 0;
        x << m_z(0), m_z(1), m_z(3);
        return x;
    }

    /// Full estimate [alpha, alpha_dot, theta, theta_dot] after the last update().
    [[nodiscard]] Vec4<S> state() const {
        Vec4<S> z = m_z;
        z(2) += m_thetaLast;
        return z;
    }
    [[nodiscard]] bool initialized() const { return m_initialized; }

private:
    [[nodiscard]] Vec4<S> predicted() const { return m_g.Phi * m_z + m_g.Gamma * m_u; }

    KalmanGains<S> m_g{};
    Vec4<S> m_z = Vec4<S>::Zero(); ///< [alpha, alpha_dot, theta - m_thetaLast, theta_dot]
    S m_thetaLast = S(0);
    S m_u = S(0);
    int m_bad = 0;
    bool m_initialized = false;
};

} // namespace rwp::control
