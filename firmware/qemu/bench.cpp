/// Benchmark image: instructions per control step of the FirmwareApp on the emulated
/// Cortex-M4 (soft float), in each mode, under `qemu-system-arm -icount shift=0`.
///
/// Method: with -icount shift=0 QEMU advances virtual time by exactly 1 ns per executed
/// instruction; SysTick counts the 25 MHz core clock of mps2-an386 in virtual time, so one
/// SysTick count = 40 instructions. Each tick() is bracketed by two SysTick reads (the fixed
/// cost of an empty bracket is measured and subtracted). The image calibrates the method with a
/// loop of known instruction count first and prints both numbers.
///
/// A "step" is everything tick() does except telemetry: sensor processing, backward-Euler
/// velocities, LQR, CBF row, Hildreth QP, supervisor, motor write, loop-time bookkeeping and
/// the watchdog. It is measured with telemetry decimated away (telemetry_decimation = 1000),
/// then again with a TELEMETRY frame (payload + CRC-32 + COBS) on every tick.
///
/// The firmware runs with its default parameters: the Kalman estimator and the robust barrier
/// (issue 11). Budget: everything in interrupt context per tick, with telemetry on every tick,
/// at most kBudgetInsns instructions worst case (10 % of a 1 ms tick at 72 MHz); the image
/// returns 1 (the ctest fails) above it, and also if the estimator or the robust option is
/// not the one measured.

#include "core/model/paper.hpp"
#include "core/control/kalman_defaults.hpp"
#include "core/control/paper_config.hpp"
#include "core/protocol/params.hpp"
#include "firmware/app/firmware_app.hpp"
#include "firmware/hal/fake_hal.hpp"
#include "firmware/qemu/cortex_m.hpp"
#include "firmware/qemu/semihosting.hpp"

#include <cmath>

namespace {

using namespace rwp::fw;
namespace proto = rwp::protocol;

constexpr std::uint32_t kInsnsPerCount = 1000000000U / qemu::cm::kCoreClockHz; // 40
constexpr int kTicks = 2000;
constexpr std::uint32_t kBudgetInsns = 7200;

FakeHal g_hal;
FirmwareApp* g_app = nullptr;
std::uint32_t g_now = 0;
std::uint32_t g_hb = 0;

inline std::uint32_t sysTickNow() { return qemu::cm::sysTick().value; }
inline std::uint32_t elapsedCounts(std::uint32_t before, std::uint32_t after) {
    return (before - after) & 0xFFFFFFU; // down-counter, 24 bit
}

void say(const char* s) { qemu::semihostWrite(s); }
void sayInt(std::int64_t v) { qemu::semihostWriteInt(v); }

/// Advance the fake clock by one period, keep the host link alive, run poll/tick/poll.
void hostTick(bool measureNothing = true) {
    static_cast<void>(measureNothing);
    g_now += g_app->tickPeriodUs();
    g_hal.nowUs = g_now;
    if (g_now - g_hb >= 20000U) {
        g_hb = g_now;
        proto::HeartbeatMsg hb;
        hb.timeUs = g_now;
        static_cast<void>(g_hal.injectMessage(hb));
    }
    g_app->poll();
    g_app->tick();
    g_app->poll();
    g_hal.discardTx();
}

void setParam(proto::ParamId id, float value) {
    proto::ParamSetMsg m;
    m.id = static_cast<std::uint16_t>(id);
    m.value = value;
    static_cast<void>(g_hal.injectMessage(m));
    hostTick();
    hostTick();
}

struct Stats {
    std::uint32_t minI = 0xFFFFFFFFU;
    std::uint32_t maxI = 0;
    std::uint64_t sumI = 0;
    int active = 0;
    int maxIter = 0;
    int excluded = 0;
    std::uint32_t pollMaxI = 0; ///< poll() that encoded a TELEMETRY frame (thread context)
    std::uint64_t pollSumI = 0;
    int pollN = 0;
    int maxTickIterations = 0; ///< QP sweeps in the tick that took maxI
    bool maxTickFallback = false;
    bool maxTickActive = false;
    [[nodiscard]] int count() const { return kTicks - excluded; }
};

/// Run kTicks measured ticks on a trajectory that crosses the barrier (|alpha| up to 0.095 rad,
/// alpha_max = 0.087 rad), so that the QP is active in some ticks of every CBF mode.
Stats measure(std::uint32_t overheadCounts, bool excludeTelemetryTicks) {
    Stats s;
    for (int k = 0; k < 5; ++k) { // warm-up: a decimation change sends one telemetry frame first
        hostTick();
    }
    constexpr double kRadPerCount = 6.283185307179586 / rwp::model::paper::kPendulumCountsPerRev;
    for (int k = 0; k < kTicks; ++k) {
        const double alpha = 0.095 * std::sin(6.283185307179586 * k / 400.0);
        g_hal.encoders.pendulum = static_cast<std::int32_t>(std::lround(alpha / kRadPerCount));
        g_hal.encoders.wheel += (k % 3 == 0) ? 1 : 0;
        g_now += g_app->tickPeriodUs();
        g_hal.nowUs = g_now;
        if (g_now - g_hb >= 20000U) {
            g_hb = g_now;
            proto::HeartbeatMsg hb;
            hb.timeUs = g_now;
            static_cast<void>(g_hal.injectMessage(hb));
        }
        g_app->poll();
        g_hal.discardTx(); // replies of poll(); what is queued after tick() is telemetry
        const std::uint32_t before = sysTickNow();
        g_app->tick();
        const std::uint32_t after = sysTickNow();
        const std::uint32_t pollBefore = sysTickNow();
        g_app->poll(); // encodes the TELEMETRY sample the tick handed over (thread context)
        const std::uint32_t pollAfter = sysTickNow();
        const bool sentTelemetry = g_hal.txQueued() != 0U;
        if (sentTelemetry) {
            const std::uint32_t pc = elapsedCounts(pollBefore, pollAfter);
            const std::uint32_t pi = (pc > overheadCounts ? pc - overheadCounts : 0U) * kInsnsPerCount;
            s.pollMaxI = pi > s.pollMaxI ? pi : s.pollMaxI;
            s.pollSumI += pi;
            ++s.pollN;
        }
        g_hal.discardTx();
        if (excludeTelemetryTicks && sentTelemetry) {
            ++s.excluded; // one telemetry frame every telemetry_decimation ticks
            continue;
        }
        const std::uint32_t c = elapsedCounts(before, after);
        const std::uint32_t counts = c > overheadCounts ? c - overheadCounts : 0U;
        const std::uint32_t insns = counts * kInsnsPerCount;
        s.minI = insns < s.minI ? insns : s.minI;
        const auto& r = g_app->lastStep().result;
        if (insns > s.maxI) {
            s.maxI = insns;
            s.maxTickIterations = r.iterations;
            s.maxTickFallback = r.fallback;
            s.maxTickActive = r.active;
        }
        s.sumI += insns;
        s.active += r.active ? 1 : 0;
        s.maxIter = r.iterations > s.maxIter ? r.iterations : s.maxIter;
    }
    return s;
}

/// Max instructions of a tick that applies a posted request (the atomic group apply: the
/// RuntimeConfig built by poll() is copied in, the Kalman filter re-gained when the period
/// changes): `n` PARAM_SET requests of `id`, alternating between the two values, each applied
/// at a tick on the barrier-crossing trajectory.
std::uint32_t applyTickMax(std::uint32_t overheadCounts, proto::ParamId id, float v0, float v1,
                           int n) {
    std::uint32_t maxI = 0;
    constexpr double kRadPerCount = 6.283185307179586 / rwp::model::paper::kPendulumCountsPerRev;
    for (int k = 0; k < n; ++k) {
        const double alpha = 0.095 * std::sin(6.283185307179586 * k / 7.0);
        g_hal.encoders.pendulum = static_cast<std::int32_t>(std::lround(alpha / kRadPerCount));
        proto::ParamSetMsg m;
        m.id = static_cast<std::uint16_t>(id);
        m.value = (k % 2 == 0) ? v1 : v0;
        static_cast<void>(g_hal.injectMessage(m));
        g_now += g_app->tickPeriodUs();
        g_hal.nowUs = g_now;
        g_hb = g_now;
        proto::HeartbeatMsg hb;
        hb.timeUs = g_now;
        static_cast<void>(g_hal.injectMessage(hb));
        g_app->poll(); // builds the configuration and posts it
        g_hal.discardTx();
        const std::uint32_t before = sysTickNow();
        g_app->tick(); // applies it
        const std::uint32_t after = sysTickNow();
        g_app->poll();
        g_hal.discardTx();
        const std::uint32_t c = elapsedCounts(before, after);
        const std::uint32_t insns = (c > overheadCounts ? c - overheadCounts : 0U) * kInsnsPerCount;
        maxI = insns > maxI ? insns : maxI;
        for (int j = 0; j < 3; ++j) {
            hostTick();
        }
    }
    return maxI;
}

void report(const char* mode, const char* what, const Stats& s) {
    say("bench: mode=");
    say(mode);
    say(" ");
    say(what);
    say(" insns/tick mean=");
    sayInt(static_cast<std::int64_t>(s.sumI / static_cast<std::uint64_t>(s.count())));
    say(" min=");
    sayInt(s.minI);
    say(" max=");
    sayInt(s.maxI);
    say(" (constraint active in ");
    sayInt(s.active);
    say("/");
    sayInt(s.count());
    say(" ticks, max QP iterations ");
    sayInt(s.maxIter);
    say("; the max tick: ");
    sayInt(s.maxTickIterations);
    say(s.maxTickFallback ? " sweeps, fallback" : " sweeps");
    say(s.maxTickActive ? ", barrier active" : "");
    say(")\n");
    if (s.pollN > 0) {
        say("bench: mode=");
        say(mode);
        say(" poll() encoding TELEMETRY (thread context) insns mean=");
        sayInt(static_cast<std::int64_t>(s.pollSumI / static_cast<std::uint64_t>(s.pollN)));
        say(" max=");
        sayInt(s.pollMaxI);
        say("\n");
    }
}


/// Instructions of one call of f (minimum over 8 runs, bracket cost removed).
template <typename F> std::uint32_t costOf(std::uint32_t overhead, F&& f) {
    std::uint32_t best = 0xFFFFFFFFU;
    for (int i = 0; i < 8; ++i) {
        const std::uint32_t a = sysTickNow();
        f();
        const std::uint32_t b = sysTickNow();
        const std::uint32_t c = elapsedCounts(a, b);
        best = c < best ? c : best;
    }
    return (best > overhead ? best - overhead : 0U) * kInsnsPerCount;
}

void sayCost(const char* what, std::uint32_t insns) {
    say("bench: cost ");
    say(what);
    say(" = ");
    sayInt(insns);
    say(" instructions\n");
}

volatile float g_sink = 0.0f;
volatile float g_in1 = 1.2345f;
volatile float g_in2 = 0.987f;

void componentCosts(std::uint32_t overhead) {
    sayCost("float add", costOf(overhead, [] { g_sink = g_in1 + g_in2; }));
    sayCost("float mul", costOf(overhead, [] { g_sink = g_in1 * g_in2; }));
    sayCost("float div", costOf(overhead, [] { g_sink = g_in1 / g_in2; }));
    sayCost("sqrtf", costOf(overhead, [] { g_sink = std::sqrt(static_cast<float>(g_in1)); }));
    const char* names[3] = {"lqr", "lqr+ccbf", "lqr+dcbf"};
    const rwp::control::Mode modes[3] = {rwp::control::Mode::LqrOnly,
                                         rwp::control::Mode::LqrContinuousCbf,
                                         rwp::control::Mode::LqrDiscreteCbf};
    for (int m = 0; m < 3; ++m) {
        const auto cfg = rwp::control::paperConfig<float>(modes[m]);
        const rwp::control::SafetyController<float> ctl(cfg);
        static rwp::control::Vec3<float> x;
        x << 0.02f, 0.1f, 1.0f;
        static rwp::control::Vec3<float> xb;
        xb << 0.085f, 0.5f, 1.0f; // at the barrier, moving out
        say("bench: controller.step mode=");
        say(names[m]);
        say(": inside ");
        sayInt(costOf(overhead, [&] { g_sink = ctl.step(x, 0.0f).u; }));
        say(", at barrier ");
        sayInt(costOf(overhead, [&] { g_sink = ctl.step(xb, 0.14f).u; }));
        say(" instructions\n");
    }
    const auto cfg = rwp::control::paperConfig<float>(rwp::control::Mode::LqrContinuousCbf);
    const rwp::control::SafetyController<float> ctl(cfg);
    static rwp::control::Vec3<float> x;
    x << 0.02f, 0.1f, 1.0f;
    sayCost("nominal()", costOf(overhead, [&] { g_sink = ctl.nominal(x, 0.0f); }));
    sayCost("continuousConstraint()", costOf(overhead, [&] { g_sink = ctl.continuousConstraint(x).b; }));
    sayCost("discreteConstraint()", costOf(overhead, [&] { g_sink = ctl.discreteConstraint(x).b; }));
    {
        rwp::control::KalmanEstimator<float> kf(
            rwp::control::kalman_defaults::defaultGains<float>(0.001));
        static_cast<void>(kf.update(0.01f, 0.0f));
        kf.setAppliedInput(0.3f);
        sayCost("KalmanEstimator::update", costOf(overhead, [&] { g_sink = kf.update(0.0105f, 0.02f)(1); }));
        for (int m = 1; m < 3; ++m) {
            auto rc = rwp::control::paperConfig<float>(modes[m]);
            rc.robust = true;
            rwp::control::kalman_defaults::setDefaultErrorModel(rc, m == 1 ? 0.001 : 0.02);
            const rwp::control::SafetyController<float> rctl(rc);
            static rwp::control::Vec3<float> xi;
            xi << 0.02f, 0.1f, 1.0f;
            static rwp::control::Vec3<float> xr;
            xr << 0.085f, 0.5f, 1.0f;
            say("bench: robust controller.step mode=");
            say(names[m]);
            say(": inside ");
            sayInt(costOf(overhead, [&] { g_sink = rctl.step(xi, 0.0f).u; }));
            say(", at barrier ");
            sayInt(costOf(overhead, [&] { g_sink = rctl.step(xr, 0.14f).u; }));
            say(" instructions\n");
        }
    }
    sayCost("solveHildreth<3> (nominal feasible)", costOf(overhead, [&] {
        Eigen::Matrix<float, 3, 1> a;
        Eigen::Matrix<float, 3, 1> b;
        a << 0.5f, 1.0f, -1.0f;
        b << 2.0f, 1.0f, 1.0f;
        g_sink = rwp::control::solveHildreth<float, 3>(0.3f, a, b, 50, 1e-5f).u;
    }));
}

} // namespace

extern "C" int firmwareMain() {
    auto& st = qemu::cm::sysTick();
    st.ctrl = 0;
    st.load = 0xFFFFFFU;
    st.value = 0;
    st.ctrl = 0x5; // core clock, no interrupt, enabled

    // Calibration 1: an empty bracket.
    std::uint32_t overhead = 0xFFFFFFFFU;
    for (int i = 0; i < 16; ++i) {
        const std::uint32_t a = sysTickNow();
        const std::uint32_t b = sysTickNow();
        const std::uint32_t c = elapsedCounts(a, b);
        overhead = c < overhead ? c : overhead;
    }
    // Calibration 2: a loop of exactly 2 instructions per iteration (subs + bne).
    const std::uint32_t a = sysTickNow();
    std::uint32_t n = 100000;
    asm volatile("1: subs %0, %0, #1\n bne 1b" : "+r"(n) : : "cc");
    const std::uint32_t b = sysTickNow();
    say("bench: calibration: 200000-instruction loop measured as ");
    sayInt(static_cast<std::int64_t>(elapsedCounts(a, b) - overhead) * kInsnsPerCount);
    say(" instructions (1 SysTick count = ");
    sayInt(kInsnsPerCount);
    say(" instructions at -icount shift=0)\n");

    componentCosts(overhead);
    say("bench: sizeof(FirmwareApp) = ");
    sayInt(static_cast<std::int64_t>(sizeof(FirmwareApp)));
    say(" bytes\n");

    static FirmwareApp app(g_hal, FirmwareConfig{});
    g_app = &app;
    app.begin();
    for (int i = 0; i < 700; ++i) { // 700 ms of healthy link
        hostTick();
    }
    static_cast<void>(g_hal.injectMessage(proto::ArmMsg{1}));
    hostTick();
    hostTick();
    if (app.supervisorState() != proto::SupervisorState::Armed) {
        say("bench: could not arm\n");
        return 1;
    }

    if (app.runtimeConfig().estimator != rwp::control::Estimator::Kalman ||
        !app.runtimeConfig().filter.robust) {
        say("bench: the defaults are not Kalman + robust barrier\n");
        return 1;
    }
    say("bench: estimator=kalman robust_cbf=on, budget ");
    sayInt(kBudgetInsns);
    say(" instructions per tick with telemetry\n");
    bool overBudget = false;
    const char* names[3] = {"lqr", "lqr+ccbf", "lqr+dcbf"};
    for (int mode = 0; mode < 3; ++mode) {
        setParam(proto::ParamId::Mode, static_cast<float>(mode));
        setParam(proto::ParamId::TelemetryDecimation, 1000.0f);
        const Stats step = measure(overhead, true);
        report(names[mode], "step", step);
        setParam(proto::ParamId::TelemetryDecimation, 1.0f);
        const Stats withTelemetry = measure(overhead, false);
        report(names[mode], "step+telemetry", withTelemetry);
        const std::uint32_t applyMax =
            applyTickMax(overhead, proto::ParamId::Gamma, 55.0f, 50.0f, 40);
        say("bench: mode=");
        say(names[mode]);
        say(" tick applying a parameter change (gamma) max=");
        sayInt(applyMax);
        say(" insns\n");
        if (withTelemetry.maxI > kBudgetInsns || step.maxI > kBudgetInsns ||
            applyMax > kBudgetInsns) {
            say("bench: OVER BUDGET in mode ");
            say(names[mode]);
            say("\n");
            overBudget = true;
        }
        if (!app.runtimeConfig().filter.robust && mode != 0) {
            say("bench: robust barrier not active\n");
            overBudget = true;
        }
    }
    {
        // The armed mode switch between the 1 ms and the 20 ms period (the Kalman filter takes
        // the other period's gains and restarts in that tick).
        const std::uint32_t switchMax = applyTickMax(overhead, proto::ParamId::Mode, 1.0f, 2.0f, 20);
        say("bench: tick applying an armed mode switch lqr+ccbf <-> lqr+dcbf max=");
        sayInt(switchMax);
        say(" insns\n");
        if (switchMax > kBudgetInsns) {
            say("bench: OVER BUDGET in the mode-switch tick\n");
            overBudget = true;
        }
    }
    if (app.supervisorState() != proto::SupervisorState::Armed) {
        say("bench: supervisor left Armed during the run (faults ");
        sayInt(app.faults());
        say(")\n");
        return 1;
    }
    if (overBudget) {
        say("bench: FAILED: interrupt budget exceeded\n");
        return 1;
    }
    say("bench: done, within budget\n");
    return 0;
}
