#pragma once
/// Design of the steady-state Kalman filter of core/control/kalman.hpp and of the error model
/// the measurement-robust barrier uses (beyond the paper; docs/model.md "Beyond the paper").
/// Host only, may allocate, throws DesignError.
///
/// Model (per controller period Ts, ZOH):
///   z_{k+1} = Phi z_k + Gamma (u_k + d_k),   y_k = C z_k + v_k,
///   z = [alpha, alpha_dot, theta, theta_dot], y = [alpha, theta], C = [e_1'; e_3'],
///   v_k white, Var = diag(res_p^2 / 12, res_w^2 / 12), res = 2 pi / counts_per_rev
///   (the variance of a uniform quantization error of one count),
///   d_k input disturbance entering where the input does, the period average of a continuous
///   white disturbance of power spectral density q [duty^2 s], so Var(d_k) = q / Ts (the noise
///   is a property of the plant, not of the period). It stands for what the filter's model
///   (eq. 9 with saturation and the identified dead zone) does not know about the input: the
///   +-10 % error of the motor and inertia parameters acting on |u| <= 1 (0.1 duty), and as much
///   again for the unmodelled friction and the uncertainty of the identified dead zone; in
///   quadrature 0.14 duty, taken as one sigma over the 1 kHz bandwidth of the fast loop:
///   q = 0.14^2 * 1e-3 = 2e-5 duty^2 s (per-step sigma 0.14 duty at 1 ms, 0.032 at 20 ms).
/// The gain is the dual DARE solution: P = Phi P Phi' - Phi P C'(C P C' + R)^-1 C P Phi' + Q_w,
/// Q_w = (q / Ts) Gamma Gamma' + sigma_a^2 Ts diag(0, 1, 0, 1) (a small acceleration random walk,
/// unmodelled friction torque, that also keeps the pair detectable), L = P C'(C P C' + R)^-1.

#include "core/model/paper.hpp"
#include "core/control/kalman.hpp"
#include "core/design/design.hpp"

#include <Eigen/Core>

#include <string>

namespace rwp::design {

/// Input-disturbance power spectral density of the default design [duty^2 s] (see above).
inline constexpr double kDefaultInputNoiseDensity = 2e-5;
/// Acceleration random-walk density of the default design [rad/s^2 / sqrt(Hz)] (regularization).
inline constexpr double kDefaultAccelNoise = 0.1;
/// Sigmas of the stochastic estimation error covered by the robust barrier margin.
inline constexpr double kDefaultRobustSigmas = 3.0;

struct KalmanDesignInputs {
    Eigen::Matrix3d A = Eigen::Matrix3d::Zero(); ///< eq. (9), reduced state
    Eigen::Vector3d B = Eigen::Vector3d::Zero();
    double Ts = 0.001;                           ///< controller period [s]
    double pendulumCountsPerRev = model::paper::kPendulumCountsPerRev;
    double wheelCountsPerRev = model::paper::kWheelCountsPerRev;
    double inputNoiseDensity = kDefaultInputNoiseDensity; ///< q [duty^2 s]
    double accelNoise = kDefaultAccelNoise;       ///< sigma_a [rad/s^2/sqrt(Hz)]
    double uMax = 1.0;                            ///< [duty]
    double deadZone = 0.0; ///< actuator dead zone the prediction models [duty]
};

struct KalmanDesign {
    Eigen::Matrix4d Phi;
    Eigen::Vector4d Gamma;
    Eigen::Matrix<double, 4, 2> L;
    Eigen::Matrix4d Qw;    ///< process-noise covariance per step
    Eigen::Matrix2d Rv;    ///< measurement-noise covariance
    Eigen::Matrix4d Prior; ///< steady-state covariance of z - z^- (DARE solution)
    Eigen::Matrix4d Post;  ///< steady-state covariance of z - z_hat, (I - L C) P
    /// Posterior covariance of the reduced error [alpha, alpha_dot, theta_dot] (FilterConfig::estCov).
    Eigen::Matrix3d errorCov;
    /// Steady-state reduced error caused by a constant pendulum reading offset of half a count
    /// (a floor-quantizing incremental encoder reads on average res/2 low): FilterConfig::estBias.
    Eigen::Vector3d errorBias;
    /// Qw(0, 0): the process noise's variance on alpha over one step (FilterConfig::stepNoiseVar).
    [[nodiscard]] double stepNoiseVar() const { return Qw(0, 0); }
    double Ts = 0.0;
    double uMax = 1.0;
    double deadZone = 0.0;
    [[nodiscard]] control::KalmanGains<double> gains() const;
};

/// Augment eq. (9) with the wheel angle: 4x4 A, 4x1 B of z = [alpha, alpha_dot, theta, theta_dot].
void augmentWithWheelAngle(const Eigen::Matrix3d& A, const Eigen::Vector3d& B,
                           Eigen::Matrix4d& A4, Eigen::Vector4d& B4);

/// Design the filter (throws DesignError naming the bad input).
[[nodiscard]] KalmanDesign designKalman(const KalmanDesignInputs& in);

/// Error model of the backward-Euler estimator for the robust barrier, under the same white
/// measurement noise: Var(alpha) = s_p^2, Var(alpha_dot) = 2 s_p^2 / Ts^2, Var(theta_dot) =
/// 2 s_w^2 / Ts^2, Cov(alpha, alpha_dot) = s_p^2 / Ts (s^2 = res^2/12); bias zero (a constant
/// offset cancels in a difference, and the angle's half count is reported in bias(0)).
void backwardEulerErrorModel(double Ts, double pendulumCountsPerRev, double wheelCountsPerRev,
                             Eigen::Matrix3d& cov, Eigen::Vector3d& bias);

/// The text of core/control/kalman_defaults.hpp: the default design (nominal plant, paper
/// encoder resolutions, default noise) for the firmware's two periods, 1 ms and 20 ms.
[[nodiscard]] std::string kalmanDefaultsHeader();

} // namespace rwp::design
