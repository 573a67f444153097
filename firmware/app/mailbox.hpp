#pragma once
/// The interface between the host server (poll(), thread context) and the control loop
/// (tick(), interrupt context). Everything the two sides share is in this header; nothing else
/// crosses between them except read-only snapshots of the loop's state (ControlLoop queries).
///
/// 1. Mailbox: one request slot, poll -> tick -> poll. States and who moves between them:
///
///        Empty --(poll: post(), release)--> Posted --(tick: markDone(), release)--> Done
///          ^                                                                        |
///          +------------------------(poll: release(), release)---------------------+
///
///    - Empty: poll owns the slot. It fills the request fields (kind, replyTo, token, paramId,
///      mask, reference, the change flags) and builds the new configuration into *config,
///      then post()s. The tick does not touch the slot.
///    - Posted: the tick owns the slot. The next tick that sees Posted (acquire, so it sees
///      every field poll wrote before the release) applies the request, writes the result
///      fields (result, tick, epoch, faults, state, mode) and swaps *config with the
///      configuration in force, then markDone()s (release). poll reads nothing of the slot
///      and stops decoding host bytes while the request is in flight.
///    - Done: poll owns the slot again. It sees Done (acquire: it sees the results and the
///      swapped config pointer), answers the host, and release()s (Empty).
///    A request is therefore applied by exactly one tick and answered exactly once; the
///    atomic state is the only synchronisation (no critical section, no lock).
///
/// 2. HostSignals: single-writer words, poll -> tick.
///    - lastRxUs, rxFrames: written by poll for every valid host frame (lastRxUs first, both
///      release); the tick reads them (acquire) for the link monitor.
///    - pollCounter: incremented by poll at its start (relaxed); the tick kicks the watchdog
///      only while it keeps changing.
///    - plantWasReset: set by poll (release, inside its critical section with the plant
///      reset); the tick exchanges it back to false (acq_rel) and restarts its differences.
///
/// 3. LoopStatus: single-writer words, tick -> poll (relaxed: poll reads a value for an
///    answer; the ordering that matters comes with the mailbox).
///    - periodUs: the tick period in force, stored by the tick when a configuration is applied.
///    - paramEpoch: incremented by the tick with every applied configuration.
///
/// The telemetry hand-over (tick -> poll) is its own ring: telemetry_ring.hpp.
/// Memory ordering: the tick is an interrupt on the same core as poll, so the orderings
/// above are needed for the compiler only; they also make the SIL (two host threads) correct.

#include "core/protocol/messages.hpp"
#include "core/protocol/reference_schedule.hpp"
#include "core/runtime/runtime_config.hpp"

#include <atomic>
#include <cstdint>

namespace rwp::fw {

/// What a request asks the tick to do.
enum class RequestKind : std::uint8_t { None, Config, Arm, Disarm, ClearFault, Reference, PlantReset };

/// The request slot. "poll" fields are written by poll while the slot is Empty, "tick" fields
/// by the tick while it is Posted.
struct Request {
    RequestKind kind = RequestKind::None;                ///< poll
    protocol::MsgId replyTo = protocol::MsgId::Invalid;  ///< poll: the message to answer
    std::uint16_t token = 0;                             ///< poll: the host's token
    std::uint16_t paramId = 0;                           ///< poll: PARAM_SET's id
    std::uint32_t mask = 0;                              ///< poll: CLEAR_FAULT's mask
    /// The configuration slot that is not in force: poll builds a new configuration there
    /// (while Empty); the tick applies it by swapping this pointer with the one in force
    /// (no copy in interrupt context), so after Done it points to the old configuration.
    runtime::RuntimeConfig* config = nullptr;
    bool periodChanged = false;      ///< poll: config vs the one in force
    bool resetKalman = false;        ///< poll: new period, gain set or estimator
    bool keepKalmanState = false;    ///< poll: ... but the same estimator and gain source
    bool decimationChanged = false;  ///< poll
    protocol::ReferenceSchedule reference{}; ///< poll: REFERENCE_PROGRAM, validated
    // results, tick
    protocol::CommandResult result = protocol::CommandResult::Ok;
    std::uint32_t tick = 0;   ///< the tick that applied the request
    std::uint16_t epoch = 0;  ///< parameter epoch after it
    std::uint32_t faults = 0; ///< COMMAND_ACK.fault_flags
    protocol::SupervisorState state = protocol::SupervisorState::Disarmed;
    protocol::ControlMode mode = protocol::ControlMode::LqrOnly;

    /// poll: set the change flags of a Config request from the configuration in force (which
    /// cannot change while the slot is Empty: only the tick applies configurations).
    void describeChange(const runtime::RuntimeConfig& inForce) {
        const runtime::RuntimeConfig& n = *config;
        const runtime::RuntimeConfig& o = inForce;
        periodChanged = n.periodUs != o.periodUs;
        decimationChanged = n.telemetryDecimation != o.telemetryDecimation;
        resetKalman = periodChanged || n.kalmanSource != o.kalmanSource || n.estimator != o.estimator ||
                      n.kalman.L != o.kalman.L || n.kalman.uMax != o.kalman.uMax;
        keepKalmanState = n.estimator == control::Estimator::Kalman &&
                          o.estimator == control::Estimator::Kalman && n.kalmanSource != 0 &&
                          o.kalmanSource != 0 && n.kalmanSource == o.kalmanSource;
    }
};

/// The one-slot mailbox (state machine above).
class Mailbox {
public:
    enum State : std::uint8_t { kEmpty = 0, kPosted = 1, kDone = 2 };

    // --- poll side (thread context) ------------------------------------------------------------
    /// The slot to fill; only while empty() (or to read the results while done()).
    [[nodiscard]] Request& slot() { return m_request; }
    [[nodiscard]] const Request& slot() const { return m_request; }
    [[nodiscard]] State state() const { return static_cast<State>(m_state.load(std::memory_order_acquire)); }
    [[nodiscard]] bool empty() const { return state() == kEmpty; }
    /// Hand the filled slot to the next tick.
    void post() { m_state.store(kPosted, std::memory_order_release); }
    /// The answer has been sent: the slot is poll's to fill again.
    void release() { m_state.store(kEmpty, std::memory_order_release); }

    // --- tick side (interrupt context) ---------------------------------------------------------
    /// A request is waiting for this tick.
    [[nodiscard]] [[gnu::always_inline]] bool posted() const {
        return m_state.load(std::memory_order_acquire) == kPosted;
    }
    /// The request has been applied and its results written.
    [[gnu::always_inline]] void markDone() { m_state.store(kDone, std::memory_order_release); }

private:
    Request m_request{};
    std::atomic<std::uint8_t> m_state{kEmpty};
};

/// poll -> tick words (see 2. above).
struct HostSignals {
    std::atomic<std::uint32_t> lastRxUs{0};
    std::atomic<std::uint32_t> rxFrames{0};
    std::atomic<std::uint32_t> pollCounter{0};
    std::atomic<bool> plantWasReset{false};
};

/// tick -> poll words (see 3. above).
struct LoopStatus {
    std::atomic<std::uint32_t> periodUs{1000};
    std::atomic<std::uint16_t> paramEpoch{0};
};

} // namespace rwp::fw
