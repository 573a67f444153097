#include "core/design/estimator_design.hpp"

#include "core/model/paper.hpp"
#include "core/model/plant.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include <cmath>
#include <cstdio>
#include <sstream>
#include <utility>

namespace rwp::design {
namespace {

constexpr double kPi = 3.14159265358979323846;

double resolution(double countsPerRev, const char* name) {
    if (!std::isfinite(countsPerRev) || !(countsPerRev > 0.0)) {
        throw DesignError(std::string(name) + " must be a finite number of counts > 0");
    }
    return 2.0 * kPi / countsPerRev;
}

Eigen::Matrix3d reduce(const Eigen::Matrix4d& P) {
    const int idx[3] = {0, 1, 3};
    Eigen::Matrix3d r;
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            r(i, j) = P(idx[i], idx[j]);
        }
    }
    return r;
}

} // namespace

control::KalmanGains<double> KalmanDesign::gains() const {
    control::KalmanGains<double> g;
    g.Phi = Phi;
    g.Gamma = Gamma;
    g.L = L;
    g.period = Ts;
    g.uMax = uMax;
    g.deadZone = deadZone;
    return g;
}

void augmentWithWheelAngle(const Eigen::Matrix3d& A, const Eigen::Vector3d& B,
                           Eigen::Matrix4d& A4, Eigen::Vector4d& B4) {
    const int idx[3] = {0, 1, 3}; // reduced index -> full index
    A4.setZero();
    B4.setZero();
    for (int i = 0; i < 3; ++i) {
        B4(idx[i]) = B(i);
        for (int j = 0; j < 3; ++j) {
            A4(idx[i], idx[j]) = A(i, j);
        }
    }
    A4(2, 3) = 1.0; // d theta / dt = theta_dot
}

KalmanDesign designKalman(const KalmanDesignInputs& in) {
    if (!in.A.allFinite() || !in.B.allFinite()) {
        throw DesignError("Kalman design: A and B must be finite");
    }
    if (!std::isfinite(in.inputNoiseDensity) || !(in.inputNoiseDensity >= 0.0)) {
        throw DesignError("Kalman design: input_noise_density must be finite and >= 0");
    }
    if (!std::isfinite(in.accelNoise) || !(in.accelNoise >= 0.0)) {
        throw DesignError("Kalman design: accel_noise must be finite and >= 0");
    }
    if (!std::isfinite(in.uMax) || !(in.uMax > 0.0)) {
        throw DesignError("Kalman design: u_max must be finite and > 0");
    }
    const double resP = resolution(in.pendulumCountsPerRev, "pendulum_counts_per_rev");
    const double resW = resolution(in.wheelCountsPerRev, "wheel_counts_per_rev");

    Eigen::Matrix4d A4;
    Eigen::Vector4d B4;
    augmentWithWheelAngle(in.A, in.B, A4, B4);
    const DiscreteModel dm = c2dZoh(A4, B4, in.Ts); // validates Ts

    KalmanDesign d;
    d.Ts = in.Ts;
    d.uMax = in.uMax;
    if (!std::isfinite(in.deadZone) || !(in.deadZone >= 0.0) || !(in.deadZone < in.uMax)) {
        throw DesignError("Kalman design: dead_zone must be in [0, u_max)");
    }
    d.deadZone = in.deadZone;
    d.Phi = dm.G;
    d.Gamma = dm.H;
    Eigen::Matrix<double, 2, 4> C = Eigen::Matrix<double, 2, 4>::Zero();
    C(0, 0) = 1.0;
    C(1, 2) = 1.0;
    d.Rv.setZero();
    d.Rv(0, 0) = resP * resP / 12.0;
    d.Rv(1, 1) = resW * resW / 12.0;
    const double sa2 = in.accelNoise * in.accelNoise * in.Ts;
    d.Qw = (in.inputNoiseDensity / in.Ts) * (d.Gamma * d.Gamma.transpose());
    d.Qw(1, 1) += sa2;
    d.Qw(3, 3) += sa2;
    d.Qw = 0.5 * (d.Qw + d.Qw.transpose());

    // Dual DARE: the filter's prior covariance is the control DARE of (Phi', C').
    const Eigen::MatrixXd P =
        solveDare(d.Phi.transpose(), C.transpose(), Eigen::MatrixXd(d.Qw), Eigen::MatrixXd(d.Rv));
    d.Prior = P;
    const Eigen::Matrix2d Sinn = C * d.Prior * C.transpose() + d.Rv;
    d.L = d.Prior * C.transpose() * Sinn.inverse();
    const Eigen::Matrix4d IminusLC = Eigen::Matrix4d::Identity() - d.L * C;
    d.Post = IminusLC * d.Prior;
    d.Post = 0.5 * (d.Post + d.Post.transpose());
    d.errorCov = reduce(d.Post);

    // Error dynamics e_k = (I - L C) Phi e_{k-1} - L delta for a constant reading offset delta:
    // steady state e = -(I - (I - L C) Phi)^-1 L delta; here delta = (-res_p / 2, 0), a reading
    // half a count low.
    const Eigen::Matrix4d M = Eigen::Matrix4d::Identity() - IminusLC * d.Phi;
    const Eigen::Vector4d eBias = M.fullPivLu().solve(d.L.col(0) * (0.5 * resP));
    if (!eBias.allFinite()) {
        throw DesignError("Kalman design: the error dynamics are not stable");
    }
    d.errorBias << eBias(0), eBias(1), eBias(3);

    // Closed-loop error dynamics must be stable (the DARE guarantees it; check anyway).
    const Eigen::VectorXcd ev = Eigen::EigenSolver<Eigen::Matrix4d>(IminusLC * d.Phi).eigenvalues();
    for (Eigen::Index i = 0; i < ev.size(); ++i) {
        if (!(std::abs(ev(i)) < 1.0)) {
            throw DesignError("Kalman design: the estimation error dynamics are not stable");
        }
    }
    return d;
}

void backwardEulerErrorModel(double Ts, double pendulumCountsPerRev, double wheelCountsPerRev,
                             Eigen::Matrix3d& cov, Eigen::Vector3d& bias) {
    if (!std::isfinite(Ts) || !(Ts > 0.0)) {
        throw DesignError("backward-Euler error model: Ts must be finite and > 0");
    }
    const double rp = resolution(pendulumCountsPerRev, "pendulum_counts_per_rev");
    const double rw = resolution(wheelCountsPerRev, "wheel_counts_per_rev");
    const double sp2 = rp * rp / 12.0;
    const double sw2 = rw * rw / 12.0;
    cov.setZero();
    cov(0, 0) = sp2;
    cov(0, 1) = cov(1, 0) = sp2 / Ts;
    cov(1, 1) = 2.0 * sp2 / (Ts * Ts);
    cov(2, 2) = 2.0 * sw2 / (Ts * Ts);
    bias << 0.5 * rp, 0.0, 0.0;
}

namespace {

void emitArray(std::ostringstream& os, const char* name, const Eigen::MatrixXd& M) {
    os << "inline constexpr double " << name << "[" << M.rows() * M.cols() << "] = {";
    for (Eigen::Index i = 0; i < M.rows(); ++i) {
        for (Eigen::Index j = 0; j < M.cols(); ++j) {
            char buf[40];
            std::snprintf(buf, sizeof buf, "%.17g", M(i, j));
            os << (i == 0 && j == 0 ? "" : ", ") << buf;
        }
    }
    os << "}; // row-major " << M.rows() << "x" << M.cols() << "\n";
}

} // namespace

std::string kalmanDefaultsHeader() {
    const model::LinearModel lm = model::linearize(model::PlantParams{});
    std::ostringstream os;
    os << "#pragma once\n"
          "/// GENERATED by `rwpsim design --write-kalman-defaults` (rwp::design::kalmanDefaultsHeader()):\n"
          "/// do not edit. The default steady-state Kalman filter (core/control/kalman.hpp) of the\n"
          "/// nominal plant (model::PlantParams{}, linearized, eq. 9) with the paper's encoders (2048 and\n"
          "/// 237.6 counts/rev) and the default noise of core/design/estimator_design.hpp, for the\n"
          "/// firmware's two controller periods, 1 ms (continuous modes) and 20 ms (discrete mode), plus\n"
          "/// the error model the robust barrier needs (FilterConfig::estCov, estBias). The MCU cannot\n"
          "/// run the DARE; tests/design checks these numbers against a fresh design.\n\n"
          "#include \"core/control/kalman.hpp\"\n\n"
          "namespace rwp::control::kalman_defaults {\n\n";
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.17g", kDefaultInputNoiseDensity);
    os << "inline constexpr double kInputNoiseDensity = " << buf << "; ///< [duty^2 s]\n";
    std::snprintf(buf, sizeof buf, "%.17g", kDefaultAccelNoise);
    os << "inline constexpr double kAccelNoise = " << buf << ";\n";
    std::snprintf(buf, sizeof buf, "%.17g", kDefaultRobustSigmas);
    os << "inline constexpr double kRobustSigmas = " << buf << ";\n";
    std::snprintf(buf, sizeof buf, "%.17g", model::paper::kDeadZone);
    os << "inline constexpr double kDeadZone = " << buf
       << "; ///< [duty] modelled in the prediction (Section V)\n\n";
    for (const auto& [tag, Ts] : {std::pair<const char*, double>{"1ms", 0.001},
                                  std::pair<const char*, double>{"20ms", model::paper::kTs}}) {
        KalmanDesignInputs in;
        in.A = lm.A;
        in.B = lm.B;
        in.Ts = Ts;
        in.deadZone = model::paper::kDeadZone;
        const KalmanDesign d = designKalman(in);
        const std::string suf = tag;
        std::snprintf(buf, sizeof buf, "%.17g", Ts);
        os << "// ---- Ts = " << buf << " s\n";
        os << "inline constexpr double kPeriod" << suf << " = " << buf << ";\n";
        emitArray(os, ("kPhi" + suf).c_str(), d.Phi);
        emitArray(os, ("kGamma" + suf).c_str(), d.Gamma);
        emitArray(os, ("kL" + suf).c_str(), d.L);
        emitArray(os, ("kErrorCov" + suf).c_str(), d.errorCov);
        emitArray(os, ("kErrorBias" + suf).c_str(), d.errorBias);
        std::snprintf(buf, sizeof buf, "%.17g", d.stepNoiseVar());
        os << "inline constexpr double kStepNoiseVar" << suf << " = " << buf << "; ///< [rad^2]\n";
        os << "\n";
    }
    os << "namespace detail {\n"
          "template <typename S>\n"
          "[[nodiscard]] inline KalmanGains<S> gains(const double* phi, const double* gamma,\n"
          "                                          const double* l, double period) {\n"
          "    KalmanGains<S> g;\n"
          "    for (int i = 0; i < 4; ++i) {\n"
          "        g.Gamma(i) = static_cast<S>(gamma[i]);\n"
          "        for (int j = 0; j < 4; ++j) {\n"
          "            g.Phi(i, j) = static_cast<S>(phi[4 * i + j]);\n"
          "        }\n"
          "        for (int j = 0; j < 2; ++j) {\n"
          "            g.L(i, j) = static_cast<S>(l[2 * i + j]);\n"
          "        }\n"
          "    }\n"
          "    g.period = static_cast<S>(period);\n"
          "    g.uMax = S(1);\n"
          "    g.deadZone = static_cast<S>(kDeadZone);\n"
          "    return g;\n"
          "}\n"
          "} // namespace detail\n\n"
          "/// Default gains for a period of 1 ms or 20 ms (any other period: the 1 ms gains when\n"
          "/// period < 10 ms, else the 20 ms gains; design them on the host for exact periods).\n"
          "template <typename S> [[nodiscard]] inline KalmanGains<S> defaultGains(double period) {\n"
          "    return period < 0.01 ? detail::gains<S>(kPhi1ms, kGamma1ms, kL1ms, kPeriod1ms)\n"
          "                         : detail::gains<S>(kPhi20ms, kGamma20ms, kL20ms, kPeriod20ms);\n"
          "}\n\n"
          "/// Fill the robust-barrier error model (estCov, estBias, robustK) of cfg for the period.\n"
          "template <typename Cfg> inline void setDefaultErrorModel(Cfg& cfg, double period) {\n"
          "    const double* cov = period < 0.01 ? kErrorCov1ms : kErrorCov20ms;\n"
          "    const double* bias = period < 0.01 ? kErrorBias1ms : kErrorBias20ms;\n"
          "    using S = typename std::decay_t<decltype(cfg.robustK)>;\n"
          "    for (int i = 0; i < 3; ++i) {\n"
          "        cfg.estBias(i) = static_cast<S>(bias[i]);\n"
          "        for (int j = 0; j < 3; ++j) {\n"
          "            cfg.estCov(i, j) = static_cast<S>(cov[3 * i + j]);\n"
          "        }\n"
          "    }\n"
          "    cfg.robustK = static_cast<S>(kRobustSigmas);\n"
          "    cfg.stepNoiseVar = static_cast<S>(period < 0.01 ? kStepNoiseVar1ms : kStepNoiseVar20ms);\n"
          "}\n\n"
          "} // namespace rwp::control::kalman_defaults\n";
    return os.str();
}

} // namespace rwp::design
