#pragma once
/// The complete design of Section V for one set of plant parameters and weights: eq. (28) A, B,
/// eq. (30) K, eq. (33) G, H and eq. (35) K_d. Host only.

#include "core/design/design.hpp"
#include "core/model/paper.hpp"
#include "core/model/plant.hpp"

namespace rwp::design {

/// Inputs of the pendulum design; defaults are the paper's.
struct PendulumDesignInputs {
    model::PlantParams plant;
    Eigen::Matrix3d Q = Eigen::Vector3d(model::paper::kQ[0], model::paper::kQ[1],
                                        model::paper::kQ[2]).asDiagonal();
    double R = model::paper::kR;
    Eigen::Matrix3d Qd = Eigen::Vector3d(model::paper::kQd[0], model::paper::kQd[1],
                                         model::paper::kQd[2]).asDiagonal();
    double Rd = model::paper::kRd;
    double Ts = model::paper::kTs; ///< [s]
};

/// Result of designPendulum(); gains are row vectors [K1, K2, K3] in duty per state unit.
struct PendulumDesign {
    Eigen::Matrix3d A;
    Eigen::Vector3d B;
    Eigen::RowVector3d K;  ///< continuous LQR designed from Q, R
    Eigen::Matrix3d G;
    Eigen::Vector3d H;
    Eigen::RowVector3d Kd; ///< discrete LQR designed from Q_d, R_d
    double Ts = 0.0;       ///< [s]
    LqrResult continuous;
    LqrResult discrete;
};

/// Linearize, discretize (ZOH) and design both LQRs. Throws DesignError (naming the plant
/// parameter or matrix) on invalid input.
[[nodiscard]] PendulumDesign designPendulum(const PendulumDesignInputs& in);

/// The gains as printed in the paper, eqs. (30) and (35).
[[nodiscard]] Eigen::RowVector3d paperK();
[[nodiscard]] Eigen::RowVector3d paperKd();

} // namespace rwp::design
