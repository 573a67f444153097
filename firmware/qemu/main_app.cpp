/// The firmware image for QEMU mps2-an386: FirmwareApp + virtual plant, UART0 as the serial
/// port. Options come from the semihosting command line (`-append`, see rwp-fw-qemu):
/// --ideal, --seed N, --alpha0 RAD, --no-hold, --protocol-version V, --exit-after S.

#include "firmware/app/firmware_app.hpp"
#include "firmware/qemu/cmsdk_uart.hpp"
#include "firmware/qemu/cortex_m.hpp"
#include "firmware/qemu/qemu_hal.hpp"
#include "firmware/qemu/semihosting.hpp"
#include "firmware/rig/virtual_rig.hpp"

#include <new>

namespace {

using namespace rwp::fw;

/// Static storage constructed in main() (after the command line is known), never destroyed.
template <typename T> class Storage {
public:
    template <typename... Args> T& emplace(Args&... args) {
        return *::new (static_cast<void*>(m_bytes)) T(args...);
    }

private:
    alignas(T) unsigned char m_bytes[sizeof(T)];
};

qemu::CmsdkUart g_uart;
Storage<VirtualRig> g_rigStorage;
Storage<qemu::QemuHal> g_halStorage;
Storage<FirmwareApp> g_appStorage;
VirtualRig* g_rig = nullptr;
qemu::QemuHal* g_hal = nullptr;
FirmwareApp* g_app = nullptr;
volatile std::uint64_t g_virtualUs = 0;

/// Split the semihosting command line into tokens in place. @return token count
int tokenize(char* line, char** tokens, int maxTokens) {
    int n = 0;
    char* p = line;
    while (*p != '\0' && n < maxTokens) {
        while (*p == ' ') {
            *p++ = '\0';
        }
        if (*p == '\0') {
            break;
        }
        tokens[n++] = p;
        while (*p != ' ' && *p != '\0') {
            ++p;
        }
    }
    return n;
}

} // namespace

extern "C" void Uart0Rx_Handler() { g_uart.onRxInterrupt(); }

/// Control timer. Interrupt context: advance the plant over the elapsed period with the duty
/// held (ZOH), then run the firmware's control tick, then follow a period change.
extern "C" void SysTick_Handler() {
    g_hal->onTimerInterrupt();
    const std::uint32_t periodUs = g_hal->periodUs();
    g_rig->advance(static_cast<double>(periodUs) * 1e-6);
    g_virtualUs = g_virtualUs + periodUs;
    g_app->tick();
    const std::uint32_t next = g_app->tickPeriodUs();
    if (next != periodUs) {
        g_hal->startTimer(next);
    }
}

extern "C" int firmwareMain() {
    RigOptions options;
    static char cmdline[256];
    if (qemu::semihostCommandLine(cmdline, static_cast<int>(sizeof cmdline))) {
        char* tokens[32];
        const int n = tokenize(cmdline, tokens, 32);
        for (int i = 1; i < n; ++i) { // tokens[0] is the image name
            const int used = applyRigOption(options, tokens[i], i + 1 < n ? tokens[i + 1] : nullptr);
            if (used == 0) {
                qemu::semihostWrite("rwp-fw-qemu: bad option ");
                qemu::semihostWrite(tokens[i]);
                qemu::semihostWrite("\n");
                return 2;
            }
            i += used - 1;
        }
    }

    g_rig = &g_rigStorage.emplace(options);
    g_hal = &g_halStorage.emplace(g_uart, *g_rig);
    FirmwareConfig fw;
    fw.name = "rwp-fw-qemu";
    fw.target = rwp::protocol::FirmwareTarget::QemuMps2;
    fw.protocolVersion = options.protocolVersion;
    fw.pendulumCountsPerRev = static_cast<float>(g_rig->pendulumCountsPerRev());
    fw.wheelCountsPerRev = static_cast<float>(g_rig->wheelCountsPerRev());
    g_app = &g_appStorage.emplace(*g_hal, fw);
    g_app->begin();
    qemu::semihostWrite(options.ideal ? "rwp-fw-qemu: ideal plant\n" : "rwp-fw-qemu: realistic plant\n");

    g_uart.init();
    qemu::cm::nvicEnable(qemu::CmsdkUart::kUart0RxIrq);
    g_hal->startTimer(g_app->tickPeriodUs());
    qemu::cm::enableIrq();

    const auto exitAfterUs = static_cast<std::uint64_t>(options.exitAfterS * 1e6);
    for (;;) {
        g_app->poll();
        g_uart.pumpTx();
        if (exitAfterUs != 0U && g_virtualUs >= exitAfterUs) {
            return 0;
        }
        // Emulated watchdog. Generous (5 s, the Teensy's is 100 ms) because the QEMU process
        // itself can be descheduled for longer than that on a loaded host.
        if (g_hal->sinceKickUs() > 5000000U) {
            qemu::semihostWrite("rwp-fw-qemu: watchdog not kicked for 5 s\n");
            return 4;
        }
        qemu::cm::waitForInterrupt();
    }
}
