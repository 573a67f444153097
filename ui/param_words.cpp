#include "ui/param_words.hpp"

#include <QCoreApplication>

namespace rwp::ui {

namespace {
QString t(const char* s) { return QCoreApplication::translate("rwp::ui::ParamWords", s); }
} // namespace

ParamWords paramWords(protocol::ParamId id) {
    using protocol::ParamId;
    switch (id) {
    case ParamId::Mode:
        return {t("Control mode"), t("LQR alone, or LQR with the continuous or the discrete safety filter."), {}, QStringLiteral("qp")};
    case ParamId::K1:
        return {t("LQR gain on alpha"), t("Motor duty per radian of pendulum angle in u = -K x."), t("eq. 30"), QStringLiteral("lqr")};
    case ParamId::K2:
        return {t("LQR gain on alpha rate"), t("Motor duty per rad/s of pendulum angular speed in u = -K x."), t("eq. 30"), QStringLiteral("lqr")};
    case ParamId::K3:
        return {t("LQR gain on wheel speed"), t("Motor duty per rad/s of wheel speed in u = -K x."), t("eq. 30"), QStringLiteral("lqr")};
    case ParamId::KRef:
        return {t("Reference gain (feed-forward)"), t("Lower-case k1: multiplies the reference alpha_ref so that alpha follows it; not the LQR gain K1."), t("eq. 31"), QStringLiteral("lqr")};
    case ParamId::Kd1:
        return {t("Discrete LQR gain on alpha"), t("The discrete controller's gain on the pendulum angle (used at the period Ts)."), t("eq. 35"), QStringLiteral("lqr")};
    case ParamId::Kd2:
        return {t("Discrete LQR gain on alpha rate"), t("The discrete controller's gain on the pendulum angular speed."), t("eq. 35"), QStringLiteral("lqr")};
    case ParamId::Kd3:
        return {t("Discrete LQR gain on wheel speed"), t("The discrete controller's gain on the wheel speed."), t("eq. 35"), QStringLiteral("lqr")};
    case ParamId::KdRef:
        return {t("Discrete reference gain"), t("Lower-case kd1: multiplies alpha_ref in the discrete controller."), t("eq. 36"), QStringLiteral("lqr")};
    case ParamId::Gamma:
        return {t("Barrier rate"), t("How fast the continuous safety filter lets h(x) approach zero: larger allows coming closer to the limit sooner."), t("eqs. 15, 19"), QStringLiteral("gamma")};
    case ParamId::C1:
        return {t("Barrier weight on alpha"), t("Scales alpha^2 in the barrier h(x); with alpha_max it sets the size of the safe set."), t("eq. 32"), QStringLiteral("barrier")};
    case ParamId::C2:
        return {t("Barrier weight on alpha rate"), t("Scales alpha_dot^2 in h(x): larger makes fast motion towards the limit count as less safe."), t("eq. 32"), QStringLiteral("barrier")};
    case ParamId::AlphaMax:
        return {t("Angle limit"), t("The largest pendulum angle the safety filter allows, either side of upright."), t("eqs. 32, 37"), QStringLiteral("alphamax")};
    case ParamId::GammaD:
        return {t("Discrete barrier rate"), t("Fraction of the remaining margin B_d the discrete filter lets be used up per step (0 to 1)."), t("eqs. 27, 39"), QStringLiteral("gammad")};
    case ParamId::CbfStartDelay:
        return {t("Safety filter start delay"), t("Seconds after arming before the safety filter starts acting (the LQR works alone until then)."), {}, QStringLiteral("qp")};
    case ParamId::UMax:
        return {t("Input limit"), t("Largest motor duty cycle sent, either sign (1 = full supply voltage)."), {}, QStringLiteral("qp")};
    case ParamId::DeadZoneComp:
        return {t("Dead-zone compensation"), t("Duty added in the sign of u to overcome the motor's static friction."), {}, {}};
    case ParamId::ControlPeriod:
        return {t("Control period"), t("Time between two control steps in the continuous modes."), {}, {}};
    case ParamId::Ts:
        return {t("Discrete period Ts"), t("Sample time of the discrete controller and filter (the paper's Ts = 20 ms)."), {}, QStringLiteral("gammad")};
    case ParamId::TelemetryDecimation:
        return {t("Telemetry every"), t("Send one telemetry frame every N control steps."), {}, {}};
    case ParamId::FallenAlpha:
        return {t("Fallen angle"), t("Beyond this angle the supervisor declares the pendulum fallen and turns the motor off."), {}, QStringLiteral("faults")};
    case ParamId::WheelOverspeed:
        return {t("Wheel speed limit"), t("Above this wheel speed the supervisor turns the motor off."), {}, QStringLiteral("faults")};
    case ParamId::LinkTimeout:
        return {t("Link timeout"), t("Without a heartbeat from this program for this long, the controller disarms."), {}, QStringLiteral("faults")};
    case ParamId::QpMaxIterations:
        return {t("QP iteration limit"), t("Most iterations the safety filter's QP solver may take per step."), {}, QStringLiteral("qp")};
    case ParamId::QpTolerance:
        return {t("QP tolerance"), t("How exactly the QP solver must meet its conditions before it stops."), {}, QStringLiteral("qp")};
    case ParamId::Estimator:
        return {t("Velocity estimator"),
                t("How the controller gets the two speeds from the encoder angles: 1 = Kalman filter "
                  "(a model-based estimate, smooth on the real encoders), 0 = backward Euler (the "
                  "paper's difference of two readings; on the real encoders at the 1 ms period one count "
                  "is 3 rad/s of pendulum speed and 26 rad/s of wheel speed, so u jumps between -1 and +1 at every "
                  "step and the pendulum ends in a limit cycle)."),
                {}, {}};
    case ParamId::RobustCbf:
        return {t("Robust safety filter"),
                t("1 = tighten the barrier condition by a bound on the Kalman filter's estimation "
                  "error, so the true angle stays inside the limit, not only the estimate; 0 = the "
                  "paper's condition. Acts with the Kalman filter only."),
                t("eqs. 32, 37"), QStringLiteral("barrier")};
    case ParamId::RobustK:
        return {t("Robust margin (sigmas)"),
                t("How many standard deviations of the estimation error the robust safety filter "
                  "covers: larger is safer and keeps the pendulum further from the limit."),
                t("eqs. 32, 37"), QStringLiteral("barrier")};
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
