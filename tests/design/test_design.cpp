/// Properties of the design solvers on systems other than the pendulum: Riccati residuals,
/// closed-loop stability, the continuous limit of the discrete design, and the error paths.

#include "core/design/design.hpp"

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>

namespace {

using Eigen::MatrixXd;
using rwp::design::DesignError;

/// Deterministic pseudo-random matrices (splitmix64 -> uniform [-1, 1)).
class TestRng {
public:
    explicit TestRng(std::uint64_t seed) : m_state(seed) {}
    double uniform() {
        std::uint64_t z = (m_state += 0x9E3779B97F4A7C15ull);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
        z ^= z >> 31;
        return static_cast<double>(z >> 11) * 0x1.0p-52 - 1.0;
    }
    MatrixXd matrix(Eigen::Index r, Eigen::Index c, double scale) {
        MatrixXd M(r, c);
        for (Eigen::Index i = 0; i < M.size(); ++i) {
            M(i) = scale * uniform();
        }
        return M;
    }

private:
    std::uint64_t m_state;
};

double maxAbs(const MatrixXd& M) { return M.cwiseAbs().maxCoeff(); }

MatrixXd careResidual(const MatrixXd& A, const MatrixXd& B, const MatrixXd& Q, const MatrixXd& R,
                      const MatrixXd& P) {
    return A.transpose() * P + P * A - P * B * R.inverse() * B.transpose() * P + Q;
}

MatrixXd dareResidual(const MatrixXd& G, const MatrixXd& H, const MatrixXd& Q, const MatrixXd& R,
                      const MatrixXd& P) {
    return Q + G.transpose() * P * G -
           G.transpose() * P * H * (R + H.transpose() * P * H).inverse() * H.transpose() * P * G -
           P;
}

double spectralAbscissa(const MatrixXd& M) {
    const Eigen::VectorXcd ev = Eigen::EigenSolver<MatrixXd>(M, false).eigenvalues();
    double m = -std::numeric_limits<double>::infinity();
    for (Eigen::Index i = 0; i < ev.size(); ++i) {
        m = std::max(m, ev(i).real());
    }
    return m;
}

double spectralRadius(const MatrixXd& M) {
    const Eigen::VectorXcd ev = Eigen::EigenSolver<MatrixXd>(M, false).eigenvalues();
    double m = 0.0;
    for (Eigen::Index i = 0; i < ev.size(); ++i) {
        m = std::max(m, std::abs(ev(i)));
    }
    return m;
}

TEST(Expm, RotationGeneratorGivesRotation) {
    for (double t : {0.1, 1.0, 10.0, 123.4}) {
        MatrixXd W(2, 2);
        W << 0.0, -t, t, 0.0;
        const MatrixXd E = rwp::design::expm(W);
        EXPECT_NEAR(E(0, 0), std::cos(t), 1e-10 * std::max(1.0, t));
        EXPECT_NEAR(E(1, 0), std::sin(t), 1e-10 * std::max(1.0, t));
        EXPECT_NEAR(E(0, 1), -std::sin(t), 1e-10 * std::max(1.0, t));
    }
}

TEST(Expm, DiagonalizableMatchesEigenDecomposition) {
    TestRng rng(7);
    for (int trial = 0; trial < 20; ++trial) {
        const MatrixXd S = rng.matrix(4, 4, 1.0) + 4.0 * MatrixXd::Identity(4, 4);
        const Eigen::Vector4d d(-3.0 * rng.uniform(), 2.0 * rng.uniform(), 5.0 * rng.uniform(),
                                -8.0 * rng.uniform());
        const MatrixXd M = S * d.asDiagonal() * S.inverse();
        const MatrixXd expected = S * d.array().exp().matrix().asDiagonal() * S.inverse();
        EXPECT_LT(maxAbs(rwp::design::expm(M) - expected), 1e-9 * std::max(1.0, maxAbs(expected)));
    }
}

TEST(C2d, DoubleIntegratorHasClosedForm) {
    MatrixXd A(2, 2);
    A << 0, 1, 0, 0;
    MatrixXd B(2, 1);
    B << 0, 1;
    const double Ts = 0.05;
    const auto d = rwp::design::c2dZoh(A, B, Ts);
    EXPECT_NEAR(d.G(0, 1), Ts, 1e-15);
    EXPECT_NEAR(d.H(0), Ts * Ts / 2.0, 1e-15);
    EXPECT_NEAR(d.H(1), Ts, 1e-15);
    EXPECT_DOUBLE_EQ(d.Ts, Ts);
}

TEST(Lqr, RandomSystemsHaveZeroResidualAndStableLoop) {
    TestRng rng(2024);
    int solved = 0;
    for (int trial = 0; trial < 40; ++trial) {
        const Eigen::Index n = 2 + trial % 5;
        const Eigen::Index m = 1 + trial % 2;
        const MatrixXd A = rng.matrix(n, n, 2.0);
        const MatrixXd B = rng.matrix(n, m, 1.0);
        const MatrixXd L = rng.matrix(n, n, 1.0);
        const MatrixXd Q = L * L.transpose() + 0.01 * MatrixXd::Identity(n, n);
        const MatrixXd R = (0.5 + std::abs(rng.uniform())) * MatrixXd::Identity(m, m);
        const auto r = rwp::design::lqr(A, B, Q, R);
        EXPECT_LT(maxAbs(careResidual(A, B, Q, R, r.P)), 1e-8 * std::max(1.0, maxAbs(r.P)));
        EXPECT_LT(spectralAbscissa(A - B * r.K), 0.0) << "trial " << trial;
        EXPECT_GE(Eigen::SelfAdjointEigenSolver<MatrixXd>(r.P).eigenvalues().minCoeff(), -1e-9);
        ++solved;
    }
    EXPECT_EQ(solved, 40);
}

TEST(Dlqr, RandomSystemsHaveZeroResidualAndStableLoop) {
    TestRng rng(99);
    for (int trial = 0; trial < 40; ++trial) {
        const Eigen::Index n = 2 + trial % 5;
        const Eigen::Index m = 1 + trial % 2;
        const MatrixXd G = rng.matrix(n, n, 1.2);
        const MatrixXd H = rng.matrix(n, m, 1.0);
        const MatrixXd L = rng.matrix(n, n, 1.0);
        const MatrixXd Q = L * L.transpose() + 0.01 * MatrixXd::Identity(n, n);
        const MatrixXd R = (0.5 + std::abs(rng.uniform())) * MatrixXd::Identity(m, m);
        const auto r = rwp::design::dlqr(G, H, Q, R);
        EXPECT_LT(maxAbs(dareResidual(G, H, Q, R, r.P)), 1e-8 * std::max(1.0, maxAbs(r.P)));
        EXPECT_LT(spectralRadius(G - H * r.K), 1.0) << "trial " << trial;
    }
}

TEST(Dlqr, ApproachesLqrAsTsGoesToZero) {
    // J_d = sum x'(Q Ts)x + u'(R Ts)u approximates the continuous cost, so K_d -> K.
    MatrixXd A(3, 3);
    A << 0, 1, 0, 4, -0.5, 0.3, -4, 0.2, -2;
    MatrixXd B(3, 1);
    B << 0, -2, 9;
    const MatrixXd Q = MatrixXd::Identity(3, 3);
    const MatrixXd R = MatrixXd::Constant(1, 1, 2.0);
    const MatrixXd K = rwp::design::lqr(A, B, Q, R).K;
    double previous = std::numeric_limits<double>::infinity();
    for (double Ts : {0.1, 0.01, 0.001, 0.0001}) {
        const auto d = rwp::design::c2dZoh(A, B, Ts);
        const MatrixXd Kd = rwp::design::dlqr(d.G, d.H, Q * Ts, R * Ts).K;
        const double err = maxAbs(Kd - K) / maxAbs(K);
        EXPECT_LT(err, previous) << "Ts " << Ts;
        previous = err;
    }
    EXPECT_LT(previous, 1e-3);
}

TEST(DesignErrors, NonStabilizablePairIsRejected) {
    MatrixXd A(2, 2);
    A << 1, 0, 0, -1; // unstable mode on x1
    MatrixXd B(2, 1);
    B << 0, 1; // ... which the input cannot reach
    const MatrixXd Q = MatrixXd::Identity(2, 2);
    const MatrixXd R = MatrixXd::Identity(1, 1);
    EXPECT_THROW((void)rwp::design::lqr(A, B, Q, R), DesignError);
    MatrixXd G(2, 2);
    G << 1.5, 0, 0, 0.5;
    EXPECT_THROW((void)rwp::design::dlqr(G, B, Q, R), DesignError);
}

TEST(DesignErrors, BadWeightsAreRejectedWithTheirName) {
    MatrixXd A(2, 2);
    A << 0, 1, 2, 0;
    MatrixXd B(2, 1);
    B << 0, 1;
    MatrixXd Qbad(2, 2);
    Qbad << 1, 0, 0, -1;
    const MatrixXd Q = MatrixXd::Identity(2, 2);
    const MatrixXd R = MatrixXd::Identity(1, 1);
    try {
        (void)rwp::design::lqr(A, B, Qbad, R);
        FAIL();
    } catch (const DesignError& e) {
        EXPECT_NE(std::string(e.what()).find("Q must be positive semi-definite"), std::string::npos);
    }
    try {
        (void)rwp::design::lqr(A, B, Q, -R);
        FAIL();
    } catch (const DesignError& e) {
        EXPECT_NE(std::string(e.what()).find("R must be positive definite"), std::string::npos);
    }
    EXPECT_THROW((void)rwp::design::lqr(A, B, Q, MatrixXd::Zero(1, 1)), DesignError);
    MatrixXd Qasym(2, 2);
    Qasym << 1, 0.5, 0, 1;
    EXPECT_THROW((void)rwp::design::lqr(A, B, Qasym, R), DesignError);
}

TEST(DesignErrors, NonFiniteAndMisshapenInputAreRejected) {
    MatrixXd A(2, 2);
    A << 0, 1, 2, 0;
    MatrixXd B(2, 1);
    B << 0, 1;
    const MatrixXd Q = MatrixXd::Identity(2, 2);
    const MatrixXd R = MatrixXd::Identity(1, 1);
    MatrixXd Anan = A;
    Anan(1, 0) = std::numeric_limits<double>::quiet_NaN();
    EXPECT_THROW((void)rwp::design::lqr(Anan, B, Q, R), DesignError);
    EXPECT_THROW((void)rwp::design::c2dZoh(Anan, B, 0.01), DesignError);
    EXPECT_THROW((void)rwp::design::expm(Anan), DesignError);
    MatrixXd Binf = B;
    Binf(1) = std::numeric_limits<double>::infinity();
    EXPECT_THROW((void)rwp::design::dlqr(A, Binf, Q, R), DesignError);
    EXPECT_THROW((void)rwp::design::lqr(A, MatrixXd::Ones(3, 1), Q, R), DesignError);
    EXPECT_THROW((void)rwp::design::lqr(A, B, MatrixXd::Identity(3, 3), R), DesignError);
    EXPECT_THROW((void)rwp::design::c2dZoh(A, B, 0.0), DesignError);
    EXPECT_THROW((void)rwp::design::c2dZoh(A, B, -0.01), DesignError);
    EXPECT_THROW((void)rwp::design::c2dZoh(A, B, std::numeric_limits<double>::quiet_NaN()),
                 DesignError);
}

TEST(DesignErrors, ImaginaryAxisHamiltonianReportsNonConvergence) {
    // Undamped oscillator with Q = 0: modes on the imaginary axis are not detectable, so no
    // stabilizing solution exists (the Hamiltonian has eigenvalues on the imaginary axis).
    MatrixXd A(2, 2);
    A << 0, 1, -1, 0;
    MatrixXd B(2, 1);
    B << 0, 1;
    EXPECT_THROW((void)rwp::design::lqr(A, B, MatrixXd::Zero(2, 2), MatrixXd::Identity(1, 1)),
                 DesignError);
}

} // namespace
