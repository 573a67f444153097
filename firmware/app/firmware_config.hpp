#pragma once
/// Target-specific constants of the firmware application, given at construction.

#include "core/model/paper.hpp"
#include "core/protocol/messages.hpp"

#include <cstdint>

namespace rwp::fw {

struct FirmwareConfig {
    const char* name = "rwp-fw";                                       ///< IDENTITY.name
    protocol::FirmwareTarget target = protocol::FirmwareTarget::Unknown; ///< IDENTITY.target
    std::uint16_t protocolVersion = 0; ///< IDENTITY.protocol_version; 0 = this build's version
    float pendulumCountsPerRev = static_cast<float>(model::paper::kPendulumCountsPerRev); ///< [counts/rev]
    float wheelCountsPerRev = static_cast<float>(model::paper::kWheelCountsPerRev); ///< [counts/rev]
    std::uint32_t bootFaults = 0;         ///< fault bits to report from boot (e.g. watchdog)
};

} // namespace rwp::fw
