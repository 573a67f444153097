#include "ui/plain_words.hpp"

#include <QCoreApplication>

namespace rwp::ui {

/// Translation context of this file (docs/gui.md "Translating").
struct PlainWordsTr {
    Q_DECLARE_TR_FUNCTIONS(rwp::ui::PlainWords)
};

QStringList faultSentences(std::uint32_t faults, const FaultLimits& limits) {
    QStringList out;
    using namespace protocol::fault;
    if ((faults & kLinkLost) != 0) {
        out << PlainWordsTr::tr("link to the host lost (no valid frame for link_timeout)");
    }
    if ((faults & kPendulumFallen) != 0) {
        out << (limits.fallenAlpha >= 0.0
                    ? PlainWordsTr::tr("pendulum fell over (|alpha| > fallen_alpha = %1 rad)").arg(limits.fallenAlpha, 0, 'g', 3)
                    : PlainWordsTr::tr("pendulum fell over (|alpha| > fallen_alpha)"));
    }
    if ((faults & kWheelOverspeed) != 0) {
        out << (limits.wheelOverspeed >= 0.0
                    ? PlainWordsTr::tr("wheel too fast (|theta_dot| > wheel_overspeed = %1 rad/s)").arg(limits.wheelOverspeed, 0, 'g', 4)
                    : PlainWordsTr::tr("wheel too fast (|theta_dot| > wheel_overspeed)"));
    }
    if ((faults & kNonFiniteState) != 0) {
        out << PlainWordsTr::tr("sensor reading not a number");
    }
    if ((faults & kNonFiniteCommand) != 0) {
        out << PlainWordsTr::tr("controller output not a number");
    }
    if ((faults & kWatchdog) != 0) {
        out << PlainWordsTr::tr("controller was reset by its watchdog");
    }
    if ((faults & kLoopOverrun) != 0) {
        out << PlainWordsTr::tr("control step took longer than its period");
    }
    const std::uint32_t unknown = faults & ~kAllDefined;
    if (unknown != 0) {
        out << PlainWordsTr::tr("unknown fault bits 0x%1").arg(unknown, 0, 16);
    }
    return out;
}

QString supervisorText(protocol::SupervisorState s) {
    switch (s) {
    case protocol::SupervisorState::Disarmed:
        return PlainWordsTr::tr("Disarmed: motor off");
    case protocol::SupervisorState::Armed:
        return PlainWordsTr::tr("Armed: controller drives the motor");
    case protocol::SupervisorState::FaultLatched:
        return PlainWordsTr::tr("Fault latched: motor off until the fault is cleared");
    }
    return PlainWordsTr::tr("unknown state");
}

QString supervisorShort(protocol::SupervisorState s) {
    switch (s) {
    case protocol::SupervisorState::Disarmed:
        return PlainWordsTr::tr("DISARMED");
    case protocol::SupervisorState::Armed:
        return PlainWordsTr::tr("ARMED");
    case protocol::SupervisorState::FaultLatched:
        return PlainWordsTr::tr("FAULT");
    }
    return QStringLiteral("?");
}

QString modeText(protocol::ControlMode m) {
    switch (m) {
    case protocol::ControlMode::LqrOnly:
        return PlainWordsTr::tr("LQR only");
    case protocol::ControlMode::LqrContinuousCbf:
        return PlainWordsTr::tr("LQR + continuous CBF");
    case protocol::ControlMode::LqrDiscreteCbf:
        return PlainWordsTr::tr("LQR + discrete CBF");
    }
    return PlainWordsTr::tr("unknown mode");
}

QString modeSlug(protocol::ControlMode m) {
    switch (m) {
    case protocol::ControlMode::LqrOnly:
        return QStringLiteral("lqr");
    case protocol::ControlMode::LqrContinuousCbf:
        return QStringLiteral("lqr-ccbf");
    case protocol::ControlMode::LqrDiscreteCbf:
        return QStringLiteral("lqr-dcbf");
    }
    return QStringLiteral("mode");
}

QString linkStateText(links::LinkState s) {
    switch (s) {
    case links::LinkState::Disconnected:
        return PlainWordsTr::tr("Disconnected");
    case links::LinkState::Connecting:
        return PlainWordsTr::tr("Connecting");
    case links::LinkState::Handshaking:
        return PlainWordsTr::tr("Handshaking");
    case links::LinkState::Connected:
        return PlainWordsTr::tr("Connected");
    case links::LinkState::VersionMismatch:
        return PlainWordsTr::tr("Version mismatch");
    case links::LinkState::Lost:
        return PlainWordsTr::tr("Link lost");
    }
    return QStringLiteral("?");
}

QString qpStatusText(protocol::QpStatus s) {
    switch (s) {
    case protocol::QpStatus::Solved:
        return PlainWordsTr::tr("solved");
    case protocol::QpStatus::IterationLimit:
        return PlainWordsTr::tr("iteration limit");
    case protocol::QpStatus::Infeasible:
        return PlainWordsTr::tr("infeasible");
    case protocol::QpStatus::NonFinite:
        return PlainWordsTr::tr("not finite");
    }
    return QStringLiteral("?");
}

} // namespace rwp::ui
