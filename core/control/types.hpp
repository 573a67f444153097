#pragma once
/// Common types of the real-time control layer (core/control).
///
/// Everything in core/control is header-only, templated on the scalar S (float on the Teensy 3.2,
/// double on the host), uses fixed-size Eigen only, never allocates, never throws, does no I/O and
/// reads no clock. Every step function is safe to call from interrupt context and accepts NaN/Inf
/// inputs (they are reported, never propagated to the output).

#include <Eigen/Core>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <type_traits>

namespace rwp::control {

/// Reduced state of eq. (9): [alpha, alpha_dot, theta_dot] ([rad, rad/s, rad/s]).
template <typename S> using Vec3 = Eigen::Matrix<S, 3, 1>;
template <typename S> using Mat3 = Eigen::Matrix<S, 3, 3>;

/// Which safety filter runs on top of the nominal LQR.
enum class Mode : std::uint8_t {
    LqrOnly = 0,          ///< nominal LQR (saturated), no barrier constraint
    LqrContinuousCbf = 1, ///< continuous CBF of eq. (32) with the QP of eq. (19)
    LqrDiscreteCbf = 2,   ///< discrete CBF of eq. (37) with the QP of eqs. (27)/(38)/(39)
};

/// Which nominal controller computes u_nom.
enum class Nominal : std::uint8_t {
    Continuous = 0, ///< u = -K x + k_1 alpha_ref, eq. (31)
    Discrete = 1,   ///< u_k = -K_d x_k + k_d1 alpha_ref, eq. (36)
};

/// Which barrier the safety filter enforces (docs/model.md, "A barrier with uniform relative
/// degree").
enum class CbfForm : std::uint8_t {
    Paper = 0, ///< eq. (32) (continuous) and eq. (37) (discrete), as printed
    Ecbf = 1,  ///< exponential CBF on alpha_max -+ alpha: both sides, dead zone and model error
};

/// Outcome of a QP solve. An inactive constraint set is still Solved (with active = false).
enum class QpStatus : std::uint8_t {
    Solved = 0,         ///< converged; every constraint holds to the tolerance
    IterationLimit = 1, ///< maxIterations sweeps without convergence
    Infeasible = 2,     ///< the constraints are inconsistent (no u satisfies all of them)
    NonFinite = 3,      ///< NaN or Inf in the problem data
};

/// Short lower-case name, for logs and CSV headers (static storage, never null).
[[nodiscard]] constexpr const char* toString(Mode m) {
    switch (m) {
    case Mode::LqrOnly:
        return "lqr";
    case Mode::LqrContinuousCbf:
        return "lqr+ccbf";
    case Mode::LqrDiscreteCbf:
        return "lqr+dcbf";
    }
    return "?";
}

/// Short lower-case name, as the scenario key cbf.form spells it (static storage, never null).
[[nodiscard]] constexpr const char* toString(CbfForm f) {
    switch (f) {
    case CbfForm::Paper:
        return "paper";
    case CbfForm::Ecbf:
        return "ecbf";
    }
    return "?";
}

/// Short lower-case name (static storage, never null).
[[nodiscard]] constexpr const char* toString(QpStatus s) {
    switch (s) {
    case QpStatus::Solved:
        return "solved";
    case QpStatus::IterationLimit:
        return "iteration_limit";
    case QpStatus::Infeasible:
        return "infeasible";
    case QpStatus::NonFinite:
        return "non_finite";
    }
    return "?";
}

/// True when v is neither NaN nor +-Inf.
/// Tests the exponent bits directly: on a soft-float MCU std::isfinite costs two library calls,
/// this costs a few integer instructions (and is exact for every IEEE-754 value).
template <typename S> [[nodiscard]] inline bool isFinite(S v) {
    if constexpr (std::is_same_v<S, float> && sizeof(float) == 4) {
        std::uint32_t bits = 0;
        std::memcpy(&bits, &v, sizeof bits);
        return (bits & 0x7F800000u) != 0x7F800000u;
    } else if constexpr (std::is_same_v<S, double> && sizeof(double) == 8) {
        std::uint64_t bits = 0;
        std::memcpy(&bits, &v, sizeof bits);
        return (bits & 0x7FF0000000000000ull) != 0x7FF0000000000000ull;
    } else {
        return std::isfinite(v);
    }
}

/// True when the sign bit of v is clear (v >= +0, or a NaN without sign): a sign test without a
/// soft-float compare on the Cortex-M4 of the Teensy (an integer test of the bit pattern).
template <typename S> [[nodiscard]] inline bool signClear(S v) {
    if constexpr (std::is_same_v<S, float> && sizeof(float) == 4) {
        std::uint32_t bits = 0;
        std::memcpy(&bits, &v, sizeof bits);
        return (bits & 0x80000000u) == 0u;
    } else {
        return !std::signbit(v);
    }
}

/// True when every entry of m is finite.
template <typename Derived> [[nodiscard]] inline bool allFinite(const Eigen::MatrixBase<Derived>& m) {
    for (Eigen::Index i = 0; i < m.size(); ++i) {
        if (!isFinite(m.coeff(i))) {
            return false;
        }
    }
    return true;
}

} // namespace rwp::control
