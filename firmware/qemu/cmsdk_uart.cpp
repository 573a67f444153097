#include "cmsdk_uart.hpp"

namespace rwp::fw::qemu {
namespace {

struct UartRegs {
    volatile std::uint32_t data;      ///< 0x000 [7:0] data
    volatile std::uint32_t state;     ///< 0x004 bit0 TX full, bit1 RX full, bit2/3 overrun
    volatile std::uint32_t ctrl;      ///< 0x008 bit0 TX en, bit1 RX en, bit2 TX irq, bit3 RX irq
    volatile std::uint32_t intStatus; ///< 0x00C write 1 to clear
    volatile std::uint32_t bauddiv;   ///< 0x010 >= 16
};

constexpr std::uint32_t kStateTxFull = 1U << 0;
constexpr std::uint32_t kStateRxFull = 1U << 1;
constexpr std::uint32_t kCtrlTxEnable = 1U << 0;
constexpr std::uint32_t kCtrlRxEnable = 1U << 1;
constexpr std::uint32_t kCtrlRxIrqEnable = 1U << 3;
constexpr std::uint32_t kIntRx = 1U << 1;

UartRegs& regs() { return *reinterpret_cast<UartRegs*>(CmsdkUart::kUart0Base); }

} // namespace

void CmsdkUart::init() {
    regs().bauddiv = 217; // 25 MHz / 115200; QEMU does not pace the line, the value is cosmetic
    regs().ctrl = kCtrlTxEnable | kCtrlRxEnable | kCtrlRxIrqEnable;
}

void CmsdkUart::onRxInterrupt() {
    // Acknowledge first, then drain: a byte that lands after the last RXFULL check raises the
    // interrupt again instead of being stranded with the interrupt already cleared.
    regs().intStatus = kIntRx;
    while ((regs().state & kStateRxFull) != 0U) {
        // A full ring drops the byte: the frame decoder above resynchronises at the next 0x00.
        static_cast<void>(m_rx.push(static_cast<std::uint8_t>(regs().data & 0xFFU)));
    }
}

void CmsdkUart::pumpTx() {
    std::uint8_t byte = 0;
    while ((regs().state & kStateTxFull) == 0U && m_tx.pop(byte)) {
        regs().data = byte;
    }
}

} // namespace rwp::fw::qemu
