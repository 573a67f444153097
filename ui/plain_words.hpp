#pragma once
/// Sentences for the user: fault flags, supervisor state, modes, link states.

#include "core/protocol/faults.hpp"
#include "device/links/link.hpp"

#include <QString>
#include <QStringList>

#include <cstdint>

namespace rwp::ui {

/// The supervisor's limits in force, to name them in the fault sentences (< 0: not known).
struct FaultLimits {
    double fallenAlpha = -1.0;    ///< fallen_alpha [rad]
    double wheelOverspeed = -1.0; ///< wheel_overspeed [rad/s]
};
/// One sentence per set fault bit ("the pendulum fell over (|alpha| > fallen_alpha)"; with the
/// limit when known: "... (|alpha| > fallen_alpha = 0.5 rad)").
[[nodiscard]] QStringList faultSentences(std::uint32_t faults, const FaultLimits& limits = {});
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
[[nodiscard]] QString linkStateText(links::LinkState s);
/// Words for the QP status ("solved", "iteration limit", ...).
[[nodiscard]] QString qpStatusText(protocol::QpStatus s);

} // namespace rwp::ui
