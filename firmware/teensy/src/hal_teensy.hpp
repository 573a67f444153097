#pragma once
/// HAL of the Teensy 3.2: two quadrature encoders (PJRC Encoder library), PWM + direction for
/// the VNH5019, USB serial through a fixed transmit ring drained from loop() without blocking,
/// micros(), the MK20DX256 hardware watchdog, and PRIMASK as the critical section.
/// Cannot be compiled without the Teensyduino core (PlatformIO: platform = teensy).

#include "firmware/hal/byte_ring.hpp"
#include "firmware/hal/hal.hpp"

#include <cstddef>
#include <cstdint>

namespace rwp::fw::teensy {

class TeensyHal final : public Hal {
public:
    static constexpr std::size_t kTxRingSize = 4096; ///< [bytes]
    static constexpr std::uint32_t kWatchdogTimeoutMs = 100;

    /// Pins, PWM, encoders. Thread context, in setup().
    void begin();
    /// Enable the watchdog (timeout kWatchdogTimeoutMs). Thread context, just before the
    /// control timer starts; from then on tick() must kick it.
    void enableWatchdog();
    /// True if the last reset was caused by the watchdog (RCM_SRS0).
    [[nodiscard]] static bool resetByWatchdog();
    /// Move queued bytes into the USB serial buffer, never more than it can take (no blocking).
    /// Thread context (loop()).
    void drainTx();

    [[nodiscard]] EncoderSample readEncoders() override;
    void writeMotor(float duty) override;
    [[nodiscard]] std::size_t serialRead(std::uint8_t* buf, std::size_t max) override;
    [[nodiscard]] std::size_t serialTxSpace() const override { return m_tx.space(); }
    [[nodiscard]] bool serialWrite(const std::uint8_t* data, std::size_t n) override {
        return m_tx.pushAll(data, n);
    }
    [[nodiscard]] std::uint32_t micros() const override;
    void kickWatchdog() override;
    [[nodiscard]] std::uint32_t enterCritical() override;
    void exitCritical(std::uint32_t state) override;

private:
    ByteRing<kTxRingSize> m_tx;
    bool m_watchdogOn = false;
};

} // namespace rwp::fw::teensy
