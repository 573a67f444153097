/// Firmware self-test image: runs on the emulated Cortex-M4 (soft float, newlib, no heap) the
/// checks that matter for the MCU build itself, and reports through the semihosting exit status
/// (0 = all passed, else the number of failed checks). Registered as a ctest.

#include "core/control/paper_config.hpp"
#include "core/control/safety_filter.hpp"
#include "core/protocol/cobs.hpp"
#include "core/protocol/crc32.hpp"
#include "core/protocol/version.hpp"
#include "firmware/app/firmware_app.hpp"
#include "core/runtime/zoh.hpp"
#include "firmware/hal/fake_hal.hpp"
#include "firmware/qemu/semihosting.hpp"

#include <cmath>

namespace {

using namespace rwp;
using namespace rwp::fw;
namespace proto = rwp::protocol;

int g_failures = 0;
int g_checks = 0;

void check(bool ok, const char* what) {
    ++g_checks;
    if (!ok) {
        ++g_failures;
        qemu::semihostWrite("FAIL: ");
        qemu::semihostWrite(what);
        qemu::semihostWrite("\n");
    }
}

void testCrcAndCobs() {
    const std::uint8_t digits[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
    check(proto::crc32(digits, sizeof digits) == proto::kCrc32Check, "crc32 check value");
    const std::uint8_t data[] = {0x11, 0x00, 0x00, 0x22, 0x00};
    std::uint8_t enc[16];
    std::uint8_t dec[16];
    const std::size_t n = proto::cobsEncode(data, sizeof data, enc, sizeof enc);
    bool noZero = n > 0;
    for (std::size_t i = 0; i < n; ++i) {
        noZero = noZero && enc[i] != 0;
    }
    check(noZero, "cobs output has no zero");
    const std::size_t m = proto::cobsDecode(enc, n, dec, sizeof dec);
    bool same = m == sizeof data;
    for (std::size_t i = 0; same && i < m; ++i) {
        same = dec[i] == data[i];
    }
    check(same, "cobs round trip");
}

void testZohMatchesPaper() {
    // eq. (33): ZOH of eq. (28) at Ts = 0.02 s; printed to 4 digits.
    runtime::ConfigBuilder builder;
    runtime::RuntimeConfig cfg;
    proto::ParamSet p;
    check(p.set(proto::ParamId::Mode, 2.0f) == proto::ParamStatus::Ok, "mode 2 accepted");
    check(builder.build(p, cfg) == proto::ParamStatus::Ok, "build discrete config");
    bool close = true;
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            const float printed = static_cast<float>(control::paper::kG[i][j]);
            close = close && std::fabs(cfg.filter.G(i, j) - printed) <= 2e-3f * std::fabs(printed) + 2e-4f;
        }
        const float printedH = static_cast<float>(control::paper::kH[i]);
        close = close && std::fabs(cfg.filter.H(i) - printedH) <= 5e-3f * std::fabs(printedH) + 2e-4f;
    }
    check(close, "ZOH G, H match eq. (33)");
    check(cfg.periodUs == 20000U, "discrete period is Ts");
}

void testFilterInFloat() {
    // Near the barrier and moving out: the continuous CBF must act and keep h_dot + gamma h >= 0.
    const auto cfg = control::paperConfig<float>(control::Mode::LqrContinuousCbf);
    const control::SafetyController<float> ctl(cfg);
    control::Vec3<float> x;
    x << 0.08f, 0.6f, 0.0f;
    const auto r = ctl.step(x, 0.14f);
    check(r.status == control::QpStatus::Solved, "ccbf solved");
    check(r.active, "ccbf constraint active near the barrier");
    const auto row = ctl.continuousConstraint(x);
    check(row.a * r.u <= row.b + 1e-4f, "ccbf constraint satisfied");
    control::Vec3<float> bad;
    bad << __builtin_nanf(""), 0.0f, 0.0f;
    const auto rn = ctl.step(bad, 0.0f);
    check(rn.u == 0.0f && rn.status == control::QpStatus::NonFinite, "NaN state -> u = 0");
}

void testAppSupervisor() {
    static FakeHal hal;
    static FirmwareApp app(hal, FirmwareConfig{});
    app.begin();
    std::uint32_t t = 0;
    auto tickFor = [&](std::uint32_t us, bool heartbeat) {
        for (std::uint32_t e = 0; e < us; e += 1000U) {
            t += 1000U;
            hal.nowUs = t;
            if (heartbeat && (t % 20000U) == 0U) {
                proto::HeartbeatMsg hb;
                hb.timeUs = t;
                static_cast<void>(hal.injectMessage(hb));
            }
            app.poll();
            app.tick();
            app.poll();
            hal.discardTx();
        }
    };
    tickFor(10000, false);
    check(app.supervisorState() == proto::SupervisorState::Disarmed, "boots disarmed");
    check(hal.lastDuty == 0.0f, "disarmed output is exactly 0");
    static_cast<void>(hal.injectMessage(proto::ArmMsg{1}));
    tickFor(3000, false);
    check(app.supervisorState() == proto::SupervisorState::Disarmed, "arm refused without link");
    tickFor(600000, true);
    static_cast<void>(hal.injectMessage(proto::ArmMsg{2}));
    tickFor(3000, true);
    check(app.supervisorState() == proto::SupervisorState::Armed, "arm accepted after 500 ms link");
    hal.encoders.pendulum = 20; // small angle, LQR acts
    tickFor(5000, true);
    check(hal.lastDuty != 0.0f, "armed output follows the controller");
    // host falls silent: failsafe within 200 ms + one tick
    const std::uint32_t silentFrom = t;
    std::uint32_t tripAt = 0;
    for (int i = 0; i < 400 && tripAt == 0U; ++i) {
        tickFor(1000, false);
        if ((app.faults() & proto::fault::kLinkLost) != 0U) {
            tripAt = t;
        }
    }
    check(tripAt != 0U && tripAt - silentFrom <= 200000U + 1000U + 20000U, "failsafe in time");
    check(hal.lastDuty == 0.0f, "failsafe output exactly 0");
    check(app.supervisorState() == proto::SupervisorState::FaultLatched, "failsafe latched");
}

} // namespace

extern "C" int firmwareMain() {
    qemu::semihostWrite("rwp-fw-qemu-selftest: running on the emulated Cortex-M4\n");
    testCrcAndCobs();
    testZohMatchesPaper();
    testFilterInFloat();
    testAppSupervisor();
    qemu::semihostWrite("rwp-fw-qemu-selftest: ");
    qemu::semihostWriteInt(g_checks - g_failures);
    qemu::semihostWrite(" of ");
    qemu::semihostWriteInt(g_checks);
    qemu::semihostWrite(" checks passed\n");
    return g_failures;
}
