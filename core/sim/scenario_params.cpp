#include "core/sim/scenario_params.hpp"

#include "core/control/kalman_defaults.hpp"
#include "core/design/estimator_design.hpp"
#include "core/design/pendulum_design.hpp"
#include "core/model/paper.hpp"
#include "core/sim/simulator.hpp"

#include <cmath>
#include <string>

namespace rwp::sim {

namespace {

using protocol::ParamId;

bool samePlant(const model::PlantParams& a, const model::PlantParams& b) {
    return a.m_p == b.m_p && a.m_r == b.m_r && a.J_p == b.J_p && a.J_r == b.J_r && a.l_p == b.l_p &&
           a.l_cp == b.l_cp && a.g == b.g && a.K_m == b.K_m && a.K_e == b.K_e && a.R_m == b.R_m &&
           a.V_supply == b.V_supply;
}

/// The firmware's built-in Kalman filter is the design of these inputs (kalman_defaults.hpp).
bool builtInKalmanFits(const Scenario& s) {
    namespace kd = control::kalman_defaults;
    const bool period = std::fabs(s.controllerPeriodS - kd::kPeriod1ms) < 0.5e-6 ||
                        std::fabs(s.controllerPeriodS - kd::kPeriod20ms) < 0.5e-6;
    // the built-in error model is that of floor-quantizing encoders (its bias is their mean error)
    return period && s.sensor == SensorModel::Quantize &&
           s.pendulumCountsPerRev == model::paper::kPendulumCountsPerRev &&
           s.wheelCountsPerRev == model::paper::kWheelCountsPerRev &&
           s.kalmanInputNoiseDensity == kd::kInputNoiseDensity &&
           s.kalmanAccelNoise == kd::kAccelNoise && s.kalmanDeadZone && s.deadZone == kd::kDeadZone &&
           s.uMax == 1.0 && samePlant(s.modelPlant, model::PlantParams{});
}

class Writer {
public:
    explicit Writer(BoardSettings& out) : m_out(out) {}

    /// Store one value; `key` names the scenario key it came from (for the error).
    void add(ParamId id, double value, const char* key) {
        const auto v = static_cast<float>(value);
        const protocol::ParamStatus st = m_out.params.set(id, v);
        if (st != protocol::ParamStatus::Ok) {
            const protocol::ParamInfo* info = protocol::findParam(id);
            throw ScenarioError(std::string("key '") + key + "': the firmware parameter " +
                                (info != nullptr ? info->name : "?") + " refuses " +
                                std::to_string(value) + " (" + protocol::paramStatusName(st) + ")");
        }
        for (auto& kv : m_out.values) {
            if (kv.first == id) {
                kv.second = v;
                return;
            }
        }
        m_out.values.emplace_back(id, v);
    }

private:
    BoardSettings& m_out;
};

} // namespace

protocol::ReferenceProgramMsg referenceProgram(const Scenario& s) {
    protocol::ReferenceProgramMsg r;
    if (s.referenceKind == ReferenceKind::Pulses) {
        std::size_t n = 0;
        for (const PulseSpec& ps : s.pulses) {
            if (n >= r.pulses.size()) {
                throw ScenarioError("key 'reference.pulses': a board takes at most " +
                                    std::to_string(r.pulses.size()) + " pulses");
            }
            protocol::Pulse& p = r.pulses[n++];
            p.start = static_cast<float>(ps.startS);
            p.width = static_cast<float>(ps.widthS);
            p.amplitude = static_cast<float>(ps.amplitudeRad);
        }
        r.pulseCount = static_cast<std::uint8_t>(n);
    } else if (s.referenceKind == ReferenceKind::Periodic) {
        const PeriodicSpec& q = s.periodic;
        r.flags = protocol::reference_flag::kPeriodic;
        if (q.alternate) {
            r.flags |= protocol::reference_flag::kAlternate;
        }
        r.periodicCount = static_cast<std::uint16_t>(q.count);
        r.periodicStart = static_cast<float>(q.startS);
        r.periodicPeriod = static_cast<float>(q.periodS);
        r.periodicWidth = static_cast<float>(q.widthS);
        r.periodicAmplitude = static_cast<float>(q.amplitudeRad);
    }
    if (protocol::validateReferenceProgram(r) != protocol::CommandResult::Ok) {
        throw ScenarioError("key 'reference': the board refuses this program (docs/protocol.md "
                            "REFERENCE_PROGRAM: times in [0, 3600] s, |alpha_ref| <= 0.5 rad)");
    }
    return r;
}

BoardSettings scenarioToParams(const Scenario& s) {
    BoardSettings out;
    Writer w(out);
    out.mode = static_cast<protocol::ControlMode>(static_cast<std::uint8_t>(s.mode));
    const bool dcbf = s.mode == control::Mode::LqrDiscreteCbf;
    const bool discreteLqr = !dcbf && s.effectiveNominal() == control::Nominal::Discrete;

    // gains
    double K[3];
    double Kd[3];
    double k1 = 0.0;
    double kd1 = 0.0;
    if (s.gains == GainSource::Paper) {
        namespace p = model::paper;
        for (int i = 0; i < 3; ++i) {
            K[i] = p::kK[static_cast<std::size_t>(i)];
            Kd[i] = p::kKd[static_cast<std::size_t>(i)];
        }
        k1 = p::kK1;
        kd1 = p::kKd1;
    } else {
        design::PendulumDesignInputs in;
        in.plant = s.modelPlant;
        in.Ts = s.controllerPeriodS;
        const design::PendulumDesign d = design::designPendulum(in);
        for (int i = 0; i < 3; ++i) {
            K[i] = d.K(i);
            Kd[i] = d.Kd(i);
        }
        k1 = d.K(0);   // k_1 = K_1 (eq. 31)
        kd1 = d.Kd(0); // k_d1 = K_d1 (eq. 36)
    }
    // The continuous modes use K at control_period, the discrete CBF mode K_d at Ts; a discrete
    // nominal without the discrete CBF (Fig. 9) runs K_d as the LQR gains at control_period.
    const double* lqr = discreteLqr ? Kd : K;
    w.add(ParamId::K1, lqr[0], "gains");
    w.add(ParamId::K2, lqr[1], "gains");
    w.add(ParamId::K3, lqr[2], "gains");
    w.add(ParamId::KRef, discreteLqr ? kd1 : k1, "gains");
    w.add(ParamId::Kd1, Kd[0], "gains");
    w.add(ParamId::Kd2, Kd[1], "gains");
    w.add(ParamId::Kd3, Kd[2], "gains");
    w.add(ParamId::KdRef, kd1, "gains");

    w.add(ParamId::Gamma, s.gamma, "cbf.gamma");
    w.add(ParamId::C1, s.c1, "cbf.c1");
    w.add(ParamId::C2, s.c2, "cbf.c2");
    w.add(ParamId::AlphaMax, s.alphaMax, "cbf.alpha_max");
    w.add(ParamId::GammaD, s.gammaD, "cbf.gamma_d");
    w.add(ParamId::CbfStartDelay, s.cbfStartS, "cbf.start_s");
    w.add(ParamId::QpMaxIterations, s.maxIterations, "qp.max_iterations");
    w.add(ParamId::QpTolerance, s.tolerance, "qp.tolerance");
    // the scenario's barrier (a paper scenario runs eqs. (32) / (37), whatever the board's
    // default form is)
    w.add(ParamId::CbfForm, s.cbfForm == control::CbfForm::Ecbf ? 1.0 : 0.0, "cbf.form");
    w.add(ParamId::CbfP1, s.cbfP1, "cbf.p1");
    w.add(ParamId::ModelError, s.cbfModelError, "cbf.model_error");
    if (dcbf) {
        w.add(ParamId::Ts, s.controllerPeriodS, "controller_period_s");
    } else {
        w.add(ParamId::ControlPeriod, s.controllerPeriodS, "controller_period_s");
    }
    w.add(ParamId::UMax, s.uMax, "u_max");
    const bool kalman = s.velocity == VelocitySource::Kalman;
    w.add(ParamId::Estimator, kalman ? 1.0 : 0.0, "sensors.velocity");
    w.add(ParamId::RobustCbf, s.cbfRobust ? 1.0 : 0.0, "cbf.robust");
    w.add(ParamId::RobustK, s.robustSigmas, "cbf.robust_k");
    if (kalman && !builtInKalmanFits(s)) {
        const design::KalmanDesign kd = buildKalmanDesign(s);
        w.add(ParamId::KfPeriod, s.controllerPeriodS, "kalman");
        const ParamId ls[8] = {ParamId::KfL11, ParamId::KfL12, ParamId::KfL21, ParamId::KfL22,
                               ParamId::KfL31, ParamId::KfL32, ParamId::KfL41, ParamId::KfL42};
        for (int i = 0; i < 4; ++i) {
            for (int j = 0; j < 2; ++j) {
                w.add(ls[2 * i + j], kd.L(i, j), "kalman");
            }
        }
        // The error model the robust margin and the exponential CBF take: the design's for
        // floor-quantizing encoders; zero-mean noise (uniform_noise) has no mean error; exact
        // angles have none at all.
        Eigen::Matrix3d c = kd.errorCov;
        Eigen::Vector3d bias = kd.errorBias;
        double stepNoise = kd.stepNoiseVar();
        if (s.sensor != SensorModel::Quantize) {
            bias.setZero();
        }
        if (s.sensor == SensorModel::Exact) {
            c.setZero();
            stepNoise = 0.0;
        }
        w.add(ParamId::KfCov11, c(0, 0), "kalman");
        w.add(ParamId::KfCov12, c(0, 1), "kalman");
        w.add(ParamId::KfCov13, c(0, 2), "kalman");
        w.add(ParamId::KfCov22, c(1, 1), "kalman");
        w.add(ParamId::KfCov23, c(1, 2), "kalman");
        w.add(ParamId::KfCov33, c(2, 2), "kalman");
        w.add(ParamId::KfBias1, bias(0), "kalman");
        w.add(ParamId::KfBias2, bias(1), "kalman");
        w.add(ParamId::KfBias3, bias(2), "kalman");
        w.add(ParamId::KfStepNoiseVar, stepNoise, "kalman");
    }
    (void)out.params.set(ParamId::Mode, static_cast<float>(static_cast<std::uint8_t>(out.mode)));

    out.reference = referenceProgram(s);
    return out;
}

} // namespace rwp::sim
