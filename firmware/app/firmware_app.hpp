#pragma once
/// The portable firmware application, compiled unchanged for the Teensy 3.2, for QEMU
/// mps2-an386 and for the Linux SIL binary: the composition of its three parts over the HAL
/// (firmware/hal/hal.hpp), each held by value (no heap, no virtuals of its own):
///
///  - ControlLoop (control_loop.hpp): tick(), INTERRUPT CONTEXT, every tickPeriodUs() [us]:
///    sensors, the control step (core/runtime/control_step.hpp), supervisor, motor, the
///    telemetry hand-over to poll, the watchdog;
///  - HostServer (host_server.hpp): poll(), THREAD CONTEXT (the main loop, preempted by the
///    tick): frame decoding, the dispatch table of host messages, the retry answer cache,
///    every frame sent (answers and the telemetry the tick handed over);
///  - ParamService (param_service.hpp): the parameter values in force and proposed, the
///    configuration builder, the parameter store.
///
/// The host server and the control loop meet only at the interface of mailbox.hpp (a one-slot
/// request mailbox and a few single-writer words) and telemetry_ring.hpp.
///
/// No heap, no exceptions, no RTTI; all buffers are members (the object is meant to be a
/// static). Telemetry never blocks: a frame that does not fit into the HAL's transmit buffer
/// is dropped whole and counted (STATS.tx_dropped), the sequence number is not consumed.

#include "core/protocol/frame.hpp"
#include "core/protocol/messages.hpp"
#include "core/protocol/params.hpp"
#include "core/runtime/runtime_config.hpp"
#include "firmware/app/control_loop.hpp"
#include "firmware/app/firmware_config.hpp"
#include "firmware/app/host_server.hpp"
#include "firmware/app/param_service.hpp"
#include "firmware/hal/hal.hpp"

#include <cstdint>

namespace rwp::fw {

class FirmwareApp {
public:
    /// Minimum time the host link must be healthy before ARM is accepted [us].
    static constexpr std::uint32_t kLinkHealthyUs = 500000;
    /// The main loop must have run within this time for the tick to kick the watchdog [us].
    static constexpr std::uint32_t kPollWatchdogUs = ControlLoop::kPollWatchdogUs;

    FirmwareApp(Hal& hal, const FirmwareConfig& config);

    /// Initialize: the saved parameter record if the HAL has a store and the record passes every
    /// check (param_store.hpp), else the defaults of the parameter table (bootParams() says
    /// which and why). Thread context, before the timer starts.
    void begin();

    /// Control task. INTERRUPT CONTEXT; sensor input may be invalid (-> NaN state -> fault).
    void tick() { m_loop.tick(); }

    /// Background task. THREAD CONTEXT; never blocks.
    void poll() { m_server.poll(); }

    /// Period at which the target must call tick() from now on [us]. Read after every tick;
    /// it changes only when a parameter change (mode, control_period, Ts) takes effect.
    [[nodiscard]] std::uint32_t tickPeriodUs() const { return m_loop.tickPeriodUs(); }

    // --- queries (any context; values are snapshots) -----------------------------------------
    [[nodiscard]] protocol::SupervisorState supervisorState() const { return m_loop.supervisor().state(); }
    [[nodiscard]] std::uint32_t faults() const { return m_loop.supervisor().faults(); }
    [[nodiscard]] std::uint32_t tickCount() const { return m_loop.tickCount(); }
    [[nodiscard]] const StepSnapshot& lastStep() const { return m_loop.lastStep(); }
    [[nodiscard]] std::uint32_t framesSent() const { return m_server.framesSent(); }
    [[nodiscard]] std::uint32_t txDropped() const { return m_server.txDropped(); }
    [[nodiscard]] std::uint32_t loopTimeMaxUs() const { return m_loop.loopTimeMaxUs(); }
    [[nodiscard]] const protocol::DecoderStats& rxStats() const { return m_server.rxStats(); }
    /// Parameter values in force (the committed set; thread context).
    [[nodiscard]] const protocol::ParamSet& params() const { return m_params.committed(); }
    [[nodiscard]] const runtime::RuntimeConfig& runtimeConfig() const { return m_loop.config(); }
    /// Where the boot parameter values came from (PARAM_HASH.boot_params).
    [[nodiscard]] protocol::BootParams bootParams() const { return m_params.bootParams(); }

private:
    ControlLoop m_loop; ///< first: the tick reaches it at `this` (no adjustment in the ISR)
    ParamService m_params;
    HostServer m_server;
};

} // namespace rwp::fw
