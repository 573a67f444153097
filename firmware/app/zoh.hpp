#pragma once
/// Zero-order-hold discretization on the MCU: G = e^{A Ts}, H = int_0^Ts e^{A s} ds B, eq. (21),
/// from the augmented exponential exp([[A, B], [0, 0]] Ts) = [[G, H], [0, 1]].
///
/// core/design does this on the host (it may allocate and throws); the firmware needs G and H
/// whenever the discrete period Ts changes, so this is a small fixed-size version: scaling and
/// squaring with a 12-term Taylor series. Thread context only (a few thousand flops; on the
/// Teensy in soft double about 2-3 ms), never from the control interrupt.

#include <Eigen/Core>

#include <cmath>

namespace rwp::fw {

template <typename S> struct DiscreteModel3 {
    Eigen::Matrix<S, 3, 3> G;
    Eigen::Matrix<S, 3, 1> H;
};

/// ZOH discretization of x_dot = A x + B u with period ts [s] (> 0, finite). Non-finite input
/// gives non-finite output (the caller validates ts; FilterConfig validation catches the rest).
template <typename S>
[[nodiscard]] DiscreteModel3<S> zohDiscretize(const Eigen::Matrix<S, 3, 3>& A,
                                              const Eigen::Matrix<S, 3, 1>& B, S ts) {
    using M4 = Eigen::Matrix<S, 4, 4>;
    M4 m = M4::Zero();
    m.template topLeftCorner<3, 3>() = A * ts;
    m.template topRightCorner<3, 1>() = B * ts;

    // Scale so that the 1-norm is below 0.5, then square back.
    S norm = S(0);
    for (int j = 0; j < 4; ++j) {
        norm = std::fmax(norm, m.col(j).cwiseAbs().sum());
    }
    int squarings = 0;
    while (norm > S(0.5) && squarings < 30) {
        norm /= S(2);
        m /= S(2);
        ++squarings;
    }
    M4 term = M4::Identity();
    M4 e = M4::Identity();
    for (int k = 1; k <= 12; ++k) {
        term = (term * m) / static_cast<S>(k);
        e += term;
    }
    for (int i = 0; i < squarings; ++i) {
        e = (e * e).eval();
    }
    DiscreteModel3<S> d;
    d.G = e.template topLeftCorner<3, 3>();
    d.H = e.template topRightCorner<3, 1>();
    return d;
}

} // namespace rwp::fw
