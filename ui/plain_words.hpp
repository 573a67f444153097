#pragma once
/// Sentences for the user: fault flags, supervisor state, modes, link states.

#include "core/protocol/faults.hpp"
#include "device/link.hpp"

#include <QString>
#include <QStringList>

#include <cstdint>

namespace rwp::ui {

/// One sentence per set fault bit ("the pendulum fell over (|alpha| > fallen_alpha)").
[[nodiscard]] QStringList faultSentences(std::uint32_t faults);
/// "Disarmed: motor off", "Armed: controller driving the motor", "Fault latched: motor off
/// until the fault is cleared".
[[nodiscard]] QString supervisorText(protocol::SupervisorState s);
/// Short name of the state ("DISARMED", "ARMED", "FAULT").
[[nodiscard]] QString supervisorShort(protocol::SupervisorState s);
/// "LQR only", "LQR + continuous CBF", "LQR + discrete CBF".
[[nodiscard]] QString modeText(protocol::ControlMode m);
/// File-name friendly mode ("lqr", "lqr-ccbf", "lqr-dcbf").
[[nodiscard]] QString modeSlug(protocol::ControlMode m);
/// "Connected", "Version mismatch", ...
[[nodiscard]] QString linkStateText(device::LinkState s);
/// Words for the QP status ("solved", "iteration limit", ...).
[[nodiscard]] QString qpStatusText(protocol::QpStatus s);

} // namespace rwp::ui
