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
///
/// FilterConfig::form = Ecbf (issue 21, docs/model.md "A barrier with uniform relative degree"):
/// the exponential CBF on both sides alpha_max -+ alpha instead of eqs. (32) / (37). Its rows
/// are two bounds lo(x) <= u <= hi(x), continuous and piecewise smooth in x, so the QP is the
/// projection u = clamp(clamp(u_nom, lo, hi), -u_max, u_max) in closed form (ecbfBounds()). Where
/// no |u| <= u_max meets them (beyond the braking authority) the same clamp gives the full brake,
/// reported as Infeasible with fallback = true; it stays continuous in x.

#include "core/control/hildreth.hpp"
#include "core/control/saturation.hpp"
#include "core/control/types.hpp"

#include <cmath>

namespace rwp::control {

/// Parameters of the control law. All physical quantities in the units of eq. (9):
/// angles [rad], rates [rad/s], input u [duty, -1..1].
template <typename S> struct FilterConfig {
    static S absv(S v) { return v >= S(0) ? v : -v; }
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

    /// Barrier form (docs/model.md, "A barrier with uniform relative degree"). Paper: eq. (32) /
    /// eq. (37) with the fields above. Ecbf: the two one-sided barriers h0 = alpha_max -+ alpha,
    /// continuous: exponential CBF h1 = h0_dot + p1 h0, h1_dot + gamma h1 >= 0; discrete:
    /// B_{k+1} >= (1 - gamma_d) B_k for both sides at once; each accounting for the dead zone
    /// below and the model-error ranges below (and the estimation margin when robust).
    CbfForm form = CbfForm::Paper;
    S p1 = S(24);        ///< inner rate of the ECBF [1/s], > 0 (gamma / gamma_d the outer one)
    S deadZone = S(0);   ///< identified actuator dead zone the Ecbf rows allow for [duty], [0, uMax)
    /// Model-error ranges the Ecbf rows cover (ratios true / model of the pendulum row
    /// alpha_ddot = a alpha + beta (u_a - rho theta_dot), core/control/model_error.hpp).
    S aErr = S(0);       ///< max |a_true / a - 1|, >= 0
    S betaLo = S(1);     ///< min beta_true / beta, > 0
    S betaHi = S(1);     ///< max beta_true / beta, >= betaLo
    S rhoErr = S(0);     ///< max |rho_true / rho - 1|, >= 0
    /// Robust Ecbf only: the signed mean of the estimation error x - x_hat (a floor-quantizing
    /// encoder reads half a count low on average: the estimator's response to that; 0 for
    /// zero-mean sensor noise). The Ecbf takes it with its sign for each side, and covers an
    /// angle error of max(robustK sigma_alpha, |meanError(0)|) around it (the residual of a
    /// quantized reading, which a slowly moving pendulum does not average out). The paper
    /// form's margin uses estBias as a +- bound instead.
    Vec3<S> meanError = Vec3<S>::Zero();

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
        if (!allFinite(estBias) || !allFinite(meanError)) return "est_bias";
        if (form != CbfForm::Paper && form != CbfForm::Ecbf) return "cbf_form";
        if (!(p1 > S(0)) || !isFinite(p1)) return "cbf_p1";
        if (!(deadZone >= S(0)) || !(deadZone < uMax)) return "dead_zone";
        if (!(aErr >= S(0)) || !isFinite(aErr) || !(betaLo > S(0)) || !(betaHi >= betaLo) ||
            !isFinite(betaHi) || !(rhoErr >= S(0)) || !isFinite(rhoErr)) return "model_error";
        if (form == CbfForm::Ecbf && mode == Mode::LqrContinuousCbf && !(absv(A.row(0).dot(B)) > S(0)))
            return "A"; // the ECBF needs the input in alpha_ddot
        if (form == CbfForm::Ecbf && mode == Mode::LqrDiscreteCbf && !(absv(H(1)) > S(0)))
            return "G"; // ... and in alpha_dot_{k+1}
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
        if (m_cfg.form == CbfForm::Ecbf) {
            return filterEcbf(x, uNom, r);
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

    /// Bounds on u of the Ecbf form (docs/model.md, "A barrier with uniform relative degree"):
    /// the barrier conditions of both sides hold for every model in the configured error ranges
    /// (and, when robust, every estimation error of the error set) iff lo <= u <= hi. Both are
    /// piecewise-linear, continuous functions of x (Lipschitz), so the projection of u_nom onto
    /// [lo, hi] is too. lo > hi: no input satisfies both sides.
    struct EcbfBounds {
        S lo = S(0);  ///< safety rows: every model of the error ranges, every estimation error
        S hi = S(0);
        bool shaped = false; ///< discrete form: the shaping rows below apply (subordinate)
        S loN = S(0); ///< shaping rows: the nominal model at the rate gamma_d
        S hiN = S(0);
    };
    [[nodiscard]] EcbfBounds ecbfBounds(const Vec3<S>& x) const {
        const EcbfTerms& t = m_ecbf;
        if (t.discrete) {
            return ecbfBoundsDiscrete(x);
        }
        const S y = t.wt0 * x(0) + t.wt1 * x(1) + t.wt2 * x(2);          // w~'x
        const S m = t.ma * std::fabs(x(0)) + t.mc * std::fabs(x(2)); // state-dependent margins
        const S qUp = t.kkUp - m - y;     // upper side alpha <= alpha_max:  s = +1
        const S qDown = t.kkDown - m + y; // lower side alpha >= -alpha_max: s = -1
        // sigma v <= Q / (lambda |beta|), lambda the worst input-gain ratio for the sign of Q
        const S vUp = qUp * (qUp >= S(0) ? t.ihi : t.ilo);
        const S vDown = qDown * (qDown >= S(0) ? t.ihi : t.ilo);
        // beta < 0 (the rig): the upper side bounds v from below, the lower side from above
        const S vLo = t.betaNeg ? -vUp : -vDown;
        const S vHi = t.betaNeg ? vDown : vUp;
        const S rt = t.rho * x(2);
        const S cLo = vLo + rt; // bounds on the duty that reaches the motor
        const S cHi = vHi + rt;
        return deadZoneBounds(cLo, cHi);
    }

    /// Discrete Ecbf (docs/model.md "Discrete form"): for each side s, e = alpha_max - s alpha,
    /// v_a = s alpha_dot, evaluated one step ahead on the ZOH model (e_f, a1: the free response).
    /// Safety rows, for every model of the error ranges and every estimation error of the set:
    /// B1s = gamma e - v_a (a straight line: exact one step ahead), B1s_{k+1} >= e^{-gamma Ts} B1s_k.
    /// Shaping rows, nominal model: B1n = phi(e) - v_a with phi(e) = gamma e / (1 + e / e_s)
    /// (speed cap gamma e_s), B1n_{k+1} >= (1 - gamma_d) B1n_k, phi tangent at e_k. The shaping
    /// bounds are applied first and the safety bounds win where they disagree (filterEcbf()).
    /// With D = 1 + e / e_s, phi = gamma e / D and phi' = gamma / D^2: one division per side
    /// (the shaping row's, multiplied through by D^2; the safety row's divisor is a constant).
    [[nodiscard]] EcbfBounds ecbfBoundsDiscrete(const Vec3<S>& x) const {
        const EcbfTerms& t = m_ecbf;
        // one step of the ZOH model at v = 0 (v-form, the estimator's mean error included):
        // a1 = alpha_dot_{k+1}, b1 = alpha_{k+1} - alpha_k; the input adds H_1 v and H_0 v
        // linear forms of the state (coefficients and the estimator's mean error fused by
        // configure()):
        //  y   = gamma b1 + a1 - kappa alpha_dot_k   (safety rows:
        //        gamma (e_{k+1} - kappa e_k) - s (alpha_dot_{k+1} - kappa alpha_dot_k)
        //        = gamma (1 - kappa) e_k - s y at v = 0)
        //  a1n = a1 - keep alpha_dot_k, pb1 = gamma b1 (shaping rows)
        // with a1 = alpha_dot_{k+1}, b1 = alpha_{k+1} - alpha_k at v = 0
        const S a1n = t.qn0 * x(0) + t.qn1 * x(1) + t.qn2 * x(2) + t.cn;
        const S pb1 = t.qp0 * x(0) + t.qp1 * x(1) + t.qp2 * x(2) + t.cp;
        // safety margins (acceleration error over the period, angle spread)
        const S m = t.fma * std::fabs(x(0)) + t.fmc * std::fabs(x(2)) + t.fmk;
        const S xs = x(0) * t.ies;
        S vb[2];
        S vn[2];
        const S zR = t.cRam - m;          // gamma (1 - kappa) alpha_max - m
        // numR = zR -+ wR, wR = gamma (1 - kappa) alpha_k + y = pb1 + a1n + (keep - kappa) x1 + ...
        const S wR = pb1 + a1n + (t.wy0 * x(0) + t.wy1 * x(1) + t.wyc);
        const S kx = t.kpn * x(0);        // gamma_d gamma e_k = kam -+ kx
        for (int side = 0; side < 2; ++side) {
            const bool up = side == 0;
            // safety row, every model (a straight line: exact one step ahead)
            const S numR = up ? zR - wR : zR + wR;
            vb[side] = numR * (signClear(numR) ? t.ihiR : t.iloR); // s sign(beta) v <= vb
            // shaping row, nominal model, phi tangent at e_k, multiplied through by D^2:
            //   gamma_d gamma e D - s (a1n D^2 + gamma b1) >= s (H_1 D^2 + gamma H_0) v
            const bool inside = up ? lt(x(0), t.alphaMax) : lt(-t.alphaMax, x(0)); // e_k > 0
            const S D = inside ? (up ? t.dk - xs : t.dk + xs) : S(1);            // 1 + e / e_s
            const S D2 = D * D;
            const S sy = a1n * D2 + pb1;
            const S numN = (up ? t.kam - kx : t.kam + kx) * D - (up ? sy : -sy);
            vn[side] = numN / (t.h1a * D2 + t.p1h0a);
        }
        // beta < 0: the upper side bounds v from below, the lower side from above
        const S rt = t.rho * x(2);
        EcbfBounds b = deadZoneBounds(rt - vb[0], rt + vb[1]);
        const EcbfBounds n = deadZoneBounds(rt - vn[0], rt + vn[1]);
        b.shaped = true;
        b.loN = n.lo;
        b.hiN = n.hi;
        return b;
    }

    /// The duty bounds for bounds [cLo, cHi] on the duty that reaches the motor: a continuous
    /// over-approximation of the dead zone's inverse (a ramp of slope 1 + 2 dz / r over [-r, 0]).
    [[nodiscard]] EcbfBounds deadZoneBounds(S cLo, S cHi) const {
        const EcbfTerms& t = m_ecbf;
        EcbfBounds b;
        if (t.hasDz) {
            // lo = cLo + dz clamp(1 + cLo idz, -1, 1), written as three pieces (one product)
            if (signClear(cLo)) {
                b.lo = cLo + t.dz;
            } else if (!lt(t.negRamp, cLo)) {
                b.lo = cLo - t.dz;
            } else {
                b.lo = cLo * t.rampSlope + t.dz;
            }
            if (!signClear(cHi)) {
                b.hi = cHi - t.dz;
            } else if (!lt(cHi, -t.negRamp)) {
                b.hi = cHi + t.dz;
            } else {
                b.hi = cHi * t.rampSlope - t.dz;
            }
        } else {
            b.lo = cLo;
            b.hi = cHi;
        }
        return b;
    }

    /// Barrier value of the active barrier kind (for telemetry in LqrOnly too). Ecbf form:
    /// alpha_max - |alpha| [rad] in every mode.
    [[nodiscard]] S barrier(const Vec3<S>& x) const {
        if (m_cfg.form == CbfForm::Ecbf) {
            return m_cfg.alphaMax - (x(0) >= S(0) ? x(0) : -x(0));
        }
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

    /// Ecbf form, both modes: |w~'x + beta v| <= K0 with v = u_a - rho theta_dot (see
    /// prepareEcbf()); kkUp / kkDown = K0 minus the constant margins of each side, ma |alpha| + mc |theta_dot| the
    /// state-dependent ones, ihi / ilo = 1 / (|beta| betaHi / betaLo).
    struct EcbfTerms {
        S wt0 = S(0), wt1 = S(0), wt2 = S(0);
        S kkUp = S(0), kkDown = S(0);
        S ma = S(0), mc = S(0);
        S ihi = S(0), ilo = S(0);
        S rho = S(0);
        S dz = S(0), idz = S(0);
        S rampSlope = S(1), negRamp = S(0); ///< dead-zone ramp: 1 + dz idz over [negRamp, 0]
        bool hasDz = false;
        bool betaNeg = true;
        // discrete form (ecbfBoundsDiscrete)
        bool discrete = false;
        S alphaMax = S(0), p1 = S(0), p1n = S(0), keep = S(0), keepR = S(0), ies = S(0);
        S fma = S(0), fmc = S(0), fmk = S(0);
        S ihiR = S(1), iloR = S(1);
        S h1a = S(0), p1h0a = S(0), cR = S(0), cRam = S(0), kpn = S(0), dk = S(0);
        S wy0 = S(0), wy1 = S(0), wyc = S(0), kam = S(0), qn0 = S(0), qn1 = S(0), qn2 = S(0), cn = S(0);
        S qp0 = S(0), qp1 = S(0), qp2 = S(0), cp = S(0);
    };

    static S absS(S v) { return v >= S(0) ? v : -v; }

    /// a < b for finite a, b. On the soft-float MCU a float compare is a library call; the
    /// IEEE bit patterns, mapped to a monotonic integer order, compare in two instructions.
    static bool lt(S a, S b) {
        if constexpr (std::is_same_v<S, float> && sizeof(float) == 4 && sizeof(std::int32_t) == 4) {
            std::int32_t ia = 0;
            std::int32_t ib = 0;
            std::memcpy(&ia, &a, sizeof ia);
            std::memcpy(&ib, &b, sizeof ib);
            ia ^= (ia >> 31) & 0x7FFFFFFF;
            ib ^= (ib >> 31) & 0x7FFFFFFF;
            return ia < ib;
        } else {
            return a < b;
        }
    }

    /// Discrete Ecbf: the largest push (duty) the shaping rows allow in the first sample from
    /// rest at alpha = 0, gamma_d v_cap / |H_1| (docs/model.md "Discrete form"): 2/3 of the 0.25
    /// per-sample step budget of issue 21, the rest for the dead-zone ramp and the estimate.
    static constexpr S kOnsetStep = S(1) / S(6);

public:
    /// Ecbf form: the filter counts as acting (FilterResult::active, the firmware's
    /// cbf_active flag, the u-step windows of the metrics) when it moves u by at least one count
    /// of the Teensy's 10-bit motor PWM from the saturated nominal input [duty]. A smaller trim
    /// does not reach the motor.
    static constexpr S kActingTolerance = S(1) / S(1023);

private:

    /// The Ecbf projection: u = clamp(u_nom, lo, hi), then |u| <= u_max. Where no input
    /// satisfies the barrier conditions (lo > hi, or the bound beyond u_max) the result is still
    /// that continuous clamp (the side of the estimate's alpha wins when lo > hi), reported as
    /// Infeasible with fallback = true.
    [[nodiscard]] FilterResult<S> filterEcbf(const Vec3<S>& x, S uNom, FilterResult<S> r) const {
        const EcbfBounds b = ecbfBounds(x);
        r.barrier = m_cfg.alphaMax - std::fabs(x(0));
        if (!isFinite(b.lo) || !isFinite(b.hi)) {
            r.u = S(0);
            r.barrier = isFinite(r.barrier) ? r.barrier : S(0);
            r.fallback = true;
            r.status = QpStatus::NonFinite;
            return r;
        }
        // shaping rows first (discrete form: the nominal model at the rate gamma_d), then the
        // safety rows, which win where the two disagree: a clamp of a clamp, continuous in x
        // (comparisons by lt(): integer compares, the operands are finite here)
        S u = uNom;
        bool moved = false;
        if (b.shaped && !lt(b.hiN, b.loN)) {
            if (lt(u, b.loN)) {
                u = b.loN;
                moved = true;
            } else if (lt(b.hiN, u)) {
                u = b.hiN;
                moved = true;
            }
        }
        bool infeasible = false;
        if (lt(b.hi, b.lo)) {
            infeasible = true;
            moved = true;
            u = signClear(x(0)) ? (m_ecbf.betaNeg ? b.lo : b.hi) : (m_ecbf.betaNeg ? b.hi : b.lo);
        } else if (lt(u, b.lo)) {
            u = b.lo;
            moved = true;
        } else if (lt(b.hi, u)) {
            u = b.hi;
            moved = true;
        }
        const S um = m_cfg.uMax;
        const S us = lt(um, u) ? um : (lt(u, -um) ? -um : u);
        r.saturated = us != u; // (bitwise: the clamp returns u itself or a bound)
        // acting: the filter moved the input by at least what the actuator resolves (below
        // kActingTolerance the motor gets the nominal's PWM count anyway)
        if (moved && !infeasible) {
            const S un = lt(um, uNom) ? um : (lt(uNom, -um) ? -um : uNom);
            moved = !lt(std::fabs(us - un), kActingTolerance);
        }
        r.active = moved;
        // the safety rows want more than |u| <= u_max gives
        infeasible = infeasible || lt(um, b.lo) || lt(b.hi, -um);
        r.u = us;
        r.iterations = r.active ? 1 : 0;
        r.status = infeasible ? QpStatus::Infeasible : QpStatus::Solved;
        r.fallback = infeasible;
        return r;
    }

    /// Ecbf terms (docs/model.md). Continuous: h0 = alpha_max - s alpha (s = +-1), h1 = h0_dot +
    /// p1 h0, condition h1_dot + gamma h1 >= 0 on x_dot = A x + B u_a:
    ///   s (w'x + beta u_a) <= K0,  w' = A_0 A + (p1 + gamma) A_0 + p1 gamma e_1',
    ///   beta = A_0 B, K0 = p1 gamma alpha_max   (A_0 = first row of A = e_2'),
    /// in v-form w'x + beta u_a = w~'x + beta v, v = u_a - rho theta_dot, rho = -c / beta = K_e / V
    /// (the back-EMF share of the duty), w~ = w + beta rho e_3. Discrete: see
    /// ecbfBoundsDiscrete(). Margins: model error on the alpha_ddot row
    ///   |Delta| <= aErr |a| |alpha| + betaHi rhoErr |c| |theta_dot| + max(1-betaLo, betaHi-1) |c| e_3
    /// with the input-gain ratio in [betaLo, betaHi] taken by the sign of the requirement (at 20 ms
    /// times the response of B1 to a constant acceleration error over a period); estimation
    /// (robust): the signed mean error meanError per side and an angle spread max(k sigma_alpha,
    /// |meanError_alpha|) times |w_alpha|.
    void prepareEcbf() {
        m_ecbf = EcbfTerms{};
        const FilterConfig<S>& c = m_cfg;
        const bool discrete = usesDiscreteBarrier();
        const Eigen::Matrix<S, 1, 3> a0 = c.A.row(0);
        const Eigen::Matrix<S, 1, 3> r = a0 * c.A; // alpha_ddot row: [a, ., c]
        const S betaC = a0.dot(c.B);
        const S aC = r(0);
        const S cC = r(2);
        const S rho = (betaC != S(0)) ? -cC / betaC : S(0);
        EcbfTerms& t = m_ecbf;
        t.rho = rho;
        t.dz = c.deadZone;
        t.hasDz = c.deadZone > S(0);
        // dead-zone ramp over [-r, 0], idz = 2 / r: r = 8 dz (slope 1.25) continuous, 2 dz (slope
        // 2) discrete, whose band is narrower (a wide ramp would eat it)
        t.idz = c.deadZone > S(0) ? (discrete ? S(1) : S(0.25)) / c.deadZone : S(0);
        t.rampSlope = S(1) + c.deadZone * t.idz;
        t.negRamp = t.idz > S(0) ? S(-2) / t.idz : S(0);
        const S betaSpread = (S(1) - c.betaLo) > (c.betaHi - S(1)) ? (S(1) - c.betaLo) : (c.betaHi - S(1));
        // estimation error (robust): the angle spread around the mean error, k sigma but at least
        // the mean's angle (a floor-quantized reading is off by up to a whole count, half of it
        // the mean, and a slowly moving pendulum does not average the other half out); the mean
        // on every component, with its sign per side; the velocity error's zero-mean fluctuation
        // is left to the barrier's second-order response (docs/model.md) and to the Monte Carlo
        S angleSpread = S(0);
        S e0 = S(0);
        S e2 = S(0);
        if (c.robust) {
            const S ks = c.robustK * sqrtPos(c.estCov(0, 0));
            angleSpread = ks > absS(c.meanError(0)) ? ks : absS(c.meanError(0));
            e0 = absS(c.meanError(0)) + angleSpread;
            e2 = absS(c.meanError(2)) + c.robustK * sqrtPos(c.estCov(2, 2));
        }
        // acceleration error bound at the true state: aErr |a| |alpha| + betaHi rhoErr |c| |theta_dot|
        // + (input-gain spread) |c| e2 (the back-EMF share of v taken at the estimate)
        const S mA = c.aErr * absS(aC);
        const S mC = c.betaHi * c.rhoErr * absS(cC);
        const S mK = mA * e0 + mC * e2 + betaSpread * absS(cC) * e2;
        if (discrete) {
            t.discrete = true;
            t.alphaMax = c.alphaMax;
            // shaping rows: the paper's rate gamma_d per period on the nominal model
            t.keep = S(1) - c.gammaD;
            // safety rows: the continuous rate gamma over one period, keep e^{-gamma Ts}; both
            // curves have the slope gamma at the boundary (a double pole at -gamma, as an ECBF
            // with p1 = gamma). Ts from the model: G_01 = sinh(sqrt(a) Ts) / sqrt(a).
            const S sa0 = aC > S(0) ? std::sqrt(aC) : S(0);
            const S ts = sa0 > S(0) ? std::log(sa0 * c.G(0, 1) + std::sqrt(S(1) + sa0 * sa0 * c.G(0, 1) * c.G(0, 1))) / sa0
                                    : c.G(0, 1);
            t.keepR = std::exp(-c.gamma * ts);
            const S p1d = c.gamma;
            t.p1 = p1d;
            t.p1n = p1d;
            // shaping curve phi_n(e) = gamma e / (1 + e / e_s): speed cap v_cap = gamma e_s, so that
            // from rest the first sample's push is at most gamma_d v_cap / |H_1| = kOnsetStep
            const S vcap = kOnsetStep * absS(c.H(1)) / c.gammaD;
            const S es = vcap / p1d;
            t.ies = S(1) / es;
            t.h1a = absS(c.H(1));                         // |H_1|
            t.dk = S(1) + c.alphaMax * t.ies;
            t.kpn = c.gammaD * t.p1n;
            t.cR = p1d * (S(1) - t.keepR);
            const S ih1p = S(1) / (absS(c.H(1)) + p1d * absS(c.H(0))); // 1 / (|H_1| + gamma |H_0|)
            t.p1h0a = t.p1n * absS(c.H(0));
            // a1 = (G_1 + H_1 rho e_3)'x, b1 = (G_0 - e_1 + H_0 rho e_3)'x (v-form), each with the
            // estimator's mean error (x_true ~ x_hat + meanError); the linear forms of the tick:
            // y = gamma b1 + a1 - kappa x1, a1n = a1 - keep x1, pb1 = gamma b1
            {
                const Vec3<S> me = c.robust ? c.meanError : Vec3<S>::Zero();
                Vec3<S> qa;
                qa << c.G(1, 0), c.G(1, 1), c.G(1, 2) + c.H(1) * rho;
                Vec3<S> qb;
                qb << c.G(0, 0) - S(1), c.G(0, 1), c.G(0, 2) + c.H(0) * rho;
                const Vec3<S> g0 = c.G.row(0).transpose();
                const Vec3<S> g1 = c.G.row(1).transpose();
                const S ca = g1.dot(me);          // mean error's share of a1
                const S cb = g0.dot(me) - me(0);  // ... of b1
                t.qn0 = qa(0);
                t.qn1 = qa(1) - t.keep;
                t.qn2 = qa(2);
                t.cn = ca - t.keep * me(1);
                t.qp0 = t.p1n * qb(0);
                t.qp1 = t.p1n * qb(1);
                t.qp2 = t.p1n * qb(2);
                t.cp = t.p1n * cb;
                // y = gamma b1 + a1 - kappa x1 = pb1 + a1n + (keep - kappa) x1 + (gamma - p1n) b1
                // (p1n = gamma), plus the mean error's: -kappa me1 + keep me1; wR = cR x0 + y
                t.wy0 = t.cR;
                t.wy1 = t.keep - t.keepR;
                t.wyc = (t.keep - t.keepR) * me(1);
            }
            t.kam = t.kpn * c.alphaMax;
            t.cRam = t.cR * c.alphaMax;
            // a constant alpha_ddot error d over one period moves alpha_dot by d sinh(sqrt(a) Ts) /
            // sqrt(a) = d G_01 and alpha by d (cosh(sqrt(a) Ts) - 1) / a = d (G_00 - 1) / a; B1 by
            // at most d (G_01 + p1 (G_00 - 1) / a) since 0 < phi' <= p1. An angle error moves
            // alpha_dot_{k+1} by G_10 and e_{k+1} by G_00 of it.
            const S fa = (aC > S(0)) ? (c.G(0, 0) - S(1)) / aC : S(0);
            const S fMax = c.G(0, 1) + p1d * absS(fa);
            t.fma = fMax * mA;
            t.fmc = fMax * mC;
            t.fmk = fMax * mK + angleSpread * (absS(c.G(1, 0)) + p1d * absS(c.G(0, 0) - t.keepR));
            t.ihiR = ih1p / c.betaHi;
            t.iloR = ih1p / c.betaLo;
            t.betaNeg = true;
            return;
        }
        // continuous: s (w'x + beta u_a) <= K0 (see above), in v-form w~ = w + beta rho e_3
        const S g = c.gamma;
        Eigen::Matrix<S, 1, 3> w = r + (c.p1 + g) * a0;
        w(0) += c.p1 * g;
        const S beta = betaC;
        const S k0 = c.p1 * g * c.alphaMax;
        t.wt0 = w(0);
        t.wt1 = w(1);
        t.wt2 = w(2) + beta * rho;
        const S ab = absS(beta);
        t.betaNeg = beta < S(0);
        t.ihi = ab > S(0) ? S(1) / (ab * c.betaHi) : S(0);
        t.ilo = ab > S(0) ? S(1) / (ab * c.betaLo) : S(0);
        t.ma = mA;
        t.mc = mC;
        const Vec3<S> wv = w.transpose();
        const S mConst = angleSpread * absS(wv(0)) + mK;
        const S meanShift = c.robust ? wv.dot(c.meanError) : S(0); // the upper side loses it
        t.kkUp = k0 - mConst - meanShift;
        t.kkDown = k0 - mConst + meanShift;
    }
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
        prepareEcbf();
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
    EcbfTerms m_ecbf{};
};

} // namespace rwp::control
