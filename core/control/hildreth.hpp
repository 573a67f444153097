#pragma once
/// Hildreth's quadratic programming procedure (C. Hildreth, 1957, ref. [39] of the paper) for the
/// safety-filter QP of eqs. (19) and (39):
///
///     u* = argmin_u  u'u - 2 u_nom' u    s.t.  A u <= b,
///
/// i.e. the point of the polyhedron {A u <= b} closest to u_nom in the Euclidean norm.
///
/// Method: the dual  min_{lambda >= 0} 1/2 lambda' P lambda + lambda' d  with P = A A' / 2 and
/// d = b - A u_nom is solved by projected Gauss-Seidel (one coordinate per constraint per sweep);
/// the primal is recovered as u = u_nom - A' lambda / 2. Rows are first scaled to unit norm, so
/// the tolerance and the reported violation are in units of u and P has a unit diagonal / 2.
///
/// Guarantees: no heap, no exceptions, bounded work (maxIterations sweeps of NC rows).
///  - Solved: the dual change of the last sweep was <= tol; every row then holds to ~tol.
///    If u_nom is already feasible it is returned unchanged with iterations = 0 (the scalar
///    solver then skips the row scaling and reports maxViolation = 0).
///  - Infeasible: a zero row with b < 0, or (scalar u) max lower bound > min upper bound.
///    For m > 1 inputs inconsistency is not detected exactly; it shows as IterationLimit.
///  - NonFinite: NaN/Inf in u_nom, A or b; u = 0.
///  - IterationLimit: u is the last iterate (callers should not apply it as is).

#include "core/control/types.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <type_traits>

namespace rwp::control {

namespace detail {
/// Class of a finite row coefficient: 0 for +-0, 1 for exactly 1, -1 for exactly -1, 2 for any
/// other positive and -2 for any other negative value. For float it reads the bit pattern (a
/// soft-float compare is a library call on the Cortex-M4 of the Teensy); same result.
template <typename S> [[nodiscard]] inline int rowKind(S v) {
    if constexpr (std::is_same_v<S, float> && sizeof(float) == 4) {
        std::uint32_t bits = 0;
        std::memcpy(&bits, &v, sizeof bits);
        if ((bits & 0x7FFFFFFFU) == 0U) return 0;
        if (bits == 0x3F800000U) return 1;
        if (bits == 0xBF800000U) return -1;
        return (bits & 0x80000000U) != 0U ? -2 : 2;
    } else {
        if (v == S(0)) return 0;
        if (v == S(1)) return 1;
        if (v == S(-1)) return -1;
        return v > S(0) ? 2 : -2;
    }
}
} // namespace detail

/// Result of a QP with an m-dimensional input.
template <typename S, int NU> struct QpResultN {
    Eigen::Matrix<S, NU, 1> u = Eigen::Matrix<S, NU, 1>::Zero(); ///< solution (see status)
    int iterations = 0;                  ///< Gauss-Seidel sweeps performed (0: u_nom feasible)
    QpStatus status = QpStatus::Solved;  ///< outcome
    std::uint32_t activeMask = 0;        ///< bit i set when constraint row i is active (lambda_i > 0)
    S maxViolation = S(0);               ///< max_i (a_i u - b_i) / |a_i| over nonzero rows [units of u]
    [[nodiscard]] bool active() const { return activeMask != 0U; }
};

/// Result of a QP with a scalar input (the paper's case, u = duty).
template <typename S> struct QpResult {
    S u = S(0);                          ///< solution [units of u_nom] (see status)
    int iterations = 0;                  ///< Gauss-Seidel sweeps performed (0: u_nom feasible)
    QpStatus status = QpStatus::Solved;  ///< outcome
    std::uint32_t activeMask = 0;        ///< bit i set when constraint row i is active
    S maxViolation = S(0);               ///< max_i (a_i u - b_i) / |a_i| over nonzero rows
    [[nodiscard]] bool active() const { return activeMask != 0U; }
};

/// Hildreth's procedure for  min u'u - 2 u_nom'u  s.t.  A u <= b  with NU inputs, NC <= 32 rows.
/// @param uNom nominal input (unconstrained optimum)
/// @param A constraint matrix (NC x NU)
/// @param b constraint bounds (NC)
/// @param maxIter maximum number of sweeps (>= 1; smaller values are treated as 1)
/// @param tol convergence tolerance on the dual change per sweep [units of u], > 0
/// Context: real-time safe (no heap, no exceptions, bounded time).
template <typename S, int NU, int NC>
[[nodiscard]] QpResultN<S, NU> solveHildrethN(const Eigen::Matrix<S, NU, 1>& uNom,
                                              const Eigen::Matrix<S, NC, NU>& A,
                                              const Eigen::Matrix<S, NC, 1>& b, int maxIter,
                                              S tol) {
    static_assert(NU >= 1 && NC >= 1 && NC <= 32, "fixed sizes: 1 <= NC <= 32");
    using VecU = Eigen::Matrix<S, NU, 1>;
    QpResultN<S, NU> r;
    if (!allFinite(uNom) || !allFinite(A) || !allFinite(b) || !isFinite(tol)) {
        r.u = VecU::Zero();
        r.status = QpStatus::NonFinite;
        return r;
    }
    if (maxIter < 1) {
        maxIter = 1;
    }

    // Row scaling to unit norm; zero rows are either trivially true (dropped) or inconsistent.
    Eigen::Matrix<S, NC, NU> An = A;
    Eigen::Matrix<S, NC, 1> bn = b;
    bool use[static_cast<std::size_t>(NC)];   // row takes part in the iteration
    bool valid[static_cast<std::size_t>(NC)]; // row is nonzero (counts for maxViolation)
    bool nominalFeasible = true;
    for (int i = 0; i < NC; ++i) {
        // |a_i| for a scalar input (no square root: the Cortex-M4 of the Teensy has no FPU).
        S n;
        if constexpr (NU == 1) {
            n = std::fabs(A(i, 0));
        } else {
            n = A.row(i).norm();
        }
        const bool unit = (n == S(1)); // the input-bound rows: no division needed
        const S bi = unit ? b(i) : ((n > S(0)) ? b(i) / n : S(0));
        if (!(n > S(0)) || !isFinite(bi)) {
            use[i] = false;
            valid[i] = false;
            if (b(i) < S(0)) {
                r.u = uNom;
                r.status = QpStatus::Infeasible;
                return r;
            }
            continue;
        }
        use[i] = true;
        valid[i] = true;
        if (!unit) {
            An.row(i) = A.row(i) / n;
        }
        bn(i) = bi;
        if (An.row(i).dot(uNom) - bn(i) > S(0)) {
            nominalFeasible = false;
        }
    }
    if (nominalFeasible) {
        r.u = uNom;
        r.maxViolation = S(0);
        for (int i = 0; i < NC; ++i) {
            if (valid[i]) {
                const S v = An.row(i).dot(uNom) - bn(i);
                r.maxViolation = (i == 0 || v > r.maxViolation) ? v : r.maxViolation;
            }
        }
        return r;
    }

    if constexpr (NU == 1) {
        // Scalar input: the feasible set is an interval [lo, hi]; detect inconsistency exactly.
        // Only the tightest upper and the tightest lower bound take part in the iteration:
        // parallel rows are redundant and make Gauss-Seidel on the dual crawl (the multiplier
        // moves from one parallel row to the other by 2 * gap per sweep).
        S lo = -std::numeric_limits<S>::infinity();
        S hi = std::numeric_limits<S>::infinity();
        int iLo = -1;
        int iHi = -1;
        for (int i = 0; i < NC; ++i) {
            if (!use[i]) {
                continue;
            }
            if (An(i, 0) > S(0)) {
                if (bn(i) < hi) { // u <= b_i
                    hi = bn(i);
                    iHi = i;
                }
            } else if (-bn(i) > lo) { // -u <= b_i  <=>  u >= -b_i
                lo = -bn(i);
                iLo = i;
            }
        }
        if (lo > hi) { // a gap, however small, would make the dual diverge
            r.u = uNom;
            r.status = QpStatus::Infeasible;
            return r;
        }
        for (int i = 0; i < NC; ++i) {
            use[i] = (i == iLo || i == iHi);
        }
    }

    // Projected Gauss-Seidel on the dual. v = A' lambda, primal u = u_nom - v / 2.
    S lambda[static_cast<std::size_t>(NC)];
    for (int i = 0; i < NC; ++i) {
        lambda[i] = S(0);
    }
    VecU v = VecU::Zero();
    bool converged = false;
    int it = 0;
    while (it < maxIter) {
        ++it;
        S maxDelta = S(0);
        for (int i = 0; i < NC; ++i) {
            if (!use[i]) {
                continue;
            }
            // residual of row i at the current primal; P_ii = 1/2 after scaling
            const S residual = An.row(i).dot(uNom - v / S(2)) - bn(i);
            S next = lambda[i] + S(2) * residual;
            next = next > S(0) ? next : S(0);
            const S delta = next - lambda[i];
            if (delta != S(0)) {
                v += An.row(i).transpose() * delta;
                lambda[i] = next;
            }
            const S ad = std::fabs(delta);
            maxDelta = ad > maxDelta ? ad : maxDelta;
        }
        if (maxDelta <= tol) {
            converged = true;
            break;
        }
    }
    r.u = uNom - v / S(2);
    r.iterations = it;
    r.status = converged ? QpStatus::Solved : QpStatus::IterationLimit;
    bool first = true;
    for (int i = 0; i < NC; ++i) {
        if (use[i] && lambda[i] > S(0)) {
            r.activeMask |= (std::uint32_t{1} << static_cast<unsigned>(i));
        }
        if (!valid[i]) {
            continue;
        }
        const S viol = An.row(i).dot(r.u) - bn(i);
        r.maxViolation = (first || viol > r.maxViolation) ? viol : r.maxViolation;
        first = false;
    }
    if (!allFinite(r.u)) { // overflow inside the iteration: never hand out a NaN
        r.u = Eigen::Matrix<S, NU, 1>::Zero();
        r.status = QpStatus::NonFinite;
    }
    return r;
}

/// Hildreth's procedure for a scalar input u (the paper's case): min u^2 - 2 u_nom u s.t. a u <= b.
///
/// Same method and results as solveHildrethN<S, 1, NC>, written with plain scalars because it runs
/// every tick on a Cortex-M4 without FPU: with one input every row is a bound on u, the rows are
/// normalized by |a_i| (a division only where |a_i| != 1), only the tightest upper and lower bound
/// take part in the Gauss-Seidel sweeps (parallel rows are redundant), and a nominal input that
/// already satisfies every row is returned after one multiply-compare per row.
/// @param uNom nominal input [duty]
/// @param a constraint coefficients (NC rows)
/// @param b constraint bounds (NC rows)
/// @param maxIter maximum number of sweeps (>= 1; smaller values are treated as 1)
/// @param tol convergence tolerance on the dual change per sweep [units of u], > 0
/// Context: real-time safe (no heap, no exceptions, bounded time).
template <typename S, int NC>
[[nodiscard]] QpResult<S> solveHildreth(S uNom, const Eigen::Matrix<S, NC, 1>& a,
                                        const Eigen::Matrix<S, NC, 1>& b, int maxIter, S tol) {
    static_assert(NC >= 1 && NC <= 32, "fixed sizes: 1 <= NC <= 32");
    QpResult<S> r;
    if (!isFinite(uNom) || !isFinite(tol) || !allFinite(a) || !allFinite(b)) {
        r.u = S(0);
        r.status = QpStatus::NonFinite;
        return r;
    }
    // Fast path, the common case at a control tick: u_nom satisfies every row (no division).
    bool feasible = true;
    for (int i = 0; i < NC; ++i) {
        feasible = feasible && (a(i) * uNom <= b(i));
    }
    if (feasible) {
        r.u = uNom;
        return r; // Solved, iterations 0, no active row, maxViolation reported as 0
    }
    if (maxIter < 1) {
        maxIter = 1;
    }

    // Each row as a bound: u <= b_i / a_i (a_i > 0) or u >= b_i / a_i (a_i < 0); a zero row is
    // trivially true (b_i >= 0) or inconsistent (b_i < 0).
    S lo = -std::numeric_limits<S>::infinity();
    S hi = std::numeric_limits<S>::infinity();
    int iLo = -1;
    int iHi = -1;
    for (int i = 0; i < NC; ++i) {
        const S ai = a(i);
        const int kind = detail::rowKind(ai);
        if (kind == 0) {
            if (b(i) < S(0)) {
                r.u = uNom;
                r.status = QpStatus::Infeasible;
                return r;
            }
            continue;
        }
        const S bound = (kind == 1) ? b(i) : (kind == -1) ? -b(i) : b(i) / ai;
        if (!isFinite(bound)) { // |a_i| so small that the bound overflows: no effect on u
            continue;
        }
        if (kind == 1 || kind == 2) {
            if (bound < hi) {
                hi = bound;
                iHi = i;
            }
        } else if (bound > lo) {
            lo = bound;
            iLo = i;
        }
    }
    if (lo > hi) { // a gap, however small, would make the dual diverge
        r.u = uNom;
        r.status = QpStatus::Infeasible;
        return r;
    }

    // Projected Gauss-Seidel on the dual of the two normalized rows  u <= hi  and  -u <= -lo,
    // u = u_nom - (lambda_hi - lambda_lo) / 2, P_ii = 1/2, from lambda = 0. For one input its
    // sweeps are known in closed form, so they are not iterated (no sweep loop on the MCU):
    //  - u_nom > hi: sweep 1 sets lambda_hi = 2 (u_nom - hi), hence u = hi, and leaves
    //    lambda_lo = max(0, 2 (lo - hi)) = 0; sweep 2 changes nothing (converged, 2 sweeps);
    //  - u_nom < lo: the mirror image (lambda_lo = 2 (lo - u_nom), u = lo);
    //  - lo <= u_nom <= hi (a row violated by rounding only): sweep 1 changes nothing.
    // A first-sweep change of at most tol already counts as converged after one sweep, and a
    // limit of one sweep on a larger change reports IterationLimit with u at the bound, exactly
    // as the iteration would.
    S u = uNom;
    S change = S(0); // |lambda change| of the first sweep
    int active = -1;
    if (iHi >= 0 && uNom > hi) {
        change = S(2) * (uNom - hi);
        u = hi;
        active = iHi;
    } else if (iLo >= 0 && uNom < lo) {
        change = S(2) * (lo - uNom);
        u = lo;
        active = iLo;
    }
    const int it = (change <= tol) ? 1 : 2;
    const bool converged = it <= maxIter;
    r.u = u;
    r.iterations = converged ? it : maxIter;
    r.status = converged ? QpStatus::Solved : QpStatus::IterationLimit;
    if (active >= 0 && change > S(0)) {
        r.activeMask |= (std::uint32_t{1} << static_cast<unsigned>(active));
    }
    // The tightest bounds carry the largest violation of all rows (in units of u).
    const S vHi = (iHi >= 0) ? u - hi : -std::numeric_limits<S>::infinity();
    const S vLo = (iLo >= 0) ? lo - u : -std::numeric_limits<S>::infinity();
    r.maxViolation = vHi > vLo ? vHi : vLo;
    return r;
}

} // namespace rwp::control
