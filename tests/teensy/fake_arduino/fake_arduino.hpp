#pragma once
/// Recording fake of the few Teensyduino calls firmware/teensy/src/hal_teensy.cpp makes, so the
/// HAL compiles and runs on the host (tests/teensy/test_teensy_hal.cpp). Written for these
/// tests from the API's signatures; it is not the core and models none of its internals.
/// State lives in one object (fake::board()), reset by the tests between cases.

#include <cstddef>
#include <cstdint>
#include <deque>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace fake {

/// One recorded call: what ("pinMode", "digitalWrite", "analogWrite", "reg", "critical" ...),
/// on what (pin number or register name), with which value.
struct Event {
    std::string what;
    std::string target;
    long value = 0;
};

/// The USB serial port: bytes the host sent (rx), bytes the board accepted for the host (tx),
/// and how much the USB buffer takes: availableForWrite() reports `room`, a write() accepts at
/// most min(room, acceptPerWrite) bytes.
struct UsbSerial {
    std::deque<std::uint8_t> rx;
    std::vector<std::uint8_t> tx;
    int room = 64;
    std::size_t acceptPerWrite = 64;
    /// If > 0, available() reports this many more bytes than rx holds (read() then returns -1).
    int overstateAvailable = 0;
    std::size_t writeCalls = 0;
};

struct Board {
    std::vector<Event> events;
    std::map<int, int> pinModes;
    std::map<int, int> pinLevels;
    std::map<int, int> pwm;
    std::uint32_t pwmResolutionBits = 8;
    std::map<int, float> pwmFrequency;
    std::map<int, std::int32_t> encoderCounts;    ///< by encoder pin A
    std::vector<std::pair<int, int>> encoderPins; ///< (A, B) of every Encoder constructed
    std::uint32_t microsNow = 0;
    std::uint8_t rcmSrs0 = 0;
    std::vector<std::uint8_t> eeprom = std::vector<std::uint8_t>(2048, 0xFF);
    std::size_t eepromOutOfRange = 0; ///< accesses beyond E2END (must stay 0)
    std::uint32_t criticalDepth = 0;
    UsbSerial serial;
};

/// The fake board (a function-local static, so static constructors may use it).
Board& board();
/// Forget every recorded call and restore the power-up state (encoders stay constructed).
void reset();
/// Events with a given `what`, in order.
std::vector<Event> eventsOf(const std::string& what);

/// A memory-mapped register: assignments are recorded as Event{"reg", name, value}.
template <typename T> class Register {
public:
    explicit Register(const char* name) : m_name(name) {}
    Register& operator=(T v) {
        m_value = v;
        board().events.push_back({"reg", m_name, static_cast<long>(v)});
        return *this;
    }
    operator T() const { return m_value; } // NOLINT(google-explicit-constructor): like the core
    void set(T v) { m_value = v; }

private:
    const char* m_name;
    T m_value = 0;
};

} // namespace fake
