#include "core/runtime/runtime_config.hpp"

#include "core/control/kalman_defaults.hpp"
#include "core/control/model_error.hpp"
#include "core/model/plant.hpp"
#include "core/runtime/zoh.hpp"

namespace rwp::runtime {

using protocol::ParamId;
using protocol::ParamStatus;

ConfigBuilder::ConfigBuilder(const model::PlantParams& plant) : m_plant(plant) {
    const model::LinearModel lm = model::linearize(m_plant); // eq. (9) / (28)
    m_A64 = lm.A;
    m_B64 = lm.B;
    m_A = m_A64.cast<float>();
    m_B = m_B64.cast<float>();
    m_G.setZero();
    m_H.setZero();
    m_kfPhi.setIdentity();
    m_kfGamma.setZero();
}

std::uint32_t ConfigBuilder::periodToUs(float seconds) {
    const float us = seconds * 1.0e6f + 0.5f;
    return us < 1.0f ? 1U : static_cast<std::uint32_t>(us);
}

namespace {

/// The parameter behind a field name of FilterConfig::firstInvalidField() or
/// KalmanGains::firstInvalidField().
[[gnu::noinline]] ParamId paramOfField(const char* field, bool kalman) {
    struct Entry {
        const char* field;
        ParamId id;
    };
    static constexpr Entry kFilter[] = {
        {"gamma", ParamId::Gamma},         {"c1", ParamId::C1},
        {"c2", ParamId::C2},               {"alpha_max", ParamId::AlphaMax},
        {"gamma_d", ParamId::GammaD},      {"u_max", ParamId::UMax},
        {"K", ParamId::K1},                {"Kd", ParamId::Kd1},
        {"G", ParamId::Ts},                {"max_iterations", ParamId::QpMaxIterations},
        {"tolerance", ParamId::QpTolerance}, {"robust_k", ParamId::RobustK},
        {"est_cov", ParamId::KfCov11},     {"step_noise_var", ParamId::KfStepNoiseVar},
        {"est_bias", ParamId::KfBias1},     {"cbf_form", ParamId::CbfForm},
        {"cbf_p1", ParamId::CbfP1},        {"dead_zone", ParamId::DeadZoneComp},
        {"model_error", ParamId::ModelError},
    };
    static constexpr Entry kKalman[] = {
        {"Phi", ParamId::KfPeriod}, {"Gamma", ParamId::KfPeriod}, {"L", ParamId::KfL11},
        {"period", ParamId::KfPeriod}, {"u_max", ParamId::UMax}, {"dead_zone", ParamId::UMax},
    };
    // (a loop of its own: the C library's strcmp costs the Teensy image 700 bytes)
    const auto same = [](const char* a, const char* b) {
        while (*a != '\0' && *a == *b) {
            ++a;
            ++b;
        }
        return *a == *b;
    };
    const auto find = [field, &same](const auto& table, ParamId fallback) {
        for (const Entry& e : table) {
            if (same(e.field, field)) {
                return e.id;
            }
        }
        return fallback;
    };
    return kalman ? find(kKalman, ParamId::KfPeriod) : find(kFilter, ParamId::Mode);
}

} // namespace

ParamStatus ConfigBuilder::build(const protocol::ParamSet& p, RuntimeConfig& out, std::uint16_t* culprit) {
    const auto refuse = [culprit](ParamStatus s, ParamId id) {
        if (culprit != nullptr) {
            *culprit = static_cast<std::uint16_t>(id);
        }
        return s;
    };
    if (culprit != nullptr) {
        *culprit = 0;
    }
    const float ts = p.get(ParamId::Ts);
    if (ts != m_cachedTs) {
        // Discretize in double: this runs rarely and G, H feed the discrete barrier directly.
        const DiscreteModel3<double> d = zohDiscretize<double>(m_A64, m_B64, static_cast<double>(ts));
        m_G = d.G.cast<float>();
        m_H = d.H.cast<float>();
        m_cachedTs = ts;
    }

    RuntimeConfig c;
    const auto modeValue = static_cast<std::uint8_t>(p.get(ParamId::Mode));
    c.mode = static_cast<protocol::ControlMode>(modeValue);
    control::FilterConfig<float>& f = c.filter;
    switch (c.mode) {
    case protocol::ControlMode::LqrOnly:
        f.mode = control::Mode::LqrOnly;
        f.nominal = control::Nominal::Continuous;
        break;
    case protocol::ControlMode::LqrContinuousCbf:
        f.mode = control::Mode::LqrContinuousCbf;
        f.nominal = control::Nominal::Continuous;
        break;
    case protocol::ControlMode::LqrDiscreteCbf:
        f.mode = control::Mode::LqrDiscreteCbf;
        f.nominal = control::Nominal::Discrete;
        break;
    }
    f.cbfEnabled = false; // switched on by the tick after cbf_start_delay
    f.gamma = p.get(ParamId::Gamma);
    f.c1 = p.get(ParamId::C1);
    f.c2 = p.get(ParamId::C2);
    f.alphaMax = p.get(ParamId::AlphaMax);
    f.gammaD = p.get(ParamId::GammaD);
    f.uMax = p.get(ParamId::UMax);
    f.K << p.get(ParamId::K1), p.get(ParamId::K2), p.get(ParamId::K3);
    f.k1 = p.get(ParamId::KRef);
    f.Kd << p.get(ParamId::Kd1), p.get(ParamId::Kd2), p.get(ParamId::Kd3);
    f.kd1 = p.get(ParamId::KdRef);
    f.A = m_A;
    f.B = m_B;
    f.G = m_G;
    f.H = m_H;
    f.maxIterations = static_cast<int>(p.get(ParamId::QpMaxIterations));
    f.tolerance = p.get(ParamId::QpTolerance);
    if (const char* bad = f.firstInvalidField()) {
        return refuse(ParamStatus::InvalidCombination, paramOfField(bad, false));
    }

    c.periodUs = periodToUs(c.mode == protocol::ControlMode::LqrDiscreteCbf
                                ? ts
                                : p.get(ParamId::ControlPeriod));
    // Estimator, Kalman gains of the period in force, robust barrier.
    c.estimator = p.get(ParamId::Estimator) >= 0.5f ? control::Estimator::Kalman
                                                      : control::Estimator::BackwardEuler;
    const float kfPeriod = p.get(ParamId::KfPeriod);
    namespace kd = control::kalman_defaults;
    if (kfPeriod > 0.0f && periodToUs(kfPeriod) == c.periodUs) {
        if (kfPeriod != m_cachedKfPeriod) {
            const DiscreteModel4<double> d =
                zohDiscretizeWithWheelAngle<double>(m_A64, m_B64, static_cast<double>(kfPeriod));
            m_kfPhi = d.Phi.cast<float>();
            m_kfGamma = d.Gamma.cast<float>();
            m_cachedKfPeriod = kfPeriod;
        }
        control::KalmanGains<float>& g = c.kalman;
        g.Phi = m_kfPhi;
        g.Gamma = m_kfGamma;
        const ParamId ls[8] = {ParamId::KfL11, ParamId::KfL12, ParamId::KfL21, ParamId::KfL22,
                               ParamId::KfL31, ParamId::KfL32, ParamId::KfL41, ParamId::KfL42};
        for (int i = 0; i < 4; ++i) {
            for (int j = 0; j < 2; ++j) {
                g.L(i, j) = p.get(ls[2 * i + j]);
            }
        }
        g.period = kfPeriod;
        g.deadZone = static_cast<float>(kd::kDeadZone);
        const float cov[6] = {p.get(ParamId::KfCov11), p.get(ParamId::KfCov12),
                              p.get(ParamId::KfCov13), p.get(ParamId::KfCov22),
                              p.get(ParamId::KfCov23), p.get(ParamId::KfCov33)};
        f.estCov << cov[0], cov[1], cov[2], cov[1], cov[3], cov[4], cov[2], cov[4], cov[5];
        f.estBias << p.get(ParamId::KfBias1), p.get(ParamId::KfBias2), p.get(ParamId::KfBias3);
        f.stepNoiseVar = p.get(ParamId::KfStepNoiseVar);
        c.kalmanSource = 2;
    } else if (c.periodUs == periodToUs(static_cast<float>(kd::kPeriod1ms)) ||
               c.periodUs == periodToUs(static_cast<float>(kd::kPeriod20ms))) {
        const double period = static_cast<double>(c.periodUs) * 1.0e-6;
        c.kalman = kd::defaultGains<float>(period);
        kd::setDefaultErrorModel(f, period);
        c.kalmanSource = 1;
    } else {
        c.kalmanSource = 0;
        if (c.estimator == control::Estimator::Kalman) { // no gain set designed for this period
            return refuse(ParamStatus::NoEstimatorGains,
                          c.mode == protocol::ControlMode::LqrDiscreteCbf ? ParamId::Ts
                                                                          : ParamId::ControlPeriod);
        }
    }
    c.kalman.uMax = f.uMax;
    if (!(c.kalman.deadZone < c.kalman.uMax)) {
        c.kalman.deadZone = 0.0f; // u_max inside the dead zone: nothing reaches the motor anyway
    }
    f.robustK = p.get(ParamId::RobustK);
    f.robust = p.get(ParamId::RobustCbf) >= 0.5f && c.estimator == control::Estimator::Kalman;
    // Barrier form (issue 21). The exponential CBF allows for the identified dead zone (less
    // what deadzone_comp adds back), the model error range of model_error around the model and,
    // robust, the estimation error with its sign: the board's encoders quantize (floor), so the
    // error model's bias is the mean error.
    f.form = p.get(ParamId::CbfForm) >= 0.5f ? control::CbfForm::Ecbf : control::CbfForm::Paper;
    f.p1 = p.get(ParamId::CbfP1);
    const float dzLeft = static_cast<float>(kd::kDeadZone) - p.get(ParamId::DeadZoneComp);
    f.deadZone = dzLeft > 0.0f ? dzLeft : 0.0f;
    const float modelError = p.get(ParamId::ModelError);
    if (modelError != m_cachedModelError) {
        m_modelErrorRange = control::modelErrorRange(m_plant, static_cast<double>(modelError));
        m_cachedModelError = modelError;
    }
    const control::ModelErrorRange& mer = m_modelErrorRange;
    const double aErr = mer.aHi - 1.0 > 1.0 - mer.aLo ? mer.aHi - 1.0 : 1.0 - mer.aLo;
    f.aErr = static_cast<float>(aErr);
    f.betaLo = static_cast<float>(mer.betaLo);
    f.betaHi = static_cast<float>(mer.betaHi);
    f.rhoErr = static_cast<float>(mer.rhoErr);
    f.meanError = f.estBias;
    if (const char* bad = f.firstInvalidField()) {
        return refuse(ParamStatus::InvalidCombination, paramOfField(bad, false));
    }
    if (c.kalmanSource != 0) {
        if (const char* bad = c.kalman.firstInvalidField()) {
            return refuse(ParamStatus::InvalidCombination, paramOfField(bad, true));
        }
    }

    c.telemetryDecimation = static_cast<std::uint32_t>(p.get(ParamId::TelemetryDecimation));
    c.cbfStartDelayUs = static_cast<std::uint64_t>(p.get(ParamId::CbfStartDelay) * 1.0e6f + 0.5f);
    c.deadZoneComp = p.get(ParamId::DeadZoneComp);
    c.limits.fallenAlpha = p.get(ParamId::FallenAlpha);
    c.limits.wheelOverspeed = p.get(ParamId::WheelOverspeed);
    c.limits.linkTimeoutUs = periodToUs(p.get(ParamId::LinkTimeout));
    c.controller.configure(f);
    out = c;
    return ParamStatus::Ok;
}

} // namespace rwp::runtime
