#pragma once
/// What the control step reads from the encoders (the HAL's EncoderSample). No dependencies:
/// the HAL headers include it.

#include <cstdint>

namespace rwp::runtime {

/// Raw quadrature counts, wrapping modulo 2^32 (differences are taken modulo 2^32, so a wheel
/// that turns for hours never overflows anything).
struct EncoderCounts {
    std::int32_t pendulum = 0; ///< pendulum encoder [counts], 0 = upright
    std::int32_t wheel = 0;    ///< wheel encoder relative to the pendulum [counts]
    /// false if the encoders could not be read (the state is then non-finite and the
    /// supervisor faults).
    bool valid = true;
};

} // namespace rwp::runtime
