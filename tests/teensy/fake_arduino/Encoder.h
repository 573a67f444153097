#pragma once
/// Host fake of the PJRC Encoder library: read() returns fake::board().encoderCounts[pin A].

#include "fake_arduino.hpp"

#include <cstdint>

class Encoder {
public:
    Encoder(std::uint8_t pin1, std::uint8_t pin2);
    std::int32_t read();
    void write(std::int32_t p);

private:
    std::uint8_t m_pinA;
};
