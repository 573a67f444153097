#include "ui/param_words.hpp"

#include <QCoreApplication>

namespace rwp::ui {

/// Translation context of this file (docs/gui.md "Translating"): ParamWordsTr::tr("...").
struct ParamWordsTr {
    Q_DECLARE_TR_FUNCTIONS(rwp::ui::ParamWords)
};

ParamWords paramWords(protocol::ParamId id) {
    using protocol::ParamId;
    switch (id) {
    case ParamId::Mode:
        return {ParamWordsTr::tr("Control mode"), ParamWordsTr::tr("LQR alone, or LQR with the continuous or the discrete safety filter."), {}, QStringLiteral("qp")};
    case ParamId::K1:
        return {ParamWordsTr::tr("LQR gain on alpha"), ParamWordsTr::tr("Motor duty per radian of pendulum angle in u = -K x."), ParamWordsTr::tr("eq. 30"), QStringLiteral("lqr")};
    case ParamId::K2:
        return {ParamWordsTr::tr("LQR gain on alpha rate"), ParamWordsTr::tr("Motor duty per rad/s of pendulum angular speed in u = -K x."), ParamWordsTr::tr("eq. 30"), QStringLiteral("lqr")};
    case ParamId::K3:
        return {ParamWordsTr::tr("LQR gain on wheel speed"), ParamWordsTr::tr("Motor duty per rad/s of wheel speed in u = -K x."), ParamWordsTr::tr("eq. 30"), QStringLiteral("lqr")};
    case ParamId::KRef:
        return {ParamWordsTr::tr("Reference gain (feed-forward)"), ParamWordsTr::tr("Lower-case k1: multiplies the reference alpha_ref so that alpha follows it; not the LQR gain K1."), ParamWordsTr::tr("eq. 31"), QStringLiteral("lqr")};
    case ParamId::Kd1:
        return {ParamWordsTr::tr("Discrete LQR gain on alpha"), ParamWordsTr::tr("The discrete controller's gain on the pendulum angle (used at the period Ts)."), ParamWordsTr::tr("eq. 35"), QStringLiteral("lqr")};
    case ParamId::Kd2:
        return {ParamWordsTr::tr("Discrete LQR gain on alpha rate"), ParamWordsTr::tr("The discrete controller's gain on the pendulum angular speed."), ParamWordsTr::tr("eq. 35"), QStringLiteral("lqr")};
    case ParamId::Kd3:
        return {ParamWordsTr::tr("Discrete LQR gain on wheel speed"), ParamWordsTr::tr("The discrete controller's gain on the wheel speed."), ParamWordsTr::tr("eq. 35"), QStringLiteral("lqr")};
    case ParamId::KdRef:
        return {ParamWordsTr::tr("Discrete reference gain"), ParamWordsTr::tr("Lower-case kd1: multiplies alpha_ref in the discrete controller."), ParamWordsTr::tr("eq. 36"), QStringLiteral("lqr")};
    case ParamId::Gamma:
        return {ParamWordsTr::tr("Barrier rate"), ParamWordsTr::tr("How fast the continuous safety filter lets h(x) approach zero: larger allows coming closer to the limit sooner."), ParamWordsTr::tr("eqs. 15, 19"), QStringLiteral("gamma")};
    case ParamId::C1:
        return {ParamWordsTr::tr("Barrier weight on alpha"), ParamWordsTr::tr("Scales alpha^2 in the barrier h(x); with alpha_max it sets the size of the safe set."), ParamWordsTr::tr("eq. 32"), QStringLiteral("barrier")};
    case ParamId::C2:
        return {ParamWordsTr::tr("Barrier weight on alpha rate"), ParamWordsTr::tr("Scales alpha_dot^2 in h(x): larger makes fast motion towards the limit count as less safe."), ParamWordsTr::tr("eq. 32"), QStringLiteral("barrier")};
    case ParamId::AlphaMax:
        return {ParamWordsTr::tr("Angle limit"), ParamWordsTr::tr("The largest pendulum angle the safety filter allows, either side of upright."), ParamWordsTr::tr("eqs. 32, 37"), QStringLiteral("alphamax")};
    case ParamId::GammaD:
        return {ParamWordsTr::tr("Discrete barrier rate"), ParamWordsTr::tr("Fraction of the remaining margin B_d the discrete filter lets be used up per step (0 to 1)."), ParamWordsTr::tr("eqs. 27, 39"), QStringLiteral("gammad")};
    case ParamId::CbfStartDelay:
        return {ParamWordsTr::tr("Safety filter start delay"), ParamWordsTr::tr("Seconds after arming before the safety filter starts acting (the LQR works alone until then)."), {}, QStringLiteral("qp")};
    case ParamId::UMax:
        return {ParamWordsTr::tr("Input limit"), ParamWordsTr::tr("Largest motor duty cycle sent, either sign (1 = full supply voltage)."), {}, QStringLiteral("qp")};
    case ParamId::DeadZoneComp:
        return {ParamWordsTr::tr("Dead-zone compensation"), ParamWordsTr::tr("Duty added in the sign of u to overcome the motor's static friction."), {}, {}};
    case ParamId::ControlPeriod:
        return {ParamWordsTr::tr("Control period"), ParamWordsTr::tr("Time between two control steps in the continuous modes."), {}, {}};
    case ParamId::Ts:
        return {ParamWordsTr::tr("Discrete period Ts"), ParamWordsTr::tr("Sample time of the discrete controller and filter (the paper's Ts = 20 ms)."), {}, QStringLiteral("gammad")};
    case ParamId::TelemetryDecimation:
        return {ParamWordsTr::tr("Telemetry every"), ParamWordsTr::tr("Send one telemetry frame every N control steps."), {}, {}};
    case ParamId::FallenAlpha:
        return {ParamWordsTr::tr("Fallen angle"), ParamWordsTr::tr("Beyond this angle the supervisor declares the pendulum fallen and turns the motor off."), {}, QStringLiteral("faults")};
    case ParamId::WheelOverspeed:
        return {ParamWordsTr::tr("Wheel speed limit"), ParamWordsTr::tr("Above this wheel speed the supervisor turns the motor off."), {}, QStringLiteral("faults")};
    case ParamId::LinkTimeout:
        return {ParamWordsTr::tr("Link timeout"), ParamWordsTr::tr("Without a heartbeat from this program for this long, the controller disarms."), {}, QStringLiteral("faults")};
    case ParamId::QpMaxIterations:
        return {ParamWordsTr::tr("QP iteration limit"), ParamWordsTr::tr("Most iterations the safety filter's QP solver may take per step."), {}, QStringLiteral("qp")};
    case ParamId::QpTolerance:
        return {ParamWordsTr::tr("QP tolerance"), ParamWordsTr::tr("How exactly the QP solver must meet its conditions before it stops."), {}, QStringLiteral("qp")};
    case ParamId::Estimator:
        return {ParamWordsTr::tr("Speeds from"),
                ParamWordsTr::tr("How the controller gets the two speeds from the encoder angles: 1 = Kalman filter "
                  "(a model-based estimate, smooth on the real encoders), 0 = backward Euler (the "
                  "paper's difference of two readings; on the real encoders at the 1 ms period one count "
                  "is 3 rad/s of pendulum speed and 26 rad/s of wheel speed, so u jumps between -1 and +1 at every "
                  "step and the pendulum ends in a limit cycle)."),
                {}, {}};
    case ParamId::RobustCbf:
        return {ParamWordsTr::tr("Robust safety filter"),
                ParamWordsTr::tr("1 = tighten the barrier condition by a bound on the Kalman filter's estimation "
                  "error, so the true angle stays inside the limit, not only the estimate; 0 = the "
                  "paper's condition. Acts with the Kalman filter only."),
                ParamWordsTr::tr("eqs. 32, 37"), QStringLiteral("barrier")};
    case ParamId::CbfForm:
        return {ParamWordsTr::tr("Barrier"),
                ParamWordsTr::tr("1 = exponential CBF on the angle limit: u stays a smooth function of the "
                  "state while the filter acts (no bang-bang at the limit), and it allows for the dead "
                  "zone and the model error below; 0 = the paper's barrier (eq. 32 / eq. 37)."),
                ParamWordsTr::tr("docs/model.md"), QStringLiteral("barrier")};
    case ParamId::CbfP1:
        return {ParamWordsTr::tr("Approach rate"),
                ParamWordsTr::tr("Exponential CBF: the pendulum may approach the limit at most this many times "
                  "its distance from it per second; gamma (gamma_d) is the rate of the second stage."),
                ParamWordsTr::tr("docs/model.md"), QStringLiteral("barrier")};
    case ParamId::ModelError:
        return {ParamWordsTr::tr("Model error covered"),
                ParamWordsTr::tr("Exponential CBF: the relative error of every plant parameter it allows for "
                  "(0.1 = +-10 %); larger is safer on a poorly known rig and keeps the pendulum further "
                  "from the limit."),
                ParamWordsTr::tr("docs/model.md"), QStringLiteral("barrier")};
    case ParamId::RobustK:
        return {ParamWordsTr::tr("Robust margin (sigmas)"),
                ParamWordsTr::tr("How many standard deviations of the estimation error the robust safety filter "
                  "covers: larger is safer and keeps the pendulum further from the limit."),
                ParamWordsTr::tr("eqs. 32, 37"), QStringLiteral("barrier")};
    default:
        break;
    }
    return {};
}

QVector<ParamChoiceWords> paramChoices(protocol::ParamId id) {
    using protocol::ParamId;
    switch (id) {
    case ParamId::Estimator:
        return {{1.0f, ParamWordsTr::tr("Kalman filter")},
                {0.0f, ParamWordsTr::tr("backward Euler (paper)")}};
    case ParamId::RobustCbf:
        return {{1.0f, ParamWordsTr::tr("on")},
                {0.0f, ParamWordsTr::tr("off (paper)")}};
    case ParamId::CbfForm:
        return {{1.0f, ParamWordsTr::tr("exponential CBF")},
                {0.0f, ParamWordsTr::tr("paper (eq. 32 / 37)")}};
    default:
        break;
    }
    return {};
}

QString paramLabel(protocol::ParamId id, const QString& symbol, const QString& unit) {
    const ParamWords w = paramWords(id);
    const QString head = w.label.isEmpty() ? symbol : QStringLiteral("%1 %2").arg(w.label, symbol);
    return unit == QLatin1String("-") || unit.isEmpty() ? head : QStringLiteral("%1 [%2]").arg(head, unit);
}

} // namespace rwp::ui
