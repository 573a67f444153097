#pragma once
/// Host fake of <Arduino.h> (Teensyduino, teensy3) for the HAL tests: the calls and register
/// names hal_teensy.cpp uses, same spelling and signatures, recorded in fake::board().

#include "fake_arduino.hpp"

#include <cstddef>
#include <cstdint>

#define LOW 0
#define HIGH 1
#define INPUT 0
#define OUTPUT 1
#define INPUT_PULLUP 2

void pinMode(std::uint8_t pin, std::uint8_t mode);
void digitalWriteFast(std::uint8_t pin, std::uint8_t val);
void analogWrite(std::uint8_t pin, int val);
std::uint32_t analogWriteResolution(std::uint32_t bits);
void analogWriteFrequency(std::uint8_t pin, float frequency);
std::uint32_t micros();

class usb_serial_class {
public:
    void begin(long baud);
    int available();
    int read();
    int availableForWrite();
    std::size_t write(const std::uint8_t* buffer, std::size_t size);
};
extern usb_serial_class Serial;

// MK20DX256 watchdog and reset-control registers (names and bit values of kinetis.h).
namespace fake::reg {
extern Register<std::uint16_t> wdogStctrlh;
extern Register<std::uint16_t> wdogTovalh;
extern Register<std::uint16_t> wdogTovall;
extern Register<std::uint16_t> wdogRefresh;
extern Register<std::uint16_t> wdogUnlock;
extern Register<std::uint16_t> wdogPresc;
extern Register<std::uint8_t> rcmSrs0;
} // namespace fake::reg
#define WDOG_STCTRLH (fake::reg::wdogStctrlh)
#define WDOG_TOVALH (fake::reg::wdogTovalh)
#define WDOG_TOVALL (fake::reg::wdogTovall)
#define WDOG_REFRESH (fake::reg::wdogRefresh)
#define WDOG_UNLOCK (fake::reg::wdogUnlock)
#define WDOG_PRESC (fake::reg::wdogPresc)
#define RCM_SRS0 (fake::reg::rcmSrs0)
#define WDOG_UNLOCK_SEQ1 (static_cast<std::uint16_t>(0xC520))
#define WDOG_UNLOCK_SEQ2 (static_cast<std::uint16_t>(0xD928))
#define WDOG_STCTRLH_WAITEN (static_cast<std::uint16_t>(0x0080))
#define WDOG_STCTRLH_STOPEN (static_cast<std::uint16_t>(0x0040))
#define WDOG_STCTRLH_ALLOWUPDATE (static_cast<std::uint16_t>(0x0010))
#define WDOG_STCTRLH_WDOGEN (static_cast<std::uint16_t>(0x0001))
#define RCM_SRS0_WDOG (static_cast<std::uint8_t>(0x20))
