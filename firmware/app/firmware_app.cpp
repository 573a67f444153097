#include "firmware/app/firmware_app.hpp"

namespace rwp::fw {

// Out of line on purpose: the targets construct the application once (the QEMU image twice),
// and the configuration slots' constructors are large.
FirmwareApp::FirmwareApp(Hal& hal, const FirmwareConfig& config)
    : m_loop(hal, config.pendulumCountsPerRev, config.wheelCountsPerRev, config.bootFaults),
      m_params(hal), m_server(hal, config, m_loop, m_params) {}

void FirmwareApp::begin() {
    m_params.begin(); // the stored record or the defaults, built into the slot in force
    m_loop.begin(m_params.inForceSlot(), m_params.spareSlot());
}

} // namespace rwp::fw
