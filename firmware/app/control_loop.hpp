#pragma once
/// The control loop: the interrupt side of the firmware application.
///
/// tick() runs in INTERRUPT CONTEXT every tickPeriodUs() [us] (control_period in modes 0/1,
/// Ts in mode 2). Order: encoders -> state estimate (runtime::ControlStep::sense) -> link
/// health -> apply a pending mailbox request -> reference, CBF schedule, control law
/// (runtime::ControlStep::control) -> supervisor -> motor -> loop time -> telemetry sample into
/// the hand-over ring -> watchdog. Sensor values may be invalid (NaN state): that latches a
/// fault and outputs 0.
///
/// The loop owns what the interrupt writes: the configuration in force (a pointer to one of
/// the parameter service's two slots), the control step, the supervisor, the link monitor and
/// the bookkeeping, and it holds the interface to poll by value (mailbox.hpp,
/// telemetry_ring.hpp), so that the tick reaches all of it at fixed offsets from `this`.
/// The host server uses the poll-side half of that interface and reads the query snapshots.

#include "core/runtime/control_step.hpp"
#include "core/runtime/runtime_config.hpp"
#include "firmware/app/mailbox.hpp"
#include "firmware/app/supervisor.hpp"
#include "firmware/app/telemetry_ring.hpp"
#include "firmware/hal/hal.hpp"

#include <atomic>
#include <cstdint>

namespace rwp::fw {

/// Snapshot of the last control step (for tests, the benchmark and the SIL log).
using StepSnapshot = runtime::StepRecord;

class ControlLoop {
public:
    /// The main loop must have run within this time for the tick to kick the watchdog [us].
    static constexpr std::uint32_t kPollWatchdogUs = 100000;

    ControlLoop(Hal& hal, float pendulumCountsPerRev, float wheelCountsPerRev,
                std::uint32_t bootFaults);

    /// Start with *inForce (already built); *spare is where poll builds the next one.
    /// Thread context, before the timer starts. Writes 0 to the motor.
    void begin(runtime::RuntimeConfig* inForce, runtime::RuntimeConfig* spare);

    /// One control step. INTERRUPT CONTEXT.
    void tick();

    // --- the interface to poll (mailbox.hpp, telemetry_ring.hpp) -------------------------------
    [[nodiscard]] Mailbox& mailbox() { return m_mail; }
    [[nodiscard]] HostSignals& hostSignals() { return m_host; }
    [[nodiscard]] TelemetryRing& telemetry() { return m_telemetry; }
    [[nodiscard]] const TelemetryRing& telemetry() const { return m_telemetry; }

    // --- queries (any context; values are snapshots) -------------------------------------------
    [[nodiscard]] std::uint32_t tickPeriodUs() const {
        return m_status.periodUs.load(std::memory_order_relaxed);
    }
    [[nodiscard]] std::uint16_t paramEpoch() const { return m_status.paramEpoch.load(); }
    [[nodiscard]] const Supervisor& supervisor() const { return m_supervisor; }
    [[nodiscard]] std::uint32_t tickCount() const { return m_tick; }
    [[nodiscard]] const StepSnapshot& lastStep() const { return m_last; }
    [[nodiscard]] std::uint32_t loopTimeMaxUs() const { return m_loopMaxUs; }
    [[nodiscard]] std::uint32_t loopOverruns() const { return m_loopOverruns; }
    /// The configuration in force. Stable in thread context while the mailbox is empty.
    [[nodiscard]] const runtime::RuntimeConfig& config() const { return *m_cfgp; }

private:
    void applyRequest(Request& r, std::uint32_t conditions);
    /// Fill one TELEMETRY sample and hand it to poll (telemetry_ring.hpp).
    void postTelemetry(const StepSnapshot& s, std::uint16_t loopUs);

    Hal& m_hal;
    runtime::RuntimeConfig* m_cfgp = nullptr; ///< the configuration in force
    /// The per-tick control step (estimator, reference, CBF schedule, control law, dead-zone
    /// compensation); Kalman gains of m_cfgp->kalman, reset on ARM, on a period or gain-set
    /// change, on a plant reset and when the estimator is switched to it.
    runtime::ControlStep m_step;
    Supervisor m_supervisor{};
    LinkMonitor m_link{};
    StepSnapshot m_last{};
    std::uint32_t m_tick = 0;
    std::uint64_t m_timeUs = 0;
    std::uint32_t m_lastMicros = 0;
    std::uint32_t m_prevIntervalUs = 0;   ///< period in force when the previous tick ended [us]
    std::uint32_t m_transitionFromUs = 0; ///< period before a change, until the next tick [us]
    std::uint32_t m_prevStartUs = 0;      ///< micros() at the start of the previous tick
    std::uint64_t m_armedAtUs = 0;
    std::uint32_t m_telemetryCountdown = 0;
    std::uint32_t m_loopMaxUs = 0;
    std::uint32_t m_loopOverruns = 0;
    std::uint32_t m_lastPollSeen = 0;
    std::uint32_t m_lastPollSeenUs = 0;
    std::uint32_t m_bootFaults = 0;

    // ---- shared with poll (mailbox.hpp, telemetry_ring.hpp) ----
    Mailbox m_mail{};
    HostSignals m_host{};
    LoopStatus m_status{};
    TelemetryRing m_telemetry{};
};

} // namespace rwp::fw
