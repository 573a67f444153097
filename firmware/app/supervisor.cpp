#include "firmware/app/supervisor.hpp"

#include "core/protocol/wire.hpp"

namespace rwp::fw {

using protocol::CommandResult;
using protocol::SupervisorState;
namespace fault = protocol::fault;

std::uint32_t stateConditions(float alpha, float alphaDot, float thetaDot,
                              const SupervisorLimits& limits) {
    // Bit-pattern finiteness test: stays correct even if someone builds with -ffast-math.
    if (!protocol::isFiniteFloat(alpha) || !protocol::isFiniteFloat(alphaDot) ||
        !protocol::isFiniteFloat(thetaDot)) {
        return fault::kNonFiniteState;
    }
    std::uint32_t c = 0;
    if (alpha > limits.fallenAlpha || alpha < -limits.fallenAlpha) {
        c |= fault::kPendulumFallen;
    }
    if (thetaDot > limits.wheelOverspeed || thetaDot < -limits.wheelOverspeed) {
        c |= fault::kWheelOverspeed;
    }
    return c;
}

void LinkMonitor::update(std::uint32_t nowUs, bool anyFrame, std::uint32_t lastRxUs,
                         const SupervisorLimits& limits) {
    // Unsigned differences are wrap-safe for gaps below 71 minutes.
    const bool alive = anyFrame && (nowUs - lastRxUs) <= limits.linkTimeoutUs;
    if (alive && !m_alive) {
        m_upSinceUs = lastRxUs;
    }
    m_alive = alive;
    m_healthy = alive && (nowUs - m_upSinceUs) >= limits.linkHealthyUs;
}

float Supervisor::gate(std::uint32_t conditions, float command, bool linkAlive) {
    if (m_state == SupervisorState::Armed) {
        std::uint32_t trip = conditions & kTrippingFaults;
        if (!linkAlive) {
            trip |= fault::kLinkLost;
        }
        if (!protocol::isFiniteFloat(command)) {
            trip |= fault::kNonFiniteCommand;
        }
        if (trip != 0U) {
            m_faults |= trip;
            m_state = SupervisorState::FaultLatched;
        }
    }
    return m_state == SupervisorState::Armed ? command : 0.0f;
}

CommandResult Supervisor::arm(bool linkHealthy, std::uint32_t conditions) {
    if (m_state == SupervisorState::Armed) {
        return CommandResult::Ok;
    }
    if (m_state == SupervisorState::FaultLatched || (m_faults & kTrippingFaults) != 0U) {
        return CommandResult::FaultLatched;
    }
    if (!linkHealthy) {
        return CommandResult::LinkNotHealthy;
    }
    if ((conditions & kTrippingFaults) != 0U) {
        return CommandResult::FaultActive;
    }
    m_state = SupervisorState::Armed;
    return CommandResult::Ok;
}

CommandResult Supervisor::disarm() {
    if (m_state == SupervisorState::Armed) {
        m_state = SupervisorState::Disarmed;
    }
    return CommandResult::Ok;
}

CommandResult Supervisor::clearFault(std::uint32_t mask, std::uint32_t conditions) {
    if ((conditions & mask & kTrippingFaults) != 0U) {
        return CommandResult::FaultActive;
    }
    m_faults &= ~mask;
    if (m_state == SupervisorState::FaultLatched && (m_faults & kTrippingFaults) == 0U) {
        m_state = SupervisorState::Disarmed;
    }
    return CommandResult::Ok;
}

} // namespace rwp::fw
