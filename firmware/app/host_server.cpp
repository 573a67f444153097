#include "firmware/app/host_server.hpp"

#include "core/protocol/crc32.hpp"
#include "core/protocol/version.hpp"
#include "core/protocol/wire.hpp"
#include "firmware/app/version.hpp"

namespace rwp::fw {

using protocol::CommandResult;
using protocol::FrameView;
using protocol::MsgId;
using protocol::ParamStatus;

namespace {
/// The u16 that starts a payload (the token of most requests), 0 if there is none.
[[nodiscard]] std::uint16_t leadingToken(const FrameView& f) {
    return static_cast<std::uint16_t>(f.length >= 2U ? (f.payload[0] | (f.payload[1] << 8)) : 0);
}
} // namespace

// =============================================================================================
// The dispatch table: one row per message a host may send.
// =============================================================================================

const HostServer::Route HostServer::kRoutes[] = {
    {MsgId::Hello, -1, &HostServer::onHello},
    {MsgId::Heartbeat, -1, &HostServer::onHeartbeat},
    {MsgId::StatsRequest, -1, &HostServer::onStatsRequest},
    {MsgId::ParamGet, -1, &HostServer::onParamGet},
    {MsgId::ParamSet, 2, &HostServer::onParamSet}, // u16 id; u16 token; f32 value
    {MsgId::ParamBatch, 0, &HostServer::onParamBatch},
    {MsgId::ParamHashRequest, -1, &HostServer::onParamHashRequest},
    {MsgId::ModeSet, 0, &HostServer::onModeSet},
    {MsgId::ReferenceProgram, 0, &HostServer::onReferenceProgram},
    {MsgId::Arm, 0, &HostServer::onArmOrDisarm},
    {MsgId::Disarm, 0, &HostServer::onArmOrDisarm},
    {MsgId::ClearFault, 0, &HostServer::onClearFault},
    {MsgId::PlantReset, 0, &HostServer::onPlantReset},
    {MsgId::SaveParams, 0, &HostServer::onSaveParams},
    {MsgId::RestoreDefaults, 0, &HostServer::onRestoreDefaults},
};

const HostServer::Route* HostServer::route(MsgId id) {
    for (const Route& r : kRoutes) {
        if (r.id == id) {
            return &r;
        }
    }
    return nullptr;
}

// =============================================================================================
// poll(), frames, retries
// =============================================================================================

void HostServer::poll() {
    m_loop.hostSignals().pollCounter.fetch_add(1U, std::memory_order_relaxed);
    flushTelemetry();
    Mailbox& mail = m_loop.mailbox();
    for (;;) {
        const Mailbox::State state = mail.state();
        if (state == Mailbox::kDone) {
            finishRequest();
            mail.release();
        } else if (state == Mailbox::kPosted) {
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
                if (!mail.empty()) {
                    break; // one request in flight at a time
                }
            }
        }
    }
}

void HostServer::flushTelemetry() {
    TelemetryRing& ring = m_loop.telemetry();
    const std::uint32_t head = ring.head();
    std::uint32_t tail = ring.tail();
    while (tail != head) {
        const std::size_t n = protocol::encodePayload(ring.at(tail), m_payload, sizeof m_payload);
        // No critical section: the tick never writes to the transmit side, and every target
        // drains its transmit ring from thread context (QEMU pumpTx, Teensy loop, SIL).
        // Masking the timer for the ~3,500 instructions of an encode would delay the tick.
        static_cast<void>(queueFrame(MsgId::Telemetry, m_payload, n));
        ++tail;
        ring.freeUpTo(tail); // the slot is free again
    }
}

bool HostServer::queueFrame(MsgId id, const std::uint8_t* payload, std::size_t len) {
    if (len == 0U) {
        return false;
    }
    const std::size_t n =
        protocol::encodeFrame(id, m_txSeq.peek(), payload, len, m_pollTx, sizeof m_pollTx);
    if (n == 0U || n > m_hal.serialTxSpace() || !m_hal.serialWrite(m_pollTx, n)) {
        ++m_txDropped; // whole frame dropped; its sequence number is not consumed
        return false;
    }
    m_txSeq.advance();
    ++m_framesSent;
    return true;
}

void HostServer::handleFrame(const FrameView& f) {
    const protocol::MessageInfo* info = protocol::findMessage(f.id);
    if (info == nullptr || info->direction == protocol::Direction::FirmwareToHost) {
        // not a host frame (e.g. an echo of our own output): not proof of a live host, not
        // rx_ok, no sequence tracking; counted in STATS.rx_not_host
        ++m_rxNotHost;
        return;
    }
    HostSignals& host = m_loop.hostSignals();
    host.lastRxUs.store(m_hal.micros(), std::memory_order_release);
    host.rxFrames.fetch_add(1U, std::memory_order_acq_rel);
    if (f.id == MsgId::Hello) {
        m_rxSeq.resync();       // a (new) host session: its numbering starts afresh,
        m_answer.valid = false; // and so may its tokens: no retry spans a handshake
    }
    static_cast<void>(m_rxSeq.update(f.seq)); // a repeated seq is processed, and counted
    const Route* r = route(f.id);
    if (answerRetry(f, r)) {
        return; // a retry of the last request: answered again, not applied again
    }
    if (r != nullptr) {
        r->handle(*this, f);
    }
}

bool HostServer::answerRetry(const FrameView& f, const Route* r) {
    m_answer.pending = false;
    const int at = r != nullptr ? r->tokenOffset : -1;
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
        static_cast<void>(queueFrame(m_answer.answerId, m_answer.answer, m_answer.answerLength));
        return true;
    }
    m_answer.valid = false;
    m_answer.pending = true;
    m_answer.requestId = f.id;
    m_answer.requestCrc = crc;
    m_answer.requestLength = static_cast<std::uint16_t>(f.length);
    return false;
}

// =============================================================================================
// The mailbox, poll's half (mailbox.hpp)
// =============================================================================================

void HostServer::postRequest(RequestKind kind, MsgId replyTo, std::uint16_t token) {
    Request& r = m_loop.mailbox().slot();
    r.kind = kind;
    r.replyTo = replyTo;
    r.token = token;
    if (kind == RequestKind::Config) {
        r.describeChange(m_loop.config());
    }
    m_loop.mailbox().post();
}

void HostServer::finishRequest() {
    Request& r = m_loop.mailbox().slot();
    if (r.kind == RequestKind::Config) {
        m_params.commit(); // the tick has applied exactly this set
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
        ack.paramHash = m_params.committed().hash();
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
    r.kind = RequestKind::None;
}

// =============================================================================================
// Answers
// =============================================================================================

template <typename Msg> void HostServer::sendFromPoll(const Msg& m) {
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
    static_cast<void>(queueFrame(Msg::kId, m_payload, n));
}

void HostServer::sendParamValue(std::uint16_t id, std::uint16_t token, ParamStatus status,
                                std::uint32_t tick) {
    protocol::ParamValueMsg v;
    v.id = id;
    v.token = token;
    v.value = m_params.reported(id);
    v.status = status;
    v.paramEpoch = m_loop.paramEpoch();
    v.tick = tick;
    sendFromPoll(v);
}

void HostServer::answerCommand(MsgId command, std::uint16_t token, CommandResult result) {
    protocol::CommandAckMsg ack;
    ack.token = token;
    ack.command = command;
    ack.result = result;
    ack.faultFlags = m_loop.supervisor().faults();
    ack.tick = m_loop.tickCount();
    ack.state = m_loop.supervisor().state();
    ack.mode = m_loop.config().mode;
    sendFromPoll(ack);
}

template <typename Msg> bool HostServer::decode(const FrameView& f, Msg& m) {
    if (protocol::decodePayload(f.payload, f.length, m)) {
        return true;
    }
    ++m_rxBadPayload; // STATS.rx_bad_payload
    return false;
}

// =============================================================================================
// Handlers (rows of kRoutes)
// =============================================================================================

void HostServer::onHello(HostServer& s, const FrameView& f) {
    protocol::HelloMsg m;
    if (!s.decode(f, m)) {
        return;
    }
    protocol::IdentityMsg id;
    id.setName(s.m_fwConfig.name);
    id.fwMajor = kFirmwareMajor;
    id.fwMinor = kFirmwareMinor;
    id.fwPatch = kFirmwarePatch;
    id.target = s.m_fwConfig.target;
    id.protocolVersion = s.m_fwConfig.protocolVersion != 0U ? s.m_fwConfig.protocolVersion
                                                            : protocol::kProtocolVersion;
    id.paramCount = static_cast<std::uint16_t>(protocol::kParamCount);
    id.schemaHash = protocol::kSchemaHash;
    id.nonce = m.nonce;
    id.paramHash = s.m_params.committed().hash();
    s.sendFromPoll(id);
}

void HostServer::onHeartbeat(HostServer& s, const FrameView& f) {
    protocol::HeartbeatMsg m;
    if (!s.decode(f, m)) {
        return;
    }
    protocol::HeartbeatMsg reply;
    reply.timeUs = s.m_hal.micros();
    reply.echoUs = m.timeUs;
    s.sendFromPoll(reply);
}

void HostServer::onStatsRequest(HostServer& s, const FrameView& f) {
    protocol::StatsRequestMsg m;
    if (!s.decode(f, m)) {
        return;
    }
    const protocol::DecoderStats& d = s.m_decoder.stats();
    protocol::StatsMsg st;
    {
        CriticalSection lock(s.m_hal); // consistent tx counters
        st.framesSent = s.m_framesSent;
        st.txDropped = s.txDropped();
    }
    st.rxOk = d.framesOk - s.m_rxNotHost;
    st.rxBadCrc = d.badCrc;
    st.rxBadLength = d.badLength;
    st.rxRunts = d.runts;
    st.rxSeqRepeated = s.m_rxSeq.stale();
    st.rxNotHost = s.m_rxNotHost;
    st.rxBadPayload = s.m_rxBadPayload;
    st.rxUnknownId = d.unknownId;
    st.rxOverflow = d.overflows;
    st.rxCobsError = d.cobsErrors;
    st.rxSeqLost = s.m_rxSeq.lost();
    st.loopOverruns = s.m_loop.loopOverruns();
    st.tick = s.m_loop.tickCount();
    st.telemetryDecimation = static_cast<std::uint16_t>(s.m_loop.config().telemetryDecimation);
    st.token = m.token;
    s.sendFromPoll(st);
}

void HostServer::onParamGet(HostServer& s, const FrameView& f) {
    protocol::ParamGetMsg m;
    if (!s.decode(f, m)) {
        return;
    }
    const bool known = protocol::findParam(m.id) != nullptr;
    s.sendParamValue(m.id, m.token, known ? ParamStatus::Ok : ParamStatus::UnknownId,
                     s.m_loop.tickCount());
}

void HostServer::onParamSet(HostServer& s, const FrameView& f) {
    protocol::ParamSetMsg m;
    if (!s.decode(f, m)) {
        return;
    }
    Request& r = s.m_loop.mailbox().slot();
    const ParamStatus v =
        s.m_params.proposeValue(m.id, m.value, s.m_loop.supervisor().state(), *r.config);
    if (v != ParamStatus::Ok) {
        s.sendParamValue(m.id, m.token, v, s.m_loop.tickCount()); // refused: the old value
        return;
    }
    r.paramId = m.id;
    s.postRequest(RequestKind::Config, MsgId::ParamSet, m.token);
}

void HostServer::onParamBatch(HostServer& s, const FrameView& f) {
    protocol::ParamBatchMsg m;
    protocol::ParamBatchAckMsg ack;
    ack.tick = s.m_loop.tickCount();
    ack.paramEpoch = s.m_loop.paramEpoch();
    if (!s.decode(f, m)) {
        // empty, or count and length disagree: answered (with the token) and counted
        ack.token = leadingToken(f);
        ack.status = ParamStatus::BadBatch;
        ack.paramHash = s.m_params.committed().hash();
        s.sendFromPoll(ack);
        return;
    }
    Request& r = s.m_loop.mailbox().slot();
    const ParamService::BatchVerdict v =
        s.m_params.proposeBatch(m, s.m_loop.supervisor().state(), *r.config);
    if (v.status != ParamStatus::Ok) {
        ack.token = m.token;
        ack.status = v.status;
        ack.failedIndex = v.failedIndex;
        ack.failedId = v.failedId;
        ack.paramHash = s.m_params.committed().hash();
        s.sendFromPoll(ack);
        return;
    }
    s.postRequest(RequestKind::Config, MsgId::ParamBatch, m.token);
}

void HostServer::onParamHashRequest(HostServer& s, const FrameView& f) {
    protocol::ParamHashRequestMsg m;
    if (!s.decode(f, m)) {
        return;
    }
    protocol::ParamHashMsg h;
    h.token = m.token;
    h.paramCount = static_cast<std::uint16_t>(protocol::kParamCount);
    h.paramEpoch = s.m_loop.paramEpoch();
    h.bootParams = s.m_params.bootParams();
    h.paramHash = s.m_params.committed().hash();
    h.schemaHash = protocol::kSchemaHash;
    s.sendFromPoll(h);
}

void HostServer::onModeSet(HostServer& s, const FrameView& f) {
    protocol::ModeSetMsg m;
    if (!s.decode(f, m)) {
        // Token is the first field; a mode out of range fails the decode.
        s.answerCommand(MsgId::ModeSet, leadingToken(f), CommandResult::InvalidArgument);
        return;
    }
    Request& r = s.m_loop.mailbox().slot();
    const CommandResult v = s.m_params.proposeMode(m.mode, s.m_loop.supervisor().state(), *r.config);
    if (v != CommandResult::Ok) {
        s.answerCommand(MsgId::ModeSet, m.token, v);
        return;
    }
    s.postRequest(RequestKind::Config, MsgId::ModeSet, m.token);
}

void HostServer::onReferenceProgram(HostServer& s, const FrameView& f) {
    protocol::ReferenceProgramMsg m;
    const std::uint16_t token = leadingToken(f);
    if (!s.decode(f, m)) {
        s.answerCommand(MsgId::ReferenceProgram, token, CommandResult::InvalidArgument);
        return;
    }
    Request& r = s.m_loop.mailbox().slot();
    const CommandResult v = r.reference.load(m);
    if (v != CommandResult::Ok) {
        s.answerCommand(MsgId::ReferenceProgram, token, v);
        return;
    }
    s.postRequest(RequestKind::Reference, MsgId::ReferenceProgram, m.token);
}

void HostServer::onArmOrDisarm(HostServer& s, const FrameView& f) {
    if (f.length < 2U) { // ARM and DISARM: u16 token
        ++s.m_rxBadPayload;
        return;
    }
    s.postRequest(f.id == MsgId::Arm ? RequestKind::Arm : RequestKind::Disarm, f.id, leadingToken(f));
}

void HostServer::onClearFault(HostServer& s, const FrameView& f) {
    protocol::ClearFaultMsg m;
    if (!s.decode(f, m)) {
        return;
    }
    s.m_loop.mailbox().slot().mask = m.mask;
    s.postRequest(RequestKind::ClearFault, MsgId::ClearFault, m.token);
}

void HostServer::onPlantReset(HostServer& s, const FrameView& f) {
    protocol::PlantResetMsg m;
    if (!s.decode(f, m)) {
        return;
    }
    // Armed changes only through the mailbox (ARM) or to FaultLatched, so a state seen
    // here as not Armed stays not Armed until we post an ARM.
    if (s.m_loop.supervisor().armed()) {
        s.answerCommand(MsgId::PlantReset, m.token, CommandResult::NotAllowedInState);
        return;
    }
    bool done = false;
    {
        CriticalSection lock(s.m_hal); // the plant is stepped in the tick's context
        done = s.m_hal.resetPlant();
        if (done) {
            s.m_loop.hostSignals().plantWasReset.store(true, std::memory_order_release);
        }
    }
    if (!done) {
        s.answerCommand(MsgId::PlantReset, m.token, CommandResult::Unsupported);
        return;
    }
    s.postRequest(RequestKind::PlantReset, MsgId::PlantReset, m.token);
}

void HostServer::onSaveParams(HostServer& s, const FrameView& f) {
    protocol::SaveParamsMsg m;
    if (!s.decode(f, m)) {
        return;
    }
    // Refused while Armed: a flash-backed EEPROM write stalls the CPU for milliseconds. The
    // state cannot become Armed during the write: ARM goes through the (empty) mailbox.
    const CommandResult result =
        s.m_loop.supervisor().armed() ? CommandResult::NotAllowedInState : s.m_params.save();
    s.answerCommand(MsgId::SaveParams, m.token, result);
}

void HostServer::onRestoreDefaults(HostServer& s, const FrameView& f) {
    protocol::RestoreDefaultsMsg m;
    if (!s.decode(f, m)) {
        return;
    }
    if (s.m_loop.supervisor().armed()) {
        s.answerCommand(MsgId::RestoreDefaults, m.token, CommandResult::NotAllowedInState);
        return;
    }
    Request& r = s.m_loop.mailbox().slot();
    const CommandResult v = s.m_params.proposeDefaults(*r.config);
    if (v != CommandResult::Ok) {
        s.answerCommand(MsgId::RestoreDefaults, m.token, v);
        return;
    }
    s.postRequest(RequestKind::Config, MsgId::RestoreDefaults, m.token);
}

} // namespace rwp::fw
