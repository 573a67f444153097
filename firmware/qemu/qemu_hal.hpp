#pragma once
/// HAL of the QEMU mps2-an386 image: UART0 (CMSDK APB UART, a host PTY under
/// `qemu-system-arm -serial pty`) as the serial port, SysTick (25 MHz core clock) as the control
/// timer and the microsecond clock, PRIMASK as the critical section, and the VirtualRig (core/sim
/// plant) in place of the encoders and the motor driver.

#include "firmware/hal/hal.hpp"
#include "firmware/qemu/cmsdk_uart.hpp"
#include "firmware/rig/virtual_rig.hpp"

#include <cstdint>

namespace rwp::fw::qemu {

class QemuHal final : public Hal {
public:
    QemuHal(CmsdkUart& uart, VirtualRig& rig) : m_uart(uart), m_rig(rig) {}

    /// Program SysTick for a tick every periodUs [us] and enable its interrupt.
    /// Thread context at start-up, or from the SysTick handler to change the period.
    void startTimer(std::uint32_t periodUs);

    /// Start of the SysTick handler: account the elapsed period. Interrupt context.
    void onTimerInterrupt() { m_baseUs += m_periodUs; }
    [[nodiscard]] std::uint32_t periodUs() const { return m_periodUs; }
    /// Test hook (`--stall-at S --stall-us N`): the first encoder read at or after atUs [us of
    /// micros()] busy-waits forUs [us], inside the measured part of the control step: a
    /// genuinely slow tick, which must latch loop_overrun. Thread context, before the timer.
    void armStall(std::uint32_t atUs, std::uint32_t forUs) {
        m_stallAtUs = atUs;
        m_stallForUs = forUs;
    }
    /// Time since the last watchdog kick [us]. Thread context (masks the tick while it reads,
    /// so a kick between the two reads cannot make the difference wrap).
    [[nodiscard]] std::uint32_t sinceKickUs() const;

    // Hal
    [[nodiscard]] EncoderSample readEncoders() override;
    void writeMotor(float duty) override { m_rig.setDuty(duty); }
    [[nodiscard]] std::size_t serialRead(std::uint8_t* buf, std::size_t max) override {
        return m_uart.rx().popSome(buf, max);
    }
    [[nodiscard]] std::size_t serialTxSpace() const override { return m_uart.tx().space(); }
    [[nodiscard]] bool serialWrite(const std::uint8_t* data, std::size_t n) override {
        return m_uart.tx().pushAll(data, n);
    }
    [[nodiscard]] std::uint32_t micros() const override;
    void kickWatchdog() override { m_lastKickUs = micros(); }
    [[nodiscard]] std::uint32_t enterCritical() override;
    void exitCritical(std::uint32_t state) override;
    /// Parameter store: RAM (kept while the image runs, lost when QEMU exits), erased 0xFF.
    static constexpr std::size_t kStorageSize = 512; ///< [bytes] (the record is 298)
    [[nodiscard]] std::size_t storageSize() const override { return kStorageSize; }
    [[nodiscard]] bool storageRead(std::size_t offset, void* dst, std::size_t n) override;
    [[nodiscard]] bool storageWrite(std::size_t offset, const void* src, std::size_t n) override;
    /// PLANT_RESET: the rig restarts from its scenario. Called with the tick masked.
    [[nodiscard]] bool resetPlant() override {
        m_rig = VirtualRig(m_rig.options());
        return true;
    }

private:
    CmsdkUart& m_uart;
    VirtualRig& m_rig;
    volatile std::uint32_t m_baseUs = 0;   ///< micros() at the start of the current period
    volatile std::uint32_t m_periodUs = 1000;
    volatile std::uint32_t m_lastKickUs = 0;
    std::uint8_t m_storage[kStorageSize];
    bool m_storageErased = false;
    std::uint32_t m_stallAtUs = 0;
    std::uint32_t m_stallForUs = 0; ///< 0: no stall armed
};

} // namespace rwp::fw::qemu
