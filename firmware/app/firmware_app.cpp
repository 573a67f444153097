#include "firmware/app/firmware_app.hpp"

#include "core/control/saturation.hpp"
#include "core/protocol/crc32.hpp"
#include "core/protocol/version.hpp"
#include "core/protocol/wire.hpp"
#include "firmware/app/version.hpp"

namespace rwp::fw {

using protocol::CommandResult;
using protocol::ControlMode;
using protocol::MsgId;
using protocol::ParamId;
using protocol::ParamStatus;
using protocol::SupervisorState;
namespace fault = protocol::fault;

namespace {

[[nodiscard]] std::uint16_t saturateU16(std::uint32_t v) {
    return v > 0xFFFFU ? std::uint16_t{0xFFFF} : static_cast<std::uint16_t>(v);
}

} // namespace

FirmwareApp::FirmwareApp(Hal& hal, const FirmwareConfig& config)
    : m_hal(hal), m_fwConfig(config),
      m_step(config.pendulumCountsPerRev, config.wheelCountsPerRev) {}

void FirmwareApp::begin() {
    m_committed = protocol::ParamSet{};
    m_bootParams = protocol::BootParams::NoStorage;
    if (m_hal.storageSize() >= kParamRecordSize) {
        if (!m_hal.storageRead(0, m_record, kParamRecordSize)) {
            m_bootParams = protocol::BootParams::StorageError;
        } else {
            protocol::ParamSet saved;
            m_bootParams = decodeParamRecord(m_record, saved);
            runtime::RuntimeConfig check;
            if (m_bootParams == protocol::BootParams::Loaded) {
                // every value passed the host-write validation; the set must also build
                if (m_builder.build(saved, check) == ParamStatus::Ok) {
                    m_committed = saved;
                } else {
                    m_bootParams = protocol::BootParams::InvalidValue;
                }
            }
        }
    }
    m_proposed = m_committed;
    m_cfgp = &m_cfgSlots[0];
    m_request.config = &m_cfgSlots[1];
    // The defaults of the parameter table always build; if they did not, the filter stays at
    // its (all-zero gains) default and the supervisor still holds the output at 0.
    runtime::RuntimeConfig& cfg = *m_request.config;
    if (m_builder.build(m_committed, cfg) == ParamStatus::Ok) {
        *m_cfgp = cfg;
    }
    m_step.setKalmanGains(m_cfgp->kalman);
    m_periodUs.store(m_cfgp->periodUs, std::memory_order_relaxed);
    m_prevIntervalUs = m_cfgp->periodUs;
    m_transitionFromUs = 0;
    m_supervisor.report(m_fwConfig.bootFaults);
    m_lastMicros = m_hal.micros();
    m_timeUs = m_lastMicros; // low 32 bits of TELEMETRY.time_us == HAL micros() at the sample
    m_lastPollSeenUs = m_lastMicros;
    m_prevStartUs = m_lastMicros;
    m_hal.writeMotor(0.0f);
}

// =============================================================================================
// tick(): interrupt context
// =============================================================================================

void FirmwareApp::tick() {
    const std::uint32_t startUs = m_hal.micros();
    m_timeUs += static_cast<std::uint32_t>(startUs - m_lastMicros);
    m_lastMicros = startUs;
    // Nominal interval since the previous tick: the period in force. On the first tick after a
    // period change the target may have scheduled this tick at the old period (Teensy's
    // IntervalTimer::update) or at the new one (SIL, QEMU): take whichever of the two is
    // nearer to the clock, so the differences below never divide by the wrong interval.
    std::uint32_t intervalUs = m_prevIntervalUs;
    if (m_transitionFromUs != 0U) {
        const std::uint32_t measured = startUs - m_prevStartUs;
        const auto dist = [](std::uint32_t a, std::uint32_t b) { return a > b ? a - b : b - a; };
        if (dist(measured, m_transitionFromUs) < dist(measured, intervalUs)) {
            intervalUs = m_transitionFromUs;
        }
        m_transitionFromUs = 0;
    }
    m_prevStartUs = startUs;
    ++m_tick;
    m_step.advanceReference(intervalUs); // reference time runs on the nominal tick clock
    if (m_plantWasReset.exchange(false, std::memory_order_acq_rel)) {
        m_step.restartEstimation(); // the virtual plant jumped: no difference across the jump
    }

    // 1. Sensors -> state estimate (core/runtime/control_step.hpp).
    StepSnapshot s;
    const runtime::Supervised sup = m_step.sense(m_hal.readEncoders(), intervalUs, *m_cfgp, s);
    const auto supervised = [&] {
        return stateConditions(sup.alpha, s.alphaDot, sup.thetaDot, m_cfgp->limits);
    };
    std::uint32_t conditions = supervised();

    // 2. Link health from the time of the last valid host frame.
    const std::uint32_t frames = m_rxFrames.load(std::memory_order_acquire);
    m_link.update(startUs, frames != 0U, m_lastRxUs.load(std::memory_order_acquire), m_cfgp->limits);

    // 3. A request from poll() takes effect at this tick, before the control step uses it.
    if (m_mail.load(std::memory_order_acquire) == kMailPosted) {
        applyRequest(m_request, conditions);
        m_mail.store(kMailDone, std::memory_order_release);
        conditions = supervised();
    }

    // 4-5. Reference, CBF schedule, control law (core/runtime/control_step.hpp).
    const bool cbfOn = runtime::ControlStep::cbfScheduled(*m_cfgp, m_supervisor.armed(),
                                                          m_timeUs - m_armedAtUs);
    float command = m_step.control(*m_cfgp, cbfOn, s);
    if (s.result.status == control::QpStatus::NonFinite && conditions == 0U) {
        // finite state but the filter met non-finite data: treat as a bad command
        command = __builtin_nanf("");
    }

    // 6. Supervisor, then the motor: exactly 0 unless armed and healthy.
    s.output = m_supervisor.gate(conditions, command, m_link.alive());
    m_hal.writeMotor(s.output);
    m_step.applied(s.output); // what the motor gets until the next tick (0 unless armed)

    // 7. Loop time (sensor read to motor write).
    // Budget: the time to the next tick. Across a period change that is the shorter of the old
    // and the new period (the target may still schedule the next tick at either).
    const std::uint32_t loopUs = m_hal.micros() - startUs;
    const std::uint32_t nextPeriodUs = m_periodUs.load(std::memory_order_relaxed);
    const std::uint32_t budgetUs = intervalUs < nextPeriodUs ? intervalUs : nextPeriodUs;
    if (loopUs > m_loopMaxUs) {
        m_loopMaxUs = loopUs;
    }
    if (loopUs > budgetUs) {
        ++m_loopOverruns;
        m_supervisor.report(fault::kLoopOverrun);
    }
    m_last = s;

    // 8. Telemetry every telemetry_decimation ticks; never blocks.
    if (m_telemetryCountdown <= 1U) {
        m_telemetryCountdown = m_cfgp->telemetryDecimation;
        postTelemetry(s, saturateU16(loopUs));
    } else {
        --m_telemetryCountdown;
    }

    // 9. Watchdog: only while the main loop is alive too.
    const std::uint32_t polls = m_pollCounter.load(std::memory_order_relaxed);
    if (polls != m_lastPollSeen) {
        m_lastPollSeen = polls;
        m_lastPollSeenUs = startUs;
    }
    if (startUs - m_lastPollSeenUs <= kPollWatchdogUs) {
        m_hal.kickWatchdog();
    }
    if (nextPeriodUs != m_prevIntervalUs) {
        m_transitionFromUs = m_prevIntervalUs;
        m_prevIntervalUs = nextPeriodUs;
    }
}

void FirmwareApp::applyRequest(Request& r, std::uint32_t conditions) {
    r.result = CommandResult::Ok;
    switch (r.kind) {
    case RequestKind::Config: {
        // poll() built the new configuration in the other slot: swap the slots (no copy).
        const bool cbf = m_cfgp->controller.config().cbfEnabled;
        runtime::RuntimeConfig* const previous = m_cfgp;
        m_cfgp = r.config;
        r.config = previous; // poll() builds the next request there
        if (r.resetKalman) {
            if (r.keepKalmanState) {
                // the same estimator on the same rig at another period: the estimate carries over
                // (a restart at zero velocity would step u through the barrier rows, issue 21)
                m_step.changeKalmanGainsKeepingState(m_cfgp->kalman);
            } else {
                m_step.setKalmanGains(m_cfgp->kalman); // estimator or gain source changed: start afresh
            }
        }
        m_cfgp->controller.setCbfEnabled(cbf); // re-evaluated by the step below
        const bool decimationChanged = r.decimationChanged;
        const bool periodChanged = r.periodChanged;
        m_periodUs.store(m_cfgp->periodUs, std::memory_order_relaxed);
        if (decimationChanged) {
            m_telemetryCountdown = 0;
        }
        if (periodChanged) {
            // loop_time_max is measured against one period: start it again for the new one
            // (a latched loop_overrun stays latched).
            m_loopMaxUs = 0;
        }
        m_paramEpoch.store(static_cast<std::uint16_t>(m_paramEpoch.load() + 1U),
                           std::memory_order_relaxed);
        break;
    }
    case RequestKind::Arm: {
        r.result = m_supervisor.arm(m_link.healthy(), conditions);
        if (r.result == CommandResult::Ok) {
            m_armedAtUs = m_timeUs;
            m_step.resetKalman(); // the estimate starts from this tick's sample
        }
        break;
    }
    case RequestKind::Disarm:
        r.result = m_supervisor.disarm();
        break;
    case RequestKind::ClearFault:
        r.result = m_supervisor.clearFault(r.mask, conditions);
        if (r.result == CommandResult::Ok) {
            m_loopMaxUs = 0;
        }
        break;
    case RequestKind::Reference:
        m_step.startReference(r.reference); // t = 0 at this tick (COMMAND_ACK.tick)
        break;
    case RequestKind::PlantReset:
        break; // done by poll inside the critical section; the ack carries this tick
    case RequestKind::None:
        break;
    }
    r.tick = m_tick;
    r.epoch = m_paramEpoch.load(std::memory_order_relaxed);
    // a refused CLEAR_FAULT or ARM names the conditions present now (COMMAND_ACK.fault_flags):
    // among the bits asked for CLEAR_FAULT, all of them for ARM
    if (r.result == CommandResult::FaultActive &&
        (r.kind == RequestKind::ClearFault || r.kind == RequestKind::Arm)) {
        r.faults = conditions & (r.kind == RequestKind::ClearFault ? r.mask : ~0U) & kTrippingFaults;
    } else {
        r.faults = m_supervisor.faults();
    }
    r.state = m_supervisor.state();
    r.mode = m_cfgp->mode;
}

void FirmwareApp::postTelemetry(const StepSnapshot& s, std::uint16_t loopUs) {
    const std::uint32_t head = m_telHead.load(std::memory_order_relaxed);
    if (head - m_telTail.load(std::memory_order_acquire) >= kTelemetrySlots) {
        m_telemetryOverruns.fetch_add(1U, std::memory_order_relaxed); // poll is behind: drop
        return;
    }
    protocol::TelemetryMsg& t = m_telemetry[head % kTelemetrySlots];
    t.tick = m_tick;
    t.timeUs = m_timeUs;
    t.alpha = s.alpha;
    t.alphaDot = s.alphaDot;
    t.theta = s.theta;
    t.thetaDot = s.thetaDot;
    t.alphaRef = s.alphaRef;
    t.u = s.output;
    t.uNom = s.result.uNom;
    t.barrier = s.result.barrier;
    t.faultFlags = m_supervisor.faults();
    t.loopTimeUs = loopUs;
    t.loopTimeMaxUs = saturateU16(m_loopMaxUs);
    t.paramEpoch = m_paramEpoch.load(std::memory_order_relaxed);
    t.mode = m_cfgp->mode;
    std::uint8_t flags = 0;
    if (s.result.active) {
        flags |= protocol::telemetry_flag::kConstraintActive;
    }
    if (m_cfgp->controller.config().cbfEnabled && m_cfgp->mode != ControlMode::LqrOnly) {
        flags |= protocol::telemetry_flag::kCbfEnabled;
    }
    if (m_step.referenceActive()) {
        flags |= protocol::telemetry_flag::kReferenceActive;
    }
    t.flags = flags;
    t.qpIterations = static_cast<std::uint8_t>(s.result.iterations > 255 ? 255 : s.result.iterations);
    t.qpStatus = static_cast<protocol::QpStatus>(static_cast<std::uint8_t>(s.result.status));
    t.supervisorState = m_supervisor.state();
    t.alphaMeasured = s.alphaMeasured;
    t.alphaDotMeasured = s.alphaDotMeasured;
    m_telHead.store(head + 1U, std::memory_order_release);
}

void FirmwareApp::flushTelemetry() {
    const std::uint32_t head = m_telHead.load(std::memory_order_acquire);
    std::uint32_t tail = m_telTail.load(std::memory_order_relaxed);
    while (tail != head) {
        const std::size_t n = protocol::encodePayload(m_telemetry[tail % kTelemetrySlots],
                                                      m_payload, sizeof m_payload);
        // No critical section: the tick no longer writes to the transmit side, and every
        // target drains its transmit ring from thread context (QEMU pumpTx, Teensy loop, SIL).
        // Masking the timer for the ~3,500 instructions of an encode would delay the tick.
        static_cast<void>(queueFrame(MsgId::Telemetry, m_payload, n, m_pollTx, sizeof m_pollTx));
        ++tail;
        m_telTail.store(tail, std::memory_order_release); // the slot is free again
    }
}

bool FirmwareApp::queueFrame(MsgId id, const std::uint8_t* payload, std::size_t len,
                             std::uint8_t* scratch, std::size_t scratchSize) {
    if (len == 0U) {
        return false;
    }
    const std::size_t n =
        protocol::encodeFrame(id, m_txSeq.peek(), payload, len, scratch, scratchSize);
    if (n == 0U || n > m_hal.serialTxSpace() || !m_hal.serialWrite(scratch, n)) {
        ++m_txDropped; // whole frame dropped; its sequence number is not consumed
        return false;
    }
    m_txSeq.advance();
    ++m_framesSent;
    return true;
}

// =============================================================================================
// poll(): thread context
// =============================================================================================

template <typename Msg> void FirmwareApp::sendFromPoll(const Msg& m) {
    const std::size_t n = protocol::encodePayload(m, m_payload, sizeof m_payload);
    constexpr bool kIsAnswer = Msg::kId == MsgId::ParamValue || Msg::kId == MsgId::ParamBatchAck ||
                               Msg::kId == MsgId::CommandAck;
    if (kIsAnswer && m_answer.pending && n <= sizeof m_answer.answer) {
        // the answer of the request being handled: kept to be sent again on a retry
        m_answer.pending = false;
        m_answer.valid = true;
        m_answer.answerId = Msg::kId;
        m_answer.answerLength = static_cast<std::uint8_t>(n);
        for (std::size_t i = 0; i < n; ++i) {
            m_answer.answer[i] = m_payload[i];
        }
    }
    CriticalSection lock(m_hal);
    static_cast<void>(queueFrame(Msg::kId, m_payload, n, m_pollTx, sizeof m_pollTx));
}

namespace {
/// Requests whose answer is cached for retries, and the offset of their u16 token.
[[nodiscard]] int retryTokenOffset(MsgId id) {
    switch (id) {
    case MsgId::ParamSet:
        return 2; // u16 id; u16 token; f32 value
    case MsgId::ParamBatch:
    case MsgId::ModeSet:
    case MsgId::ReferenceProgram:
    case MsgId::Arm:
    case MsgId::Disarm:
    case MsgId::ClearFault:
    case MsgId::PlantReset:
    case MsgId::SaveParams:
    case MsgId::RestoreDefaults:
        return 0;
    default:
        return -1;
    }
}
} // namespace

bool FirmwareApp::answerRetry(const protocol::FrameView& f) {
    m_answer.pending = false;
    const int at = retryTokenOffset(f.id);
    if (at < 0 || f.length < static_cast<std::size_t>(at) + 2U) {
        return false;
    }
    const auto token = static_cast<std::uint16_t>(f.payload[at] | (f.payload[at + 1] << 8));
    if (token == 0U) {
        return false; // token 0: no retry detection, every frame is a new request
    }
    const std::uint32_t crc = protocol::crc32(f.payload, f.length);
    if (m_answer.valid && m_answer.requestId == f.id && m_answer.requestCrc == crc &&
        m_answer.requestLength == f.length) {
        CriticalSection lock(m_hal);
        static_cast<void>(queueFrame(m_answer.answerId, m_answer.answer, m_answer.answerLength,
                                     m_pollTx, sizeof m_pollTx));
        return true;
    }
    m_answer.valid = false;
    m_answer.pending = true;
    m_answer.requestId = f.id;
    m_answer.requestCrc = crc;
    m_answer.requestLength = static_cast<std::uint16_t>(f.length);
    return false;
}

void FirmwareApp::poll() {
    m_pollCounter.fetch_add(1U, std::memory_order_relaxed);
    flushTelemetry();
    for (;;) {
        const std::uint8_t mail = m_mail.load(std::memory_order_acquire);
        if (mail == kMailDone) {
            finishRequest();
            m_mail.store(kMailEmpty, std::memory_order_release);
        } else if (mail == kMailPosted) {
            return; // the next tick takes it; keep the remaining bytes for later
        }
        if (m_rxPos == m_rxLen) {
            m_rxLen = m_hal.serialRead(m_rxBuf, sizeof m_rxBuf);
            m_rxPos = 0;
            if (m_rxLen == 0U) {
                return;
            }
        }
        while (m_rxPos < m_rxLen) {
            if (m_decoder.pushByte(m_rxBuf[m_rxPos++])) {
                handleFrame(m_decoder.frame());
                if (m_mail.load(std::memory_order_acquire) != kMailEmpty) {
                    break; // one request in flight at a time
                }
            }
        }
    }
}

void FirmwareApp::handleFrame(const protocol::FrameView& f) {
    const protocol::MessageInfo* info = protocol::findMessage(f.id);
    if (info == nullptr || info->direction == protocol::Direction::FirmwareToHost) {
        // not a host frame (e.g. an echo of our own output): not proof of a live host, not
        // rx_ok, no sequence tracking; counted in STATS.rx_not_host
        ++m_rxNotHost;
        return;
    }
    m_lastRxUs.store(m_hal.micros(), std::memory_order_release);
    m_rxFrames.fetch_add(1U, std::memory_order_acq_rel);
    if (f.id == MsgId::Hello) {
        m_rxSeq.resync();      // a (new) host session: its numbering starts afresh,
        m_answer.valid = false; // and so may its tokens: no retry spans a handshake
    }
    static_cast<void>(m_rxSeq.update(f.seq)); // a repeated seq is processed, and counted
    if (answerRetry(f)) {
        return; // a retry of the last request: answered again, not applied again
    }

    const std::uint8_t* p = f.payload;
    const std::size_t n = f.length;
    const std::uint32_t nowTick = m_tick;
    switch (f.id) {
    case MsgId::Hello: {
        protocol::HelloMsg m;
        if (!protocol::decodePayload(p, n, m)) {
            ++m_rxBadPayload;
            return;
        }
        protocol::IdentityMsg id;
        id.setName(m_fwConfig.name);
        id.fwMajor = kFirmwareMajor;
        id.fwMinor = kFirmwareMinor;
        id.fwPatch = kFirmwarePatch;
        id.target = m_fwConfig.target;
        id.protocolVersion = m_fwConfig.protocolVersion != 0U ? m_fwConfig.protocolVersion
                                                                : protocol::kProtocolVersion;
        id.paramCount = static_cast<std::uint16_t>(protocol::kParamCount);
        id.schemaHash = protocol::kSchemaHash;
        id.nonce = m.nonce;
        id.paramHash = m_committed.hash();
        sendFromPoll(id);
        return;
    }
    case MsgId::Heartbeat: {
        protocol::HeartbeatMsg m;
        if (!protocol::decodePayload(p, n, m)) {
            ++m_rxBadPayload;
            return;
        }
        protocol::HeartbeatMsg reply;
        reply.timeUs = m_hal.micros();
        reply.echoUs = m.timeUs;
        sendFromPoll(reply);
        return;
    }
    case MsgId::StatsRequest: {
        protocol::StatsRequestMsg m;
        if (!protocol::decodePayload(p, n, m)) {
            ++m_rxBadPayload;
            return;
        }
        const protocol::DecoderStats& d = m_decoder.stats();
        protocol::StatsMsg st;
        {
            CriticalSection lock(m_hal); // consistent tx counters
            st.framesSent = m_framesSent;
            st.txDropped = m_txDropped + m_telemetryOverruns.load(std::memory_order_relaxed);
        }
        st.rxOk = d.framesOk - m_rxNotHost;
        st.rxBadCrc = d.badCrc;
        st.rxBadLength = d.badLength;
        st.rxRunts = d.runts;
        st.rxSeqRepeated = m_rxSeq.stale();
        st.rxNotHost = m_rxNotHost;
        st.rxBadPayload = m_rxBadPayload;
        st.rxUnknownId = d.unknownId;
        st.rxOverflow = d.overflows;
        st.rxCobsError = d.cobsErrors;
        st.rxSeqLost = m_rxSeq.lost();
        st.loopOverruns = m_loopOverruns;
        st.tick = nowTick;
        st.telemetryDecimation = static_cast<std::uint16_t>(m_cfgp->telemetryDecimation);
        st.token = m.token;
        sendFromPoll(st);
        return;
    }
    case MsgId::ParamGet: {
        protocol::ParamGetMsg m;
        if (!protocol::decodePayload(p, n, m)) {
            ++m_rxBadPayload;
            return;
        }
        const bool known = protocol::findParam(m.id) != nullptr;
        sendParamValue(m.id, m.token, known ? ParamStatus::Ok : ParamStatus::UnknownId, nowTick);
        return;
    }
    case MsgId::ParamSet: {
        protocol::ParamSetMsg m;
        if (protocol::decodePayload(p, n, m)) {
            handleParamSet(m);
        } else {
            ++m_rxBadPayload;
        }
        return;
    }
    case MsgId::ParamBatch: {
        protocol::ParamBatchMsg m;
        if (protocol::decodePayload(p, n, m)) {
            handleParamBatch(m);
        } else {
            // empty, or count and length disagree: answered (with the token) and counted
            ++m_rxBadPayload;
            protocol::ParamBatchAckMsg ack;
            ack.token = static_cast<std::uint16_t>(n >= 2U ? (p[0] | (p[1] << 8)) : 0);
            ack.status = ParamStatus::BadBatch;
            ack.paramEpoch = m_paramEpoch.load();
            ack.tick = nowTick;
            ack.paramHash = m_committed.hash();
            sendFromPoll(ack);
        }
        return;
    }
    case MsgId::ParamHashRequest: {
        protocol::ParamHashRequestMsg m;
        if (!protocol::decodePayload(p, n, m)) {
            ++m_rxBadPayload;
            return;
        }
        protocol::ParamHashMsg h;
        h.token = m.token;
        h.paramCount = static_cast<std::uint16_t>(protocol::kParamCount);
        h.paramEpoch = m_paramEpoch.load();
        h.bootParams = m_bootParams;
        h.paramHash = m_committed.hash();
        h.schemaHash = protocol::kSchemaHash;
        sendFromPoll(h);
        return;
    }
    case MsgId::ModeSet: {
        protocol::ModeSetMsg m;
        if (protocol::decodePayload(p, n, m)) {
            handleModeSet(m);
        } else {
            // Token is the first field; a mode out of range fails the decode.
            ++m_rxBadPayload;
            const std::uint16_t token = static_cast<std::uint16_t>(n >= 2U ? (p[0] | (p[1] << 8)) : 0);
            sendCommandAck(MsgId::ModeSet, token, CommandResult::InvalidArgument, nowTick);
        }
        return;
    }
    case MsgId::ReferenceProgram: {
        protocol::ReferenceProgramMsg m;
        const std::uint16_t token = static_cast<std::uint16_t>(n >= 2U ? (p[0] | (p[1] << 8)) : 0);
        if (!protocol::decodePayload(p, n, m)) {
            ++m_rxBadPayload;
            sendCommandAck(MsgId::ReferenceProgram, token, CommandResult::InvalidArgument, nowTick);
            return;
        }
        const CommandResult v = m_request.reference.load(m);
        if (v != CommandResult::Ok) {
            sendCommandAck(MsgId::ReferenceProgram, token, v, nowTick);
            return;
        }
        m_request.kind = RequestKind::Reference;
        m_request.replyTo = MsgId::ReferenceProgram;
        m_request.token = m.token;
        postRequest();
        return;
    }
    case MsgId::Arm:
    case MsgId::Disarm: {
        protocol::ArmMsg m; // same layout as DISARM
        if (n < 2U) {
            ++m_rxBadPayload;
            return;
        }
        m.token = static_cast<std::uint16_t>(p[0] | (p[1] << 8));
        m_request.kind = f.id == MsgId::Arm ? RequestKind::Arm : RequestKind::Disarm;
        m_request.replyTo = f.id;
        m_request.token = m.token;
        postRequest();
        return;
    }
    case MsgId::ClearFault: {
        protocol::ClearFaultMsg m;
        if (!protocol::decodePayload(p, n, m)) {
            ++m_rxBadPayload;
            return;
        }
        m_request.kind = RequestKind::ClearFault;
        m_request.replyTo = MsgId::ClearFault;
        m_request.token = m.token;
        m_request.mask = m.mask;
        postRequest();
        return;
    }
    case MsgId::PlantReset: {
        protocol::PlantResetMsg m;
        if (!protocol::decodePayload(p, n, m)) {
            ++m_rxBadPayload;
            return;
        }
        handlePlantReset(m);
        return;
    }
    case MsgId::SaveParams: {
        protocol::SaveParamsMsg m;
        if (!protocol::decodePayload(p, n, m)) {
            ++m_rxBadPayload;
            return;
        }
        handleSaveParams(m);
        return;
    }
    case MsgId::RestoreDefaults: {
        protocol::RestoreDefaultsMsg m;
        if (!protocol::decodePayload(p, n, m)) {
            ++m_rxBadPayload;
            return;
        }
        handleRestoreDefaults(m);
        return;
    }
    default:
        return; // known, host-allowed, but nothing to do
    }
}

void FirmwareApp::handleSaveParams(const protocol::SaveParamsMsg& m) {
    // Refused while Armed: a flash-backed EEPROM write stalls the CPU for milliseconds. The
    // state cannot become Armed during the write: ARM goes through the (empty) mailbox.
    if (m_supervisor.armed()) {
        sendCommandAck(MsgId::SaveParams, m.token, CommandResult::NotAllowedInState, m_tick);
        return;
    }
    if (m_hal.storageSize() < kParamRecordSize) {
        sendCommandAck(MsgId::SaveParams, m.token, CommandResult::Unsupported, m_tick);
        return;
    }
    encodeParamRecord(m_committed, m_record);
    bool ok = m_hal.storageWrite(0, m_record, kParamRecordSize);
    if (ok) { // read back and verify: what the next boot will see
        std::uint8_t back[kParamRecordSize];
        protocol::ParamSet check;
        ok = m_hal.storageRead(0, back, kParamRecordSize) &&
             decodeParamRecord(back, check) == protocol::BootParams::Loaded &&
             check.hash() == m_committed.hash();
    }
    sendCommandAck(MsgId::SaveParams, m.token, ok ? CommandResult::Ok : CommandResult::Unsupported,
                   m_tick);
}

void FirmwareApp::handleRestoreDefaults(const protocol::RestoreDefaultsMsg& m) {
    if (m_supervisor.armed()) {
        sendCommandAck(MsgId::RestoreDefaults, m.token, CommandResult::NotAllowedInState, m_tick);
        return;
    }
    m_proposed = protocol::ParamSet{};
    if (m_builder.build(m_proposed, *m_request.config) != ParamStatus::Ok) {
        sendCommandAck(MsgId::RestoreDefaults, m.token, CommandResult::InvalidArgument, m_tick);
        return;
    }
    if (m_hal.storageSize() >= kParamRecordSize) {
        const std::uint8_t erased[4] = {0, 0, 0, 0}; // no magic: the next boot finds no record
        if (!m_hal.storageWrite(0, erased, sizeof erased)) {
            m_proposed = m_committed;
            sendCommandAck(MsgId::RestoreDefaults, m.token, CommandResult::Unsupported, m_tick);
            return;
        }
    }
    m_request.kind = RequestKind::Config;
    m_request.replyTo = MsgId::RestoreDefaults;
    m_request.token = m.token;
    postRequest();
}

void FirmwareApp::handlePlantReset(const protocol::PlantResetMsg& m) {
    // Armed changes only through this mailbox (ARM) or to FaultLatched, so a state seen
    // here as not Armed stays not Armed until we post an ARM.
    if (m_supervisor.armed()) {
        sendCommandAck(MsgId::PlantReset, m.token, CommandResult::NotAllowedInState, m_tick);
        return;
    }
    bool done = false;
    {
        CriticalSection lock(m_hal); // the plant is stepped in the tick's context
        done = m_hal.resetPlant();
        if (done) {
            m_plantWasReset.store(true, std::memory_order_release);
        }
    }
    if (!done) {
        sendCommandAck(MsgId::PlantReset, m.token, CommandResult::Unsupported, m_tick);
        return;
    }
    m_request.kind = RequestKind::PlantReset;
    m_request.replyTo = MsgId::PlantReset;
    m_request.token = m.token;
    postRequest();
}

void FirmwareApp::postRequest() {
    if (m_request.kind == RequestKind::Config) {
        // Compared here, in thread context: the configuration in force cannot change while
        // poll() runs without a request in flight.
        const runtime::RuntimeConfig& n = *m_request.config;
        const runtime::RuntimeConfig& o = *m_cfgp;
        m_request.periodChanged = n.periodUs != o.periodUs;
        m_request.decimationChanged = n.telemetryDecimation != o.telemetryDecimation;
        m_request.resetKalman = m_request.periodChanged || n.kalmanSource != o.kalmanSource ||
                                n.estimator != o.estimator || n.kalman.L != o.kalman.L ||
                                n.kalman.uMax != o.kalman.uMax;
        m_request.keepKalmanState = n.estimator == control::Estimator::Kalman &&
                                    o.estimator == control::Estimator::Kalman && n.kalmanSource != 0 &&
                                    o.kalmanSource != 0 && n.kalmanSource == o.kalmanSource;
    }
    m_mail.store(kMailPosted, std::memory_order_release);
}

void FirmwareApp::handleParamSet(const protocol::ParamSetMsg& m) {
    const ParamStatus v = protocol::validateParamWrite(m.id, m.value, m_supervisor.state());
    if (v != ParamStatus::Ok) {
        sendParamValue(m.id, m.token, v, m_tick); // refused: the old value is reported
        return;
    }
    m_proposed = m_committed;
    static_cast<void>(m_proposed.set(m.id, m.value));
    const ParamStatus b = m_builder.build(m_proposed, *m_request.config);
    if (b != ParamStatus::Ok) {
        sendParamValue(m.id, m.token, b, m_tick);
        return;
    }
    m_request.kind = RequestKind::Config;
    m_request.replyTo = MsgId::ParamSet;
    m_request.token = m.token;
    m_request.paramId = m.id;
    postRequest();
}

void FirmwareApp::handleParamBatch(const protocol::ParamBatchMsg& m) {
    protocol::ParamBatchAckMsg ack;
    ack.token = m.token;
    ack.tick = m_tick;
    ack.paramEpoch = m_paramEpoch.load();
    m_proposed = m_committed;
    ParamStatus status = ParamStatus::Ok;
    std::uint8_t failed = 0xFF;
    if (m.count == 0U || m.count > protocol::kMaxBatchEntries) {
        status = ParamStatus::BadBatch;
    }
    for (std::uint8_t i = 0; status == ParamStatus::Ok && i < m.count; ++i) {
        const protocol::ParamBatchEntry& e = m.entries[i];
        for (std::uint8_t j = 0; j < i; ++j) {
            if (m.entries[j].id == e.id) {
                status = ParamStatus::BadBatch;
            }
        }
        if (status == ParamStatus::Ok) {
            status = protocol::validateParamWrite(e.id, e.value, m_supervisor.state());
        }
        if (status == ParamStatus::Ok) {
            static_cast<void>(m_proposed.set(e.id, e.value));
        } else {
            failed = i;
        }
    }
    std::uint16_t culprit = 0;
    if (status == ParamStatus::Ok) {
        status = m_builder.build(m_proposed, *m_request.config, &culprit);
        // the parameter that decides, and where it is in the batch (0xFF: a value in force)
        for (std::uint8_t i = 0; status != ParamStatus::Ok && i < m.count; ++i) {
            if (m.entries[i].id == culprit) {
                failed = i;
            }
        }
    }
    if (status != ParamStatus::Ok) {
        ack.status = status;
        ack.failedIndex = failed;
        ack.failedId = failed < m.count ? m.entries[failed].id : culprit;
        ack.paramHash = m_committed.hash();
        sendFromPoll(ack);
        return;
    }
    m_request.kind = RequestKind::Config;
    m_request.replyTo = MsgId::ParamBatch;
    m_request.token = m.token;
    postRequest();
}

void FirmwareApp::handleModeSet(const protocol::ModeSetMsg& m) {
    const auto id = static_cast<std::uint16_t>(ParamId::Mode);
    const float value = static_cast<float>(static_cast<std::uint8_t>(m.mode));
    const ParamStatus v = protocol::validateParamWrite(id, value, m_supervisor.state());
    m_proposed = m_committed;
    static_cast<void>(m_proposed.set(id, value));
    const ParamStatus b = v == ParamStatus::Ok ? m_builder.build(m_proposed, *m_request.config) : v;
    if (b != ParamStatus::Ok) {
        // the reasons a parameter write names, as a command result (docs/protocol.md, 7)
        const CommandResult r = b == ParamStatus::NoEstimatorGains     ? CommandResult::NoEstimatorGains
                                : b == ParamStatus::InvalidCombination ? CommandResult::InvalidCombination
                                : b == ParamStatus::NotAllowedInState  ? CommandResult::NotAllowedInState
                                                                       : CommandResult::InvalidArgument;
        sendCommandAck(MsgId::ModeSet, m.token, r, m_tick);
        return;
    }
    m_request.kind = RequestKind::Config;
    m_request.replyTo = MsgId::ModeSet;
    m_request.token = m.token;
    postRequest();
}

void FirmwareApp::finishRequest() {
    const Request& r = m_request;
    if (r.kind == RequestKind::Config) {
        m_committed = m_proposed; // the tick has applied exactly this set
    }
    switch (r.replyTo) {
    case MsgId::ParamSet:
        sendParamValue(r.paramId, r.token, ParamStatus::Ok, r.tick);
        break;
    case MsgId::ParamBatch: {
        protocol::ParamBatchAckMsg ack;
        ack.token = r.token;
        ack.status = ParamStatus::Ok;
        ack.paramEpoch = r.epoch;
        ack.tick = r.tick;
        ack.paramHash = m_committed.hash();
        sendFromPoll(ack);
        break;
    }
    default: {
        protocol::CommandAckMsg ack;
        ack.token = r.token;
        ack.command = r.replyTo;
        ack.result = r.result;
        ack.faultFlags = r.faults;
        ack.tick = r.tick;
        ack.state = r.state;
        ack.mode = r.mode;
        sendFromPoll(ack);
        break;
    }
    }
    m_request.kind = RequestKind::None;
}

void FirmwareApp::sendParamValue(std::uint16_t id, std::uint16_t token, ParamStatus status,
                                 std::uint32_t tick) {
    protocol::ParamValueMsg v;
    v.id = id;
    v.token = token;
    v.value = protocol::findParam(id) != nullptr ? m_committed.get(static_cast<ParamId>(id)) : 0.0f;
    v.status = status;
    v.paramEpoch = m_paramEpoch.load();
    v.tick = tick;
    sendFromPoll(v);
}

void FirmwareApp::sendCommandAck(MsgId command, std::uint16_t token, CommandResult result,
                                 std::uint32_t tick) {
    protocol::CommandAckMsg ack;
    ack.token = token;
    ack.command = command;
    ack.result = result;
    ack.faultFlags = m_supervisor.faults();
    ack.tick = tick;
    ack.state = m_supervisor.state();
    ack.mode = m_cfgp->mode;
    sendFromPoll(ack);
}

} // namespace rwp::fw
