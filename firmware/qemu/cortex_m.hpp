#pragma once
/// The few Cortex-M4 core registers the QEMU image touches (SysTick, NVIC, PRIMASK).
/// Real hardware code would take these from CMSIS; they are spelled out here to keep the
/// image free of vendor headers.

#include <cstdint>

namespace rwp::fw::qemu::cm {

struct SysTickRegs {
    volatile std::uint32_t ctrl;  ///< SYST_CSR: bit0 enable, bit1 tick irq, bit2 core clock
    volatile std::uint32_t load;  ///< SYST_RVR: reload (24 bit)
    volatile std::uint32_t value; ///< SYST_CVR: current value, counts down
    volatile std::uint32_t calib; ///< SYST_CALIB
};

inline SysTickRegs& sysTick() { return *reinterpret_cast<SysTickRegs*>(0xE000E010U); }

/// Core clock that SysTick counts with on mps2-an386 under QEMU (SYSCLK) [Hz].
inline constexpr std::uint32_t kCoreClockHz = 25000000U;

/// Enable an external interrupt line in the NVIC.
inline void nvicEnable(std::uint32_t irq) {
    auto* iser = reinterpret_cast<volatile std::uint32_t*>(0xE000E100U);
    iser[irq / 32U] = 1U << (irq % 32U);
}

/// Disable interrupts and return the previous PRIMASK.
inline std::uint32_t disableIrq() {
    std::uint32_t primask = 0;
    asm volatile("mrs %0, primask\n cpsid i" : "=r"(primask) : : "memory");
    return primask;
}

/// Restore PRIMASK as returned by disableIrq().
inline void restoreIrq(std::uint32_t primask) {
    asm volatile("msr primask, %0" : : "r"(primask) : "memory");
}

inline void enableIrq() { asm volatile("cpsie i" : : : "memory"); }

/// Sleep until the next interrupt.
inline void waitForInterrupt() { asm volatile("wfi" : : : "memory"); }

} // namespace rwp::fw::qemu::cm
