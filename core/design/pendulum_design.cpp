#include "core/design/pendulum_design.hpp"

#include <string>

namespace rwp::design {

PendulumDesign designPendulum(const PendulumDesignInputs& in) {
    if (const char* bad = model::firstInvalidParam(in.plant)) {
        throw DesignError(std::string("plant parameter ") + bad +
                          " must be finite and positive");
    }
    const model::LinearModel lin = model::linearize(in.plant); // eq. (9)
    PendulumDesign d;
    d.A = lin.A;
    d.B = lin.B;
    const Eigen::MatrixXd R = Eigen::MatrixXd::Constant(1, 1, in.R);
    const Eigen::MatrixXd Rd = Eigen::MatrixXd::Constant(1, 1, in.Rd);
    d.continuous = lqr(lin.A, lin.B, in.Q, R);
    d.K = d.continuous.K;
    const DiscreteModel disc = c2dZoh(lin.A, lin.B, in.Ts); // eq. (33)
    d.G = disc.G;
    d.H = disc.H;
    d.Ts = in.Ts;
    d.discrete = dlqr(disc.G, disc.H, in.Qd, Rd);
    d.Kd = d.discrete.K;
    return d;
}

Eigen::RowVector3d paperK() {
    return {model::paper::kK[0], model::paper::kK[1], model::paper::kK[2]};
}

Eigen::RowVector3d paperKd() {
    return {model::paper::kKd[0], model::paper::kKd[1], model::paper::kKd[2]};
}

} // namespace rwp::design
