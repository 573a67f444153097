#include "ui/presets.hpp"

#include "core/model/paper.hpp"

#include <QCoreApplication>

namespace rwp::ui {

/// Translation context of this file (docs/gui.md "Translating").
struct PresetsTr {
    Q_DECLARE_TR_FUNCTIONS(rwp::ui::Presets)
};

namespace {

using protocol::ParamId;

float f(double v) { return static_cast<float>(v); }

QVector<std::pair<ParamId, float>> common() {
    namespace p = model::paper;
    return {
        {ParamId::C1, f(p::kC1)},           {ParamId::C2, f(p::kC2)},
        {ParamId::AlphaMax, f(p::kAlphaMax)}, {ParamId::Gamma, f(p::kGamma)},
        {ParamId::GammaD, f(p::kGammaD)},   {ParamId::CbfStartDelay, 0.5f},
        {ParamId::Kd1, f(p::kKd[0])},       {ParamId::Kd2, f(p::kKd[1])},
        {ParamId::Kd3, f(p::kKd[2])},       {ParamId::KdRef, f(p::kKd1)},
        {ParamId::Ts, f(p::kTs)},           {ParamId::UMax, 1.0f},
        {ParamId::CbfForm, 0.0f}, // the paper's barrier, eqs. (32) / (37)
    };
}

/// The firmware's defaults of the barrier and the estimator (issue 21: the exponential CBF).
void benchDefaults(QVector<std::pair<ParamId, float>>& v) {
    for (const ParamId id : {ParamId::CbfForm, ParamId::CbfP1, ParamId::ModelError, ParamId::Estimator,
                             ParamId::RobustCbf, ParamId::RobustK, ParamId::CbfStartDelay}) {
        if (const protocol::ParamInfo* info = protocol::findParam(id)) {
            bool replaced = false;
            for (auto& kv : v) {
                if (kv.first == id) {
                    kv.second = info->defaultValue;
                    replaced = true;
                }
            }
            if (!replaced) {
                v.push_back({id, info->defaultValue});
            }
        }
    }
}

void continuousGains(QVector<std::pair<ParamId, float>>& v) {
    namespace p = model::paper;
    v.push_back({ParamId::K1, f(p::kK[0])});
    v.push_back({ParamId::K2, f(p::kK[1])});
    v.push_back({ParamId::K3, f(p::kK[2])});
    v.push_back({ParamId::KRef, f(p::kK1)});
    v.push_back({ParamId::ControlPeriod, 0.001f});
}

} // namespace

QVector<Preset> paperPresets() {
    namespace p = model::paper;
    QVector<Preset> out;
    {
        Preset s;
        s.name = QStringLiteral("paper-fig5");
        s.description = PresetsTr::tr("LQR only, printed gains, 1 kHz (Fig. 5)");
        s.mode = protocol::ControlMode::LqrOnly;
        s.values = common();
        continuousGains(s.values);
        s.reference = links::ReferenceProgram::paperPulses();
        out.push_back(s);
    }
    {
        Preset s;
        s.name = QStringLiteral("paper-fig6");
        s.description = PresetsTr::tr("LQR + continuous CBF, gamma = 55, c1 = 0.5, c2 = 0.001, alpha_max = 0.087 rad (Fig. 6)");
        s.mode = protocol::ControlMode::LqrContinuousCbf;
        s.values = common();
        continuousGains(s.values);
        s.reference = links::ReferenceProgram::paperPulses();
        out.push_back(s);
    }
    {
        Preset s;
        s.name = QStringLiteral("paper-fig9");
        s.description = PresetsTr::tr(
            "discrete LQR without CBF: the printed K_d as the LQR gains, control period = Ts = 20 ms (Fig. 9)");
        s.mode = protocol::ControlMode::LqrOnly;
        s.values = common();
        s.values.push_back({ParamId::K1, f(p::kKd[0])});
        s.values.push_back({ParamId::K2, f(p::kKd[1])});
        s.values.push_back({ParamId::K3, f(p::kKd[2])});
        s.values.push_back({ParamId::KRef, f(p::kKd1)});
        s.values.push_back({ParamId::ControlPeriod, f(p::kTs)});
        s.reference = links::ReferenceProgram::paperPulses();
        out.push_back(s);
    }
    {
        Preset s;
        s.name = QStringLiteral("paper-fig10");
        s.description = PresetsTr::tr("LQR + discrete CBF, gamma_d = 0.25, Ts = 20 ms (Fig. 10)");
        s.mode = protocol::ControlMode::LqrDiscreteCbf;
        s.values = common();
        continuousGains(s.values);
        s.reference = links::ReferenceProgram::paperPulses();
        out.push_back(s);
    }
    {
        Preset s;
        s.name = QStringLiteral("bench-fig6");
        s.description = PresetsTr::tr(
            "the Fig. 6 pulses with the firmware's defaults: exponential CBF, gamma = 55, Kalman filter, robust margin");
        s.mode = protocol::ControlMode::LqrContinuousCbf;
        s.values = common();
        continuousGains(s.values);
        benchDefaults(s.values);
        s.reference = links::ReferenceProgram::paperPulses();
        out.push_back(s);
    }
    {
        Preset s;
        s.name = QStringLiteral("bench-fig10");
        s.description = PresetsTr::tr(
            "the Fig. 10 pulses with the firmware's defaults: exponential CBF, gamma_d = 0.25, Ts = 20 ms, Kalman filter, robust margin");
        s.mode = protocol::ControlMode::LqrDiscreteCbf;
        s.values = common();
        continuousGains(s.values);
        benchDefaults(s.values);
        s.reference = links::ReferenceProgram::paperPulses();
        out.push_back(s);
    }
    return out;
}

} // namespace rwp::ui
