#include "core/design/design.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/QR>

#include <algorithm>
#include <cmath>
#include <complex>
#include <sstream>

namespace rwp::design {
namespace {

using Eigen::MatrixXd;

[[noreturn]] void fail(const std::string& what) { throw DesignError(what); }

void requireFinite(const MatrixXd& M, const char* name) {
    if (M.size() == 0) {
        fail(std::string(name) + " is empty");
    }
    if (!M.allFinite()) {
        fail(std::string(name) + " contains a non-finite entry (NaN or Inf)");
    }
}

void requireSquare(const MatrixXd& M, const char* name) {
    if (M.rows() != M.cols()) {
        std::ostringstream os;
        os << name << " must be square, got " << M.rows() << "x" << M.cols();
        fail(os.str());
    }
}

void requireRows(const MatrixXd& M, Eigen::Index rows, const char* name, const char* ref) {
    if (M.rows() != rows) {
        std::ostringstream os;
        os << name << " has " << M.rows() << " rows but " << ref << " needs " << rows;
        fail(os.str());
    }
}

double scaleOf(const MatrixXd& M) { return std::max(1.0, M.cwiseAbs().maxCoeff()); }

void requireSymmetric(const MatrixXd& M, const char* name) {
    if ((M - M.transpose()).cwiseAbs().maxCoeff() > 1e-10 * scaleOf(M)) {
        fail(std::string(name) + " must be symmetric");
    }
}

void requirePsd(const MatrixXd& Q, const char* name) {
    requireSymmetric(Q, name);
    const double minEig = Eigen::SelfAdjointEigenSolver<MatrixXd>(Q).eigenvalues().minCoeff();
    if (minEig < -1e-12 * scaleOf(Q)) {
        std::ostringstream os;
        os << name << " must be positive semi-definite (smallest eigenvalue " << minEig << ")";
        fail(os.str());
    }
}

void requirePd(const MatrixXd& R, const char* name) {
    requireSymmetric(R, name);
    const double minEig = Eigen::SelfAdjointEigenSolver<MatrixXd>(R).eigenvalues().minCoeff();
    if (!(minEig > 0.0)) {
        std::ostringstream os;
        os << name << " must be positive definite (smallest eigenvalue " << minEig << ")";
        fail(os.str());
    }
}

/// PBH test: every mode that needs stabilizing (unstable(lambda) true) must be controllable.
template <typename Pred>
void requireStabilizable(const MatrixXd& A, const MatrixXd& B, Pred unstable, const char* what) {
    const Eigen::Index n = A.rows();
    const Eigen::VectorXcd lambda = Eigen::EigenSolver<MatrixXd>(A, false).eigenvalues();
    for (Eigen::Index i = 0; i < lambda.size(); ++i) {
        if (!unstable(lambda(i))) {
            continue;
        }
        Eigen::MatrixXcd pbh(n, n + B.cols());
        pbh.leftCols(n) = A.cast<std::complex<double>>() -
                          lambda(i) * Eigen::MatrixXcd::Identity(n, n);
        pbh.rightCols(B.cols()) = B.cast<std::complex<double>>();
        Eigen::ColPivHouseholderQR<Eigen::MatrixXcd> qr(pbh.transpose());
        qr.setThreshold(1e-10);
        if (qr.rank() < n) {
            std::ostringstream os;
            os << "the pair is not stabilizable: " << what << " eigenvalue " << lambda(i)
               << " is not controllable";
            fail(os.str());
        }
    }
}

/// Solves A'X + XA + C = 0 (small n: Kronecker form).
MatrixXd solveLyapunov(const MatrixXd& A, const MatrixXd& C) {
    const Eigen::Index n = A.rows();
    const MatrixXd I = MatrixXd::Identity(n, n);
    MatrixXd L(n * n, n * n);
    // vec(A'X + XA) = (I kron A' + A' kron I) vec(X)
    for (Eigen::Index i = 0; i < n; ++i) {
        for (Eigen::Index j = 0; j < n; ++j) {
            L.block(i * n, j * n, n, n) = I(i, j) * A.transpose() + A(j, i) * I;
        }
    }
    const Eigen::VectorXd c = Eigen::Map<const Eigen::VectorXd>(C.data(), n * n);
    const Eigen::VectorXd x = L.fullPivLu().solve(-c);
    MatrixXd X = Eigen::Map<const MatrixXd>(x.data(), n, n);
    return 0.5 * (X + X.transpose());
}

MatrixXd careResidual(const MatrixXd& A, const MatrixXd& B, const MatrixXd& Q,
                      const MatrixXd& R, const MatrixXd& P) {
    return A.transpose() * P + P * A - P * B * R.ldlt().solve(B.transpose() * P) + Q;
}

MatrixXd dareResidual(const MatrixXd& G, const MatrixXd& H, const MatrixXd& Q,
                      const MatrixXd& R, const MatrixXd& P) {
    const MatrixXd S = R + H.transpose() * P * H;
    return Q + G.transpose() * P * G -
           G.transpose() * P * H * S.ldlt().solve(H.transpose() * P * G) - P;
}

double maxAbs(const MatrixXd& M) { return M.cwiseAbs().maxCoeff(); }

void checkInputs(const MatrixXd& A, const MatrixXd& B, const MatrixXd& Q, const MatrixXd& R,
                 const char* aName, const char* bName) {
    requireFinite(A, aName);
    requireFinite(B, bName);
    requireFinite(Q, "Q");
    requireFinite(R, "R");
    requireSquare(A, aName);
    requireRows(B, A.rows(), bName, aName);
    requireSquare(Q, "Q");
    requireRows(Q, A.rows(), "Q", aName);
    requireSquare(R, "R");
    requireRows(R, B.cols(), "R", bName);
    requirePsd(Q, "Q");
    requirePd(R, "R");
}

} // namespace

MatrixXd expm(const MatrixXd& M) {
    requireFinite(M, "matrix");
    requireSquare(M, "matrix");
    // Higham (2005): Pade(13) with scaling and squaring.
    static constexpr double kB[14] = {64764752532480000.0, 32382376266240000.0,
                                      7771770303897600.0,  1187353796428800.0,
                                      129060195264000.0,   10559470521600.0,
                                      670442572800.0,      33522128640.0,
                                      1323241920.0,        40840800.0,
                                      960960.0,            16380.0,
                                      182.0,               1.0};
    constexpr double kTheta13 = 5.371920351148152;
    const Eigen::Index n = M.rows();
    const double norm1 = M.cwiseAbs().colwise().sum().maxCoeff();
    int s = 0;
    if (norm1 > kTheta13) {
        s = static_cast<int>(std::ceil(std::log2(norm1 / kTheta13)));
    }
    const MatrixXd X = M / std::ldexp(1.0, s);
    const MatrixXd I = MatrixXd::Identity(n, n);
    const MatrixXd X2 = X * X;
    const MatrixXd X4 = X2 * X2;
    const MatrixXd X6 = X4 * X2;
    const MatrixXd U =
        X * (X6 * (kB[13] * X6 + kB[11] * X4 + kB[9] * X2) + kB[7] * X6 + kB[5] * X4 +
             kB[3] * X2 + kB[1] * I);
    const MatrixXd V = X6 * (kB[12] * X6 + kB[10] * X4 + kB[8] * X2) + kB[6] * X6 +
                       kB[4] * X4 + kB[2] * X2 + kB[0] * I;
    MatrixXd E = (V - U).partialPivLu().solve(V + U);
    for (int i = 0; i < s; ++i) {
        E = E * E;
    }
    return E;
}

DiscreteModel c2dZoh(const MatrixXd& A, const MatrixXd& B, double Ts) {
    requireFinite(A, "A");
    requireFinite(B, "B");
    requireSquare(A, "A");
    requireRows(B, A.rows(), "B", "A");
    if (!std::isfinite(Ts) || !(Ts > 0.0)) {
        std::ostringstream os;
        os << "Ts must be a positive finite sampling period, got " << Ts;
        fail(os.str());
    }
    const Eigen::Index n = A.rows();
    const Eigen::Index m = B.cols();
    // exp([[A, B], [0, 0]] Ts) = [[G, H], [0, I]]
    MatrixXd aug = MatrixXd::Zero(n + m, n + m);
    aug.topLeftCorner(n, n) = A * Ts;
    aug.topRightCorner(n, m) = B * Ts;
    const MatrixXd E = expm(aug);
    DiscreteModel d;
    d.G = E.topLeftCorner(n, n);
    d.H = E.topRightCorner(n, m);
    d.Ts = Ts;
    return d;
}

MatrixXd solveCare(const MatrixXd& A, const MatrixXd& B, const MatrixXd& Q, const MatrixXd& R) {
    checkInputs(A, B, Q, R, "A", "B");
    requireStabilizable(A, B, [](std::complex<double> l) { return l.real() >= -1e-12; },
                        "continuous-time");
    const Eigen::Index n = A.rows();
    const MatrixXd S = B * R.ldlt().solve(B.transpose());
    // Hamiltonian and its matrix sign function (Newton iteration with determinant scaling).
    MatrixXd Z(2 * n, 2 * n);
    Z << A, -S, -Q, -A.transpose();
    bool converged = false;
    for (int it = 0; it < 100; ++it) {
        Eigen::PartialPivLU<MatrixXd> lu(Z);
        const double logDet = lu.matrixLU().diagonal().cwiseAbs().array().log().sum();
        if (!std::isfinite(logDet)) {
            fail("CARE: the Hamiltonian has eigenvalues on the imaginary axis (no stabilizing "
                 "solution; is (Q, A) detectable?)");
        }
        const double c = std::exp(-logDet / static_cast<double>(2 * n));
        const MatrixXd Zn = 0.5 * (c * Z + lu.inverse() / c);
        const double change = maxAbs(Zn - Z) / std::max(1.0, maxAbs(Zn));
        Z = Zn;
        if (!Z.allFinite()) {
            break;
        }
        if (change < 1e-13) {
            converged = true;
            break;
        }
    }
    if (!converged || !Z.allFinite()) {
        fail("CARE: the sign-function iteration did not converge (eigenvalues near the "
             "imaginary axis?)");
    }
    const MatrixXd I = MatrixXd::Identity(n, n);
    MatrixXd lhs(2 * n, n);
    lhs << Z.topRightCorner(n, n), Z.bottomRightCorner(n, n) + I;
    MatrixXd rhs(2 * n, n);
    rhs << Z.topLeftCorner(n, n) + I, Z.bottomLeftCorner(n, n);
    MatrixXd P = lhs.colPivHouseholderQr().solve(-rhs);
    P = 0.5 * (P + P.transpose());
    // Newton-Kleinman refinement: (A - S P)' X + X (A - S P) + Q + P S P = 0
    for (int it = 0; it < 3; ++it) {
        const MatrixXd Acl = A - S * P;
        const MatrixXd next = solveLyapunov(Acl, Q + P * S * P);
        if (!next.allFinite()) {
            break;
        }
        P = next;
    }
    const double res = maxAbs(careResidual(A, B, Q, R, P));
    const double scale = std::max({1.0, maxAbs(P), maxAbs(Q)}) * std::max(1.0, maxAbs(A));
    if (!P.allFinite() || res > 1e-8 * scale) {
        std::ostringstream os;
        os << "CARE: no accurate stabilizing solution (residual " << res << ")";
        fail(os.str());
    }
    return P;
}

MatrixXd solveDare(const MatrixXd& G, const MatrixXd& H, const MatrixXd& Q, const MatrixXd& R) {
    checkInputs(G, H, Q, R, "G", "H");
    requireStabilizable(G, H, [](std::complex<double> l) { return std::abs(l) >= 1.0 - 1e-12; },
                        "discrete-time");
    const Eigen::Index n = G.rows();
    const MatrixXd I = MatrixXd::Identity(n, n);
    // Structure-preserving doubling algorithm: X_k -> P quadratically.
    MatrixXd Ak = G;
    MatrixXd Gk = H * R.ldlt().solve(H.transpose());
    MatrixXd Xk = Q;
    bool converged = false;
    for (int it = 0; it < 100; ++it) {
        const Eigen::PartialPivLU<MatrixXd> W(I + Gk * Xk);
        const MatrixXd WA = W.solve(Ak);
        const MatrixXd WG = W.solve(Gk);
        const MatrixXd Xn = Xk + Ak.transpose() * Xk * WA;
        Gk = Gk + Ak * WG * Ak.transpose();
        Ak = Ak * WA;
        const double change = maxAbs(Xn - Xk) / std::max(1.0, maxAbs(Xn));
        Xk = 0.5 * (Xn + Xn.transpose());
        if (!Xk.allFinite() || !Ak.allFinite()) {
            break;
        }
        if (change < 1e-14) {
            converged = true;
            break;
        }
    }
    if (!converged || !Xk.allFinite()) {
        fail("DARE: the doubling iteration did not converge (eigenvalues on the unit circle? "
             "is (Q, G) detectable?)");
    }
    const double res = maxAbs(dareResidual(G, H, Q, R, Xk));
    const double scale = std::max({1.0, maxAbs(Xk), maxAbs(Q)});
    if (res > 1e-8 * scale) {
        std::ostringstream os;
        os << "DARE: no accurate stabilizing solution (residual " << res << ")";
        fail(os.str());
    }
    return Xk;
}

LqrResult lqr(const MatrixXd& A, const MatrixXd& B, const MatrixXd& Q, const MatrixXd& R) {
    LqrResult r;
    r.P = solveCare(A, B, Q, R);
    r.K = R.ldlt().solve(B.transpose() * r.P); // eq. (13)
    r.closedLoopPoles = Eigen::EigenSolver<MatrixXd>(A - B * r.K, false).eigenvalues();
    r.residual = maxAbs(careResidual(A, B, Q, R, r.P));
    for (Eigen::Index i = 0; i < r.closedLoopPoles.size(); ++i) {
        if (!(r.closedLoopPoles(i).real() < 0.0)) {
            fail("LQR: the closed loop A - B K is not stable");
        }
    }
    return r;
}

LqrResult dlqr(const MatrixXd& G, const MatrixXd& H, const MatrixXd& Q, const MatrixXd& R) {
    LqrResult r;
    r.P = solveDare(G, H, Q, R);
    const MatrixXd S = R + H.transpose() * r.P * H;
    r.K = S.ldlt().solve(H.transpose() * r.P * G); // eq. (25)
    r.closedLoopPoles = Eigen::EigenSolver<MatrixXd>(G - H * r.K, false).eigenvalues();
    r.residual = maxAbs(dareResidual(G, H, Q, R, r.P));
    for (Eigen::Index i = 0; i < r.closedLoopPoles.size(); ++i) {
        if (!(std::abs(r.closedLoopPoles(i)) < 1.0)) {
            fail("DLQR: the closed loop G - H K_d is not stable");
        }
    }
    return r;
}

} // namespace rwp::design
