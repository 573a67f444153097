#pragma once
/// The control law of the paper: nominal LQR (eq. 31 or eq. 36) followed by a CBF safety filter,
/// either continuous (eqs. 15-19, 32) or discrete (eqs. 26-27, 37-39), solved with Hildreth's
/// procedure with the input bounds |u| <= u_max as two extra constraint rows.
///
/// Real-time safe: no heap, no exceptions, no I/O, no clock. step() and filter() may be called
/// from interrupt context; their inputs may be NaN/Inf (the result is then the documented
/// fallback u = 0 with status NonFinite, never a NaN).
///
/// Fallback (result.fallback = true) when the QP cannot be solved:
///  - NonFinite (NaN/Inf state, reference or problem data): u = 0 exactly.
///  - Infeasible or IterationLimit: the saturated input that best increases the barrier, i.e. the
///    bound that minimizes the left-hand side a_cbf u of the barrier row: u = -u_max sign(a_cbf).
///    If a_cbf = 0 (u has no effect on the barrier) it is the saturated nominal input.
///    With the robust option in the continuous mode the direction is taken over a horizon
///    1/gamma instead (see recoveryInput()): the first-order choice flips with the sign of
///    alpha_dot, which a velocity estimate cannot resolve near alpha_dot = 0.

#include "core/control/hildreth.hpp"
#include "core/control/saturation.hpp"
#include "core/control/types.hpp"

namespace rwp::control {

/// Parameters of the control law. All physical quantities in the units of eq. (9):
/// angles [rad], rates [rad/s], input u [duty, -1..1].
template <typename S> struct FilterConfig {
    Mode mode = Mode::LqrOnly;             ///< which safety filter
    Nominal nominal = Nominal::Continuous; ///< which nominal LQR computes u_nom
    bool cbfEnabled = true;                ///< false: nominal (saturated) only, whatever the mode

    S gamma = S(55);           ///< continuous CBF rate, alpha_cbf(h) = gamma h [1/s], > 0
    S c1 = S(0.5);             ///< eq. (32) scale [-], > 0
    S c2 = S(0.001);           ///< eq. (32) velocity weight [s^2], > 0
    S alphaMax = S(0.087);     ///< safe-set half-width [rad], > 0
    S gammaD = S(0.25);        ///< discrete CBF rate [-], in (0, 1]
    S uMax = S(1);             ///< input bound |u| <= uMax [duty], > 0

    Vec3<S> K = Vec3<S>::Zero();  ///< continuous LQR gain, eq. (30) [duty/state]
    S k1 = S(0);                  ///< reference gain, eq. (31) [duty/rad]
    Vec3<S> Kd = Vec3<S>::Zero(); ///< discrete LQR gain, eq. (35)
    S kd1 = S(0);                 ///< reference gain, eq. (36) [duty/rad]

    Mat3<S> A = Mat3<S>::Zero(); ///< continuous linear model x_dot = A x + B u, eq. (9)
    Vec3<S> B = Vec3<S>::Zero();
    Mat3<S> G = Mat3<S>::Zero(); ///< discrete model x_{k+1} = G x_k + H u_k, eq. (21), at the
    Vec3<S> H = Vec3<S>::Zero(); ///< controller period

    int maxIterations = 50;              ///< Hildreth sweeps, >= 1
    S tolerance = static_cast<S>(1e-6);  ///< Hildreth tolerance [duty], > 0

    /// Measurement-robust barrier (beyond the paper, docs/model.md "Beyond the paper"): the
    /// barrier row of eq. (32) / eq. (37) is tightened by a margin that bounds the effect of the
    /// state-estimation error e = x - x_hat, modelled as e = bias + e_s with |bias| <= estBias
    /// (componentwise direction, either sign) and e_s inside the robustK-sigma ellipsoid of
    /// estCov. The margin terms are precomputed by SafetyController::configure().
    bool robust = false;
    S robustK = S(3);                   ///< sigmas of the stochastic part, >= 0
    Mat3<S> estCov = Mat3<S>::Zero();   ///< covariance of e_s (reduced state), symmetric PSD
    Vec3<S> estBias = Vec3<S>::Zero();  ///< worst deterministic error vector (e.g. half a count)
    /// Variance of the process noise's effect on alpha over one period [rad^2] (the filter
    /// design's Q_w(0,0)): the discrete row constrains alpha_{k+1}, which it also moves.
    S stepNoiseVar = S(0);

    /// Name of the first invalid field, or nullptr when the configuration is valid.
    [[nodiscard]] const char* firstInvalidField() const {
        if (!(gamma > S(0)) || !isFinite(gamma)) return "gamma";
        if (!(c1 > S(0)) || !isFinite(c1)) return "c1";
        if (!(c2 > S(0)) || !isFinite(c2)) return "c2";
        if (!(alphaMax > S(0)) || !isFinite(alphaMax)) return "alpha_max";
        if (!(gammaD > S(0)) || !(gammaD <= S(1))) return "gamma_d";
        if (!(uMax > S(0)) || !isFinite(uMax)) return "u_max";
        if (!allFinite(K) || !isFinite(k1)) return "K";
        if (!allFinite(Kd) || !isFinite(kd1)) return "Kd";
        if (!allFinite(A) || !allFinite(B)) return "A";
        if (!allFinite(G) || !allFinite(H)) return "G";
        if (maxIterations < 1) return "max_iterations";
        if (!(tolerance > S(0)) || !isFinite(tolerance)) return "tolerance";
        if (!(robustK >= S(0)) || !isFinite(robustK)) return "robust_k";
        if (!allFinite(estCov) || !(estCov(0, 0) >= S(0)) || !(estCov(1, 1) >= S(0)) ||
            !(estCov(2, 2) >= S(0))) return "est_cov";
        if (!(stepNoiseVar >= S(0)) || !isFinite(stepNoiseVar)) return "step_noise_var";
        if (!allFinite(estBias)) return "est_bias";
        return nullptr;
    }
};

/// One barrier constraint row a u + aAbs |u| <= b (before the input bounds are appended).
template <typename S> struct CbfRow {
    S a = S(0);       ///< A_cbf [barrier-rate/duty]
    S b = S(0);       ///< b_cbf
    S barrier = S(0); ///< h(x) of eq. (32) or B_dk of eq. (37)
    /// Robust continuous mode only (else 0): the input term of the margin, c_b |u|. The row is
    /// convex and the QP takes it as the two rows (a + aAbs) u <= b and (a - aAbs) u <= b.
    S aAbs = S(0);
};

/// Everything the GUI, the telemetry and the CSV need from one control step.
template <typename S> struct FilterResult {
    S u = S(0);        ///< applied input [duty], always finite, |u| <= uMax
    S uNom = S(0);     ///< nominal LQR input before filtering [duty] (0 if non-finite)
    S barrier = S(0);  ///< h(x) (continuous) or B_dk (discrete) at this state (0 if non-finite)
    bool active = false;    ///< the barrier constraint was active at the solution
    bool saturated = false; ///< an input bound was active (or the nominal input was clipped)
    bool fallback = false;  ///< the QP could not be solved; u is the documented fallback
    int iterations = 0;     ///< Hildreth sweeps (0: the nominal input was already admissible)
    QpStatus status = QpStatus::Solved;
};

/// Nominal LQR + CBF-QP safety filter. Cheap to copy; step() is const and re-entrant.
template <typename S> class SafetyController {
public:
    SafetyController() { prepareTerms(); }
    explicit SafetyController(const FilterConfig<S>& cfg) : m_cfg(cfg) { prepareTerms(); }

    /// Replace the whole configuration. Also precomputes every parameter-only term of the rows
    /// and of the robust margin (a few hundred flops, two square roots, no allocation): on the
    /// firmware call it in thread context and hand the configured controller to the tick.
    void configure(const FilterConfig<S>& cfg) {
        m_cfg = cfg;
        prepareTerms();
    }
    /// Switch the barrier constraint on or off (e.g. at cbf_start_s).
    void setCbfEnabled(bool on) { m_cfg.cbfEnabled = on; }
    [[nodiscard]] const FilterConfig<S>& config() const { return m_cfg; }

    /// One control step: nominal LQR then the safety filter of the configured mode.
    /// @param x reduced state [alpha rad, alpha_dot rad/s, theta_dot rad/s] (may be non-finite)
    /// @param alphaRef pendulum angle reference [rad]
    /// Context: real-time (interrupt) safe.
    [[nodiscard]] FilterResult<S> step(const Vec3<S>& x, S alphaRef) const {
        if (!allFinite(x) || !isFinite(alphaRef)) {
            return nonFinite(x);
        }
        return filter(x, nominal(x, alphaRef));
    }

    /// Nominal input: eq. (31) u = -K x + k1 alpha_ref, or eq. (36) u = -K_d x + k_d1 alpha_ref.
    [[nodiscard]] S nominal(const Vec3<S>& x, S alphaRef) const {
        if (m_cfg.nominal == Nominal::Discrete) {
            return -m_cfg.Kd.dot(x) + m_cfg.kd1 * alphaRef; // eq. (36)
        }
        return -m_cfg.K.dot(x) + m_cfg.k1 * alphaRef; // eq. (31)
    }

    /// Safety filter alone: the admissible input closest to uNom (eq. 19 / eq. 39).
    /// Context: real-time (interrupt) safe.
    [[nodiscard]] FilterResult<S> filter(const Vec3<S>& x, S uNom) const {
        if (!allFinite(x) || !isFinite(uNom)) {
            return nonFinite(x);
        }
        FilterResult<S> r;
        r.uNom = uNom;
        const bool discrete = usesDiscreteBarrier();
        if (m_cfg.mode == Mode::LqrOnly || !m_cfg.cbfEnabled) {
            const S bval = barrier(x); // reported only: the barrier value, not the whole row
            r.barrier = isFinite(bval) ? bval : S(0);
            r.u = saturate(uNom, m_cfg.uMax);
            r.saturated = (r.u != uNom);
            r.status = QpStatus::Solved;
            return r;
        }
        const CbfRow<S> row = discrete ? discreteConstraint(x) : continuousConstraint(x);
        r.barrier = isFinite(row.barrier) ? row.barrier : S(0);

        // Barrier row plus the input bounds u <= uMax and -u <= uMax (robust continuous mode:
        // the barrier row split in two for its |u| term).
        QpResult<S> qp;
        std::uint32_t barrierBits = 1U;
        if (row.aAbs > S(0)) {
            Eigen::Matrix<S, 4, 1> a;
            Eigen::Matrix<S, 4, 1> b;
            a << row.a + row.aAbs, row.a - row.aAbs, S(1), S(-1);
            b << row.b, row.b, m_cfg.uMax, m_cfg.uMax;
            qp = solveHildreth<S, 4>(uNom, a, b, m_cfg.maxIterations, m_cfg.tolerance);
            barrierBits = 3U;
        } else {
            Eigen::Matrix<S, 3, 1> a;
            Eigen::Matrix<S, 3, 1> b;
            a << row.a, S(1), S(-1);
            b << row.b, m_cfg.uMax, m_cfg.uMax;
            qp = solveHildreth<S, 3>(uNom, a, b, m_cfg.maxIterations, m_cfg.tolerance);
        }
        r.iterations = qp.iterations;
        r.status = qp.status;
        switch (qp.status) {
        case QpStatus::Solved:
            r.u = saturate(qp.u, m_cfg.uMax); // clip the <= tol bound overshoot
            r.active = (qp.activeMask & barrierBits) != 0U;
            r.saturated = (qp.activeMask & ~barrierBits) != 0U;
            break;
        case QpStatus::NonFinite:
            r.u = S(0);
            r.fallback = true;
            break;
        case QpStatus::Infeasible:
        case QpStatus::IterationLimit:
            r.u = (m_cfg.robust && !discrete) ? recoveryInput(x, uNom) : fallbackInput(row.a, uNom);
            r.active = true;
            r.saturated = true;
            r.fallback = true;
            break;
        }
        return r;
    }

    /// Continuous CBF of eq. (32) and its QP row of eq. (19) on the linear model (9):
    /// h = c1 (alpha_max^2 - alpha^2 - c2 alpha_dot^2), A_cbf = -L_g h, b_cbf = L_f h + gamma h.
    /// Evaluated in the quadratic form of docs/model.md ("Beyond the paper"): b_cbf = gamma c1
    /// alpha_max^2 + x'N x and A_cbf = -g_b'x, with N and g_b precomputed by configure() (every
    /// flop counts on a soft-float MCU; N has N_22 = 0 because h does not depend on theta_dot).
    [[nodiscard]] CbfRow<S> continuousConstraint(const Vec3<S>& x) const {
        const RobustTerms& t = m_rob;
        CbfRow<S> row;
        row.barrier = t.c1am2 - (t.c1 * x(0) * x(0) + t.c1c2 * x(1) * x(1)); // eq. (32)
        const S p0 = t.n00 * x(0) + t.n01 * x(1) + t.n02 * x(2); // p = N x
        const S p1 = t.n01 * x(0) + t.n11 * x(1) + t.n12 * x(2);
        const S p2 = t.n02 * x(0) + t.n12 * x(1);
        row.a = t.ga0 * x(0) + t.ga1 * x(1);                  // eq. (19): -L_g h
        row.b = t.k0 + (x(0) * p0 + x(1) * p1 + x(2) * p2);   // L_f h + gamma h
        if (m_cfg.robust) {
            row.b -= t.w0 * std::fabs(p0) + t.w1 * std::fabs(p1) + t.w2 * std::fabs(p2) + t.m0c;
            row.aAbs = t.cb;
        }
        return row;
    }

    /// Margin subtracted from b_cbf of eq. (32) in robust mode (docs/model.md, "Beyond the
    /// paper"): sum_i |(2 N x)_i| e_i + m0 with e_i the per-component error bound
    /// |bias_i| + k sqrt(Sigma_ii), and m0 the bound of the quadratic term; the input term
    /// c_b |u| is the row's aAbs. Square-root free. 0 when not robust.
    [[nodiscard]] S continuousMargin(const Vec3<S>& x) const {
        if (!m_cfg.robust) {
            return S(0);
        }
        const RobustTerms& t = m_rob;
        const S p0 = t.n00 * x(0) + t.n01 * x(1) + t.n02 * x(2);
        const S p1 = t.n01 * x(0) + t.n11 * x(1) + t.n12 * x(2);
        const S p2 = t.n02 * x(0) + t.n12 * x(1);
        return t.w0 * std::fabs(p0) + t.w1 * std::fabs(p1) + t.w2 * std::fabs(p2) + t.m0c;
    }

    /// Coefficient c_b of |u| in the robust continuous row (CbfRow::aAbs); 0 when not robust.
    [[nodiscard]] S continuousInputMargin() const { return m_cfg.robust ? m_rob.cb : S(0); }

    /// Margin subtracted from the right-hand side of the eq. (37) row in robust mode (a
    /// constant: the discrete row is linear in x). 0 when not robust.
    [[nodiscard]] S discreteMargin() const { return m_cfg.robust ? m_rob.m0d : S(0); }

    /// Discrete CBF of eq. (37) and its QP row derived from eq. (27) with (38):
    /// B_{k+1}(x,u) - B_k + gamma_d B_k >= 0,  B_{k+1} = alpha_max - s (G_1 x + H_1 u),
    /// s = +1 for alpha_k >= 0 and -1 otherwise  =>  s H_1 u <= alpha_max - s G_1 x - (1 - gamma_d) B_k.
    /// (The printed eq. (40) has the sign of the gamma_d B_k term wrong for alpha_k >= 0.)
    [[nodiscard]] CbfRow<S> discreteConstraint(const Vec3<S>& x) const {
        const S s = x(0) >= S(0) ? S(1) : S(-1);
        CbfRow<S> row;
        row.barrier = m_cfg.alphaMax - s * x(0); // eq. (37)
        const S alphaFree = m_cfg.G.row(0).dot(x); // alpha_{k+1} with u_k = 0
        row.a = s * m_cfg.H(0);
        row.b = m_cfg.alphaMax - s * alphaFree - (S(1) - m_cfg.gammaD) * row.barrier;
        if (m_cfg.robust) {
            row.b -= m_rob.m0d;
        }
        return row;
    }

    /// Barrier value of the active barrier kind (for telemetry in LqrOnly too).
    [[nodiscard]] S barrier(const Vec3<S>& x) const {
        if (usesDiscreteBarrier()) {
            return m_cfg.alphaMax - (x(0) >= S(0) ? x(0) : -x(0)); // eq. (37)
        }
        return m_rob.c1am2 - (m_rob.c1 * x(0) * x(0) + m_rob.c1c2 * x(1) * x(1)); // eq. (32)
    }

    /// The discrete barrier B_dk is reported/enforced in LqrDiscreteCbf, and in LqrOnly with the
    /// discrete nominal; otherwise the continuous h(x).
    [[nodiscard]] bool usesDiscreteBarrier() const {
        return m_cfg.mode == Mode::LqrDiscreteCbf ||
               (m_cfg.mode == Mode::LqrOnly && m_cfg.nominal == Nominal::Discrete);
    }

private:
    /// Terms that depend on the parameters only, computed by configure() (thread context on
    /// the firmware), so that a tick does no more than the products with the state.
    struct RobustTerms {
        // continuous row in quadratic form (always): h = c1am2 - c1 x0^2 - c1c2 x1^2,
        // b_cbf = k0 + x'N x, a_cbf = ga0 x0 + ga1 x1
        S c1 = S(0);
        S c1c2 = S(0);
        S c1am2 = S(0);
        S k0 = S(0);
        S n00 = S(0), n01 = S(0), n02 = S(0), n11 = S(0), n12 = S(0);
        S ga0 = S(0), ga1 = S(0);
        // robust continuous margin: w . |N x| + m0c, input term cb |u|
        S w0 = S(0), w1 = S(0), w2 = S(0);
        S cb = S(0);
        S m0c = S(0);
        S m0d = S(0); ///< robust discrete margin (a constant)
        // robust fallback direction: grad h . (B + tau/2 A B) = rd0 x0 + rd1 x1
        S rd0 = S(0), rd1 = S(0);
    };

    static S absS(S v) { return v >= S(0) ? v : -v; }
    static S sqrtPos(S v) { return v > S(0) ? std::sqrt(v) : S(0); }

    /// Continuous row: Psi(x, u) = a(x) + b(x) u with a = gamma c1 am^2 + x'N x (quadratic) and
    /// b = gb'x (linear), N = -c1 (D A + A'D) - gamma c1 D, gb = -2 c1 D B, D = diag(1, c2, 0).
    /// Psi(x_hat + e, u) - Psi(x_hat, u) = (2 N x_hat + u gb)'e + e'N e exactly. The error set
    /// (e = +-bias + e_s, e_s in the k-sigma ellipsoid of Sigma) lies in the box |e_i| <= e_i^max =
    /// |bias_i| + k sqrt(Sigma_ii) (the ellipsoid's extent along axis i), on which
    ///   |2 x_hat'N e| <= sum_i 2 e_i^max |(N x_hat)_i|                  (state-dependent, w)
    ///   |u gb'e|      <= |u| sum_i |gb_i| e_i^max                       (input term, cb)
    ///   |e'N e|       <= sum_ij |N_ij| e_i^max e_j^max                  (constant, m0c)
    /// Discrete row: exact linear dependence on e through v = G_1' - (1 - gamma_d) e_1, plus the
    /// process noise w_0 on alpha_{k+1}: k sqrt(v'S v + var(w_0)) + |v'bias| (a constant).
    void prepareTerms() {
        m_rob = RobustTerms{};
        const FilterConfig<S>& c = m_cfg;
        Mat3<S> D = Mat3<S>::Zero();
        D(0, 0) = S(1);
        D(1, 1) = c.c2;
        const Mat3<S> N = -c.c1 * (D * c.A + c.A.transpose() * D) - c.gamma * c.c1 * D;
        const Vec3<S> gb = S(-2) * c.c1 * (D * c.B);
        RobustTerms& t = m_rob;
        t.c1 = c.c1;
        t.c1c2 = c.c1 * c.c2;
        t.c1am2 = c.c1 * c.alphaMax * c.alphaMax;
        t.k0 = c.gamma * t.c1am2;
        t.n00 = N(0, 0);
        t.n01 = S(0.5) * (N(0, 1) + N(1, 0));
        t.n02 = S(0.5) * (N(0, 2) + N(2, 0));
        t.n11 = N(1, 1);
        t.n12 = S(0.5) * (N(1, 2) + N(2, 1));
        t.ga0 = -gb(0);
        t.ga1 = -gb(1);
        if (!c.robust) {
            return;
        }
        const Mat3<S>& Sg = c.estCov;
        const Vec3<S>& bi = c.estBias;
        const S k = c.robustK;
        Vec3<S> em;
        for (int i = 0; i < 3; ++i) {
            em(i) = absS(bi(i)) + k * sqrtPos(Sg(i, i));
        }
        t.w0 = S(2) * em(0);
        t.w1 = S(2) * em(1);
        t.w2 = S(2) * em(2);
        t.cb = absS(gb(0)) * em(0) + absS(gb(1)) * em(1) + absS(gb(2)) * em(2);
        S q = S(0);
        for (int i = 0; i < 3; ++i) {
            for (int j = 0; j < 3; ++j) {
                q += absS(N(i, j)) * em(i) * em(j);
            }
        }
        t.m0c = q;
        Vec3<S> v = c.G.row(0).transpose();
        v(0) -= (S(1) - c.gammaD);
        t.m0d = k * sqrtPos(v.dot(Sg * v) + c.stepNoiseVar) + absS(v.dot(bi));
        const S tau = S(1) / c.gamma;
        const Vec3<S> dir = c.B + (S(0.5) * tau) * (c.A * c.B);
        t.rd0 = S(-2) * c.c1 * dir(0);
        t.rd1 = S(-2) * c.c1 * c.c2 * dir(1);
    }

    /// Robust continuous mode's fallback: the bound that most increases h over the horizon
    /// tau = 1 / gamma, h(x(t + tau)) ~ h + tau grad h (A x + B u) + tau^2/2 grad h A (A x + B u),
    /// i.e. u = u_max sign(grad h . (B + tau/2 A B)). At alpha_dot ~ 0 (where L_g h of eq. (32)
    /// vanishes and the first-order choice flips with the sign of a noisy alpha_dot) it pushes
    /// the pendulum back towards alpha = 0.
    [[nodiscard]] S recoveryInput(const Vec3<S>& x, S uNom) const {
        const S c = m_rob.rd0 * x(0) + m_rob.rd1 * x(1); // direction precomputed by configure()
        if (c > S(0)) {
            return m_cfg.uMax;
        }
        if (c < S(0)) {
            return -m_cfg.uMax;
        }
        return saturate(uNom, m_cfg.uMax);
    }

    [[nodiscard]] S fallbackInput(S aCbf, S uNom) const {
        if (aCbf > S(0)) {
            return -m_cfg.uMax;
        }
        if (aCbf < S(0)) {
            return m_cfg.uMax;
        }
        return saturate(uNom, m_cfg.uMax);
    }

    [[nodiscard]] FilterResult<S> nonFinite(const Vec3<S>& x) const {
        FilterResult<S> r;
        r.u = S(0);
        r.uNom = S(0);
        r.barrier = S(0);
        if (allFinite(x)) {
            const S bval = barrier(x);
            r.barrier = isFinite(bval) ? bval : S(0);
        }
        r.status = QpStatus::NonFinite;
        r.fallback = true;
        return r;
    }

    FilterConfig<S> m_cfg{};
    RobustTerms m_rob{};
};

} // namespace rwp::control
