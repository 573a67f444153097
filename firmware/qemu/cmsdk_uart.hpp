#pragma once
/// Driver for the ARM CMSDK APB UART (UART0 of mps2-an386 at 0x40004000), as modelled by
/// QEMU: a one-byte transmit holding register and a one-byte receive register. QEMU exposes
/// the line as a host PTY with `-serial pty`.
///
/// Reception is interrupt driven (UART0 RX, IRQ 0) into a lock-free ring so that QEMU can
/// deliver the next byte at once; transmission is polled from thread context (pumpTx).

#include "firmware/hal/byte_ring.hpp"

#include <cstddef>
#include <cstdint>

namespace rwp::fw::qemu {

class CmsdkUart {
public:
    static constexpr std::uintptr_t kUart0Base = 0x40004000U;
    static constexpr std::uint32_t kUart0RxIrq = 0U;
    static constexpr std::size_t kRxRingSize = 1024; ///< [bytes]
    static constexpr std::size_t kTxRingSize = 4096; ///< [bytes]

    /// Enable TX and RX and the RX interrupt. Thread context, before interrupts are on.
    void init();

    /// Move one received byte from the data register into the RX ring.
    /// Runs in interrupt context (UART0 RX handler).
    void onRxInterrupt();

    /// Write queued bytes to the data register while the holding register is free.
    /// Thread context (main loop); never blocks.
    void pumpTx();

    ByteRing<kRxRingSize>& rx() { return m_rx; }
    ByteRing<kTxRingSize>& tx() { return m_tx; }

private:
    ByteRing<kRxRingSize> m_rx;
    ByteRing<kTxRingSize> m_tx;
};

} // namespace rwp::fw::qemu
