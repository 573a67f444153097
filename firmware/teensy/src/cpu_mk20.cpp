/// The Cortex-M4 instructions of the Teensy HAL (PRIMASK, wait states), kept apart from
/// hal_teensy.cpp so that the latter compiles for the host against tests/teensy/fake_arduino.

#include "hal_teensy.hpp"

namespace rwp::fw::teensy31 {

std::uint32_t TeensyHal::enterCritical() {
    std::uint32_t primask = 0;
    __asm__ volatile("mrs %0, primask\n cpsid i" : "=r"(primask) : : "memory");
    return primask;
}

void TeensyHal::exitCritical(std::uint32_t state) {
    __asm__ volatile("msr primask, %0" : : "r"(state) : "memory");
}

void TeensyHal::waitWatchdogUnlocked() {
    __asm__ volatile("nop\n nop" : : : "memory");
}

} // namespace rwp::fw::teensy31
