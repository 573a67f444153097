#pragma once
/// HAL of the Teensy 3.2: two quadrature encoders (PJRC Encoder library), PWM + direction for
/// the VNH5019, USB serial through a fixed transmit ring drained from loop() without blocking,
/// micros(), the MK20DX256 hardware watchdog, PRIMASK as the critical section, and the core's
/// EEPROM emulation (2 KB in FlexRAM, backed by FlexNVM) as the parameter store.
/// hal_teensy.cpp uses only the Teensyduino API (compiled for the host against a fake of it in
/// tests/teensy); the few Cortex-M4 instructions are in cpu_mk20.cpp.

#include "firmware/hal/hal.hpp"

#include <cstddef>
#include <cstdint>

namespace rwp::fw::teensy31 {

/// One per board (it owns the USB serial port, the encoders and the pins). The transmit ring is
/// a static in hal_teensy.cpp, not a member: a polymorphic global is constant-initialised into
/// .data, which would put 4 KB of zeros into flash as its initial image.
class TeensyHal final : public Hal {
public:
    static constexpr std::size_t kTxRingSize = 4096; ///< [bytes]
    static constexpr std::uint32_t kWatchdogTimeoutMs = 100;
    static constexpr std::size_t kStorageSize = 2048; ///< EEPROM emulation (E2END + 1) [bytes]
    /// storageWrite() kicks the watchdog after each piece of this size [bytes].
    static constexpr std::size_t kStorageWritePiece = 16;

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
    [[nodiscard]] std::size_t serialTxSpace() const override;
    [[nodiscard]] bool serialWrite(const std::uint8_t* data, std::size_t n) override;
    [[nodiscard]] std::uint32_t micros() const override;
    void kickWatchdog() override;
    [[nodiscard]] std::uint32_t enterCritical() override;
    void exitCritical(std::uint32_t state) override;

    /// The whole 2 KB EEPROM emulation [bytes].
    [[nodiscard]] std::size_t storageSize() const override { return kStorageSize; }
    /// Bounds-checked eeprom_read_block(). Thread context.
    [[nodiscard]] bool storageRead(std::size_t offset, void* dst, std::size_t n) override;
    /// Bounds-checked eeprom_write_block(); blocks while the flash is written (milliseconds),
    /// kicking the watchdog every kStorageWritePiece bytes. Thread context, never while armed.
    [[nodiscard]] bool storageWrite(std::size_t offset, const void* src, std::size_t n) override;

private:
    /// The watchdog's unlock needs a bus clock or two before its registers accept writes
    /// (cpu_mk20.cpp).
    static void waitWatchdogUnlocked();

    bool m_watchdogOn = false;
};

} // namespace rwp::fw::teensy31
