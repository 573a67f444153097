#pragma once
/// Reaction wheel pendulum plant: parameters of Section V, nonlinear dynamics of eqs. (1)-(7),
/// and the analytic linearization of eq. (9) at the upright equilibrium.
///
/// Conventions (see docs/model.md):
///  - alpha is the pendulum angle from upright [rad]; upright (alpha = 0) is unstable.
///  - theta is the wheel angle *relative to the pendulum* [rad]; the kinetic energy (2) contains
///    J_r (theta_dot + alpha_dot)^2, so the motor torque acts on theta only.
///  - u is the normalized PWM duty in [-1, 1]; the armature voltage is V_m = V_supply * u.
///
/// Header-only and allocation-free: the firmware's virtual plant compiles it too.

#include "core/model/paper.hpp"
#include <Eigen/Core>

#include <cmath>

namespace rwp::model {

/// Physical parameters, SI units, defaults from Section V of the paper.
struct PlantParams {
    double m_p = 0.117;       ///< pendulum mass [kg]
    double m_r = 0.119;       ///< reaction wheel mass [kg]
    double J_p = 6.2533e-4;   ///< pendulum moment of inertia [kg m^2]
    double J_r = 9.4559e-4;   ///< wheel moment of inertia [kg m^2]
    double l_p = 0.14298;     ///< pivot to wheel axis [m]
    double l_cp = 0.0987;     ///< pivot to pendulum centre of mass [m]
    double g = 9.81;          ///< gravitational acceleration [m/s^2]
    double K_m = 0.0601;      ///< motor torque constant [N m/A] (printed "Nm/V")
    double K_e = 0.1836;      ///< back-EMF constant [V s/rad]
    double R_m = 2.44;        ///< armature resistance [ohm]
    double V_supply = paper::kSupplyVoltage;   ///< supply voltage; V_m = V_supply * u [V]

    /// Pendulum-side inertia about the pivot, without the wheel's own J_r [kg m^2].
    [[nodiscard]] double pendulumInertia() const { return m_p * l_cp * l_cp + m_r * l_p * l_p + J_p; }
    /// Gravity moment coefficient (m_p l_cp + m_r l_p) g [N m].
    [[nodiscard]] double gravityMoment() const { return (m_p * l_cp + m_r * l_p) * g; }
};

/// Full nonlinear state [alpha, alpha_dot, theta, theta_dot] ([rad, rad/s, rad, rad/s]).
using FullState = Eigen::Vector4d;
/// Reduced state of eq. (9): [alpha, alpha_dot, theta_dot].
using ReducedState = Eigen::Vector3d;
using Matrix3 = Eigen::Matrix3d;
using Vector3 = Eigen::Vector3d;

/// Motor torque, eqs. (6)-(7) with the inductance neglected [N m].
/// @param u normalized duty [-1..1] (not clipped here)
/// @param thetaDot wheel speed relative to the pendulum [rad/s]
[[nodiscard]] inline double motorTorque(const PlantParams& p, double u, double thetaDot) {
    return p.K_m * (p.V_supply * u - p.K_e * thetaDot) / p.R_m;
}

/// Nonlinear dynamics x_dot = f(x) + g(x) u, eqs. (4)-(7) with the sign of the gravity term as
/// reproduced by the printed A (see docs/model.md).
/// @param x full state [rad, rad/s, rad, rad/s]
/// @param u normalized duty applied to the driver [-1..1]
[[nodiscard]] inline FullState dynamics(const PlantParams& p, const FullState& x, double u) {
    const double tau = motorTorque(p, u, x(3));
    // Subtracting (5) from (4): (m_p l_cp^2 + m_r l_p^2 + J_p) alpha_ddot = M g l sin(alpha) - tau
    const double alphaDdot = (p.gravityMoment() * std::sin(x(0)) - tau) / p.pendulumInertia();
    // (5): J_r (alpha_ddot + theta_ddot) = tau
    const double thetaDdot = tau / p.J_r - alphaDdot;
    FullState dx;
    dx << x(1), alphaDdot, x(3), thetaDdot;
    return dx;
}

/// Continuous linear model of eq. (9) on x = [alpha, alpha_dot, theta_dot], input u in duty.
struct LinearModel {
    Matrix3 A;
    Vector3 B;
};

/// Analytic linearization of dynamics() at the upright equilibrium x* = 0, eq. (9) / (28).
[[nodiscard]] inline LinearModel linearize(const PlantParams& p) {
    const double M = p.pendulumInertia();
    const double a = p.gravityMoment() / M;      // d alpha_ddot / d alpha
    const double kb = p.K_m * p.K_e / p.R_m;     // back-EMF damping [N m s/rad]
    const double ku = p.K_m * p.V_supply / p.R_m; // torque per unit duty [N m]
    LinearModel lm;
    lm.A << 0.0, 1.0, 0.0,                      //
        a, 0.0, kb / M,                         //
        -a, 0.0, -kb / p.J_r - kb / M;
    lm.B << 0.0, -ku / M, ku / p.J_r + ku / M;
    return lm;
}

/// Project the full state onto the reduced state of eq. (9).
[[nodiscard]] inline ReducedState reduce(const FullState& x) { return {x(0), x(1), x(3)}; }

} // namespace rwp::model

namespace rwp::model {

/// Name of the first physically meaningless parameter (non-finite, or not > 0 where it must be;
/// K_e may be 0), or nullptr when all are valid. Allocation-free so the firmware can use it.
[[nodiscard]] inline const char* firstInvalidParam(const PlantParams& p) {
    struct Entry {
        const char* name;
        double value;
        bool mayBeZero;
    };
    const Entry entries[] = {{"m_p", p.m_p, false}, {"m_r", p.m_r, false},
                             {"J_p", p.J_p, false}, {"J_r", p.J_r, false},
                             {"l_p", p.l_p, false}, {"l_cp", p.l_cp, false},
                             {"g", p.g, false},     {"K_m", p.K_m, false},
                             {"K_e", p.K_e, true},  {"R_m", p.R_m, false},
                             {"V_supply", p.V_supply, false}};
    for (const Entry& e : entries) {
        const bool ok = std::isfinite(e.value) && (e.mayBeZero ? e.value >= 0.0 : e.value > 0.0);
        if (!ok) {
            return e.name;
        }
    }
    return nullptr;
}

/// Pointer to the named parameter (for command-line and scenario overrides), nullptr if unknown.
[[nodiscard]] inline double* paramByName(PlantParams& p, const char* name) {
    struct Entry {
        const char* name;
        double* value;
    };
    const Entry entries[] = {{"m_p", &p.m_p}, {"m_r", &p.m_r}, {"J_p", &p.J_p},
                             {"J_r", &p.J_r}, {"l_p", &p.l_p}, {"l_cp", &p.l_cp},
                             {"g", &p.g},     {"K_m", &p.K_m}, {"K_e", &p.K_e},
                             {"R_m", &p.R_m}, {"V_supply", &p.V_supply}};
    for (const Entry& e : entries) {
        const char* a = e.name;
        const char* b = name;
        while (*a != '\0' && *a == *b) {
            ++a;
            ++b;
        }
        if (*a == '\0' && *b == '\0') {
            return e.value;
        }
    }
    return nullptr;
}

/// Names accepted by paramByName(), in declaration order.
inline constexpr const char* kPlantParamNames[] = {"m_p", "m_r", "J_p", "J_r", "l_p", "l_cp",
                                                   "g",   "K_m", "K_e", "R_m", "V_supply"};

} // namespace rwp::model
