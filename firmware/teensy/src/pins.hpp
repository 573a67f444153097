#pragma once
/// Pin assignment of the RWP Bench on a Teensy 3.2 with a Pololu VNH5019 driver (one channel).
/// The one place that knows the wiring; docs/firmware.md has the same table.
///
///  Signal                 Teensy pin  Notes
///  pendulum encoder A     2           quadrature, interrupt-capable (all pins are on 3.2)
///  pendulum encoder B     3
///  wheel encoder A        5
///  wheel encoder B        6
///  VNH5019 INA            7           direction
///  VNH5019 INB            8           direction
///  VNH5019 PWM            9           FTM0, 20 kHz (analogWriteFrequency), 10-bit
///  VNH5019 EN/DIAG        10          input with pull-up: low = driver fault (read only)
///  status LED             13          on while armed

#include "core/model/paper.hpp"
#include <cstdint>

namespace rwp::fw::teensy31::pins {
inline constexpr std::uint8_t kPendulumEncA = 2;
inline constexpr std::uint8_t kPendulumEncB = 3;
inline constexpr std::uint8_t kWheelEncA = 5;
inline constexpr std::uint8_t kWheelEncB = 6;
inline constexpr std::uint8_t kMotorInA = 7;
inline constexpr std::uint8_t kMotorInB = 8;
inline constexpr std::uint8_t kMotorPwm = 9;
inline constexpr std::uint8_t kMotorEnDiag = 10;
inline constexpr std::uint8_t kLed = 13;

inline constexpr std::uint32_t kPwmFrequencyHz = 20000; ///< above hearing, VNH5019 max 20 kHz
inline constexpr std::uint8_t kPwmResolutionBits = 10;  ///< 20 kHz at F_BUS 36 MHz allows ~10 bits

/// Encoder resolutions [counts/rev], as counted by the quadrature decoder: the paper's rig
/// (Section V, core/model/paper.hpp). If your encoders differ, change them here.
inline constexpr float kPendulumCountsPerRev = static_cast<float>(rwp::model::paper::kPendulumCountsPerRev);
inline constexpr float kWheelCountsPerRev = static_cast<float>(rwp::model::paper::kWheelCountsPerRev);
/// +1 or -1 so that alpha > 0 and theta > 0 match docs/model.md (check with the bring-up list).
inline constexpr int kPendulumSign = 1;
inline constexpr int kWheelSign = 1;
/// +1 or -1 so that u > 0 accelerates the wheel in +theta.
inline constexpr int kMotorSign = 1;
} // namespace rwp::fw::teensy31::pins
