#include "Arduino.h"
#include "Encoder.h"
#include "avr/eeprom.h"

#include "firmware/teensy/src/hal_teensy.hpp"

#include <cstdint>
#include <cstring>

namespace fake {

Board& board() {
    static Board b;
    return b;
}

void reset() {
    Board& b = board();
    auto pins = b.encoderPins; // constructed once, at static initialisation
    b = Board{};
    b.encoderPins = pins;
    reg::rcmSrs0.set(0);
}

std::vector<Event> eventsOf(const std::string& what) {
    std::vector<Event> out;
    for (const Event& e : board().events) {
        if (e.what == what) {
            out.push_back(e);
        }
    }
    return out;
}

namespace reg {
Register<std::uint16_t> wdogStctrlh("WDOG_STCTRLH");
Register<std::uint16_t> wdogTovalh("WDOG_TOVALH");
Register<std::uint16_t> wdogTovall("WDOG_TOVALL");
Register<std::uint16_t> wdogRefresh("WDOG_REFRESH");
Register<std::uint16_t> wdogUnlock("WDOG_UNLOCK");
Register<std::uint16_t> wdogPresc("WDOG_PRESC");
Register<std::uint8_t> rcmSrs0("RCM_SRS0");
} // namespace reg

namespace {
/// Offset encoded in an AVR-style EEPROM address; counts out-of-range use.
bool eepromRange(const void* addr, std::uint32_t len, std::size_t& offset) {
    offset = static_cast<std::size_t>(reinterpret_cast<std::uintptr_t>(addr));
    if (offset > E2END + 1U || len > E2END + 1U - offset) {
        ++board().eepromOutOfRange;
        return false;
    }
    return true;
}
} // namespace

} // namespace fake

void pinMode(std::uint8_t pin, std::uint8_t mode) {
    fake::board().pinModes[pin] = mode;
    fake::board().events.push_back({"pinMode", std::to_string(pin), mode});
}

void digitalWriteFast(std::uint8_t pin, std::uint8_t val) {
    fake::board().pinLevels[pin] = val;
    fake::board().events.push_back({"digitalWrite", std::to_string(pin), val});
}

void analogWrite(std::uint8_t pin, int val) {
    fake::board().pwm[pin] = val;
    fake::board().events.push_back({"analogWrite", std::to_string(pin), val});
}

std::uint32_t analogWriteResolution(std::uint32_t bits) {
    const std::uint32_t old = fake::board().pwmResolutionBits;
    fake::board().pwmResolutionBits = bits;
    return old;
}

void analogWriteFrequency(std::uint8_t pin, float frequency) {
    fake::board().pwmFrequency[pin] = frequency;
}

std::uint32_t micros() {
    return fake::board().microsNow;
}

usb_serial_class Serial;

void usb_serial_class::begin(long /*baud*/) {}

int usb_serial_class::available() {
    auto& s = fake::board().serial;
    return static_cast<int>(s.rx.size()) + s.overstateAvailable;
}

int usb_serial_class::read() {
    auto& s = fake::board().serial;
    if (s.rx.empty()) {
        return -1;
    }
    const std::uint8_t c = s.rx.front();
    s.rx.pop_front();
    return c;
}

int usb_serial_class::availableForWrite() {
    return fake::board().serial.room;
}

std::size_t usb_serial_class::write(const std::uint8_t* buffer, std::size_t size) {
    auto& s = fake::board().serial;
    ++s.writeCalls;
    std::size_t n = size;
    const std::size_t room = s.room > 0 ? static_cast<std::size_t>(s.room) : 0U;
    n = n < room ? n : room;
    n = n < s.acceptPerWrite ? n : s.acceptPerWrite;
    s.tx.insert(s.tx.end(), buffer, buffer + n);
    s.room -= static_cast<int>(n);
    return n;
}

Encoder::Encoder(std::uint8_t pin1, std::uint8_t pin2) : m_pinA(pin1) {
    fake::board().encoderPins.emplace_back(pin1, pin2);
}

std::int32_t Encoder::read() {
    return fake::board().encoderCounts[m_pinA];
}

void Encoder::write(std::int32_t p) {
    fake::board().encoderCounts[m_pinA] = p;
}

void eeprom_read_block(void* buf, const void* addr, std::uint32_t len) {
    std::size_t offset = 0;
    fake::board().events.push_back({"eepromRead",
                                    std::to_string(reinterpret_cast<std::uintptr_t>(addr)),
                                    static_cast<long>(len)});
    if (fake::eepromRange(addr, len, offset)) {
        std::memcpy(buf, fake::board().eeprom.data() + offset, len);
    }
}

void eeprom_write_block(const void* buf, void* addr, std::uint32_t len) {
    std::size_t offset = 0;
    fake::board().events.push_back({"eepromWrite",
                                    std::to_string(reinterpret_cast<std::uintptr_t>(addr)),
                                    static_cast<long>(len)});
    if (fake::eepromRange(addr, len, offset)) {
        std::memcpy(fake::board().eeprom.data() + offset, buf, len);
    }
}

// The Cortex-M4 part of the HAL (firmware/teensy/src/cpu_mk20.cpp) replaced by recording
// stand-ins: PRIMASK state = nesting depth before entry.
namespace rwp::fw::teensy31 {

std::uint32_t TeensyHal::enterCritical() {
    const std::uint32_t state = fake::board().criticalDepth++;
    fake::board().events.push_back({"critical", "enter", static_cast<long>(state)});
    return state;
}

void TeensyHal::exitCritical(std::uint32_t state) {
    fake::board().criticalDepth = state;
    fake::board().events.push_back({"critical", "exit", static_cast<long>(state)});
}

void TeensyHal::waitWatchdogUnlocked() {
    fake::board().events.push_back({"wait", "unlock", 0});
}

} // namespace rwp::fw::teensy31
