#include "ui/plain_words.hpp"

namespace rwp::ui {

QStringList faultSentences(std::uint32_t faults) {
    QStringList out;
    using namespace protocol::fault;
    if ((faults & kLinkLost) != 0) {
        out << QStringLiteral("link to the host lost (no valid frame for link_timeout)");
    }
    if ((faults & kPendulumFallen) != 0) {
        out << QStringLiteral("pendulum fell over (|alpha| > fallen_alpha)");
    }
    if ((faults & kWheelOverspeed) != 0) {
        out << QStringLiteral("wheel too fast (|theta_dot| > wheel_overspeed)");
    }
    if ((faults & kNonFiniteState) != 0) {
        out << QStringLiteral("sensor reading not a number");
    }
    if ((faults & kNonFiniteCommand) != 0) {
        out << QStringLiteral("controller output not a number");
    }
    if ((faults & kWatchdog) != 0) {
        out << QStringLiteral("controller was reset by its watchdog");
    }
    if ((faults & kLoopOverrun) != 0) {
        out << QStringLiteral("control step took longer than its period");
    }
    const std::uint32_t unknown = faults & ~kAllDefined;
    if (unknown != 0) {
        out << QStringLiteral("unknown fault bits 0x%1").arg(unknown, 0, 16);
    }
    return out;
}

QString supervisorText(protocol::SupervisorState s) {
    switch (s) {
    case protocol::SupervisorState::Disarmed:
        return QStringLiteral("Disarmed: motor off");
    case protocol::SupervisorState::Armed:
        return QStringLiteral("Armed: controller drives the motor");
    case protocol::SupervisorState::FaultLatched:
        return QStringLiteral("Fault latched: motor off until the fault is cleared");
    }
    return QStringLiteral("unknown state");
}

QString supervisorShort(protocol::SupervisorState s) {
    switch (s) {
    case protocol::SupervisorState::Disarmed:
        return QStringLiteral("DISARMED");
    case protocol::SupervisorState::Armed:
        return QStringLiteral("ARMED");
    case protocol::SupervisorState::FaultLatched:
        return QStringLiteral("FAULT");
    }
    return QStringLiteral("?");
}

QString modeText(protocol::ControlMode m) {
    switch (m) {
    case protocol::ControlMode::LqrOnly:
        return QStringLiteral("LQR only");
    case protocol::ControlMode::LqrContinuousCbf:
        return QStringLiteral("LQR + continuous CBF");
    case protocol::ControlMode::LqrDiscreteCbf:
        return QStringLiteral("LQR + discrete CBF");
    }
    return QStringLiteral("unknown mode");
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

QString linkStateText(device::LinkState s) {
    switch (s) {
    case device::LinkState::Disconnected:
        return QStringLiteral("Disconnected");
    case device::LinkState::Connecting:
        return QStringLiteral("Connecting");
    case device::LinkState::Handshaking:
        return QStringLiteral("Handshaking");
    case device::LinkState::Connected:
        return QStringLiteral("Connected");
    case device::LinkState::VersionMismatch:
        return QStringLiteral("Version mismatch");
    case device::LinkState::Lost:
        return QStringLiteral("Link lost");
    }
    return QStringLiteral("?");
}

QString qpStatusText(protocol::QpStatus s) {
    switch (s) {
    case protocol::QpStatus::Solved:
        return QStringLiteral("solved");
    case protocol::QpStatus::IterationLimit:
        return QStringLiteral("iteration limit");
    case protocol::QpStatus::Infeasible:
        return QStringLiteral("infeasible");
    case protocol::QpStatus::NonFinite:
        return QStringLiteral("not finite");
    }
    return QStringLiteral("?");
}

} // namespace rwp::ui
