#pragma once
/// The simulated board: the rig side of the HAL (encoders, motor, watchdog, the microsecond
/// clock, the plant reset) over a VirtualRig, and the one control-period step that both
/// rwp-fw-sil and the host's SimulatedLink (device/) run. Only the serial port differs between
/// them (a PTY there, an in-memory pipe here), so a target derives from RigHal and implements
/// serialRead / serialTxSpace / serialWrite.
///
/// The clock is virtual: micros() is the sum of the control periods stepped so far (the plant's
/// own time), not a wall clock. Two boards stepped with the same rig options and the same host
/// frames at the same ticks therefore produce bit-identical telemetry, wherever they run; a
/// control step takes no virtual time, so TELEMETRY.loop_time_us is 0 on a simulated board
/// (the real step cost is measured on the Teensy and in QEMU).

#include "firmware/app/firmware_app.hpp"
#include "firmware/hal/hal.hpp"
#include "firmware/rig/virtual_rig.hpp"

#include <cstdint>

namespace rwp::fw {

class RigHal : public Hal {
public:
    explicit RigHal(const RigOptions& options) : m_rig(options) {}

    /// Counts per revolution the firmware must be built with for this rig (FirmwareConfig).
    void configure(FirmwareConfig& config) const {
        config.pendulumCountsPerRev = static_cast<float>(m_rig.pendulumCountsPerRev());
        config.wheelCountsPerRev = static_cast<float>(m_rig.wheelCountsPerRev());
    }

    /// One control period: the firmware's tick at the present virtual time, then the plant runs
    /// with the duty it wrote held (ZOH) until the next tick, and the clock moves on to it. The
    /// next tick comes after tickPeriodUs() as read after this tick (a tick that applies a new
    /// period, e.g. a mode switch to the discrete CBF, schedules the next one with it, like the
    /// Teensy's and QEMU's control timers). @return the period stepped [us]
    std::uint32_t step(FirmwareApp& app) {
        app.tick();
        const std::uint32_t periodUs = app.tickPeriodUs();
        m_rig.advance(static_cast<double>(periodUs) * 1e-6);
        m_nowUs += periodUs;
        return periodUs;
    }

    /// Virtual time since boot [us].
    [[nodiscard]] std::uint64_t nowUs() const { return m_nowUs; }
    /// Virtual time since the firmware last kicked the watchdog [us].
    [[nodiscard]] std::uint64_t sinceWatchdogKickUs() const { return m_nowUs - m_lastKickUs; }
    [[nodiscard]] VirtualRig& rig() { return m_rig; }
    [[nodiscard]] const VirtualRig& rig() const { return m_rig; }

    // Hal (rig side)
    [[nodiscard]] EncoderSample readEncoders() override { return m_rig.sample(); }
    void writeMotor(float duty) override { m_rig.setDuty(duty); }
    [[nodiscard]] std::uint32_t micros() const override {
        return static_cast<std::uint32_t>(m_nowUs & 0xFFFFFFFFULL);
    }
    void kickWatchdog() override { m_lastKickUs = m_nowUs; }
    /// Single-threaded targets: tick() and poll() never preempt each other.
    [[nodiscard]] std::uint32_t enterCritical() override { return 0; }
    void exitCritical(std::uint32_t /*state*/) override {}
    [[nodiscard]] bool resetPlant() override {
        m_rig.standUp();
        return true;
    }

protected:
    ~RigHal() = default;

private:
    VirtualRig m_rig;
    std::uint64_t m_nowUs = 0;
    std::uint64_t m_lastKickUs = 0;
};

} // namespace rwp::fw
