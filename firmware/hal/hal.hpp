#pragma once
/// The thin hardware abstraction under the portable firmware application (firmware/app).
///
/// Three implementations: the Teensy 3.2 (firmware/teensy), QEMU mps2-an386 with a virtual plant
/// (firmware/qemu) and the Linux software-in-the-loop binary (firmware/sil); the unit tests add
/// a fake. Everything here is fixed-size and never blocks.
///
/// Contexts: the application's tick() runs in interrupt context (the control timer) and calls
/// readEncoders(), writeMotor(), serialWrite()/serialTxSpace(), micros() and kickWatchdog();
/// the application's poll() runs in thread context (the main loop) and calls serialRead(),
/// serialWrite() inside enterCritical()/exitCritical(), and micros(). An implementation must make
/// these safe in those contexts (single-producer/single-consumer rings, see byte_ring.hpp).
///
/// The destructor is protected and non-virtual on purpose: HAL objects are never deleted through
/// this interface, and a virtual destructor would drag operator delete (and the heap) into the
/// MCU images.

#include "core/runtime/encoder_counts.hpp"

#include <cstddef>
#include <cstdint>

namespace rwp::fw {

/// Raw quadrature counts (core/runtime/control_step.hpp).
using EncoderSample = runtime::EncoderCounts;

class Hal {
public:
    Hal() = default;
    Hal(const Hal&) = delete;
    Hal& operator=(const Hal&) = delete;

    /// Latch both encoders. Interrupt context (control tick).
    [[nodiscard]] virtual EncoderSample readEncoders() = 0;

    /// Drive the motor: duty in [-1, 1] -> PWM magnitude + direction. The application passes
    /// exactly 0.0f whenever it is not armed or a fault is latched; an implementation must map
    /// 0 to zero PWM (no drive) and clamp anything outside [-1, 1]. A NaN must be treated as 0.
    /// Interrupt context (control tick).
    virtual void writeMotor(float duty) = 0;

    /// Copy up to max received bytes into buf. Never blocks. Thread context.
    /// @return bytes copied (0 if none are pending)
    [[nodiscard]] virtual std::size_t serialRead(std::uint8_t* buf, std::size_t max) = 0;

    /// Free space of the fixed transmit buffer [bytes]. Any context (the caller holds the
    /// critical section when it is in thread context).
    [[nodiscard]] virtual std::size_t serialTxSpace() const = 0;

    /// Queue n bytes for transmission: all of them, or none if they do not fit. Never blocks.
    /// @return false if nothing was queued (the caller counts the frame as dropped)
    [[nodiscard]] virtual bool serialWrite(const std::uint8_t* data, std::size_t n) = 0;

    /// Free-running microsecond clock, wrapping at 2^32 [us]. Any context.
    [[nodiscard]] virtual std::uint32_t micros() const = 0;

    /// Kick the hardware watchdog. Interrupt context (control tick).
    virtual void kickWatchdog() = 0;

    /// Mask the control-tick interrupt (and anything else that writes the transmit buffer).
    /// @return opaque state for exitCritical()
    [[nodiscard]] virtual std::uint32_t enterCritical() = 0;
    /// Restore the state returned by enterCritical().
    virtual void exitCritical(std::uint32_t state) = 0;

    // --- optional services (a target that lacks one keeps the default) ------------------------

    /// Size of the non-volatile parameter store [bytes]: the Teensy's EEPROM emulation, a file
    /// for the SIL, RAM for QEMU, a buffer for the fake HAL. 0 = no persistent storage.
    [[nodiscard]] virtual std::size_t storageSize() const { return 0; }
    /// Read n bytes at offset into dst. Thread context, never while armed.
    /// @return false if the range is outside storageSize() or the medium failed
    [[nodiscard]] virtual bool storageRead(std::size_t offset, void* dst, std::size_t n) {
        (void)offset, (void)dst, (void)n;
        return false;
    }
    /// Write n bytes from src at offset. Thread context, never while armed (on the Teensy a
    /// flash-backed EEPROM write stalls the CPU for milliseconds).
    /// @return false if the range is outside storageSize() or the medium failed
    [[nodiscard]] virtual bool storageWrite(std::size_t offset, const void* src, std::size_t n) {
        (void)offset, (void)src, (void)n;
        return false;
    }
    /// Stand the virtual pendulum up again (what a student does by hand on the real rig).
    /// Simulated targets only; thread context, never while armed.
    /// @return false where there is no virtual plant (the Teensy)
    [[nodiscard]] virtual bool resetPlant() { return false; }

protected:
    ~Hal() = default;
};

/// RAII guard for Hal::enterCritical()/exitCritical().
class CriticalSection {
public:
    explicit CriticalSection(Hal& hal) : m_hal(hal), m_state(hal.enterCritical()) {}
    ~CriticalSection() { m_hal.exitCritical(m_state); }
    CriticalSection(const CriticalSection&) = delete;
    CriticalSection& operator=(const CriticalSection&) = delete;

private:
    Hal& m_hal;
    std::uint32_t m_state;
};

} // namespace rwp::fw
