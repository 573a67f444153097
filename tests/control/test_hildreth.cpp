// Hildreth's QP: the solution is the minimum-norm change of u_nom that satisfies A u <= b.
// Checked against the closed form for one constraint and against brute force (grid search for a
// scalar input, active-set enumeration for two inputs) for several.
#include "core/control/hildreth.hpp"
#include "test_util.hpp"

#include <Eigen/LU>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using rwp::control::QpStatus;
using rwp::control::solveHildreth;
using rwp::control::solveHildrethN;

namespace {

constexpr double kTol = 1e-10;
constexpr int kMaxIter = 10000;

} // namespace

TEST(Hildreth, OneConstraintMatchesClosedForm) {
    rwptest::Random rnd(1);
    int active = 0;
    for (int trial = 0; trial < 2000; ++trial) {
        const double a = rnd.uniform(-3.0, 3.0);
        const double b = rnd.uniform(-2.0, 2.0);
        const double uNom = rnd.uniform(-3.0, 3.0);
        Eigen::Matrix<double, 1, 1> A;
        Eigen::Matrix<double, 1, 1> B;
        A << a;
        B << b;
        const auto r = solveHildreth<double, 1>(uNom, A, B, kMaxIter, kTol);
        ASSERT_EQ(r.status, QpStatus::Solved);
        // Projection onto the half-line {a u <= b}: u = u_nom - max(0, a u_nom - b) / a.
        const double expected = uNom - std::max(0.0, a * uNom - b) / a;
        EXPECT_NEAR(r.u, expected, 1e-9) << "a=" << a << " b=" << b << " uNom=" << uNom;
        EXPECT_LE(a * r.u - b, 1e-9 * std::fabs(a));
        active += r.active() ? 1 : 0;
        if (a * uNom <= b) {
            EXPECT_EQ(r.u, uNom);
            EXPECT_EQ(r.iterations, 0);
            EXPECT_FALSE(r.active());
        }
    }
    EXPECT_GT(active, 200); // both branches were exercised
    EXPECT_LT(active, 1800);
}

TEST(Hildreth, ScalarSeveralConstraintsMatchesGridSearch) {
    rwptest::Random rnd(2);
    int solved = 0;
    for (int trial = 0; trial < 300; ++trial) {
        Eigen::Matrix<double, 4, 1> a;
        Eigen::Matrix<double, 4, 1> b;
        for (int i = 0; i < 4; ++i) {
            // |a| >= 0.2 keeps every bound b/a inside the grid
            a(i) = (rnd.uniform(0.0, 1.0) < 0.5 ? -1.0 : 1.0) * rnd.uniform(0.2, 2.0);
            b(i) = rnd.uniform(-1.0, 2.0);
        }
        const double uNom = rnd.uniform(-3.0, 3.0);
        const auto r = solveHildreth<double, 4>(uNom, a, b, kMaxIter, kTol);
        // Brute force: the feasible grid point closest to u_nom (grid step 1e-4 on [-20, 20]).
        double best = std::numeric_limits<double>::quiet_NaN();
        constexpr double kStep = 1e-4;
        for (int k = -200000; k <= 200000; ++k) {
            const double u = kStep * static_cast<double>(k);
            bool ok = true;
            for (int i = 0; i < 4 && ok; ++i) {
                ok = a(i) * u <= b(i);
            }
            if (ok && (std::isnan(best) || std::fabs(u - uNom) < std::fabs(best - uNom))) {
                best = u;
            }
        }
        if (std::isnan(best)) {
            EXPECT_EQ(r.status, QpStatus::Infeasible) << "trial " << trial;
            continue;
        }
        ASSERT_EQ(r.status, QpStatus::Solved) << "trial " << trial;
        ++solved;
        EXPECT_NEAR(r.u, best, 2e-4) << "trial " << trial;
        for (int i = 0; i < 4; ++i) {
            EXPECT_LE(a(i) * r.u - b(i), 1e-8 * std::fabs(a(i)));
        }
    }
    EXPECT_GT(solved, 30);
}

namespace {

/// Brute force for 2 inputs: enumerate active sets of size 0, 1, 2, keep the feasible candidate
/// closest to u_nom.
template <int NC>
bool bruteForce2(const Eigen::Vector2d& uNom, const Eigen::Matrix<double, NC, 2>& A,
                 const Eigen::Matrix<double, NC, 1>& b, Eigen::Vector2d& best) {
    bool found = false;
    auto consider = [&](const Eigen::Vector2d& u) {
        for (int i = 0; i < NC; ++i) {
            if (A.row(i).dot(u) - b(i) > 1e-9) {
                return;
            }
        }
        if (!found || (u - uNom).norm() < (best - uNom).norm()) {
            best = u;
            found = true;
        }
    };
    consider(uNom);
    for (int i = 0; i < NC; ++i) {
        const Eigen::RowVector2d ai = A.row(i);
        consider(uNom - ai.transpose() * (ai.dot(uNom) - b(i)) / ai.squaredNorm());
        for (int j = i + 1; j < NC; ++j) {
            Eigen::Matrix2d M;
            M.row(0) = A.row(i);
            M.row(1) = A.row(j);
            if (std::fabs(M.determinant()) < 1e-9) {
                continue;
            }
            consider(M.inverse() * Eigen::Vector2d(b(i), b(j)));
        }
    }
    return found;
}

} // namespace

TEST(Hildreth, TwoInputsMatchActiveSetEnumeration) {
    rwptest::Random rnd(3);
    for (int trial = 0; trial < 500; ++trial) {
        Eigen::Matrix<double, 5, 2> A;
        Eigen::Matrix<double, 5, 1> b;
        // A known interior point p makes every problem feasible.
        const Eigen::Vector2d p(rnd.uniform(-1.0, 1.0), rnd.uniform(-1.0, 1.0));
        for (int i = 0; i < 5; ++i) {
            A(i, 0) = rnd.uniform(-1.0, 1.0);
            A(i, 1) = rnd.uniform(-1.0, 1.0);
            b(i) = A.row(i).dot(p) + rnd.uniform(0.01, 1.0);
        }
        const Eigen::Vector2d uNom(rnd.uniform(-4.0, 4.0), rnd.uniform(-4.0, 4.0));
        const auto r = solveHildrethN<double, 2, 5>(uNom, A, b, 100000, 1e-12);
        Eigen::Vector2d best = Eigen::Vector2d::Zero();
        ASSERT_TRUE(bruteForce2<5>(uNom, A, b, best));
        ASSERT_EQ(r.status, QpStatus::Solved) << "trial " << trial;
        EXPECT_NEAR((r.u - best).norm(), 0.0, 1e-6) << "trial " << trial;
        for (int i = 0; i < 5; ++i) {
            EXPECT_LE(A.row(i).dot(r.u) - b(i), 1e-6 * A.row(i).norm());
        }
    }
}

TEST(Hildreth, DetectsInconsistentScalarConstraints) {
    Eigen::Matrix<double, 2, 1> a(1.0, -1.0);
    Eigen::Matrix<double, 2, 1> b(0.2, -0.5); // u <= 0.2 and u >= 0.5
    const auto r = solveHildreth<double, 2>(0.0, a, b, 100, 1e-9);
    EXPECT_EQ(r.status, QpStatus::Infeasible);
}

TEST(Hildreth, ZeroRowIsIgnoredOrInconsistent) {
    Eigen::Matrix<double, 2, 1> a(0.0, 1.0);
    Eigen::Matrix<double, 2, 1> b(0.5, 0.3); // 0 <= 0.5 holds; u <= 0.3
    auto r = solveHildreth<double, 2>(1.0, a, b, 100, 1e-9);
    EXPECT_EQ(r.status, QpStatus::Solved);
    EXPECT_NEAR(r.u, 0.3, 1e-12);
    EXPECT_EQ(r.activeMask, 2U);
    b(0) = -0.1; // 0 <= -0.1 is false whatever u
    r = solveHildreth<double, 2>(1.0, a, b, 100, 1e-9);
    EXPECT_EQ(r.status, QpStatus::Infeasible);
}

TEST(Hildreth, NonFiniteInputGivesZeroAndStatus) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    Eigen::Matrix<double, 2, 1> a(1.0, -1.0);
    Eigen::Matrix<double, 2, 1> b(1.0, 1.0);
    auto r = solveHildreth<double, 2>(nan, a, b, 100, 1e-9);
    EXPECT_EQ(r.status, QpStatus::NonFinite);
    EXPECT_EQ(r.u, 0.0);
    a(0) = inf;
    r = solveHildreth<double, 2>(0.5, a, b, 100, 1e-9);
    EXPECT_EQ(r.status, QpStatus::NonFinite);
    EXPECT_EQ(r.u, 0.0);
    a(0) = 1.0;
    b(1) = nan;
    r = solveHildreth<double, 2>(0.5, a, b, 100, 1e-9);
    EXPECT_EQ(r.status, QpStatus::NonFinite);
    EXPECT_EQ(r.u, 0.0);
}

TEST(Hildreth, IterationLimitIsReported) {
    // Two constraints at an acute angle, both violated: one Gauss-Seidel sweep is not enough.
    Eigen::Matrix<double, 2, 2> A;
    A << 1.0, 0.2, 1.0, -0.2;
    Eigen::Matrix<double, 2, 1> b(0.0, 0.0);
    const Eigen::Vector2d uNom(1.0, 0.1);
    const auto limited = solveHildrethN<double, 2, 2>(uNom, A, b, 1, 1e-12);
    EXPECT_EQ(limited.status, QpStatus::IterationLimit);
    EXPECT_EQ(limited.iterations, 1);
    const auto full = solveHildrethN<double, 2, 2>(uNom, A, b, 10000, 1e-12);
    EXPECT_EQ(full.status, QpStatus::Solved);
    EXPECT_GT(full.iterations, 1);
    EXPECT_NEAR(full.u(0), 0.0, 1e-9);
    EXPECT_NEAR(full.u(1), 0.0, 1e-9);
}

TEST(Hildreth, FloatAgreesWithDouble) {
    rwptest::Random rnd(4);
    for (int trial = 0; trial < 500; ++trial) {
        Eigen::Matrix<double, 3, 1> a(rnd.uniform(-2.0, 2.0), 1.0, -1.0);
        Eigen::Matrix<double, 3, 1> b(rnd.uniform(-1.0, 1.0), 1.0, 1.0);
        const double uNom = rnd.uniform(-2.0, 2.0);
        const auto rd = solveHildreth<double, 3>(uNom, a, b, 50, 1e-9);
        const auto rf = solveHildreth<float, 3>(static_cast<float>(uNom), a.cast<float>(),
                                                b.cast<float>(), 50, 1e-6f);
        ASSERT_EQ(rd.status, rf.status) << "trial " << trial;
        if (rd.status == QpStatus::Solved) {
            EXPECT_NEAR(static_cast<double>(rf.u), rd.u, 1e-5) << "trial " << trial;
        }
    }
}

TEST(Hildreth, ScalarSolverGivesWhatTheIteratedSweepsGive) {
    // The scalar solver evaluates its Gauss-Seidel sweeps in closed form; the generic solver
    // (solveHildrethN with one input) iterates them. Same problems, including the robust
    // continuous row's shape (a +- c, plus the +-1 input bounds), a sweep limit of 1, float and
    // double: the same status, sweeps, active rows and solution.
    rwptest::Random rnd(11);
    int active = 0;
    int limited = 0;
    for (int trial = 0; trial < 4000; ++trial) {
        const double a0 = rnd.uniform(-2.0, 2.0);
        const double c = rnd.uniform(0.0, 0.5);
        const double b0 = rnd.uniform(-0.5, 1.0);
        Eigen::Matrix<double, 4, 1> a(a0 + c, a0 - c, 1.0, -1.0);
        Eigen::Matrix<double, 4, 1> b(b0, b0, 1.0, 1.0);
        const double uNom = rnd.uniform(-2.0, 2.0);
        const int maxIter = (trial % 5 == 0) ? 1 : 50;
        const double tol = (trial % 7 == 0) ? 0.5 : 1e-9;
        const auto s = solveHildreth<double, 4>(uNom, a, b, maxIter, tol);
        const auto n = solveHildrethN<double, 1, 4>(Eigen::Matrix<double, 1, 1>(uNom), a, b,
                                                    maxIter, tol);
        ASSERT_EQ(s.status, n.status) << "trial " << trial;
        if (s.status == QpStatus::Infeasible) {
            continue;
        }
        EXPECT_EQ(s.iterations, n.iterations) << "trial " << trial;
        EXPECT_EQ(s.activeMask, n.activeMask) << "trial " << trial;
        EXPECT_NEAR(s.u, n.u(0), 1e-12) << "trial " << trial;
        active += s.active() ? 1 : 0;
        limited += s.status == QpStatus::IterationLimit ? 1 : 0;

        // float: a tolerance float resolves (qp_tolerance defaults to 1e-5); below ~1e-7 the
        // iterated float sweeps can oscillate in the last bit, the closed form does not
        const float tolF = std::max(static_cast<float>(tol), 1e-6f);
        const auto sf = solveHildreth<float, 4>(static_cast<float>(uNom), a.cast<float>(),
                                                b.cast<float>(), maxIter, tolF);
        const auto nf = solveHildrethN<float, 1, 4>(
            Eigen::Matrix<float, 1, 1>(static_cast<float>(uNom)), a.cast<float>(), b.cast<float>(),
            maxIter, tolF);
        ASSERT_EQ(sf.status, nf.status) << "trial " << trial;
        if (sf.status != QpStatus::Infeasible) {
            EXPECT_EQ(sf.iterations, nf.iterations) << "trial " << trial;
            EXPECT_NEAR(static_cast<double>(sf.u), static_cast<double>(nf.u(0)), 1e-6)
                << "trial " << trial;
        }
    }
    EXPECT_GT(active, 500); // the bounds were hit, and some sweep limits too
    EXPECT_GT(limited, 50);
}
