#pragma once
/// Controller design (host only, may allocate): ZOH discretization, continuous and discrete
/// algebraic Riccati equations, LQR and DLQR. Every function validates its input and throws
/// rwp::design::DesignError with a message naming what is wrong; it never returns garbage.

#include <Eigen/Core>

#include <stdexcept>
#include <string>

namespace rwp::design {

/// Thrown for non-finite input, wrong dimensions, a non-stabilizable pair, a Q that is not PSD,
/// an R that is not PD, or a solver that did not converge.
class DesignError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// Discrete model x_{k+1} = G x_k + H u_k, eq. (21).
struct DiscreteModel {
    Eigen::MatrixXd G;
    Eigen::MatrixXd H;
    double Ts = 0.0; ///< sampling period [s]
};

/// Result of a Riccati-based design.
struct LqrResult {
    Eigen::MatrixXd K; ///< state feedback u = -K x (m x n)
    Eigen::MatrixXd P; ///< stabilizing Riccati solution (n x n, symmetric PSD)
    Eigen::VectorXcd closedLoopPoles; ///< eigenvalues of A - B K (or G - H K)
    double residual = 0.0; ///< max-abs entry of the Riccati residual
};

/// Matrix exponential e^{M} (scaling and squaring with a Pade(13) approximant).
[[nodiscard]] Eigen::MatrixXd expm(const Eigen::MatrixXd& M);

/// Zero-order-hold discretization: G = e^{A Ts}, H = int_0^Ts e^{A s} ds B (augmented expm).
/// @param Ts sampling period [s], > 0 and finite
[[nodiscard]] DiscreteModel c2dZoh(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double Ts);

/// Stabilizing solution of A'P + PA - P B R^-1 B' P + Q = 0, eq. (12).
[[nodiscard]] Eigen::MatrixXd solveCare(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                        const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R);

/// Stabilizing solution of P = Q + G'PG - G'PH (R + H'PH)^-1 H'PG, eq. (24).
[[nodiscard]] Eigen::MatrixXd solveDare(const Eigen::MatrixXd& G, const Eigen::MatrixXd& H,
                                        const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R);

/// Continuous LQR, eqs. (11)-(13): K = R^-1 B' P.
[[nodiscard]] LqrResult lqr(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                            const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R);

/// Discrete LQR, eqs. (23)-(25): K_d = (R + H'PH)^-1 H'PG. The 1/2 in (23) does not change K_d.
[[nodiscard]] LqrResult dlqr(const Eigen::MatrixXd& G, const Eigen::MatrixXd& H,
                             const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R);

} // namespace rwp::design
