#pragma once
/// Supervisor of the firmware: arming, link-loss failsafe, limits, latched faults.
///
/// Rules (issue 4, docs/firmware.md):
///  - boots Disarmed; ARM only with a link that has been healthy (valid host frames with no gap
///    longer than link_timeout) for >= 500 ms, no latched fault and no fault condition present;
///  - while Armed: no valid host frame for link_timeout (default 200 ms) latches link_lost;
///    |alpha| > fallen_alpha latches pendulum_fallen; |theta_dot| > wheel_overspeed latches
///    wheel_overspeed; a NaN/Inf state or command latches nonfinite_state/command. Any of
///    them moves to FaultLatched, where the output is exactly 0 until CLEAR_FAULT succeeds
///    (which leaves the supervisor Disarmed: a new ARM is needed);
///  - CLEAR_FAULT is refused while a condition is still present;
///  - loop_overrun and watchdog are reported (latched bits) but do not by themselves disarm.
///
/// Pure logic: no I/O, no clock (times come in as arguments). All methods run in the control
/// interrupt; inputs may be NaN.

#include "core/protocol/faults.hpp"
#include "core/runtime/runtime_config.hpp"

#include <cstdint>

namespace rwp::fw {

using runtime::SupervisorLimits; // the limits a parameter set configures (core/runtime)

/// Fault bits that force the output to zero and the supervisor to FaultLatched.
inline constexpr std::uint32_t kTrippingFaults =
    protocol::fault::kLinkLost | protocol::fault::kPendulumFallen |
    protocol::fault::kWheelOverspeed | protocol::fault::kNonFiniteState |
    protocol::fault::kNonFiniteCommand;

/// Fault conditions of one sample (fault:: bits): fallen, overspeed, non-finite state.
/// @param alpha [rad], alphaDot [rad/s], thetaDot [rad/s]: may be NaN
/// Context: interrupt.
[[nodiscard]] std::uint32_t stateConditions(float alpha, float alphaDot, float thetaDot,
                                            const SupervisorLimits& limits);

/// Tracks how long the host link has been alive, from the times of valid host frames.
class LinkMonitor {
public:
    /// Called every tick with the time of the latest valid host frame (if any has arrived).
    /// @param nowUs current time [us, wrapping]; lastRxUs time of the last valid frame [us]
    /// Context: interrupt.
    void update(std::uint32_t nowUs, bool anyFrame, std::uint32_t lastRxUs,
                const SupervisorLimits& limits);
    /// A valid frame arrived within link_timeout.
    [[nodiscard]] bool alive() const { return m_alive; }
    /// Alive for at least linkHealthyUs without a gap.
    [[nodiscard]] bool healthy() const { return m_healthy; }

private:
    bool m_alive = false;
    bool m_healthy = false;
    std::uint32_t m_upSinceUs = 0;
};

class Supervisor {
public:
    [[nodiscard]] protocol::SupervisorState state() const { return m_state; }
    /// Latched fault bits (fault::).
    [[nodiscard]] std::uint32_t faults() const { return m_faults; }
    [[nodiscard]] bool armed() const { return m_state == protocol::SupervisorState::Armed; }

    /// Latch bits that are reported but do not trip (watchdog reset, loop overrun).
    void report(std::uint32_t bits) { m_faults |= bits & ~kTrippingFaults; }

    /// One tick of monitoring. Latches every present condition while Armed and trips to
    /// FaultLatched if any of them is a tripping fault.
    /// @param conditions stateConditions() of this sample
    /// @param command the command about to be applied [duty] (may be NaN)
    /// @param linkAlive LinkMonitor::alive()
    /// @return the output to apply: command when still Armed, else exactly 0.0f
    /// Context: interrupt.
    [[nodiscard]] float gate(std::uint32_t conditions, float command, bool linkAlive);

    /// ARM request. @param conditions stateConditions() now
    [[nodiscard]] protocol::CommandResult arm(bool linkHealthy, std::uint32_t conditions);
    /// DISARM request: Armed -> Disarmed (a latched fault stays latched).
    [[nodiscard]] protocol::CommandResult disarm();
    /// CLEAR_FAULT request for the bits in mask. Refused while a masked tripping condition is
    /// present. When no tripping bit remains, FaultLatched -> Disarmed.
    [[nodiscard]] protocol::CommandResult clearFault(std::uint32_t mask, std::uint32_t conditions);

private:
    protocol::SupervisorState m_state = protocol::SupervisorState::Disarmed;
    std::uint32_t m_faults = 0;
};

} // namespace rwp::fw
