/// The firmware image for QEMU mps2-an386: FirmwareApp + virtual plant, UART0 as the serial
/// port. Options come from the semihosting command line (`-append`, see rwp-fw-qemu):
/// --ideal, --seed N, --alpha0 RAD, --no-hold, --protocol-version V, --exit-after S, and the
/// test hook --stall-at S --stall-us N (one control step made N us slower at S s).
///
/// Start-up: QEMU translates guest code the first time it runs, in host time, and without
/// icount SysTick (our micros()) follows the host clock, so the very first control step used to
/// take ~0.9-1.5 ms of "emulated" time and latched loop_overrun on every boot. The first 12
/// SysTick interrupts therefore run the control step's code paths (every mode, the QP with an
/// active constraint, telemetry encoding) on a scratch FirmwareApp over a FakeHal, in handler
/// mode like the real ticks (QEMU's translations depend on the exception state), so the
/// translations exist when the real application's first tick comes. It does not touch the real application, its
/// counters or its overrun check: a genuinely slow step still latches loop_overrun.

#include "core/model/paper.hpp"
#include "firmware/app/firmware_app.hpp"
#include "firmware/hal/fake_hal.hpp"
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
Storage<FirmwareApp> g_warmAppStorage;
FakeHal g_warmHal;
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

/// Scratch application for the start-up warm-up (see the top).
FirmwareApp* g_warmApp = nullptr;
constexpr int kWarmTicks = 12; ///< 4 control steps in each mode
volatile int g_warmTick = 0;
float g_warmCountsPerRad = static_cast<float>(rwp::model::paper::kPendulumCountsPerRev / 6.283185307179586);

void warmUpBegin(const FirmwareConfig& fw) {
    g_warmCountsPerRad = fw.pendulumCountsPerRev / 6.2831853f;
    g_warmApp = &g_warmAppStorage.emplace(g_warmHal, fw);
    g_warmApp->begin();
}

/// One warm-up step, from the SysTick handler: QEMU's translations depend on the exception
/// state, so the control step must first run in handler mode, as the real ticks do.
void warmUpStep(int i) {
    FirmwareApp& app = *g_warmApp;
    if (i % 4 == 0) {
        static constexpr rwp::protocol::ControlMode kModes[3] = {
            rwp::protocol::ControlMode::LqrContinuousCbf, rwp::protocol::ControlMode::LqrDiscreteCbf,
            rwp::protocol::ControlMode::LqrOnly};
        rwp::protocol::ModeSetMsg m;
        m.token = static_cast<std::uint16_t>(i + 1);
        m.mode = kModes[(i / 4) % 3];
        static_cast<void>(g_warmHal.injectMessage(m));
    }
    // Near alpha_max and moving towards it: the barrier constraint is active.
    const float alpha = 0.05f + 0.01f * static_cast<float>(i % 4);
    g_warmHal.encoders.pendulum = static_cast<std::int32_t>(alpha * g_warmCountsPerRad);
    g_warmHal.encoders.wheel += 3;
    g_warmHal.nowUs += app.tickPeriodUs();
    app.poll();
    app.tick();
    app.poll();
    g_warmHal.discardTx();
    static_cast<void>(g_hal->readEncoders()); // the real HAL's encoder path (no side effect)
}

} // namespace

extern "C" void Uart0Rx_Handler() { g_uart.onRxInterrupt(); }

/// Control timer. Interrupt context: advance the plant over the elapsed period with the duty
/// held (ZOH), then run the firmware's control tick, then follow a period change.
extern "C" void SysTick_Handler() {
    g_hal->onTimerInterrupt();
    if (g_warmTick < kWarmTicks) { // start-up only: the real application has not ticked yet
        warmUpStep(g_warmTick);
        g_warmTick = g_warmTick + 1;
        return;
    }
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
    double stallAtS = 0.0;
    double stallForUs = 0.0;
    static char cmdline[256];
    if (qemu::semihostCommandLine(cmdline, static_cast<int>(sizeof cmdline))) {
        char* tokens[32];
        const int n = tokenize(cmdline, tokens, 32);
        for (int i = 1; i < n; ++i) { // tokens[0] is the image name
            double v = 0.0;
            const bool stallAt = tokens[i][0] == '-' && i + 1 < n &&
                                 __builtin_strcmp(tokens[i], "--stall-at") == 0;
            const bool stallUs = tokens[i][0] == '-' && i + 1 < n &&
                                 __builtin_strcmp(tokens[i], "--stall-us") == 0;
            if ((stallAt || stallUs) && parseNumber(tokens[i + 1], v) && v >= 0.0) {
                (stallAt ? stallAtS : stallForUs) = v;
                ++i;
                continue;
            }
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
    warmUpBegin(fw);
    g_app = &g_appStorage.emplace(*g_hal, fw);
    g_app->begin();
    if (stallForUs > 0.0) {
        g_hal->armStall(g_hal->micros() + static_cast<std::uint32_t>(stallAtS * 1e6),
                        static_cast<std::uint32_t>(stallForUs));
    }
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
