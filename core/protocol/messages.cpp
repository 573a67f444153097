#include "core/protocol/messages.hpp"

#include "core/protocol/reference_schedule.hpp"
#include "core/protocol/wire.hpp"

namespace rwp::protocol {
namespace {

constexpr const MessageInfo& info(MsgId id) {
    const MessageInfo* i = findMessage(id);
    return *i; // every id used below is in the table (checked by the static_asserts)
}

constexpr bool tableIsConsistent() {
    for (std::size_t i = 0; i < kMessageTable.size(); ++i) {
        const MessageInfo& m = kMessageTable[i];
        if (m.minPayload == 0 || m.id == MsgId::Invalid) {
            return false; // malformed layout string, or an empty payload
        }
        if ((m.maxElements == 0) != (m.element[0] == '\0')) {
            return false;
        }
        if (m.maxElements != 0 && layoutSize(m.element) == 0) {
            return false;
        }
        if (i + 1 < kMessageTable.size() &&
            static_cast<std::uint8_t>(kMessageTable[i + 1].id) <= static_cast<std::uint8_t>(m.id)) {
            return false; // ordered and unique
        }
    }
    return true;
}
static_assert(tableIsConsistent(), "message table rows must be valid, ordered and unique");

// The hand-written codecs below follow the layout strings; these pin the sizes together.
static_assert(info(MsgId::Hello).maxPayload == 6);
static_assert(info(MsgId::Identity).maxPayload == 36);
static_assert(info(MsgId::Heartbeat).maxPayload == 8);
static_assert(info(MsgId::Log).minPayload == 8 && info(MsgId::Log).maxPayload == 56);
static_assert(info(MsgId::Telemetry).maxPayload == 60);
static_assert(info(MsgId::StatsRequest).maxPayload == 2);
static_assert(info(MsgId::Stats).maxPayload == 64);
static_assert(info(MsgId::ParamGet).maxPayload == 4);
static_assert(info(MsgId::ParamSet).maxPayload == 8);
static_assert(info(MsgId::ParamValue).maxPayload == 16);
static_assert(info(MsgId::ParamBatch).minPayload == 4 && info(MsgId::ParamBatch).maxPayload == 196);
static_assert(info(MsgId::ParamBatchAck).maxPayload == 16);
static_assert(info(MsgId::ParamHashRequest).maxPayload == 2);
static_assert(info(MsgId::ParamHash).maxPayload == 16);
static_assert(info(MsgId::ModeSet).maxPayload == 4);
static_assert(info(MsgId::ReferenceProgram).minPayload == 24 &&
              info(MsgId::ReferenceProgram).maxPayload == 216);
static_assert(info(MsgId::Arm).maxPayload == 2);
static_assert(info(MsgId::Disarm).maxPayload == 2);
static_assert(info(MsgId::ClearFault).maxPayload == 8);
static_assert(info(MsgId::CommandAck).maxPayload == 16);
static_assert(info(MsgId::PlantReset).maxPayload == 2);
static_assert(kMaxPayload == 216);

constexpr std::size_t kLogHeader = 8;
constexpr std::size_t kBatchHeader = 4;
constexpr std::size_t kBatchEntry = 6;
constexpr std::size_t kReferenceHeader = 24;
constexpr std::size_t kPulseSize = 12;

template <MsgId Id>
bool fixedLength(std::size_t n) {
    constexpr std::size_t kSize = info(Id).minPayload; // compile-time table look-up
    return n == kSize;
}

bool isFiniteNonNegative(float v) { return isFiniteFloat(v) && v >= 0.0f; }

} // namespace

// --- helpers on structs ------------------------------------------------------------------------

void IdentityMsg::setName(const char* s) {
    name.fill('\0');
    for (std::size_t i = 0; i < name.size() && s != nullptr && s[i] != '\0'; ++i) {
        name[i] = s[i];
    }
}

void LogMsg::setText(const char* s) {
    text.fill('\0');
    std::size_t i = 0;
    for (; i < text.size() && s != nullptr && s[i] != '\0'; ++i) {
        text[i] = s[i];
    }
    textLength = static_cast<std::uint8_t>(i);
}

const char* messageName(MsgId id) {
    const MessageInfo* i = findMessage(id);
    return i == nullptr ? "?" : i->name;
}

// --- HELLO ---------------------------------------------------------------------------------------

std::size_t encodePayload(const HelloMsg& m, std::uint8_t* out, std::size_t capacity) {
    ByteWriter w(out, capacity);
    w.u16(m.protocolVersion);
    w.u32(m.nonce);
    return w.result();
}

bool decodePayload(const std::uint8_t* data, std::size_t n, HelloMsg& out) {
    if (!fixedLength<MsgId::Hello>(n)) {
        return false;
    }
    ByteReader r(data, n);
    out.protocolVersion = r.u16();
    out.nonce = r.u32();
    return r.ok();
}

// --- IDENTITY ------------------------------------------------------------------------------------

std::size_t encodePayload(const IdentityMsg& m, std::uint8_t* out, std::size_t capacity) {
    ByteWriter w(out, capacity);
    for (char c : m.name) {
        w.u8(static_cast<std::uint8_t>(c));
    }
    w.u8(m.fwMajor);
    w.u8(m.fwMinor);
    w.u8(m.fwPatch);
    w.u8(static_cast<std::uint8_t>(m.target));
    w.u16(m.protocolVersion);
    w.u16(m.paramCount);
    w.u32(m.schemaHash);
    w.u32(m.nonce);
    w.u32(m.paramHash);
    return w.result();
}

bool decodePayload(const std::uint8_t* data, std::size_t n, IdentityMsg& out) {
    if (!fixedLength<MsgId::Identity>(n)) {
        return false;
    }
    ByteReader r(data, n);
    IdentityMsg m;
    for (char& c : m.name) {
        c = static_cast<char>(r.u8());
    }
    m.fwMajor = r.u8();
    m.fwMinor = r.u8();
    m.fwPatch = r.u8();
    const std::uint8_t target = r.u8();
    m.protocolVersion = r.u16();
    m.paramCount = r.u16();
    m.schemaHash = r.u32();
    m.nonce = r.u32();
    m.paramHash = r.u32();
    // IDENTITY must stay decodable across versions: an unknown target is reported as Unknown.
    m.target = target < kFirmwareTargetCount ? static_cast<FirmwareTarget>(target)
                                             : FirmwareTarget::Unknown;
    if (!r.ok()) {
        return false;
    }
    out = m;
    return true;
}

// --- HEARTBEAT -----------------------------------------------------------------------------------

std::size_t encodePayload(const HeartbeatMsg& m, std::uint8_t* out, std::size_t capacity) {
    ByteWriter w(out, capacity);
    w.u32(m.timeUs);
    w.u32(m.echoUs);
    return w.result();
}

bool decodePayload(const std::uint8_t* data, std::size_t n, HeartbeatMsg& out) {
    if (!fixedLength<MsgId::Heartbeat>(n)) {
        return false;
    }
    ByteReader r(data, n);
    out.timeUs = r.u32();
    out.echoUs = r.u32();
    return r.ok();
}

// --- LOG -----------------------------------------------------------------------------------------

std::size_t encodePayload(const LogMsg& m, std::uint8_t* out, std::size_t capacity) {
    if (m.textLength > kMaxLogText || static_cast<std::uint8_t>(m.level) >= kLogLevelCount) {
        return 0;
    }
    ByteWriter w(out, capacity);
    w.u8(static_cast<std::uint8_t>(m.level));
    w.u8(0);
    w.u16(m.code);
    w.u32(m.tick);
    for (std::size_t i = 0; i < m.textLength; ++i) {
        w.u8(static_cast<std::uint8_t>(m.text[i]));
    }
    return w.result();
}

bool decodePayload(const std::uint8_t* data, std::size_t n, LogMsg& out) {
    if (n < kLogHeader || n > kLogHeader + kMaxLogText) {
        return false;
    }
    ByteReader r(data, n);
    LogMsg m;
    const std::uint8_t level = r.u8();
    (void)r.u8();
    m.code = r.u16();
    m.tick = r.u32();
    if (level >= kLogLevelCount) {
        return false;
    }
    m.level = static_cast<LogLevel>(level);
    m.textLength = static_cast<std::uint8_t>(n - kLogHeader);
    for (std::size_t i = 0; i < m.textLength; ++i) {
        m.text[i] = static_cast<char>(r.u8());
    }
    if (!r.ok()) {
        return false;
    }
    out = m;
    return true;
}

// --- TELEMETRY -----------------------------------------------------------------------------------

std::size_t encodePayload(const TelemetryMsg& m, std::uint8_t* out, std::size_t capacity) {
    ByteWriter w(out, capacity);
    w.u32(m.tick);
    w.u64(m.timeUs);
    w.f32(m.alpha);
    w.f32(m.alphaDot);
    w.f32(m.theta);
    w.f32(m.thetaDot);
    w.f32(m.alphaRef);
    w.f32(m.u);
    w.f32(m.uNom);
    w.f32(m.barrier);
    w.u32(m.faultFlags);
    w.u16(m.loopTimeUs);
    w.u16(m.loopTimeMaxUs);
    w.u16(m.paramEpoch);
    w.u8(static_cast<std::uint8_t>(m.mode));
    w.u8(m.flags);
    w.u8(m.qpIterations);
    w.u8(static_cast<std::uint8_t>(m.qpStatus));
    w.u8(static_cast<std::uint8_t>(m.supervisorState));
    w.u8(0);
    return w.result();
}

bool decodePayload(const std::uint8_t* data, std::size_t n, TelemetryMsg& out) {
    if (!fixedLength<MsgId::Telemetry>(n)) {
        return false;
    }
    ByteReader r(data, n);
    TelemetryMsg m;
    m.tick = r.u32();
    m.timeUs = r.u64();
    m.alpha = r.f32();
    m.alphaDot = r.f32();
    m.theta = r.f32();
    m.thetaDot = r.f32();
    m.alphaRef = r.f32();
    m.u = r.f32();
    m.uNom = r.f32();
    m.barrier = r.f32();
    m.faultFlags = r.u32();
    m.loopTimeUs = r.u16();
    m.loopTimeMaxUs = r.u16();
    m.paramEpoch = r.u16();
    const std::uint8_t mode = r.u8();
    m.flags = r.u8();
    m.qpIterations = r.u8();
    const std::uint8_t qp = r.u8();
    const std::uint8_t state = r.u8();
    (void)r.u8();
    if (!r.ok() || mode >= kControlModeCount || qp >= kQpStatusCount ||
        state >= kSupervisorStateCount) {
        return false;
    }
    m.mode = static_cast<ControlMode>(mode);
    m.qpStatus = static_cast<QpStatus>(qp);
    m.supervisorState = static_cast<SupervisorState>(state);
    out = m;
    return true;
}

// --- STATS_REQUEST / STATS -----------------------------------------------------------------------

std::size_t encodePayload(const StatsRequestMsg& m, std::uint8_t* out, std::size_t capacity) {
    ByteWriter w(out, capacity);
    w.u16(m.token);
    return w.result();
}

bool decodePayload(const std::uint8_t* data, std::size_t n, StatsRequestMsg& out) {
    if (!fixedLength<MsgId::StatsRequest>(n)) {
        return false;
    }
    ByteReader r(data, n);
    out.token = r.u16();
    return r.ok();
}

std::size_t encodePayload(const StatsMsg& m, std::uint8_t* out, std::size_t capacity) {
    ByteWriter w(out, capacity);
    w.u32(m.framesSent);
    w.u32(m.txDropped);
    w.u32(m.rxOk);
    w.u32(m.rxBadCrc);
    w.u32(m.rxBadLength);
    w.u32(m.rxUnknownId);
    w.u32(m.rxOverflow);
    w.u32(m.rxCobsError);
    w.u32(m.rxSeqLost);
    w.u32(m.loopOverruns);
    w.u32(m.tick);
    w.u16(m.telemetryDecimation);
    w.u16(m.token);
    w.u32(m.rxRunts);
    w.u32(m.rxSeqRepeated);
    w.u32(m.rxNotHost);
    w.u32(m.rxBadPayload);
    return w.result();
}

bool decodePayload(const std::uint8_t* data, std::size_t n, StatsMsg& out) {
    if (!fixedLength<MsgId::Stats>(n)) {
        return false;
    }
    ByteReader r(data, n);
    StatsMsg m;
    m.framesSent = r.u32();
    m.txDropped = r.u32();
    m.rxOk = r.u32();
    m.rxBadCrc = r.u32();
    m.rxBadLength = r.u32();
    m.rxUnknownId = r.u32();
    m.rxOverflow = r.u32();
    m.rxCobsError = r.u32();
    m.rxSeqLost = r.u32();
    m.loopOverruns = r.u32();
    m.tick = r.u32();
    m.telemetryDecimation = r.u16();
    m.token = r.u16();
    m.rxRunts = r.u32();
    m.rxSeqRepeated = r.u32();
    m.rxNotHost = r.u32();
    m.rxBadPayload = r.u32();
    if (!r.ok()) {
        return false;
    }
    out = m;
    return true;
}

// --- PARAM_GET / PARAM_SET / PARAM_VALUE ---------------------------------------------------------

std::size_t encodePayload(const ParamGetMsg& m, std::uint8_t* out, std::size_t capacity) {
    ByteWriter w(out, capacity);
    w.u16(m.id);
    w.u16(m.token);
    return w.result();
}

bool decodePayload(const std::uint8_t* data, std::size_t n, ParamGetMsg& out) {
    if (!fixedLength<MsgId::ParamGet>(n)) {
        return false;
    }
    ByteReader r(data, n);
    out.id = r.u16();
    out.token = r.u16();
    return r.ok();
}

std::size_t encodePayload(const ParamSetMsg& m, std::uint8_t* out, std::size_t capacity) {
    ByteWriter w(out, capacity);
    w.u16(m.id);
    w.u16(m.token);
    w.f32(m.value);
    return w.result();
}

bool decodePayload(const std::uint8_t* data, std::size_t n, ParamSetMsg& out) {
    if (!fixedLength<MsgId::ParamSet>(n)) {
        return false;
    }
    ByteReader r(data, n);
    out.id = r.u16();
    out.token = r.u16();
    out.value = r.f32(); // may be NaN/Inf: the receiver answers NonFinite
    return r.ok();
}

std::size_t encodePayload(const ParamValueMsg& m, std::uint8_t* out, std::size_t capacity) {
    ByteWriter w(out, capacity);
    w.u16(m.id);
    w.u16(m.token);
    w.f32(m.value);
    w.u8(static_cast<std::uint8_t>(m.status));
    w.u8(0);
    w.u16(m.paramEpoch);
    w.u32(m.tick);
    return w.result();
}

bool decodePayload(const std::uint8_t* data, std::size_t n, ParamValueMsg& out) {
    if (!fixedLength<MsgId::ParamValue>(n)) {
        return false;
    }
    ByteReader r(data, n);
    ParamValueMsg m;
    m.id = r.u16();
    m.token = r.u16();
    m.value = r.f32();
    const std::uint8_t status = r.u8();
    (void)r.u8();
    m.paramEpoch = r.u16();
    m.tick = r.u32();
    if (!r.ok() || status >= kParamStatusCount) {
        return false;
    }
    m.status = static_cast<ParamStatus>(status);
    out = m;
    return true;
}

// --- PARAM_BATCH / PARAM_BATCH_ACK ---------------------------------------------------------------

std::size_t encodePayload(const ParamBatchMsg& m, std::uint8_t* out, std::size_t capacity) {
    if (m.count == 0 || m.count > kMaxBatchEntries) {
        return 0;
    }
    ByteWriter w(out, capacity);
    w.u16(m.token);
    w.u8(m.count);
    w.u8(0);
    for (std::size_t i = 0; i < m.count; ++i) {
        w.u16(m.entries[i].id);
        w.f32(m.entries[i].value);
    }
    return w.result();
}

bool decodePayload(const std::uint8_t* data, std::size_t n, ParamBatchMsg& out) {
    if (n < kBatchHeader + kBatchEntry || n > kBatchHeader + kMaxBatchEntries * kBatchEntry) {
        return false;
    }
    ByteReader r(data, n);
    ParamBatchMsg m;
    m.token = r.u16();
    m.count = r.u8();
    (void)r.u8();
    if (m.count == 0 || m.count > kMaxBatchEntries ||
        n != kBatchHeader + static_cast<std::size_t>(m.count) * kBatchEntry) {
        return false;
    }
    for (std::size_t i = 0; i < m.count; ++i) {
        m.entries[i].id = r.u16();
        m.entries[i].value = r.f32();
    }
    if (!r.ok()) {
        return false;
    }
    out = m;
    return true;
}

std::size_t encodePayload(const ParamBatchAckMsg& m, std::uint8_t* out, std::size_t capacity) {
    ByteWriter w(out, capacity);
    w.u16(m.token);
    w.u8(static_cast<std::uint8_t>(m.status));
    w.u8(m.failedIndex);
    w.u16(m.failedId);
    w.u16(m.paramEpoch);
    w.u32(m.tick);
    w.u32(m.paramHash);
    return w.result();
}

bool decodePayload(const std::uint8_t* data, std::size_t n, ParamBatchAckMsg& out) {
    if (!fixedLength<MsgId::ParamBatchAck>(n)) {
        return false;
    }
    ByteReader r(data, n);
    ParamBatchAckMsg m;
    m.token = r.u16();
    const std::uint8_t status = r.u8();
    m.failedIndex = r.u8();
    m.failedId = r.u16();
    m.paramEpoch = r.u16();
    m.tick = r.u32();
    m.paramHash = r.u32();
    if (!r.ok() || status >= kParamStatusCount) {
        return false;
    }
    m.status = static_cast<ParamStatus>(status);
    out = m;
    return true;
}

// --- PARAM_HASH_REQUEST / PARAM_HASH -------------------------------------------------------------

std::size_t encodePayload(const ParamHashRequestMsg& m, std::uint8_t* out, std::size_t capacity) {
    ByteWriter w(out, capacity);
    w.u16(m.token);
    return w.result();
}

bool decodePayload(const std::uint8_t* data, std::size_t n, ParamHashRequestMsg& out) {
    if (!fixedLength<MsgId::ParamHashRequest>(n)) {
        return false;
    }
    ByteReader r(data, n);
    out.token = r.u16();
    return r.ok();
}

std::size_t encodePayload(const ParamHashMsg& m, std::uint8_t* out, std::size_t capacity) {
    ByteWriter w(out, capacity);
    w.u16(m.token);
    w.u16(m.paramCount);
    w.u16(m.paramEpoch);
    w.u16(0);
    w.u32(m.paramHash);
    w.u32(m.schemaHash);
    return w.result();
}

bool decodePayload(const std::uint8_t* data, std::size_t n, ParamHashMsg& out) {
    if (!fixedLength<MsgId::ParamHash>(n)) {
        return false;
    }
    ByteReader r(data, n);
    ParamHashMsg m;
    m.token = r.u16();
    m.paramCount = r.u16();
    m.paramEpoch = r.u16();
    (void)r.u16();
    m.paramHash = r.u32();
    m.schemaHash = r.u32();
    if (!r.ok()) {
        return false;
    }
    out = m;
    return true;
}

// --- MODE_SET ------------------------------------------------------------------------------------

std::size_t encodePayload(const ModeSetMsg& m, std::uint8_t* out, std::size_t capacity) {
    ByteWriter w(out, capacity);
    w.u16(m.token);
    w.u8(static_cast<std::uint8_t>(m.mode));
    w.u8(0);
    return w.result();
}

bool decodePayload(const std::uint8_t* data, std::size_t n, ModeSetMsg& out) {
    if (!fixedLength<MsgId::ModeSet>(n)) {
        return false;
    }
    ByteReader r(data, n);
    const std::uint16_t token = r.u16();
    const std::uint8_t mode = r.u8();
    (void)r.u8();
    if (!r.ok() || mode >= kControlModeCount) {
        return false;
    }
    out.token = token;
    out.mode = static_cast<ControlMode>(mode);
    return true;
}

// --- REFERENCE_PROGRAM ---------------------------------------------------------------------------

std::size_t encodePayload(const ReferenceProgramMsg& m, std::uint8_t* out, std::size_t capacity) {
    if (m.pulseCount > kMaxPulses) {
        return 0;
    }
    ByteWriter w(out, capacity);
    w.u16(m.token);
    w.u8(m.pulseCount);
    w.u8(m.flags);
    w.u16(m.periodicCount);
    w.u16(0);
    w.f32(m.periodicStart);
    w.f32(m.periodicPeriod);
    w.f32(m.periodicWidth);
    w.f32(m.periodicAmplitude);
    for (std::size_t i = 0; i < m.pulseCount; ++i) {
        w.f32(m.pulses[i].start);
        w.f32(m.pulses[i].width);
        w.f32(m.pulses[i].amplitude);
    }
    return w.result();
}

bool decodePayload(const std::uint8_t* data, std::size_t n, ReferenceProgramMsg& out) {
    if (n < kReferenceHeader || n > kReferenceHeader + kMaxPulses * kPulseSize) {
        return false;
    }
    ByteReader r(data, n);
    ReferenceProgramMsg m;
    m.token = r.u16();
    m.pulseCount = r.u8();
    m.flags = r.u8();
    if (m.pulseCount > kMaxPulses ||
        n != kReferenceHeader + static_cast<std::size_t>(m.pulseCount) * kPulseSize) {
        return false;
    }
    m.periodicCount = r.u16();
    (void)r.u16();
    m.periodicStart = r.f32();
    m.periodicPeriod = r.f32();
    m.periodicWidth = r.f32();
    m.periodicAmplitude = r.f32();
    for (std::size_t i = 0; i < m.pulseCount; ++i) {
        m.pulses[i].start = r.f32();
        m.pulses[i].width = r.f32();
        m.pulses[i].amplitude = r.f32();
    }
    if (!r.ok()) {
        return false;
    }
    out = m;
    return true;
}

CommandResult validateReferenceProgram(const ReferenceProgramMsg& m) {
    const bool periodic = (m.flags & reference_flag::kPeriodic) != 0;
    if (m.pulseCount > kMaxPulses || (m.flags & ~reference_flag::kAllDefined) != 0 ||
        (periodic && m.pulseCount != 0)) {
        return CommandResult::InvalidArgument;
    }
    auto timeOk = [](float t) { return isFiniteNonNegative(t) && t <= kMaxReferenceTime; };
    auto widthOk = [&](float w) { return timeOk(w) && w > 0.0f; };
    auto ampOk = [](float a) {
        return isFiniteFloat(a) && a <= kMaxReferenceAmplitude && a >= -kMaxReferenceAmplitude;
    };
    for (std::size_t i = 0; i < m.pulseCount; ++i) {
        const Pulse& p = m.pulses[i];
        if (!timeOk(p.start) || !widthOk(p.width) || !ampOk(p.amplitude)) {
            return CommandResult::InvalidArgument;
        }
    }
    if (periodic && (!timeOk(m.periodicStart) || !timeOk(m.periodicPeriod) ||
                     !widthOk(m.periodicWidth) || !ampOk(m.periodicAmplitude) ||
                     !(m.periodicPeriod > m.periodicWidth))) {
        return CommandResult::InvalidArgument;
    }
    return CommandResult::Ok;
}

float evaluateReference(const ReferenceProgramMsg& m, float t) {
    ReferenceSchedule s;
    if (s.load(m) != CommandResult::Ok || !(t >= 0.0f) || !isFiniteFloat(t)) {
        return 0.0f;
    }
    return s.value(static_cast<std::uint64_t>(static_cast<double>(t) * 1.0e6 + 0.5));
}

// --- ARM / DISARM / CLEAR_FAULT / COMMAND_ACK ----------------------------------------------------

std::size_t encodePayload(const ArmMsg& m, std::uint8_t* out, std::size_t capacity) {
    ByteWriter w(out, capacity);
    w.u16(m.token);
    return w.result();
}

bool decodePayload(const std::uint8_t* data, std::size_t n, ArmMsg& out) {
    if (!fixedLength<MsgId::Arm>(n)) {
        return false;
    }
    ByteReader r(data, n);
    out.token = r.u16();
    return r.ok();
}

std::size_t encodePayload(const DisarmMsg& m, std::uint8_t* out, std::size_t capacity) {
    ByteWriter w(out, capacity);
    w.u16(m.token);
    return w.result();
}

bool decodePayload(const std::uint8_t* data, std::size_t n, DisarmMsg& out) {
    if (!fixedLength<MsgId::Disarm>(n)) {
        return false;
    }
    ByteReader r(data, n);
    out.token = r.u16();
    return r.ok();
}

std::size_t encodePayload(const ClearFaultMsg& m, std::uint8_t* out, std::size_t capacity) {
    ByteWriter w(out, capacity);
    w.u16(m.token);
    w.u16(0);
    w.u32(m.mask);
    return w.result();
}

bool decodePayload(const std::uint8_t* data, std::size_t n, ClearFaultMsg& out) {
    if (!fixedLength<MsgId::ClearFault>(n)) {
        return false;
    }
    ByteReader r(data, n);
    const std::uint16_t token = r.u16();
    (void)r.u16();
    const std::uint32_t mask = r.u32();
    if (!r.ok()) {
        return false;
    }
    out.token = token;
    out.mask = mask;
    return true;
}

std::size_t encodePayload(const CommandAckMsg& m, std::uint8_t* out, std::size_t capacity) {
    ByteWriter w(out, capacity);
    w.u16(m.token);
    w.u8(static_cast<std::uint8_t>(m.command));
    w.u8(static_cast<std::uint8_t>(m.result));
    w.u32(m.faultFlags);
    w.u32(m.tick);
    w.u8(static_cast<std::uint8_t>(m.state));
    w.u8(static_cast<std::uint8_t>(m.mode));
    w.u16(0);
    return w.result();
}

bool decodePayload(const std::uint8_t* data, std::size_t n, CommandAckMsg& out) {
    if (!fixedLength<MsgId::CommandAck>(n)) {
        return false;
    }
    ByteReader r(data, n);
    CommandAckMsg m;
    m.token = r.u16();
    const std::uint8_t command = r.u8();
    const std::uint8_t result = r.u8();
    m.faultFlags = r.u32();
    m.tick = r.u32();
    const std::uint8_t state = r.u8();
    const std::uint8_t mode = r.u8();
    (void)r.u16();
    if (!r.ok() || findMessage(command) == nullptr || result >= kCommandResultCount ||
        state >= kSupervisorStateCount || mode >= kControlModeCount) {
        return false;
    }
    m.command = static_cast<MsgId>(command);
    m.result = static_cast<CommandResult>(result);
    m.state = static_cast<SupervisorState>(state);
    m.mode = static_cast<ControlMode>(mode);
    out = m;
    return true;
}

std::size_t encodePayload(const PlantResetMsg& m, std::uint8_t* out, std::size_t capacity) {
    ByteWriter w(out, capacity);
    w.u16(m.token);
    return w.result();
}

bool decodePayload(const std::uint8_t* data, std::size_t n, PlantResetMsg& out) {
    if (!fixedLength<MsgId::PlantReset>(n)) {
        return false;
    }
    ByteReader r(data, n);
    out.token = r.u16();
    return r.ok();
}

} // namespace rwp::protocol
