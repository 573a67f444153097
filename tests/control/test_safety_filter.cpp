// The safety filter: barrier conditions (15) and (27) hold at every solved QP, the result is the
// minimum-norm change of u_nom, fallbacks are as documented, float agrees with double.
#include "core/control/paper_config.hpp"
#include "core/control/safety_filter.hpp"
#include "test_util.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>

using rwp::control::FilterConfig;
using rwp::control::FilterResult;
using rwp::control::Mode;
using rwp::control::Nominal;
using rwp::control::paperConfig;
using rwp::control::QpStatus;
using rwp::control::SafetyController;
using Vec3 = rwp::control::Vec3<double>;

namespace {

/// h(x) of eq. (32), written out again here (not taken from the implementation).
double hOf(const FilterConfig<double>& c, const Vec3& x) {
    return c.c1 * (c.alphaMax * c.alphaMax - x(0) * x(0) - c.c2 * x(1) * x(1));
}

/// dh/dt along the linear model (9) by central differences: independent of the Lie derivatives.
double hDot(const FilterConfig<double>& c, const Vec3& x, double u) {
    const Vec3 f = c.A * x + c.B * u;
    const double e = 1e-6;
    return (hOf(c, x + e * f) - hOf(c, x - e * f)) / (2.0 * e);
}

/// B_d of eq. (37) with the branch chosen by the sign of alpha_branch (eq. 38 keeps alpha_k's).
double bdOf(const FilterConfig<double>& c, double alpha, double alphaBranch) {
    return alphaBranch >= 0.0 ? c.alphaMax - alpha : c.alphaMax + alpha;
}

/// The admissible interval of the QP rows, intersected with |u| <= uMax, for the closed form.
struct Interval {
    double lo;
    double hi;
};

Interval admissible(double a, double b, double uMax) {
    Interval iv{-uMax, uMax};
    if (a > 0.0) {
        iv.hi = std::min(iv.hi, b / a);
    } else if (a < 0.0) {
        iv.lo = std::max(iv.lo, b / a);
    } else if (b < 0.0) {
        iv.lo = 1.0;
        iv.hi = -1.0;
    }
    return iv;
}

Vec3 randomState(rwptest::Random& rnd) {
    return {rnd.uniform(-0.12, 0.12), rnd.uniform(-1.5, 1.5), rnd.uniform(-60.0, 60.0)};
}

} // namespace

TEST(SafetyFilter, NominalLawsAreEq31AndEq36) {
    FilterConfig<double> c = paperConfig<double>(Mode::LqrOnly, Nominal::Continuous);
    const Vec3 x(0.01, -0.2, 3.0);
    SafetyController<double> ctrl(c);
    EXPECT_NEAR(ctrl.nominal(x, 0.05),
                -(-3.906 * 0.01 - 0.599 * -0.2 - 0.0569 * 3.0) + -3.906 * 0.05, 1e-12);
    c.nominal = Nominal::Discrete;
    ctrl.configure(c);
    EXPECT_NEAR(ctrl.nominal(x, 0.05),
                -(-3.3908 * 0.01 - 0.4475 * -0.2 - 0.0351 * 3.0) + -3.3908 * 0.05, 1e-12);
    // LqrOnly applies the saturated nominal input
    const FilterResult<double> r = ctrl.step(Vec3(0.5, 0.0, 0.0), 0.0);
    EXPECT_EQ(r.u, 1.0);
    EXPECT_TRUE(r.saturated);
    EXPECT_FALSE(r.active);
}

TEST(SafetyFilter, ContinuousBarrierConditionHoldsAndIsMinimumNorm) {
    const FilterConfig<double> c = paperConfig<double>(Mode::LqrContinuousCbf);
    const SafetyController<double> ctrl(c);
    rwptest::Random rnd(10);
    int active = 0;
    int infeasible = 0;
    for (int trial = 0; trial < 20000; ++trial) {
        const Vec3 x = randomState(rnd);
        const double uNom = rnd.uniform(-1.5, 1.5);
        const FilterResult<double> r = ctrl.filter(x, uNom);
        ASSERT_TRUE(std::isfinite(r.u));
        ASSERT_LE(std::fabs(r.u), c.uMax);
        EXPECT_NEAR(r.barrier, hOf(c, x), 1e-15);
        const auto row = ctrl.continuousConstraint(x);
        const Interval iv = admissible(row.a, row.b, c.uMax);
        if (r.status == QpStatus::Solved) {
            // eq. (15): L_f h + L_g h u + gamma h >= 0 (to the QP tolerance, scaled by |L_g h|)
            const double cond = hDot(c, x, r.u) + c.gamma * hOf(c, x);
            EXPECT_GE(cond, -1e-6 * (1.0 + std::fabs(row.a))) << "trial " << trial;
            // minimum-norm change of u_nom: the projection onto the admissible interval
            const double expected = std::min(std::max(uNom, iv.lo), iv.hi);
            EXPECT_NEAR(r.u, expected, 1e-6) << "trial " << trial;
            EXPECT_FALSE(r.fallback);
            if (r.active) {
                ++active;
                EXPECT_NEAR(cond, 0.0, 1e-5 * (1.0 + std::fabs(row.a)));
            }
        } else {
            ASSERT_EQ(r.status, QpStatus::Infeasible) << "trial " << trial;
            EXPECT_GT(iv.lo, iv.hi);
            EXPECT_TRUE(r.fallback);
            ++infeasible;
            // the fallback is the bound that best increases the barrier
            const double other = -r.u;
            EXPECT_GE(hDot(c, x, r.u), hDot(c, x, other));
            EXPECT_EQ(std::fabs(r.u), c.uMax);
        }
    }
    EXPECT_GT(active, 1000);
    EXPECT_GT(infeasible, 10);
}

TEST(SafetyFilter, DiscreteBarrierConditionEq27HoldsAndIsMinimumNorm) {
    const FilterConfig<double> c = paperConfig<double>(Mode::LqrDiscreteCbf);
    const SafetyController<double> ctrl(c);
    rwptest::Random rnd(11);
    int active = 0;
    int negativeBranchActive = 0;
    for (int trial = 0; trial < 20000; ++trial) {
        const Vec3 x = randomState(rnd);
        const double uNom = rnd.uniform(-1.5, 1.5);
        const FilterResult<double> r = ctrl.filter(x, uNom);
        ASSERT_TRUE(std::isfinite(r.u));
        ASSERT_LE(std::fabs(r.u), c.uMax);
        const double bk = bdOf(c, x(0), x(0));
        EXPECT_NEAR(r.barrier, bk, 1e-15);
        const auto row = ctrl.discreteConstraint(x);
        const Interval iv = admissible(row.a, row.b, c.uMax);
        if (r.status == QpStatus::Solved) {
            // eq. (27): B_{k+1}(x_k, u_k) - B_k + gamma_d B_k >= 0 with x_{k+1} = G x + H u (21)
            const Vec3 next = c.G * x + c.H * r.u;
            const double cond = bdOf(c, next(0), x(0)) - bk + c.gammaD * bk;
            EXPECT_GE(cond, -1e-6 * std::fabs(c.H(0))) << "trial " << trial;
            const double expected = std::min(std::max(uNom, iv.lo), iv.hi);
            EXPECT_NEAR(r.u, expected, 1e-6) << "trial " << trial;
            if (r.active) {
                ++active;
                negativeBranchActive += x(0) < 0.0 ? 1 : 0;
                EXPECT_NEAR(cond, 0.0, 1e-6);
            }
        } else {
            ASSERT_EQ(r.status, QpStatus::Infeasible) << "trial " << trial;
            EXPECT_GT(iv.lo, iv.hi);
            EXPECT_TRUE(r.fallback);
        }
    }
    EXPECT_GT(active, 1000);
    EXPECT_GT(negativeBranchActive, 300);
}

TEST(SafetyFilter, PrintedEq40IsOnlyCorrectForNegativeAlpha) {
    // Our row is derived from (27). Against the printed expansion (40): identical for alpha < 0,
    // and off by exactly 2 gamma_d B_k in b for alpha >= 0 (the sign slip).
    const FilterConfig<double> c = paperConfig<double>(Mode::LqrDiscreteCbf);
    const SafetyController<double> ctrl(c);
    for (const double alpha : {-0.05, 0.05}) {
        const Vec3 x(alpha, 0.3, -4.0);
        const auto row = ctrl.discreteConstraint(x);
        const double g1x = 1.013 * x(0) + 0.02009 * x(1) + 0.0002078 * x(2);
        const double bk = c.alphaMax - std::fabs(alpha);
        const double printedB = alpha >= 0.0
                                    ? c.alphaMax - g1x - bk - c.gammaD * bk
                                    : c.alphaMax + g1x - bk + c.gammaD * bk;
        EXPECT_NEAR(row.a, (alpha >= 0.0 ? 1.0 : -1.0) * c.H(0), 1e-15);
        if (alpha < 0.0) {
            EXPECT_NEAR(row.b, printedB, 1e-12);
        } else {
            EXPECT_NEAR(row.b - printedB, 2.0 * c.gammaD * bk, 1e-12);
        }
    }
}

TEST(SafetyFilter, InactiveConstraintKeepsNominalExactly) {
    const SafetyController<double> ctrl(paperConfig<double>(Mode::LqrContinuousCbf));
    const FilterResult<double> r = ctrl.filter(Vec3(0.0, 0.0, 0.0), 0.3);
    EXPECT_EQ(r.status, QpStatus::Solved);
    EXPECT_EQ(r.u, 0.3);
    EXPECT_EQ(r.uNom, 0.3);
    EXPECT_FALSE(r.active);
    EXPECT_EQ(r.iterations, 0);
}

TEST(SafetyFilter, CbfDisabledMeansSaturatedNominal) {
    FilterConfig<double> c = paperConfig<double>(Mode::LqrContinuousCbf);
    c.cbfEnabled = false;
    const SafetyController<double> ctrl(c);
    const Vec3 x(0.086, 2.0, 0.0); // heading out of the safe set fast
    const FilterResult<double> r = ctrl.step(x, 0.0);
    EXPECT_EQ(r.u, std::min(std::max(r.uNom, -1.0), 1.0));
    EXPECT_FALSE(r.active);
}

TEST(SafetyFilter, NonFiniteInputsGiveFallbackNeverNaN) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    for (const Mode m : {Mode::LqrOnly, Mode::LqrContinuousCbf, Mode::LqrDiscreteCbf}) {
        const SafetyController<double> ctrl(paperConfig<double>(m));
        const Vec3 bad[] = {Vec3(nan, 0.0, 0.0), Vec3(0.0, inf, 0.0), Vec3(0.0, 0.0, -inf)};
        for (const Vec3& x : bad) {
            const FilterResult<double> r = ctrl.step(x, 0.0);
            EXPECT_EQ(r.status, QpStatus::NonFinite);
            EXPECT_TRUE(r.fallback);
            EXPECT_EQ(r.u, 0.0);
            EXPECT_TRUE(std::isfinite(r.uNom));
            EXPECT_TRUE(std::isfinite(r.barrier));
        }
        const FilterResult<double> rr = ctrl.step(Vec3(0.01, 0.0, 0.0), nan);
        EXPECT_EQ(rr.status, QpStatus::NonFinite);
        EXPECT_EQ(rr.u, 0.0);
        EXPECT_TRUE(std::isfinite(rr.barrier));
        const FilterResult<double> ru = ctrl.filter(Vec3(0.01, 0.0, 0.0), inf);
        EXPECT_EQ(ru.status, QpStatus::NonFinite);
        EXPECT_EQ(ru.u, 0.0);
    }
    // Non-finite model data (e.g. a corrupted parameter) reaches the QP: still u = 0.
    FilterConfig<double> c = paperConfig<double>(Mode::LqrContinuousCbf);
    c.A(1, 0) = inf;
    const SafetyController<double> ctrl(c);
    const FilterResult<double> r = ctrl.filter(Vec3(0.05, 0.3, 1.0), 0.2);
    EXPECT_EQ(r.status, QpStatus::NonFinite);
    EXPECT_TRUE(r.fallback);
    EXPECT_EQ(r.u, 0.0);
}

TEST(SafetyFilter, IterationLimitUsesTheBarrierFallback) {
    FilterConfig<double> c = paperConfig<double>(Mode::LqrContinuousCbf);
    c.maxIterations = 1;
    c.tolerance = 1e-300; // the second pass of a sweep can never be "converged"
    const SafetyController<double> ctrl(c);
    const Vec3 x(0.08, 0.5, 0.0);
    const FilterResult<double> r = ctrl.filter(x, 1.0);
    if (r.status == QpStatus::IterationLimit) {
        EXPECT_TRUE(r.fallback);
        EXPECT_EQ(std::fabs(r.u), 1.0);
        EXPECT_GE(hDot(c, x, r.u), hDot(c, x, -r.u));
    } else {
        // a single sweep converged exactly: then it must be the exact projection
        EXPECT_EQ(r.status, QpStatus::Solved);
    }
}

TEST(SafetyFilter, FloatAgreesWithDoubleToFloatPrecision) {
    rwptest::Random rnd(12);
    for (const Mode m : {Mode::LqrOnly, Mode::LqrContinuousCbf, Mode::LqrDiscreteCbf}) {
        const SafetyController<double> cd(paperConfig<double>(m));
        const SafetyController<float> cf(paperConfig<float>(m));
        double worst = 0.0;
        int compared = 0;
        for (int trial = 0; trial < 20000; ++trial) {
            const Vec3 x(rnd.uniform(-0.1, 0.1), rnd.uniform(-1.0, 1.0), rnd.uniform(-40.0, 40.0));
            const double ref = rnd.uniform(-0.14, 0.14);
            const auto rd = cd.step(x, ref);
            const auto rf = cf.step(x.cast<float>(), static_cast<float>(ref));
            if (rd.status != QpStatus::Solved || rf.status != QpStatus::Solved) {
                continue; // feasibility can flip on the boundary; both are then fallbacks
            }
            ++compared;
            const double err = std::fabs(static_cast<double>(rf.u) - rd.u);
            // Float precision of the result: the nominal input carries a few float epsilons of
            // |K||x|; an active barrier row gives u = b / a, which carries the rounding of the
            // terms of b (L_f h, gamma h) divided by |a| = |L_g h| (or |H_1|).
            constexpr double kEps = static_cast<double>(std::numeric_limits<float>::epsilon());
            double tol = 32.0 * kEps * (1.0 + std::fabs(x(0)) * 4.0 + std::fabs(x(1)) +
                                        std::fabs(x(2)) * 0.06 + 4.0 * std::fabs(ref));
            if (rd.active) {
                const auto row = m == Mode::LqrDiscreteCbf ? cd.discreteConstraint(x)
                                                           : cd.continuousConstraint(x);
                const double h = std::fabs(row.barrier);
                const double terms = m == Mode::LqrDiscreteCbf
                                         ? 1.1 * cd.config().alphaMax + 0.1 * x.norm()
                                         : std::fabs(row.b) + 55.0 * h + 0.01 * x.squaredNorm();
                tol += 32.0 * kEps * (terms / std::fabs(row.a) + 1.0);
            }
            worst = std::max(worst, err / tol);
            EXPECT_LE(err, tol) << toString(m) << " trial " << trial;
            EXPECT_NEAR(static_cast<double>(rf.uNom), rd.uNom, 1e-5);
            EXPECT_NEAR(static_cast<double>(rf.barrier), rd.barrier, 1e-7);
        }
        EXPECT_GT(compared, 15000);
        RecordProperty(std::string("worst_error_over_tolerance_") + toString(m), std::to_string(worst));
        EXPECT_LT(worst, 1.0);
    }
}

TEST(SafetyFilter, RowTermsFollowTheConfigurationHoweverTheControllerIsMade) {
    // configure() precomputes the parameter-only terms of the rows: a default-constructed, a
    // constructed and a reconfigured controller give the rows of eq. (32) / (19) of their
    // configuration, spelled out here from the definitions.
    const FilterConfig<double> paper = paperConfig<double>(Mode::LqrContinuousCbf);
    FilterConfig<double> other = paper;
    other.gamma = 7.0;
    other.c1 = 2.0;
    other.c2 = 0.01;
    other.alphaMax = 0.05;
    SafetyController<double> reconfigured(paper);
    reconfigured.configure(other);
    const Vec3 x(0.03, -0.4, 12.0);
    auto expected = [&](const FilterConfig<double>& c) {
        const double h = c.c1 * (c.alphaMax * c.alphaMax - x(0) * x(0) - c.c2 * x(1) * x(1));
        const double g0 = -2.0 * c.c1 * x(0);
        const double g1 = -2.0 * c.c1 * c.c2 * x(1);
        const double lfh = g0 * c.A.row(0).dot(x) + g1 * c.A.row(1).dot(x);
        const double lgh = g0 * c.B(0) + g1 * c.B(1);
        return std::array<double, 3>{h, -lgh, lfh + c.gamma * h};
    };
    const FilterConfig<double> defaults{};
    for (const auto& [ctl, cfg] :
         {std::pair{SafetyController<double>(), defaults}, std::pair{SafetyController<double>(paper), paper},
          std::pair{reconfigured, other}}) {
        const auto row = ctl.continuousConstraint(x);
        const auto e = expected(cfg);
        EXPECT_NEAR(row.barrier, e[0], 1e-12);
        EXPECT_NEAR(ctl.barrier(x), e[0], 1e-12);
        EXPECT_NEAR(row.a, e[1], 1e-12);
        EXPECT_NEAR(row.b, e[2], 1e-9 * (1.0 + std::fabs(e[2])));
    }
}
