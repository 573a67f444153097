/// Start-up code for the mps2-an386 image: vector table, reset handler (copy .data, clear
/// .bss, run static constructors, call main) and fault handlers that report through
/// semihosting so that a crash under QEMU ends the run with a distinct exit status.

#include "semihosting.hpp"

#include <cstdint>

extern "C" {
// Provided by mps2_an386.ld
extern std::uint32_t __data_load;
extern std::uint32_t __data_start;
extern std::uint32_t __data_end;
extern std::uint32_t __bss_start;
extern std::uint32_t __bss_end;
extern std::uint32_t __stack_top;
extern void (*__preinit_array_start[])();
extern void (*__preinit_array_end[])();
extern void (*__init_array_start[])();
extern void (*__init_array_end[])();

int firmwareMain(); // defined by each image (C++ forbids calling main)

void Reset_Handler();
void Default_Handler();
void HardFault_Handler();
// Overridden by the image that needs them.
void SysTick_Handler() __attribute__((weak, alias("Default_Handler")));
void Uart0Rx_Handler() __attribute__((weak, alias("Default_Handler")));

// C++ runtime hooks that a -fno-exceptions image still references.
void __cxa_pure_virtual() { rwp::fw::qemu::semihostExit(70); }
void* __dso_handle = nullptr;
}

namespace {

using Vector = void (*)();
constexpr int kExitFault = 3; ///< exit status of an unexpected exception

constexpr int kNumIrq = 32; // AN385/AN386 NVIC lines

struct VectorTable {
    std::uint32_t* initialStack;
    Vector system[15];
    Vector irq[kNumIrq];
};

} // namespace

extern "C" __attribute__((section(".isr_vector"), used)) const VectorTable g_vectorTable = {
    &__stack_top,
    {
        Reset_Handler,     // 1  Reset
        Default_Handler,   // 2  NMI
        HardFault_Handler, // 3  HardFault
        HardFault_Handler, // 4  MemManage
        HardFault_Handler, // 5  BusFault
        HardFault_Handler, // 6  UsageFault
        nullptr, nullptr, nullptr, nullptr,
        Default_Handler,   // 11 SVCall
        Default_Handler,   // 12 DebugMonitor
        nullptr,
        Default_Handler,   // 14 PendSV
        SysTick_Handler,   // 15 SysTick
    },
    {
        Uart0Rx_Handler, // IRQ 0: UART0 RX
    },
};

extern "C" void Reset_Handler() {
    const std::uint32_t* src = &__data_load;
    for (std::uint32_t* dst = &__data_start; dst < &__data_end;) {
        *dst++ = *src++;
    }
    for (std::uint32_t* dst = &__bss_start; dst < &__bss_end;) {
        *dst++ = 0;
    }
    for (auto* f = __preinit_array_start; f < __preinit_array_end; ++f) {
        (*f)();
    }
    for (auto* f = __init_array_start; f < __init_array_end; ++f) {
        (*f)();
    }
    rwp::fw::qemu::semihostExit(firmwareMain());
}

extern "C" void Default_Handler() {
    rwp::fw::qemu::semihostWrite("rwp-fw: unexpected exception\n");
    rwp::fw::qemu::semihostExit(kExitFault);
}

extern "C" void HardFault_Handler() {
    rwp::fw::qemu::semihostWrite("rwp-fw: hard fault\n");
    rwp::fw::qemu::semihostExit(kExitFault);
}
