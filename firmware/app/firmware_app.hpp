#pragma once
/// The portable firmware application: one class over the HAL (firmware/hal/hal.hpp), compiled
/// unchanged for the Teensy 3.2, for QEMU mps2-an386 and for the Linux SIL binary.
///
/// Two entry points, driven by the target's main:
///  - tick(): the control task, called by the control timer every tickPeriodUs() [us]
///    (control_period in modes 0/1, Ts in mode 2). Runs in INTERRUPT CONTEXT. Applies a pending
///    parameter/command request (atomically, at the start of the tick), reads the encoders,
///    estimates velocities (parameter `estimator`: the steady-state Kalman filter of
///    core/control/kalman.hpp, fed with both angles and the duty actually written to the motor,
///    or backward Euler, Section V), runs the core/control safety
///    filter in float, runs the supervisor, writes the motor, hands a telemetry sample to
///    poll() (lock-free ring; poll encodes it), kicks the
///    watchdog. Sensor values may be invalid (NaN state): that latches a fault and outputs 0.
///  - poll(): the background task, called from the main loop as often as possible. Runs in
///    THREAD CONTEXT (preempted by tick()). Decodes host frames, answers queries directly,
///    validates parameter writes and commands and hands them to the next tick through a
///    one-slot mailbox, then answers with the value actually in force.
///
/// No heap, no exceptions, no RTTI; all buffers are members (the object is meant to be a
/// static). Every frame, telemetry included, is encoded and queued by poll(). Telemetry never
/// blocks: a frame that does not fit into the HAL's transmit buffer is
/// dropped whole and counted (STATS.tx_dropped), the sequence number is not consumed.

#include "core/model/paper.hpp"
#include "core/control/kalman.hpp"
#include "core/control/safety_filter.hpp"
#include "core/protocol/frame.hpp"
#include "core/protocol/messages.hpp"
#include "core/protocol/params.hpp"
#include "core/protocol/reference_schedule.hpp"
#include "firmware/app/param_store.hpp"
#include "core/runtime/control_step.hpp"
#include "core/runtime/runtime_config.hpp"
#include "firmware/app/supervisor.hpp"
#include "firmware/hal/hal.hpp"

#include <atomic>
#include <cstddef>
#include <cstdint>

namespace rwp::fw {

/// Target-specific constants given at construction.
struct FirmwareConfig {
    const char* name = "rwp-fw";                                       ///< IDENTITY.name
    protocol::FirmwareTarget target = protocol::FirmwareTarget::Unknown; ///< IDENTITY.target
    std::uint16_t protocolVersion = 0; ///< IDENTITY.protocol_version; 0 = this build's version
    float pendulumCountsPerRev = static_cast<float>(model::paper::kPendulumCountsPerRev); ///< [counts/rev]
    float wheelCountsPerRev = static_cast<float>(model::paper::kWheelCountsPerRev); ///< [counts/rev]
    std::uint32_t bootFaults = 0;         ///< fault bits to report from boot (e.g. watchdog)
};

/// Snapshot of the last control step (for tests, the benchmark and the SIL log).
using StepSnapshot = runtime::StepRecord;

class FirmwareApp {
public:
    /// Minimum time the host link must be healthy before ARM is accepted [us].
    static constexpr std::uint32_t kLinkHealthyUs = 500000;
    /// The main loop must have run within this time for the tick to kick the watchdog [us].
    static constexpr std::uint32_t kPollWatchdogUs = 100000;

    FirmwareApp(Hal& hal, const FirmwareConfig& config);

    /// Initialize: the saved parameter record if the HAL has a store and the record passes every
    /// check (param_store.hpp), else the defaults of the parameter table (bootParams() says
    /// which and why). Thread context, before the timer starts.
    void begin();

    /// Control task. INTERRUPT CONTEXT; sensor input may be invalid (-> NaN state -> fault).
    void tick();

    /// Background task. THREAD CONTEXT; never blocks.
    void poll();

    /// Period at which the target must call tick() from now on [us]. Read after every tick;
    /// it changes only when a parameter change (mode, control_period, Ts) takes effect.
    [[nodiscard]] std::uint32_t tickPeriodUs() const {
        return m_periodUs.load(std::memory_order_relaxed);
    }

    // --- queries (any context; values are snapshots) -----------------------------------------
    [[nodiscard]] protocol::SupervisorState supervisorState() const { return m_supervisor.state(); }
    [[nodiscard]] std::uint32_t faults() const { return m_supervisor.faults(); }
    [[nodiscard]] std::uint32_t tickCount() const { return m_tick; }
    [[nodiscard]] const StepSnapshot& lastStep() const { return m_last; }
    [[nodiscard]] std::uint32_t framesSent() const { return m_framesSent; }
    [[nodiscard]] std::uint32_t txDropped() const {
        return m_txDropped + m_telemetryOverruns.load(std::memory_order_relaxed);
    }
    [[nodiscard]] std::uint32_t loopTimeMaxUs() const { return m_loopMaxUs; }
    [[nodiscard]] const protocol::DecoderStats& rxStats() const { return m_decoder.stats(); }
    /// Parameter values in force (poll's committed copy; thread context).
    [[nodiscard]] const protocol::ParamSet& params() const { return m_committed; }
    [[nodiscard]] const runtime::RuntimeConfig& runtimeConfig() const { return *m_cfgp; }
    /// Where the boot parameter values came from (PARAM_HASH.boot_params).
    [[nodiscard]] protocol::BootParams bootParams() const { return m_bootParams; }

private:
    using ReferenceT = protocol::ReferenceSchedule;
    enum class RequestKind : std::uint8_t {
        None, Config, Arm, Disarm, ClearFault, Reference, PlantReset
    };
    enum MailState : std::uint8_t { kMailEmpty = 0, kMailPosted = 1, kMailDone = 2 };

    /// One request from poll() to tick(); the result fields are written by the tick.
    struct Request {
        RequestKind kind = RequestKind::None;
        protocol::MsgId replyTo = protocol::MsgId::Invalid;
        std::uint16_t token = 0;
        std::uint16_t paramId = 0;
        std::uint32_t mask = 0;
        /// Configuration built by poll(): the slot of m_cfgSlots that is not in force. The tick
        /// applies it by swapping the two slots (no copy in interrupt context).
        runtime::RuntimeConfig* config = nullptr;
        bool periodChanged = false;     ///< config vs the one in force (set by postRequest())
        bool resetKalman = false;       ///< new period, gain set or estimator
        bool keepKalmanState = false;   ///< ... but the same estimator and gain source: keep the estimate
        bool decimationChanged = false;
        ReferenceT reference{};
        // results
        protocol::CommandResult result = protocol::CommandResult::Ok;
        std::uint32_t tick = 0;
        std::uint16_t epoch = 0;
        std::uint32_t faults = 0;
        protocol::SupervisorState state = protocol::SupervisorState::Disarmed;
        protocol::ControlMode mode = protocol::ControlMode::LqrOnly;
    };

    // tick() helpers (interrupt context)
    void applyRequest(Request& r, std::uint32_t conditions);
    /// Fill one TELEMETRY sample and hand it to poll() (lock-free, one producer, one consumer).
    void postTelemetry(const StepSnapshot& s, std::uint16_t loopUs);
    /// poll(): encode and queue every handed-over sample (thread context).
    void flushTelemetry();
    // poll() helpers (thread context)
    void handleFrame(const protocol::FrameView& f);
    void finishRequest();
    void postRequest();
    void handleParamSet(const protocol::ParamSetMsg& m);
    void handleParamBatch(const protocol::ParamBatchMsg& m);
    void handleModeSet(const protocol::ModeSetMsg& m);
    void handlePlantReset(const protocol::PlantResetMsg& m);
    void handleSaveParams(const protocol::SaveParamsMsg& m);
    void handleRestoreDefaults(const protocol::RestoreDefaultsMsg& m);
    /// Retry detection: true if f repeats the last answered request (same id, non-zero token,
    /// same payload); the cached answer has then been sent again.
    bool answerRetry(const protocol::FrameView& f);
    void sendParamValue(std::uint16_t id, std::uint16_t token, protocol::ParamStatus status,
                        std::uint32_t tick);
    void sendCommandAck(protocol::MsgId command, std::uint16_t token,
                        protocol::CommandResult result, std::uint32_t tick);
    /// Encode and queue from thread context (masks the tick while it holds the sequence).
    template <typename Msg> void sendFromPoll(const Msg& m);
    /// Encode a payload into a frame and queue it whole or count it as dropped.
    /// Caller must own the transmit side (tick context, or the critical section).
    bool queueFrame(protocol::MsgId id, const std::uint8_t* payload, std::size_t len,
                    std::uint8_t* scratch, std::size_t scratchSize);

    Hal& m_hal;
    FirmwareConfig m_fwConfig;

    // ---- tick-owned state ----
    /// The configuration in force (*m_cfgp) and the one poll() builds (*m_request.config).
    runtime::RuntimeConfig m_cfgSlots[2]{};
    runtime::RuntimeConfig* m_cfgp = &m_cfgSlots[0];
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
    std::uint32_t m_prevIntervalUs = 0; ///< period in force when the previous tick ended [us]
    std::uint32_t m_transitionFromUs = 0; ///< period before a change, until the next tick [us]
    std::uint32_t m_prevStartUs = 0;      ///< micros() at the start of the previous tick
    std::uint64_t m_armedAtUs = 0;
    std::uint32_t m_telemetryCountdown = 0;
    std::uint32_t m_loopMaxUs = 0;
    std::uint32_t m_loopOverruns = 0;
    std::uint32_t m_lastPollSeen = 0;
    std::uint32_t m_lastPollSeenUs = 0;

    // ---- shared between tick() and poll() ----
    Request m_request{};
    std::atomic<std::uint8_t> m_mail{kMailEmpty};
    std::atomic<std::uint32_t> m_lastRxUs{0};
    std::atomic<std::uint32_t> m_rxFrames{0};
    std::atomic<std::uint32_t> m_pollCounter{0};
    std::atomic<std::uint32_t> m_periodUs{1000};
    std::atomic<std::uint16_t> m_paramEpoch{0};
    std::atomic<bool> m_plantWasReset{false}; ///< poll reset the plant: restart the differences
    /// Telemetry hand-over, tick -> poll: a single-producer single-consumer ring of samples.
    /// The tick writes slot head and then publishes head + 1 (release); poll reads up to head
    /// (acquire), encodes, and then frees the slots by publishing tail (release). A full ring
    /// drops the new sample (counted in STATS.tx_dropped). Encoding (payload, CRC-32, COBS,
    /// ring copy, ~3,500 instructions) thus runs in thread context, not in the interrupt.
    static constexpr std::uint32_t kTelemetrySlots = 32; // 32 ms of 1 kHz samples
    protocol::TelemetryMsg m_telemetry[kTelemetrySlots] = {};
    std::atomic<std::uint32_t> m_telHead{0};
    std::atomic<std::uint32_t> m_telTail{0};
    std::atomic<std::uint32_t> m_telemetryOverruns{0};
    // transmit side: written in poll only (telemetry is encoded there too)
    protocol::SeqCounter m_txSeq{};
    std::uint32_t m_framesSent = 0;
    std::uint32_t m_txDropped = 0;

    // ---- poll-owned state ----
    protocol::FrameDecoder m_decoder{};
    protocol::SeqTracker m_rxSeq{};
    runtime::ConfigBuilder m_builder{};
    protocol::ParamSet m_committed{};
    protocol::ParamSet m_proposed{};
    std::uint8_t m_rxBuf[64] = {};
    std::size_t m_rxPos = 0;
    std::size_t m_rxLen = 0;
    std::uint8_t m_pollTx[protocol::kMaxWireFrame] = {};
    std::uint8_t m_payload[protocol::kMaxPayload] = {};
    protocol::BootParams m_bootParams = protocol::BootParams::NoStorage;
    std::uint8_t m_record[kParamRecordSize] = {}; ///< SAVE_PARAMS / boot record buffer
    std::uint32_t m_rxNotHost = 0;    ///< frames with a firmware-to-host id (ignored)
    std::uint32_t m_rxBadPayload = 0; ///< payloads refused by the message decoder
    // last answered request and its answer (idempotent retries)
    struct AnswerCache {
        protocol::MsgId requestId = protocol::MsgId::Invalid;
        std::uint32_t requestCrc = 0;
        std::uint16_t requestLength = 0;
        bool pending = false; ///< the next answer belongs to this request
        bool valid = false;   ///< answer below is complete
        protocol::MsgId answerId = protocol::MsgId::Invalid;
        std::uint8_t answerLength = 0;
        std::uint8_t answer[24] = {};
    };
    AnswerCache m_answer{};
};

} // namespace rwp::fw
