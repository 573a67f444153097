#pragma once
/// Zero-order-hold discretization on the MCU: G = e^{A Ts}, H = int_0^Ts e^{A s} ds B, eq. (21),
/// from the augmented exponential exp([[A, B], [0, 0]] Ts) = [[G, H], [0, 1]].
///
/// core/design does this on the host (it may allocate and throws); the firmware needs G and H
/// whenever the discrete period Ts changes, so this is a small fixed-size version: scaling and
/// squaring with a 12-term Taylor series, in double. Thread context only (a few thousand flops;
/// on the Teensy in soft double about 2-3 ms), never from the control interrupt.

#include <Eigen/Core>

#include <cmath>
#include <cstddef>

namespace rwp::runtime {

template <typename S> struct DiscreteModel3 {
    Eigen::Matrix<S, 3, 3> G;
    Eigen::Matrix<S, 3, 1> H;
};

namespace detail {
/// out = a * b for n x n row-major matrices (n <= 5). Plain loops, not unrolled templates: this
/// runs rarely (thread context) and must stay small in flash (one copy for every size).
inline void zohMatMul(const double* a, const double* b, double* out, int n) {
    for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) {
            double acc = 0.0;
            for (int k = 0; k < n; ++k) {
                acc += a[i * n + k] * b[k * n + j];
            }
            out[i * n + j] = acc;
        }
    }
}

/// e = exp(m) for an n x n row-major matrix (n <= 5), in place of m: scaling and squaring
/// with a 12-term Taylor series.
[[gnu::noinline]] inline void zohExpInPlace(double* m, int n) {
    constexpr int kMax = 25;
    const int nn = n * n;
    double norm = 0.0; // 1-norm
    for (int j = 0; j < n; ++j) {
        double c = 0.0;
        for (int i = 0; i < n; ++i) {
            c += std::fabs(m[i * n + j]);
        }
        norm = std::fmax(norm, c);
    }
    int squarings = 0;
    double scale = 1.0;
    while (norm > 0.5 && squarings < 30) {
        norm /= 2.0;
        scale /= 2.0;
        ++squarings;
    }
    double x[kMax];
    double term[kMax];
    double e[kMax];
    double tmp[kMax];
    for (int i = 0; i < nn; ++i) {
        x[i] = m[i] * scale;
        term[i] = (i % (n + 1)) == 0 ? 1.0 : 0.0;
        e[i] = term[i];
    }
    for (int k = 1; k <= 12; ++k) {
        zohMatMul(term, x, tmp, n);
        for (int i = 0; i < nn; ++i) {
            term[i] = tmp[i] / static_cast<double>(k);
            e[i] += term[i];
        }
    }
    for (int s = 0; s < squarings; ++s) {
        zohMatMul(e, e, tmp, n);
        for (int i = 0; i < nn; ++i) {
            e[i] = tmp[i];
        }
    }
    for (int i = 0; i < nn; ++i) {
        m[i] = e[i];
    }
}
} // namespace detail

/// ZOH discretization of x_dot = A x + B u (N states, one input) with period ts [s] (> 0,
/// finite): returns exp([[A, B], [0, 0]] ts), whose top-left block is G and top-right column H.
/// Non-finite input gives non-finite output. Computed in double whatever S is.
template <typename S, int N>
[[nodiscard]] Eigen::Matrix<S, N + 1, N + 1> zohExponential(const Eigen::Matrix<S, N, N>& A,
                                                           const Eigen::Matrix<S, N, 1>& B, S ts) {
    static_assert(N + 1 <= 5, "small systems only");
    constexpr int n = N + 1;
    double m[static_cast<std::size_t>(n * n)] = {};
    for (int i = 0; i < N; ++i) {
        for (int j = 0; j < N; ++j) {
            m[i * n + j] = static_cast<double>(A(i, j)) * static_cast<double>(ts);
        }
        m[i * n + N] = static_cast<double>(B(i)) * static_cast<double>(ts);
    }
    detail::zohExpInPlace(m, n);
    Eigen::Matrix<S, n, n> e;
    for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) {
            e(i, j) = static_cast<S>(m[i * n + j]);
        }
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

} // namespace rwp::runtime
