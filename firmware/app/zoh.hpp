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

/// ZOH discretization of x_dot = A x + B u (N states, one input) with period ts [s] (> 0,
/// finite): returns exp([[A, B], [0, 0]] ts), whose top-left block is G and top-right column H.
/// Non-finite input gives non-finite output.
template <typename S, int N>
[[nodiscard]] Eigen::Matrix<S, N + 1, N + 1> zohExponential(const Eigen::Matrix<S, N, N>& A,
                                                           const Eigen::Matrix<S, N, 1>& B, S ts) {
    using M = Eigen::Matrix<S, N + 1, N + 1>;
    M m = M::Zero();
    m.template topLeftCorner<N, N>() = A * ts;
    m.template topRightCorner<N, 1>() = B * ts;

    // Scale so that the 1-norm is below 0.5, then square back.
    S norm = S(0);
    for (int j = 0; j < N + 1; ++j) {
        norm = std::fmax(norm, m.col(j).cwiseAbs().sum());
    }
    int squarings = 0;
    while (norm > S(0.5) && squarings < 30) {
        norm /= S(2);
        m /= S(2);
        ++squarings;
    }
    M term = M::Identity();
    M e = M::Identity();
    for (int k = 1; k <= 12; ++k) {
        term = (term * m) / static_cast<S>(k);
        e += term;
    }
    for (int i = 0; i < squarings; ++i) {
        e = (e * e).eval();
    }
    return e;
}

/// ZOH discretization of the reduced model of eq. (9) (3 states), eq. (21).
template <typename S>
[[nodiscard]] DiscreteModel3<S> zohDiscretize(const Eigen::Matrix<S, 3, 3>& A,
                                              const Eigen::Matrix<S, 3, 1>& B, S ts) {
    const Eigen::Matrix<S, 4, 4> e = zohExponential<S, 3>(A, B, ts);
    DiscreteModel3<S> d;
    d.G = e.template topLeftCorner<3, 3>();
    d.H = e.template topRightCorner<3, 1>();
    return d;
}

/// ZOH model of the Kalman filter's state [alpha, alpha_dot, theta, theta_dot]: eq. (9) with
/// the wheel angle added (d theta / dt = theta_dot), the layout of core/control/kalman.hpp.
template <typename S> struct DiscreteModel4 {
    Eigen::Matrix<S, 4, 4> Phi;
    Eigen::Matrix<S, 4, 1> Gamma;
};

template <typename S>
[[nodiscard]] DiscreteModel4<S> zohDiscretizeWithWheelAngle(const Eigen::Matrix<S, 3, 3>& A,
                                                            const Eigen::Matrix<S, 3, 1>& B,
                                                            S ts) {
    constexpr int kIdx[3] = {0, 1, 3}; // reduced state -> augmented state
    Eigen::Matrix<S, 4, 4> a4 = Eigen::Matrix<S, 4, 4>::Zero();
    Eigen::Matrix<S, 4, 1> b4 = Eigen::Matrix<S, 4, 1>::Zero();
    for (int i = 0; i < 3; ++i) {
        b4(kIdx[i]) = B(i);
        for (int j = 0; j < 3; ++j) {
            a4(kIdx[i], kIdx[j]) = A(i, j);
        }
    }
    a4(2, 3) = S(1);
    const Eigen::Matrix<S, 5, 5> e = zohExponential<S, 4>(a4, b4, ts);
    DiscreteModel4<S> d;
    d.Phi = e.template topLeftCorner<4, 4>();
    d.Gamma = e.template topRightCorner<4, 1>();
    return d;
}

} // namespace rwp::fw
