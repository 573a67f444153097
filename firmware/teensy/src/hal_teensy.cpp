#include "hal_teensy.hpp"

#include "pins.hpp"

#include "firmware/hal/byte_ring.hpp"

#include <Arduino.h>
#include <Encoder.h>
#include <avr/eeprom.h>

#include <cstdint>

namespace rwp::fw::teensy31 {
namespace {

// Encoder objects attach pin-change interrupts (x4 decoding); constructed at static init.
Encoder g_pendulumEncoder(pins::kPendulumEncA, pins::kPendulumEncB);
Encoder g_wheelEncoder(pins::kWheelEncA, pins::kWheelEncB);

/// USB transmit ring: frames queued by tick() and poll(), drained by loop(). Zero-initialised
/// (.bss).
ByteRing<TeensyHal::kTxRingSize> g_tx;

constexpr std::uint32_t kPwmMax = (1U << pins::kPwmResolutionBits) - 1U;
static_assert(TeensyHal::kStorageSize == E2END + 1, "EEPROM emulation size of the MK20DX256");

/// True if [offset, offset + n) lies inside the EEPROM (no overflow for any offset and n).
constexpr bool inStorage(std::size_t offset, std::size_t n) {
    return offset <= TeensyHal::kStorageSize && n <= TeensyHal::kStorageSize - offset;
}

/// The core addresses the emulated EEPROM through pointers holding the byte offset (AVR style).
void* eepromAddress(std::size_t offset) {
    return reinterpret_cast<void*>(static_cast<std::uintptr_t>(offset));
}

} // namespace

void TeensyHal::begin() {
    pinMode(pins::kMotorInA, OUTPUT);
    pinMode(pins::kMotorInB, OUTPUT);
    pinMode(pins::kMotorPwm, OUTPUT);
    pinMode(pins::kMotorEnDiag, INPUT_PULLUP);
    pinMode(pins::kLed, OUTPUT);
    digitalWriteFast(pins::kMotorInA, LOW);
    digitalWriteFast(pins::kMotorInB, LOW);
    analogWriteResolution(pins::kPwmResolutionBits);
    analogWriteFrequency(pins::kMotorPwm, static_cast<float>(pins::kPwmFrequencyHz));
    analogWrite(pins::kMotorPwm, 0);
    g_pendulumEncoder.write(0); // 0 counts = the pendulum's position at power-up: hold it upright
    g_wheelEncoder.write(0);
}

EncoderSample TeensyHal::readEncoders() {
    EncoderSample s;
    s.pendulum = pins::kPendulumSign * g_pendulumEncoder.read();
    s.wheel = pins::kWheelSign * g_wheelEncoder.read();
    s.valid = true;
    return s;
}

void TeensyHal::writeMotor(float duty) {
    // NaN and exactly 0 -> no drive: PWM 0 and INA = INB = 0 (VNH5019: brake to GND).
    if (!(duty == duty) || duty == 0.0f) {
        analogWrite(pins::kMotorPwm, 0);
        digitalWriteFast(pins::kMotorInA, LOW);
        digitalWriteFast(pins::kMotorInB, LOW);
        digitalWriteFast(pins::kLed, LOW);
        return;
    }
    float d = duty * static_cast<float>(pins::kMotorSign);
    d = d > 1.0f ? 1.0f : (d < -1.0f ? -1.0f : d);
    const bool forward = d > 0.0f;
    const float magnitude = forward ? d : -d;
    const auto pwm = static_cast<std::uint32_t>(magnitude * static_cast<float>(kPwmMax) + 0.5f);
    digitalWriteFast(pins::kMotorInA, forward ? HIGH : LOW);
    digitalWriteFast(pins::kMotorInB, forward ? LOW : HIGH);
    analogWrite(pins::kMotorPwm, static_cast<int>(pwm > kPwmMax ? kPwmMax : pwm));
    digitalWriteFast(pins::kLed, HIGH);
}

std::size_t TeensyHal::serialRead(std::uint8_t* buf, std::size_t max) {
    std::size_t n = 0;
    int avail = Serial.available();
    while (avail > 0 && n < max) {
        const int c = Serial.read();
        if (c < 0) {
            break;
        }
        buf[n++] = static_cast<std::uint8_t>(c);
        --avail;
    }
    return n;
}

std::size_t TeensyHal::serialTxSpace() const {
    return g_tx.space();
}

bool TeensyHal::serialWrite(const std::uint8_t* data, std::size_t n) {
    return g_tx.pushAll(data, n);
}

void TeensyHal::drainTx() {
    for (;;) {
        const int room = Serial.availableForWrite();
        std::size_t len = 0;
        const std::uint8_t* p = g_tx.peekContiguous(len);
        if (len == 0U || room <= 0) {
            return;
        }
        const std::size_t n =
            len < static_cast<std::size_t>(room) ? len : static_cast<std::size_t>(room);
        const std::size_t written = Serial.write(p, n);
        g_tx.consume(written);
        if (written < n) {
            return;
        }
    }
}

std::uint32_t TeensyHal::micros() const {
    return ::micros();
}

bool TeensyHal::resetByWatchdog() {
    return (RCM_SRS0 & RCM_SRS0_WDOG) != 0;
}

void TeensyHal::enableWatchdog() {
    // The Teensyduino start-up code unlocked the watchdog and left ALLOWUPDATE set, so it can be
    // reconfigured once here. Unlock sequence, then configure within the unlock window.
    const std::uint32_t s = enterCritical();
    WDOG_UNLOCK = WDOG_UNLOCK_SEQ1;
    WDOG_UNLOCK = WDOG_UNLOCK_SEQ2;
    waitWatchdogUnlocked();
    WDOG_TOVALH = 0;
    WDOG_TOVALL = kWatchdogTimeoutMs; // LPO clock, 1 kHz
    WDOG_PRESC = 0;
    WDOG_STCTRLH = WDOG_STCTRLH_ALLOWUPDATE | WDOG_STCTRLH_WDOGEN | WDOG_STCTRLH_WAITEN |
                   WDOG_STCTRLH_STOPEN; // CLKSRC = 0: LPO
    exitCritical(s);
    m_watchdogOn = true;
}

void TeensyHal::kickWatchdog() {
    if (!m_watchdogOn) {
        return;
    }
    // The two refresh words must follow each other within 20 bus clocks: no interrupt between.
    const std::uint32_t s = enterCritical();
    WDOG_REFRESH = 0xA602;
    WDOG_REFRESH = 0xB480;
    exitCritical(s);
}

bool TeensyHal::storageRead(std::size_t offset, void* dst, std::size_t n) {
    if (!inStorage(offset, n) || (dst == nullptr && n != 0U)) {
        return false;
    }
    if (n != 0U) {
        eeprom_read_block(dst, eepromAddress(offset), static_cast<std::uint32_t>(n));
    }
    return true;
}

bool TeensyHal::storageWrite(std::size_t offset, const void* src, std::size_t n) {
    if (!inStorage(offset, n) || (src == nullptr && n != 0U)) {
        return false;
    }
    // eeprom_write_block() blocks until every changed byte is in the FlexRAM (unchanged bytes
    // are not rewritten), up to milliseconds per 32-bit word: never while armed (the caller's
    // rule). loop() is busy here, so the application's tick stops kicking the watchdog (it kicks
    // only while poll() runs); a record of a few hundred bytes could outlast the 100 ms timeout.
    // So the write goes in small pieces and the (alive) thread kicks between them itself.
    const auto* bytes = static_cast<const std::uint8_t*>(src);
    while (n != 0U) {
        const std::size_t piece = n < kStorageWritePiece ? n : kStorageWritePiece;
        eeprom_write_block(bytes, eepromAddress(offset), static_cast<std::uint32_t>(piece));
        kickWatchdog();
        bytes += piece;
        offset += piece;
        n -= piece;
    }
    return true;
}

} // namespace rwp::fw::teensy31
