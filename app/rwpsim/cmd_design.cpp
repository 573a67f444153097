/// rwpsim design: the paper's linearization, discretization and LQR/DLQR designs.

#include "app/rwpsim/cli.hpp"
#include "app/rwpsim/commands.hpp"
#include "core/design/estimator_design.hpp"
#include "core/design/pendulum_design.hpp"

#include <Eigen/Eigenvalues>

#include <cstdio>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

namespace rwpsim {
namespace {

const char* const kHelp =
    R"(usage: rwpsim design [options]

Prints the continuous model A, B of eq. (9)/(28), the LQR gain K designed from Q, R next to the
K printed in the paper (eq. 30), the ZOH model G, H at Ts (eq. 33) and the DLQR gain K_d (eq. 35).

options:
Also the steady-state Kalman filter at Ts (core/design/estimator_design.hpp): Phi, Gamma, the gain
L, and the error model of the robust barrier (posterior covariance and half-count bias).

options:
  --json              print exactly one JSON object {A, B, K, K_paper, G, H, Kd, Kd_paper, Ts,
                      kalman_Phi, kalman_Gamma, kalman_L, kalman_error_cov, kalman_error_bias}
  --write-kalman-defaults FILE
                      write core/control/kalman_defaults.hpp (the firmware's default filter for
                      1 ms and 20 ms, nominal plant) to FILE and exit
  --input-noise-density q
                      Kalman input-disturbance PSD [duty^2 s], >= 0        default 1e-5
  --accel-noise s     Kalman acceleration random walk [rad/s^2/sqrt(Hz)]  default 0.1
  --dead-zone d       dead zone the Kalman prediction models [duty]       default 0.13
  --Q a,b,c           diagonal of Q (or 9 values, row-major)        default 4.5837,3.2058,0.0071
  --R r               input weight, > 0                             default 30
  --Qd a,b,c          diagonal of Q_d (or 9 values)                  default 0.0057,0.0040,0.0001
  --Rd r              discrete input weight, > 0                    default 0.28
  --Ts s              sampling period [s], > 0                      default 0.02
  --<param> value     any plant parameter: m_p m_r J_p J_r l_p l_cp g K_m K_e R_m V_supply
)";

Eigen::Matrix3d parseWeight(const std::string& option, const std::string& text) {
    const std::vector<double> v = parseList(option, text);
    Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
    if (v.size() == 3) {
        M.diagonal() << v[0], v[1], v[2];
    } else if (v.size() == 9) {
        M = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(v.data());
    } else {
        throw UsageError("option " + option + ": expected 3 (diagonal) or 9 values, got " +
                         std::to_string(v.size()));
    }
    if ((M - M.transpose()).cwiseAbs().maxCoeff() > 1e-12 * std::max(1.0, M.cwiseAbs().maxCoeff())) {
        throw UsageError("option " + option + ": the weight matrix must be symmetric");
    }
    const double minEig = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(M).eigenvalues().minCoeff();
    if (minEig < -1e-12 * std::max(1.0, M.cwiseAbs().maxCoeff())) {
        std::ostringstream os;
        os << "option " << option << ": must be positive semi-definite (smallest eigenvalue "
           << minEig << ")";
        throw UsageError(os.str());
    }
    return M;
}

double parsePositive(const std::string& option, const std::string& text) {
    const double v = parseNumber(option, text);
    if (!(v > 0.0)) {
        throw UsageError("option " + option + ": must be > 0, got " + text);
    }
    return v;
}

void printMatrix(std::ostream& os, const char* name, const Eigen::MatrixXd& M) {
    os << name << " =\n";
    const Eigen::IOFormat fmt(6, 0, "  ", "\n", "  [", "]");
    os << std::setprecision(6) << M.format(fmt) << "\n\n";
}

} // namespace

int cmdDesign(const Args& args) {
    rwp::design::PendulumDesignInputs in;
    rwp::design::KalmanDesignInputs kin;
    kin.deadZone = rwp::model::paper::kDeadZone;
    bool json = false;
    for (std::size_t i = 0; i < args.size(); ++i) {
        const std::string& opt = args[i];
        if (opt == "--help" || opt == "-h") {
            std::fputs(kHelp, stdout);
            return 0;
        }
        if (opt == "--json") {
            json = true;
            continue;
        }
        if (opt.rfind("--", 0) != 0) {
            throw UsageError("unexpected argument '" + opt + "' (see rwpsim design --help)");
        }
        if (i + 1 >= args.size()) {
            throw UsageError("option " + opt + " needs a value");
        }
        const std::string& val = args[++i];
        const std::string name = opt.substr(2);
        if (name == "write-kalman-defaults") {
            std::ofstream out(val, std::ios::binary);
            out << rwp::design::kalmanDefaultsHeader();
            if (!out) {
                throw UsageError("option " + opt + ": cannot write " + val);
            }
            return 0;
        }
        if (name == "input-noise-density" || name == "accel-noise" || name == "dead-zone") {
            const double v = parseNumber(opt, val);
            if (!(v >= 0.0)) {
                throw UsageError("option " + opt + ": must be >= 0, got " + val);
            }
            (name == "input-noise-density" ? kin.inputNoiseDensity
                                   : name == "accel-noise" ? kin.accelNoise : kin.deadZone) = v;
        } else if (name == "Q") {
            in.Q = parseWeight(opt, val);
        } else if (name == "Qd") {
            in.Qd = parseWeight(opt, val);
        } else if (name == "R") {
            in.R = parsePositive(opt, val);
        } else if (name == "Rd") {
            in.Rd = parsePositive(opt, val);
        } else if (name == "Ts") {
            in.Ts = parsePositive(opt, val);
        } else if (double* p = rwp::model::paramByName(in.plant, name.c_str())) {
            *p = parseNumber(opt, val);
            const bool mayBeZero = name == "K_e";
            if (mayBeZero ? *p < 0.0 : !(*p > 0.0)) {
                throw UsageError("option " + opt + ": plant parameter must be " +
                                 (mayBeZero ? ">= 0" : "> 0") + ", got " + val);
            }
        } else {
            throw UsageError("unknown option " + opt + " (see rwpsim design --help)");
        }
    }

    const rwp::design::PendulumDesign d = rwp::design::designPendulum(in);
    kin.A = d.A;
    kin.B = d.B;
    kin.Ts = d.Ts;
    const rwp::design::KalmanDesign kd = rwp::design::designKalman(kin);
    const Eigen::RowVector3d Kp = rwp::design::paperK();
    const Eigen::RowVector3d Kdp = rwp::design::paperKd();

    if (json) {
        JsonWriter w;
        w.beginObject();
        w.key("A").matrix(d.A);
        w.key("B").matrix(d.B);
        w.key("K").matrix(d.K);
        w.key("K_paper").matrix(Kp);
        w.key("G").matrix(d.G);
        w.key("H").matrix(d.H);
        w.key("Kd").matrix(d.Kd);
        w.key("Kd_paper").matrix(Kdp);
        w.key("Ts").value(d.Ts);
        w.key("kalman_Phi").matrix(kd.Phi);
        w.key("kalman_Gamma").matrix(kd.Gamma);
        w.key("kalman_L").matrix(kd.L);
        w.key("kalman_error_cov").matrix(kd.errorCov);
        w.key("kalman_error_bias").matrix(kd.errorBias);
        w.endObject();
        std::cout << w.str() << "\n";
        return 0;
    }

    std::ostringstream os;
    os << "Reaction wheel pendulum, x = [alpha, alpha_dot, theta_dot], u = duty (V_m = "
       << in.plant.V_supply << " V * u)\n\n";
    printMatrix(os, "A (eq. 28)", d.A);
    printMatrix(os, "B (eq. 28)", d.B);
    printMatrix(os, "K designed from Q, R (u = -K x)", d.K);
    printMatrix(os, "K as printed in the paper (eq. 30)", Kp);
    os << "closed-loop poles of A - B K: " << d.continuous.closedLoopPoles.transpose() << "\n\n";
    os << "Ts = " << d.Ts << " s\n\n";
    printMatrix(os, "G (eq. 33)", d.G);
    printMatrix(os, "H (eq. 33)", d.H);
    printMatrix(os, "K_d designed from Q_d, R_d", d.Kd);
    printMatrix(os, "K_d as printed in the paper (eq. 35)", Kdp);
    os << "closed-loop poles of G - H K_d: " << d.discrete.closedLoopPoles.transpose() << "\n\n";
    os << "Kalman filter at Ts, z = [alpha, alpha_dot, theta, theta_dot], y = [alpha, theta]\n";
    printMatrix(os, "L (steady-state gain)", kd.L);
    os << "error std [alpha, alpha_dot, theta_dot]: "
       << kd.errorCov.diagonal().cwiseSqrt().transpose() << "\n";
    os << "error from a half-count pendulum offset: " << kd.errorBias.transpose() << "\n";
    std::cout << os.str();
    return 0;
}

} // namespace rwpsim
