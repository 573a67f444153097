#pragma once
/// How far the pendulum's acceleration can be from the controller's model when every plant
/// parameter may be off by a relative error e (the Monte Carlo of rwpsim draws each of m_p, m_r,
/// J_p, J_r, l_p, l_cp, K_m, K_e, R_m from U(1 - e, 1 + e); g and V_supply are exact).
///
/// The pendulum row of eqs. (4)-(7), linearized at the upright:
///     alpha_ddot = a alpha + beta (u_a - rho theta_dot),
///     a = m g l / M,  beta = -K_m V / (R_m M),  rho = K_e / V
/// (u_a the duty that reaches the motor). ModelErrorRange gives the ratios true / nominal of a and
/// beta over the corners of the parameter box (each of a and beta is a ratio of sums of products
/// of the parameters; its extremes over a box sit at corners, and the 2^9 corners are checked),
/// and the relative error of rho (K_e only, so exactly e).
///
/// MCU-safe: header-only, no heap, no exceptions, bounded work (512 corners, ~20 flops each, in
/// double: a few milliseconds in soft float, so call it in thread context).

#include "core/model/plant.hpp"

namespace rwp::control {

struct ModelErrorRange {
    double aLo = 1.0;    ///< min over the box of a_true / a_model
    double aHi = 1.0;    ///< max of a_true / a_model
    double betaLo = 1.0; ///< min of beta_true / beta_model (weakest input gain)
    double betaHi = 1.0; ///< max of beta_true / beta_model (strongest input gain)
    double rhoErr = 0.0; ///< max |rho_true / rho_model - 1|
};

/// Ranges for relative error e in [0, 1) around the nominal parameters p (e <= 0: exact model).
[[nodiscard]] inline ModelErrorRange modelErrorRange(const model::PlantParams& p, double e) {
    ModelErrorRange r;
    if (!(e > 0.0) || !(e < 1.0)) {
        return r;
    }
    auto aOf = [](const model::PlantParams& q) { return q.gravityMoment() / q.pendulumInertia(); };
    auto bOf = [](const model::PlantParams& q) {
        return q.K_m * q.V_supply / (q.R_m * q.pendulumInertia());
    };
    const double a0 = aOf(p);
    const double b0 = bOf(p);
    bool first = true;
    for (unsigned mask = 0; mask < 512U; ++mask) {
        model::PlantParams q = p;
        double* vals[9] = {&q.m_p, &q.m_r, &q.J_p, &q.J_r, &q.l_p, &q.l_cp, &q.K_m, &q.K_e, &q.R_m};
        for (unsigned i = 0; i < 9U; ++i) {
            *vals[i] *= ((mask >> i) & 1U) != 0U ? 1.0 + e : 1.0 - e;
        }
        const double ra = aOf(q) / a0;
        const double rb = bOf(q) / b0;
        if (first) {
            r.aLo = r.aHi = ra;
            r.betaLo = r.betaHi = rb;
            first = false;
        } else {
            r.aLo = ra < r.aLo ? ra : r.aLo;
            r.aHi = ra > r.aHi ? ra : r.aHi;
            r.betaLo = rb < r.betaLo ? rb : r.betaLo;
            r.betaHi = rb > r.betaHi ? rb : r.betaHi;
        }
    }
    r.rhoErr = e;
    return r;
}

} // namespace rwp::control
