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
static_assert(info(MsgId::Telemetry).maxPayload == 68);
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
static_assert(info(MsgId::SaveParams).maxPayload == 2);
static_assert(info(MsgId::RestoreDefaults).maxPayload == 2);
static_assert(kMaxPayload == 216);

// ---------------------------------------------------------------------------------------------
// Generic codec over the descriptors of messages.hpp (schema::Schema<Msg>). Everything inlines:
// the loops unroll at compile time into the same straight-line reads and writes a hand-written
// codec would have.
// ---------------------------------------------------------------------------------------------

using schema::Field;
using schema::Reserved;
using schema::Schema;

inline void put(ByteWriter& w, std::uint8_t v) { w.u8(v); }
inline void put(ByteWriter& w, std::uint16_t v) { w.u16(v); }
inline void put(ByteWriter& w, std::uint32_t v) { w.u32(v); }
inline void put(ByteWriter& w, std::uint64_t v) { w.u64(v); }
inline void put(ByteWriter& w, float v) { w.f32(v); }
inline void put(ByteWriter& w, char v) { w.u8(static_cast<std::uint8_t>(v)); }
template <std::size_t N> void put(ByteWriter& w, const std::array<char, N>& v) {
    for (char c : v) {
        w.u8(static_cast<std::uint8_t>(c));
    }
}
template <typename E, std::enable_if_t<std::is_enum_v<E>, int> = 0> void put(ByteWriter& w, E v) {
    w.u8(static_cast<std::uint8_t>(v));
}

inline void get(ByteReader& r, std::uint8_t& v) { v = r.u8(); }
inline void get(ByteReader& r, std::uint16_t& v) { v = r.u16(); }
inline void get(ByteReader& r, std::uint32_t& v) { v = r.u32(); }
inline void get(ByteReader& r, std::uint64_t& v) { v = r.u64(); }
inline void get(ByteReader& r, float& v) { v = r.f32(); }
inline void get(ByteReader& r, char& v) { v = static_cast<char>(r.u8()); }
template <std::size_t N> void get(ByteReader& r, std::array<char, N>& v) {
    for (char& c : v) {
        c = static_cast<char>(r.u8());
    }
}

/// Enum fields: a value outside the enum refuses the payload, except IDENTITY.target, which
/// maps an unknown target to Unknown (IDENTITY is frozen and must stay decodable).
template <typename E> constexpr std::uint8_t kEnumCount = 0;
template <> constexpr std::uint8_t kEnumCount<LogLevel> = kLogLevelCount;
template <> constexpr std::uint8_t kEnumCount<ControlMode> = kControlModeCount;
template <> constexpr std::uint8_t kEnumCount<QpStatus> = kQpStatusCount;
template <> constexpr std::uint8_t kEnumCount<SupervisorState> = kSupervisorStateCount;
template <> constexpr std::uint8_t kEnumCount<ParamStatus> = kParamStatusCount;
template <> constexpr std::uint8_t kEnumCount<CommandResult> = kCommandResultCount;
template <> constexpr std::uint8_t kEnumCount<BootParams> = kBootParamsCount;

template <typename E> bool enumFromWire(std::uint8_t raw, E& out) {
    static_assert(kEnumCount<E> != 0, "every wire enum has a value count");
    if (raw >= kEnumCount<E>) {
        return false;
    }
    out = static_cast<E>(raw);
    return true;
}
inline bool enumFromWire(std::uint8_t raw, FirmwareTarget& out) {
    out = raw < kFirmwareTargetCount ? static_cast<FirmwareTarget>(raw) : FirmwareTarget::Unknown;
    return true;
}
inline bool enumFromWire(std::uint8_t raw, MsgId& out) { // COMMAND_ACK.command: a known id
    if (findMessage(raw) == nullptr) {
        return false;
    }
    out = static_cast<MsgId>(raw);
    return true;
}
template <typename E, std::enable_if_t<std::is_enum_v<E>, int> = 0> bool getChecked(ByteReader& r, E& v) {
    return enumFromWire(r.u8(), v);
}
template <typename T, std::enable_if_t<!std::is_enum_v<T>, int> = 0>
bool getChecked(ByteReader& r, T& v) {
    get(r, v);
    return true;
}

template <typename M, typename T> void putField(ByteWriter& w, const M& m, const Field<M, T>& f) {
    put(w, m.*(f.member));
}
template <typename M, typename T> void putField(ByteWriter& w, const M& /*m*/, const Reserved<T>&) {
    put(w, T{});
}
template <typename M, typename T> bool getField(ByteReader& r, M& m, const Field<M, T>& f) {
    return getChecked(r, m.*(f.member));
}
template <typename M, typename T> bool getField(ByteReader& r, M& /*m*/, const Reserved<T>&) {
    T ignored{};
    get(r, ignored);
    return true;
}

template <typename M, typename Tuple> void putAll(ByteWriter& w, const M& m, const Tuple& fields) {
    std::apply([&](const auto&... f) { (putField(w, m, f), ...); }, fields);
}
template <typename M, typename Tuple> bool getAll(ByteReader& r, M& m, const Tuple& fields) {
    bool ok = true;
    std::apply([&](const auto&... f) { ((ok = getField(r, m, f) && ok), ...); }, fields);
    return ok;
}

/// Fixed-length message: exactly its layout.
template <typename M> std::size_t encodeFixed(const M& m, std::uint8_t* out, std::size_t capacity) {
    ByteWriter w(out, capacity);
    putAll(w, m, Schema<M>::kFields);
    return w.result();
}
template <typename M> bool decodeFixed(const std::uint8_t* data, std::size_t n, M& out) {
    if (n != schema::Layout<M>::kSize) {
        return false;
    }
    ByteReader r(data, n);
    M m;
    if (!getAll(r, m, Schema<M>::kFields) || !r.ok()) {
        return false;
    }
    out = m;
    return true;
}

/// Message with a repeated element: the fixed part, then count elements.
template <typename M, typename Elements>
std::size_t encodeRepeated(const M& m, const Elements& elements, std::size_t count,
                           std::uint8_t* out, std::size_t capacity) {
    using E = typename Schema<M>::Element;
    ByteWriter w(out, capacity);
    putAll(w, m, Schema<M>::kFields);
    for (std::size_t i = 0; i < count; ++i) {
        putAll(w, static_cast<const E&>(elements[i]), Schema<M>::kElement);
    }
    return w.result();
}
/// Decodes the fixed part and returns the element count implied by the length (or -1 when
/// the length is not the fixed part plus a whole number of elements, at most maxElements).
template <typename M> int decodeHeader(ByteReader& r, std::size_t n, M& m, std::size_t maxElements) {
    constexpr std::size_t kHead = schema::Layout<M>::kSize;
    constexpr std::size_t kElem = schema::ElementLayout<M>::kSize;
    if (n < kHead || (n - kHead) % kElem != 0 || (n - kHead) / kElem > maxElements) {
        return -1;
    }
    if (!getAll(r, m, Schema<M>::kFields)) {
        return -1;
    }
    return static_cast<int>((n - kHead) / kElem);
}
template <typename M, typename Elements>
void decodeElements(ByteReader& r, Elements& elements, std::size_t count) {
    using E = typename Schema<M>::Element;
    for (std::size_t i = 0; i < count; ++i) {
        E e{};
        static_cast<void>(getAll(r, e, Schema<M>::kElement)); // elements have no enums
        elements[i] = e;
    }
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

// --- fixed-length messages: the descriptor is the codec ----------------------------------------

#define RWP_FIXED_CODEC(Type)                                                                      \
    std::size_t encodePayload(const Type& m, std::uint8_t* out, std::size_t capacity) {            \
        return encodeFixed(m, out, capacity);                                                      \
    }                                                                                              \
    bool decodePayload(const std::uint8_t* data, std::size_t n, Type& out) {                       \
        return decodeFixed(data, n, out);                                                          \
    }
RWP_FIXED_CODEC(HelloMsg)
RWP_FIXED_CODEC(IdentityMsg)
RWP_FIXED_CODEC(HeartbeatMsg)
RWP_FIXED_CODEC(TelemetryMsg)
RWP_FIXED_CODEC(StatsRequestMsg)
RWP_FIXED_CODEC(StatsMsg)
RWP_FIXED_CODEC(ParamGetMsg)
RWP_FIXED_CODEC(ParamSetMsg)
RWP_FIXED_CODEC(ParamValueMsg)
RWP_FIXED_CODEC(ParamBatchAckMsg)
RWP_FIXED_CODEC(ParamHashRequestMsg)
RWP_FIXED_CODEC(ParamHashMsg)
RWP_FIXED_CODEC(ModeSetMsg)
RWP_FIXED_CODEC(ArmMsg)
RWP_FIXED_CODEC(DisarmMsg)
RWP_FIXED_CODEC(ClearFaultMsg)
RWP_FIXED_CODEC(CommandAckMsg)
RWP_FIXED_CODEC(PlantResetMsg)
RWP_FIXED_CODEC(SaveParamsMsg)
RWP_FIXED_CODEC(RestoreDefaultsMsg)
#undef RWP_FIXED_CODEC

// --- LOG: the text is the repeated element, its length is the payload's ------------------------

std::size_t encodePayload(const LogMsg& m, std::uint8_t* out, std::size_t capacity) {
    if (m.textLength > kMaxLogText || static_cast<std::uint8_t>(m.level) >= kLogLevelCount) {
        return 0;
    }
    std::array<LogChar, kMaxLogText> text{};
    for (std::size_t i = 0; i < m.textLength; ++i) {
        text[i].c = m.text[i];
    }
    return encodeRepeated(m, text, m.textLength, out, capacity);
}

bool decodePayload(const std::uint8_t* data, std::size_t n, LogMsg& out) {
    ByteReader r(data, n);
    LogMsg m;
    const int count = decodeHeader(r, n, m, kMaxLogText);
    if (count < 0) {
        return false;
    }
    std::array<LogChar, kMaxLogText> text{};
    decodeElements<LogMsg>(r, text, static_cast<std::size_t>(count));
    if (!r.ok()) {
        return false;
    }
    m.textLength = static_cast<std::uint8_t>(count);
    for (std::size_t i = 0; i < m.textLength; ++i) {
        m.text[i] = text[i].c;
    }
    out = m;
    return true;
}

// --- PARAM_BATCH: count entries, 1..32, consistent with the length ----------------------------

std::size_t encodePayload(const ParamBatchMsg& m, std::uint8_t* out, std::size_t capacity) {
    if (m.count == 0 || m.count > kMaxBatchEntries) {
        return 0;
    }
    return encodeRepeated(m, m.entries, m.count, out, capacity);
}

bool decodePayload(const std::uint8_t* data, std::size_t n, ParamBatchMsg& out) {
    ByteReader r(data, n);
    ParamBatchMsg m;
    const int count = decodeHeader(r, n, m, kMaxBatchEntries);
    if (count <= 0 || m.count != static_cast<std::uint8_t>(count)) {
        return false;
    }
    decodeElements<ParamBatchMsg>(r, m.entries, m.count);
    if (!r.ok()) {
        return false;
    }
    out = m;
    return true;
}

// --- REFERENCE_PROGRAM: pulse_count pulses, consistent with the length -------------------------

std::size_t encodePayload(const ReferenceProgramMsg& m, std::uint8_t* out, std::size_t capacity) {
    if (m.pulseCount > kMaxPulses) {
        return 0;
    }
    return encodeRepeated(m, m.pulses, m.pulseCount, out, capacity);
}

bool decodePayload(const std::uint8_t* data, std::size_t n, ReferenceProgramMsg& out) {
    ByteReader r(data, n);
    ReferenceProgramMsg m;
    const int count = decodeHeader(r, n, m, kMaxPulses);
    if (count < 0 || m.pulseCount != static_cast<std::uint8_t>(count)) {
        return false;
    }
    decodeElements<ReferenceProgramMsg>(r, m.pulses, m.pulseCount);
    if (!r.ok()) {
        return false;
    }
    out = m;
    return true;
}

// --- reference programs -------------------------------------------------------------------------

CommandResult validateReferenceProgram(const ReferenceProgramMsg& m) {
    const bool periodic = (m.flags & reference_flag::kPeriodic) != 0;
    // exactly one of the three forms (docs/protocol.md, section 7): the fields of the other
    // forms are 0, and kAlternate belongs to the periodic form only
    if (m.pulseCount > kMaxPulses || (m.flags & ~reference_flag::kAllDefined) != 0 ||
        (periodic && m.pulseCount != 0)) {
        return CommandResult::InvalidArgument;
    }
    if (!periodic && ((m.flags & reference_flag::kAlternate) != 0 || m.periodicCount != 0 ||
                      m.periodicStart != 0.0f || m.periodicPeriod != 0.0f ||
                      m.periodicWidth != 0.0f || m.periodicAmplitude != 0.0f)) {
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
    // Overlapping pulses add up: the limit holds for alpha_ref itself. The sum is piecewise
    // constant and changes only at pulse edges, so its extremes are at pulse starts; the edges
    // are compared in whole microseconds, exactly as ReferenceSchedule evaluates them.
    std::array<std::uint32_t, kMaxPulses> startUs{};
    std::array<std::uint32_t, kMaxPulses> endUs{};
    for (std::size_t i = 0; i < m.pulseCount; ++i) {
        startUs[i] = ReferenceSchedule::toMicros(m.pulses[i].start);
        endUs[i] = startUs[i] + ReferenceSchedule::toMicros(m.pulses[i].width);
    }
    for (std::size_t i = 0; i < m.pulseCount; ++i) {
        float sum = 0.0f;
        for (std::size_t j = 0; j < m.pulseCount; ++j) {
            if (startUs[i] >= startUs[j] && startUs[i] < endUs[j]) {
                sum += m.pulses[j].amplitude;
            }
        }
        if (!ampOk(sum)) {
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

} // namespace rwp::protocol
