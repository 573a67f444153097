#pragma once
/// Message ids, the message table (direction, payload layout and length limits) and one struct
/// with encodePayload()/decodePayload() per message. Layouts are little-endian, packed, with
/// explicit offsets (docs/protocol.md); floats are IEEE-754 binary32.
///
/// Each message has one descriptor (schema::Schema<Msg>, below: its fields in wire order with
/// their member pointers). The table's canonical layout strings ("u16 token;f32 value") are
/// generated from the descriptors at compile time; the length limits are computed from them,
/// the schema hash covers them, the docs are printed from them, and the codecs loop over the
/// same descriptors, so a field order or type change changes all of them together.

#include "core/protocol/faults.hpp"
#include "core/protocol/schema.hpp"

#include <array>
#include <cstddef>
#include <cstdint>

namespace rwp::protocol {

/// Message id (first byte of every frame body). 0x00 is never a valid id.
enum class MsgId : std::uint8_t {
    Invalid = 0x00,
    Hello = 0x01,             ///< host -> fw: start of the handshake
    Identity = 0x02,          ///< fw -> host: answer to HELLO
    Heartbeat = 0x03,         ///< both: liveness and round-trip time
    Log = 0x04,               ///< fw -> host: text event
    Telemetry = 0x10,         ///< fw -> host: one control tick
    StatsRequest = 0x11,      ///< host -> fw
    Stats = 0x12,             ///< fw -> host: link counters
    ParamGet = 0x20,          ///< host -> fw
    ParamSet = 0x21,          ///< host -> fw: one value, applied at the next tick
    ParamValue = 0x22,        ///< fw -> host: value in force (answer to GET and SET)
    ParamBatch = 0x23,        ///< host -> fw: up to 32 values, all-or-nothing at one tick
    ParamBatchAck = 0x24,     ///< fw -> host
    ParamHashRequest = 0x25,  ///< host -> fw
    ParamHash = 0x26,         ///< fw -> host: hash of all values in force
    ModeSet = 0x30,           ///< host -> fw
    ReferenceProgram = 0x31,  ///< host -> fw: pulse list and periodic pulse
    Arm = 0x32,               ///< host -> fw
    Disarm = 0x33,            ///< host -> fw
    ClearFault = 0x34,        ///< host -> fw
    CommandAck = 0x35,        ///< fw -> host: answer to MODE_SET, REFERENCE_PROGRAM, ARM, ...
    PlantReset = 0x36,        ///< host -> fw: stand the virtual pendulum up (simulated targets)
    SaveParams = 0x37,        ///< host -> fw: store the values in force on the board
    RestoreDefaults = 0x38,   ///< host -> fw: defaults in force now, stored record erased
};

/// Who sends a message.
enum class Direction : std::uint8_t { HostToFirmware = 1, FirmwareToHost = 2, Both = 3 };

/// Size of a canonical layout string: fields "T name" separated by ';', T one of u8 u16 u32
/// u64 f32 or cN (N chars). Returns 0 on a malformed string (caught by static_assert).
[[nodiscard]] constexpr std::size_t layoutSize(const char* layout) {
    std::size_t total = 0;
    const char* p = layout;
    while (*p != '\0') {
        while (*p == ' ' || *p == ';') {
            ++p;
        }
        if (*p == '\0') {
            break;
        }
        const char kind = *p++;
        std::size_t n = 0;
        while (*p >= '0' && *p <= '9') {
            n = n * 10 + static_cast<std::size_t>(*p - '0');
            ++p;
        }
        if (kind == 'u' || kind == 'f') {
            if (n != 8 && n != 16 && n != 32 && n != 64) {
                return 0;
            }
            total += n / 8;
        } else if (kind == 'c') {
            total += n;
        } else {
            return 0;
        }
        if (*p != ' ') {
            return 0;
        }
        while (*p != ';' && *p != '\0') { // field name
            ++p;
        }
    }
    return total;
}

/// One row of the message table.
struct MessageInfo {
    MsgId id;
    const char* name;            ///< canonical upper-case name (docs, logs)
    Direction direction;
    const char* layout;          ///< fixed part
    const char* element;         ///< repeated element ("" if none)
    std::uint8_t maxElements;    ///< repeat limit (0 if none)
    std::uint16_t minPayload;    ///< = layoutSize(layout)
    std::uint16_t maxPayload;    ///< = min + maxElements * layoutSize(element)
};

namespace detail {
constexpr MessageInfo msg(MsgId id, const char* name, Direction d, const char* layout,
                          const char* element = "", std::uint8_t maxElements = 0) {
    return MessageInfo{id,
                       name,
                       d,
                       layout,
                       element,
                       maxElements,
                       static_cast<std::uint16_t>(layoutSize(layout)),
                       static_cast<std::uint16_t>(layoutSize(layout) +
                                                  maxElements * layoutSize(element))};
}
} // namespace detail

inline constexpr std::uint8_t kMaxLogText = 48;       ///< LOG text bytes
inline constexpr std::uint8_t kMaxBatchEntries = 32;  ///< PARAM_BATCH entries
inline constexpr std::uint8_t kMaxPulses = 16;        ///< REFERENCE_PROGRAM pulses
inline constexpr std::size_t kNameLength = 16;        ///< IDENTITY.name bytes

// ---------------------------------------------------------------------------------------------
// Message structs. Reserved bytes are sent as 0 and ignored on receipt. Decoders check the exact
// length (and count fields against it) and refuse enum values outside their range.
// ---------------------------------------------------------------------------------------------

/// Where a firmware image runs (IDENTITY.target).
enum class FirmwareTarget : std::uint8_t {
    Unknown = 0,
    Teensy31 = 1,    ///< the real board
    QemuMps2 = 2,    ///< QEMU mps2-an386 with the virtual plant
    HostSil = 3,     ///< Linux software-in-the-loop
    Simulated = 4,   ///< in-process SimulatedLink of the desktop app
};
inline constexpr std::uint8_t kFirmwareTargetCount = 5;

/// HELLO: the host asks who is there. Frozen across protocol versions (with IDENTITY).
struct HelloMsg {
    static constexpr MsgId kId = MsgId::Hello;
    std::uint16_t protocolVersion = 0; ///< the host's kProtocolVersion
    std::uint32_t nonce = 0;           ///< echoed in IDENTITY
};

/// IDENTITY: answer to HELLO, sent whatever HELLO.protocol_version says.
struct IdentityMsg {
    static constexpr MsgId kId = MsgId::Identity;
    std::array<char, kNameLength> name{}; ///< ASCII, NUL-padded, not necessarily terminated
    std::uint8_t fwMajor = 0;
    std::uint8_t fwMinor = 0;
    std::uint8_t fwPatch = 0;
    FirmwareTarget target = FirmwareTarget::Unknown;
    std::uint16_t protocolVersion = 0;
    std::uint16_t paramCount = 0;
    std::uint32_t schemaHash = 0;
    std::uint32_t nonce = 0;     ///< HELLO.nonce
    std::uint32_t paramHash = 0; ///< values hash in force
    /// Copies up to 16 chars of a NUL-terminated string, NUL-padding the rest.
    void setName(const char* s);
};

/// HEARTBEAT: host -> fw at >= 10 Hz keeps the link healthy; fw -> host answers each one.
struct HeartbeatMsg {
    static constexpr MsgId kId = MsgId::Heartbeat;
    std::uint32_t timeUs = 0; ///< sender's clock [us], wrapping
    std::uint32_t echoUs = 0; ///< last time_us received from the peer (0 if none) [us]
};

enum class LogLevel : std::uint8_t { Debug = 0, Info = 1, Warning = 2, Error = 3 };
inline constexpr std::uint8_t kLogLevelCount = 4;

/// LOG: an event with a numeric code and a short text (not NUL-terminated on the wire).
struct LogMsg {
    static constexpr MsgId kId = MsgId::Log;
    LogLevel level = LogLevel::Info;
    std::uint16_t code = 0;
    std::uint32_t tick = 0;
    std::uint8_t textLength = 0; ///< 0..48
    std::array<char, kMaxLogText> text{};
    /// Copies up to 48 chars of a NUL-terminated string.
    void setText(const char* s);
};

/// TELEMETRY.flags bits.
namespace telemetry_flag {
inline constexpr std::uint8_t kConstraintActive = 1u << 0; ///< the CBF constraint is active
inline constexpr std::uint8_t kCbfEnabled = 1u << 1;       ///< a CBF mode, after its start delay
inline constexpr std::uint8_t kReferenceActive = 1u << 2;  ///< a reference program is running
} // namespace telemetry_flag

/// TELEMETRY: one control tick (sent every telemetry_decimation ticks).
struct TelemetryMsg {
    static constexpr MsgId kId = MsgId::Telemetry;
    std::uint32_t tick = 0;       ///< control tick counter since boot
    std::uint64_t timeUs = 0;     ///< firmware clock at the sensor sample [us]
    float alpha = 0.0f;           ///< pendulum angle from upright [rad]
    float alphaDot = 0.0f;        ///< [rad/s]
    float theta = 0.0f;           ///< wheel angle relative to the pendulum [rad]
    float thetaDot = 0.0f;        ///< [rad/s]
    float alphaRef = 0.0f;        ///< [rad]
    float u = 0.0f;               ///< applied command [duty, -1..1]
    float uNom = 0.0f;            ///< nominal LQR command [duty]
    /// h(x) of eq. (32) (modes 0 and 1) or B_d of eq. (37) (mode 2, and mode 0 with the
    /// discrete nominal law): in LQR only it is reported, not enforced.
    float barrier = 0.0f;
    std::uint32_t faultFlags = 0; ///< fault:: bits
    std::uint16_t loopTimeUs = 0;    ///< duration of this control step [us], saturating
    std::uint16_t loopTimeMaxUs = 0; ///< maximum since boot or the last CLEAR_FAULT [us]
    std::uint16_t paramEpoch = 0;    ///< count of applied parameter changes (wrapping)
    ControlMode mode = ControlMode::LqrOnly;
    std::uint8_t flags = 0;          ///< telemetry_flag bits
    std::uint8_t qpIterations = 0;
    QpStatus qpStatus = QpStatus::Solved;
    SupervisorState supervisorState = SupervisorState::Disarmed;
    /// The pendulum encoder's angle as read this tick [rad]; alpha above is the estimate the
    /// controller used (equal to this one with estimator = backward_euler).
    float alphaMeasured = 0.0f;
    /// Backward-Euler difference of the pendulum encoder over the tick [rad/s] (the paper's
    /// speed estimate, computed whichever estimator is in force; 0 on the first sample).
    float alphaDotMeasured = 0.0f;
    [[nodiscard]] bool constraintActive() const {
        return (flags & telemetry_flag::kConstraintActive) != 0;
    }
};

/// STATS_REQUEST: ask for one STATS frame.
struct StatsRequestMsg {
    static constexpr MsgId kId = MsgId::StatsRequest;
    std::uint16_t token = 0;
};

/// STATS: firmware-side link counters (answer to STATS_REQUEST, or unsolicited with token 0).
struct StatsMsg {
    static constexpr MsgId kId = MsgId::Stats;
    std::uint32_t framesSent = 0;
    std::uint32_t txDropped = 0;    ///< frames dropped whole for lack of transmit buffer
    std::uint32_t rxOk = 0;         ///< valid host frames (the ones that refresh the link timer)
    std::uint32_t rxBadCrc = 0;
    std::uint32_t rxBadLength = 0;  ///< payload length outside the id's [min, max]
    std::uint32_t rxUnknownId = 0;
    std::uint32_t rxOverflow = 0;
    std::uint32_t rxCobsError = 0;
    std::uint32_t rxSeqLost = 0;    ///< host frames missing by sequence gap
    std::uint32_t loopOverruns = 0;
    std::uint32_t tick = 0;
    std::uint16_t telemetryDecimation = 0;
    std::uint16_t token = 0;
    std::uint32_t rxRunts = 0;        ///< bodies shorter than 7 bytes
    std::uint32_t rxSeqRepeated = 0;  ///< host frames with a repeated or older seq (processed)
    std::uint32_t rxNotHost = 0;      ///< valid frames with a firmware-to-host id (ignored)
    std::uint32_t rxBadPayload = 0;   ///< payload refused by the message decoder (count vs
                                      ///< length, enum out of range): answered where possible
};

struct ParamGetMsg {
    static constexpr MsgId kId = MsgId::ParamGet;
    std::uint16_t id = 0;
    std::uint16_t token = 0; ///< echoed in PARAM_VALUE
};

struct ParamSetMsg {
    static constexpr MsgId kId = MsgId::ParamSet;
    std::uint16_t id = 0;
    std::uint16_t token = 0; ///< echoed in PARAM_VALUE
    float value = 0.0f;
};

/// PARAM_VALUE: the value in force after a GET or SET (a refused SET reports the old value).
struct ParamValueMsg {
    static constexpr MsgId kId = MsgId::ParamValue;
    std::uint16_t id = 0;
    std::uint16_t token = 0;
    float value = 0.0f;
    ParamStatus status = ParamStatus::Ok; ///< Ok, or why the write was refused
    std::uint16_t paramEpoch = 0;  ///< epoch after this write
    std::uint32_t tick = 0;        ///< first tick computed with this value (SET ok), else now
};

struct ParamBatchEntry {
    std::uint16_t id = 0;
    float value = 0.0f;
};

/// PARAM_BATCH: all entries are validated first; either all are applied at one control tick or
/// none is (a mode switch with its gains and barrier settings in one frame).
struct ParamBatchMsg {
    static constexpr MsgId kId = MsgId::ParamBatch;
    std::uint16_t token = 0;
    std::uint8_t count = 0; ///< 1..32
    std::array<ParamBatchEntry, kMaxBatchEntries> entries{};
};

struct ParamBatchAckMsg {
    static constexpr MsgId kId = MsgId::ParamBatchAck;
    std::uint16_t token = 0;
    ParamStatus status = ParamStatus::Ok; ///< of the first failing entry, or Ok
    /// index of that entry, 0xFF if none (or, for no_estimator_gains / invalid_combination,
    /// when the deciding parameter is not in the batch)
    std::uint8_t failedIndex = 0xFF;
    /// its id, 0 if none; for no_estimator_gains / invalid_combination the parameter that
    /// decides (the period in force, the first value the controller refuses)
    std::uint16_t failedId = 0;
    std::uint16_t paramEpoch = 0;
    std::uint32_t tick = 0;           ///< tick at which the batch took effect (ok), else now
    std::uint32_t paramHash = 0;      ///< values hash in force after the batch
};

struct ParamHashRequestMsg {
    static constexpr MsgId kId = MsgId::ParamHashRequest;
    std::uint16_t token = 0;
};

struct ParamHashMsg {
    static constexpr MsgId kId = MsgId::ParamHash;
    std::uint16_t token = 0;
    std::uint16_t paramCount = 0;
    std::uint16_t paramEpoch = 0;
    BootParams bootParams = BootParams::NoStorage; ///< where the boot values came from
    std::uint32_t paramHash = 0;
    std::uint32_t schemaHash = 0;
};

/// MODE_SET: shorthand for writing parameter "mode"; answered by COMMAND_ACK.
struct ModeSetMsg {
    static constexpr MsgId kId = MsgId::ModeSet;
    std::uint16_t token = 0;
    ControlMode mode = ControlMode::LqrOnly;
};

/// One rectangular pulse of alpha_ref: amplitude on [start, start + width).
struct Pulse {
    float start = 0.0f;     ///< [s] from the tick the program takes effect
    float width = 0.0f;     ///< [s], > 0
    float amplitude = 0.0f; ///< [rad]
};

/// REFERENCE_PROGRAM.flags bits.
namespace reference_flag {
inline constexpr std::uint8_t kPeriodic = 1u << 0;  ///< use the periodic form (pulse_count = 0)
inline constexpr std::uint8_t kAlternate = 1u << 1; ///< periodic: odd pulses have -amplitude
inline constexpr std::uint8_t kAllDefined = kPeriodic | kAlternate;
inline constexpr std::uint8_t kPeriodicEnabled = kPeriodic; ///< older name of kPeriodic
} // namespace reference_flag

/// REFERENCE_PROGRAM: the alpha_ref program, one of (mirrors rwp::control::Reference)
///  - zero:     pulse_count = 0, kPeriodic clear;
///  - train:    pulse_count = 1..16 pulses, overlapping pulses add up;
///  - periodic: kPeriodic set, pulse_count = 0; pulse n = 0, 1, ... starts at
///              start + n period, lasts width, amplitude * (-1 if kAlternate and n odd);
///              periodic_count pulses (0 = unbounded).
/// t = 0 at the tick at which the program takes effect (COMMAND_ACK.tick).
struct ReferenceProgramMsg {
    static constexpr MsgId kId = MsgId::ReferenceProgram;
    std::uint16_t token = 0;
    std::uint8_t pulseCount = 0;     ///< 0..16
    std::uint8_t flags = 0;          ///< reference_flag bits
    std::uint16_t periodicCount = 0; ///< number of periodic pulses, 0 = unbounded
    float periodicStart = 0.0f;      ///< first pulse [s]
    float periodicPeriod = 0.0f;     ///< [s], > width
    float periodicWidth = 0.0f;      ///< [s], > 0
    float periodicAmplitude = 0.0f;  ///< [rad]
    std::array<Pulse, kMaxPulses> pulses{};
};

/// Largest |amplitude| a reference program may ask for [rad].
inline constexpr float kMaxReferenceAmplitude = 0.5f;
/// Largest start, width or period of a reference program [s].
inline constexpr float kMaxReferenceTime = 3600.0f;

/// Semantic check of a reference program: exactly one of the three forms (the fields of the
/// other forms 0; kAlternate only with kPeriodic), no reserved flag, all values finite, times
/// in [0, 3600] s, widths > 0, period > width, |alpha_ref| <= 0.5 rad at every instant
/// (overlapping pulses summed). InvalidArgument or Ok.
[[nodiscard]] CommandResult validateReferenceProgram(const ReferenceProgramMsg& m);

/// alpha_ref of a (validated) program at t seconds after it took effect [rad], with the
/// semantics of ReferenceSchedule (reference_schedule.hpp: t rounded to whole microseconds,
/// edges compared in microseconds). Convenience for tests and hosts: a control loop should
/// load the program once into a ReferenceSchedule and evaluate that.
[[nodiscard]] float evaluateReference(const ReferenceProgramMsg& m, float t);

struct ArmMsg {
    static constexpr MsgId kId = MsgId::Arm;
    std::uint16_t token = 0;
};

struct DisarmMsg {
    static constexpr MsgId kId = MsgId::Disarm;
    std::uint16_t token = 0;
};

struct ClearFaultMsg {
    static constexpr MsgId kId = MsgId::ClearFault;
    std::uint16_t token = 0;
    std::uint32_t mask = 0xFFFFFFFFu; ///< fault bits to clear
};

struct CommandAckMsg {
    static constexpr MsgId kId = MsgId::CommandAck;
    std::uint16_t token = 0;
    MsgId command = MsgId::Invalid; ///< id of the acknowledged message
    CommandResult result = CommandResult::Ok;
    /// after the command; for a CLEAR_FAULT refused with fault_active: the conditions still
    /// present among the bits asked (the latched word is unchanged, TELEMETRY has it)
    std::uint32_t faultFlags = 0;
    std::uint32_t tick = 0;         ///< tick at which it took effect (ok), else now
    SupervisorState state = SupervisorState::Disarmed;
    ControlMode mode = ControlMode::LqrOnly;
};

/// PLANT_RESET: simulated targets only, Disarmed or FaultLatched only: put the virtual
/// pendulum back to the initial state of its scenario (held upright until the first non-zero
/// duty, like a student's hand on the real rig). COMMAND_ACK: ok, not_allowed_in_state while
/// Armed, unsupported on a real board.
struct PlantResetMsg {
    static constexpr MsgId kId = MsgId::PlantReset;
    std::uint16_t token = 0;
};

/// SAVE_PARAMS: Disarmed or FaultLatched only: write the values in force to the board's
/// parameter store (record: magic, layout version, parameter-schema hash, every value,
/// CRC-32), read it back and verify. COMMAND_ACK: ok, not_allowed_in_state while Armed,
/// unsupported without a store or if writing / verifying it failed.
struct SaveParamsMsg {
    static constexpr MsgId kId = MsgId::SaveParams;
    std::uint16_t token = 0;
};

/// RESTORE_DEFAULTS: Disarmed or FaultLatched only: the defaults of the parameter table take
/// effect at one tick (like a batch, new param_epoch) and the stored record is erased, so the
/// board also boots on them. COMMAND_ACK: ok, not_allowed_in_state while Armed,
/// unsupported if the store exists but the record could not be erased (then nothing changes).
struct RestoreDefaultsMsg {
    static constexpr MsgId kId = MsgId::RestoreDefaults;
    std::uint16_t token = 0;
};

// ---------------------------------------------------------------------------------------------
// The schema: one descriptor per message (schema.hpp). The layout strings of the table below are
// generated from these, and the codecs (messages.cpp) loop over the same descriptors.
// ---------------------------------------------------------------------------------------------

/// One character of LOG.text (the repeated element of LOG).
struct LogChar {
    char c = '\0';
};

namespace schema {
using std::make_tuple;
template <> struct Schema<HelloMsg> {
    static constexpr auto kFields = make_tuple(field("protocol_version", &HelloMsg::protocolVersion),
                                               field("nonce", &HelloMsg::nonce));
};
template <> struct Schema<IdentityMsg> {
    static constexpr auto kFields = make_tuple(
        field("name", &IdentityMsg::name), field("fw_major", &IdentityMsg::fwMajor),
        field("fw_minor", &IdentityMsg::fwMinor), field("fw_patch", &IdentityMsg::fwPatch),
        field("target", &IdentityMsg::target), field("protocol_version", &IdentityMsg::protocolVersion),
        field("param_count", &IdentityMsg::paramCount), field("schema_hash", &IdentityMsg::schemaHash),
        field("nonce", &IdentityMsg::nonce), field("param_hash", &IdentityMsg::paramHash));
};
template <> struct Schema<HeartbeatMsg> {
    static constexpr auto kFields = make_tuple(field("time_us", &HeartbeatMsg::timeUs),
                                               field("echo_us", &HeartbeatMsg::echoUs));
};
template <> struct Schema<LogMsg> {
    static constexpr auto kFields =
        make_tuple(field("level", &LogMsg::level), reserved<std::uint8_t>(),
                   field("code", &LogMsg::code), field("tick", &LogMsg::tick));
    using Element = LogChar;
    static constexpr auto kElement = make_tuple(field("text", &LogChar::c));
};
template <> struct Schema<TelemetryMsg> {
    static constexpr auto kFields = make_tuple(
        field("tick", &TelemetryMsg::tick), field("time_us", &TelemetryMsg::timeUs),
        field("alpha", &TelemetryMsg::alpha), field("alpha_dot", &TelemetryMsg::alphaDot),
        field("theta", &TelemetryMsg::theta), field("theta_dot", &TelemetryMsg::thetaDot),
        field("alpha_ref", &TelemetryMsg::alphaRef), field("u", &TelemetryMsg::u),
        field("u_nom", &TelemetryMsg::uNom), field("barrier", &TelemetryMsg::barrier),
        field("fault_flags", &TelemetryMsg::faultFlags),
        field("loop_time_us", &TelemetryMsg::loopTimeUs),
        field("loop_time_max_us", &TelemetryMsg::loopTimeMaxUs),
        field("param_epoch", &TelemetryMsg::paramEpoch), field("mode", &TelemetryMsg::mode),
        field("flags", &TelemetryMsg::flags), field("qp_iterations", &TelemetryMsg::qpIterations),
        field("qp_status", &TelemetryMsg::qpStatus),
        field("supervisor_state", &TelemetryMsg::supervisorState), reserved<std::uint8_t>(),
        field("alpha_measured", &TelemetryMsg::alphaMeasured),
        field("alpha_dot_measured", &TelemetryMsg::alphaDotMeasured));
};
template <> struct Schema<StatsRequestMsg> {
    static constexpr auto kFields = make_tuple(field("token", &StatsRequestMsg::token));
};
template <> struct Schema<StatsMsg> {
    static constexpr auto kFields = make_tuple(
        field("frames_sent", &StatsMsg::framesSent), field("tx_dropped", &StatsMsg::txDropped),
        field("rx_ok", &StatsMsg::rxOk), field("rx_bad_crc", &StatsMsg::rxBadCrc),
        field("rx_bad_length", &StatsMsg::rxBadLength), field("rx_unknown_id", &StatsMsg::rxUnknownId),
        field("rx_overflow", &StatsMsg::rxOverflow), field("rx_cobs_error", &StatsMsg::rxCobsError),
        field("rx_seq_lost", &StatsMsg::rxSeqLost), field("loop_overruns", &StatsMsg::loopOverruns),
        field("tick", &StatsMsg::tick), field("telemetry_decimation", &StatsMsg::telemetryDecimation),
        field("token", &StatsMsg::token), field("rx_runts", &StatsMsg::rxRunts),
        field("rx_seq_repeated", &StatsMsg::rxSeqRepeated), field("rx_not_host", &StatsMsg::rxNotHost),
        field("rx_bad_payload", &StatsMsg::rxBadPayload));
};
template <> struct Schema<ParamGetMsg> {
    static constexpr auto kFields =
        make_tuple(field("id", &ParamGetMsg::id), field("token", &ParamGetMsg::token));
};
template <> struct Schema<ParamSetMsg> {
    static constexpr auto kFields =
        make_tuple(field("id", &ParamSetMsg::id), field("token", &ParamSetMsg::token),
                   field("value", &ParamSetMsg::value));
};
template <> struct Schema<ParamValueMsg> {
    static constexpr auto kFields = make_tuple(
        field("id", &ParamValueMsg::id), field("token", &ParamValueMsg::token),
        field("value", &ParamValueMsg::value), field("status", &ParamValueMsg::status),
        reserved<std::uint8_t>(), field("param_epoch", &ParamValueMsg::paramEpoch),
        field("tick", &ParamValueMsg::tick));
};
template <> struct Schema<ParamBatchMsg> {
    static constexpr auto kFields = make_tuple(field("token", &ParamBatchMsg::token),
                                               field("count", &ParamBatchMsg::count),
                                               reserved<std::uint8_t>());
    using Element = ParamBatchEntry;
    static constexpr auto kElement =
        make_tuple(field("id", &ParamBatchEntry::id), field("value", &ParamBatchEntry::value));
};
template <> struct Schema<ParamBatchAckMsg> {
    static constexpr auto kFields = make_tuple(
        field("token", &ParamBatchAckMsg::token), field("status", &ParamBatchAckMsg::status),
        field("failed_index", &ParamBatchAckMsg::failedIndex),
        field("failed_id", &ParamBatchAckMsg::failedId),
        field("param_epoch", &ParamBatchAckMsg::paramEpoch), field("tick", &ParamBatchAckMsg::tick),
        field("param_hash", &ParamBatchAckMsg::paramHash));
};
template <> struct Schema<ParamHashRequestMsg> {
    static constexpr auto kFields = make_tuple(field("token", &ParamHashRequestMsg::token));
};
template <> struct Schema<ParamHashMsg> {
    static constexpr auto kFields = make_tuple(
        field("token", &ParamHashMsg::token), field("param_count", &ParamHashMsg::paramCount),
        field("param_epoch", &ParamHashMsg::paramEpoch),
        field("boot_params", &ParamHashMsg::bootParams), reserved<std::uint8_t>(),
        field("param_hash", &ParamHashMsg::paramHash), field("schema_hash", &ParamHashMsg::schemaHash));
};
template <> struct Schema<ModeSetMsg> {
    static constexpr auto kFields = make_tuple(field("token", &ModeSetMsg::token),
                                               field("mode", &ModeSetMsg::mode),
                                               reserved<std::uint8_t>());
};
template <> struct Schema<ReferenceProgramMsg> {
    static constexpr auto kFields = make_tuple(
        field("token", &ReferenceProgramMsg::token),
        field("pulse_count", &ReferenceProgramMsg::pulseCount),
        field("flags", &ReferenceProgramMsg::flags),
        field("periodic_count", &ReferenceProgramMsg::periodicCount), reserved<std::uint16_t>(),
        field("periodic_start", &ReferenceProgramMsg::periodicStart),
        field("periodic_period", &ReferenceProgramMsg::periodicPeriod),
        field("periodic_width", &ReferenceProgramMsg::periodicWidth),
        field("periodic_amplitude", &ReferenceProgramMsg::periodicAmplitude));
    using Element = Pulse;
    static constexpr auto kElement = make_tuple(field("start", &Pulse::start),
                                                field("width", &Pulse::width),
                                                field("amplitude", &Pulse::amplitude));
};
template <> struct Schema<ArmMsg> {
    static constexpr auto kFields = make_tuple(field("token", &ArmMsg::token));
};
template <> struct Schema<DisarmMsg> {
    static constexpr auto kFields = make_tuple(field("token", &DisarmMsg::token));
};
template <> struct Schema<ClearFaultMsg> {
    static constexpr auto kFields = make_tuple(field("token", &ClearFaultMsg::token),
                                               reserved<std::uint16_t>(),
                                               field("mask", &ClearFaultMsg::mask));
};
template <> struct Schema<CommandAckMsg> {
    static constexpr auto kFields = make_tuple(
        field("token", &CommandAckMsg::token), field("command", &CommandAckMsg::command),
        field("result", &CommandAckMsg::result), field("fault_flags", &CommandAckMsg::faultFlags),
        field("tick", &CommandAckMsg::tick), field("state", &CommandAckMsg::state),
        field("mode", &CommandAckMsg::mode), reserved<std::uint16_t>());
};
template <> struct Schema<PlantResetMsg> {
    static constexpr auto kFields = make_tuple(field("token", &PlantResetMsg::token));
};
template <> struct Schema<SaveParamsMsg> {
    static constexpr auto kFields = make_tuple(field("token", &SaveParamsMsg::token));
};
template <> struct Schema<RestoreDefaultsMsg> {
    static constexpr auto kFields = make_tuple(field("token", &RestoreDefaultsMsg::token));
};
} // namespace schema

namespace detail {
template <typename M> constexpr MessageInfo row(const char* name, Direction d) {
    return msg(M::kId, name, d, schema::Layout<M>::kText.data);
}
template <typename M> constexpr MessageInfo rowWithElement(const char* name, Direction d,
                                                          std::uint8_t maxElements) {
    return msg(M::kId, name, d, schema::Layout<M>::kText.data,
               schema::ElementLayout<M>::kText.data, maxElements);
}
} // namespace detail

/// The message table, ordered by id; layouts generated from the descriptors above.
inline constexpr std::array<MessageInfo, 23> kMessageTable = {{
    detail::row<HelloMsg>("HELLO", Direction::HostToFirmware),
    detail::row<IdentityMsg>("IDENTITY", Direction::FirmwareToHost),
    detail::row<HeartbeatMsg>("HEARTBEAT", Direction::Both),
    detail::rowWithElement<LogMsg>("LOG", Direction::FirmwareToHost, kMaxLogText),
    detail::row<TelemetryMsg>("TELEMETRY", Direction::FirmwareToHost),
    detail::row<StatsRequestMsg>("STATS_REQUEST", Direction::HostToFirmware),
    detail::row<StatsMsg>("STATS", Direction::FirmwareToHost),
    detail::row<ParamGetMsg>("PARAM_GET", Direction::HostToFirmware),
    detail::row<ParamSetMsg>("PARAM_SET", Direction::HostToFirmware),
    detail::row<ParamValueMsg>("PARAM_VALUE", Direction::FirmwareToHost),
    detail::rowWithElement<ParamBatchMsg>("PARAM_BATCH", Direction::HostToFirmware,
                                          kMaxBatchEntries),
    detail::row<ParamBatchAckMsg>("PARAM_BATCH_ACK", Direction::FirmwareToHost),
    detail::row<ParamHashRequestMsg>("PARAM_HASH_REQUEST", Direction::HostToFirmware),
    detail::row<ParamHashMsg>("PARAM_HASH", Direction::FirmwareToHost),
    detail::row<ModeSetMsg>("MODE_SET", Direction::HostToFirmware),
    detail::rowWithElement<ReferenceProgramMsg>("REFERENCE_PROGRAM", Direction::HostToFirmware,
                                                kMaxPulses),
    detail::row<ArmMsg>("ARM", Direction::HostToFirmware),
    detail::row<DisarmMsg>("DISARM", Direction::HostToFirmware),
    detail::row<ClearFaultMsg>("CLEAR_FAULT", Direction::HostToFirmware),
    detail::row<CommandAckMsg>("COMMAND_ACK", Direction::FirmwareToHost),
    detail::row<PlantResetMsg>("PLANT_RESET", Direction::HostToFirmware),
    detail::row<SaveParamsMsg>("SAVE_PARAMS", Direction::HostToFirmware),
    detail::row<RestoreDefaultsMsg>("RESTORE_DEFAULTS", Direction::HostToFirmware),
}};

/// Largest payload of any message [bytes].
[[nodiscard]] constexpr std::size_t computeMaxPayload() {
    std::size_t m = 0;
    for (const MessageInfo& i : kMessageTable) {
        m = i.maxPayload > m ? i.maxPayload : m;
    }
    return m;
}
inline constexpr std::size_t kMaxPayload = computeMaxPayload();

/// Table row of an id byte, or nullptr for an unknown id.
[[nodiscard]] constexpr const MessageInfo* findMessage(std::uint8_t id) {
    for (const MessageInfo& i : kMessageTable) {
        if (static_cast<std::uint8_t>(i.id) == id) {
            return &i;
        }
    }
    return nullptr;
}
[[nodiscard]] constexpr const MessageInfo* findMessage(MsgId id) {
    return findMessage(static_cast<std::uint8_t>(id));
}


// encodePayload(): writes the payload (not the frame) into out; returns its length, or 0 if it
// does not fit or a count field is out of range. No message has an empty payload.
// decodePayload(): true if the bytes are a valid payload of that message (exact length, counts
// consistent with the length, enums in range); out is fully written only on success.
#define RWP_PROTOCOL_CODEC(Type)                                                                   \
    [[nodiscard]] std::size_t encodePayload(const Type& m, std::uint8_t* out,                      \
                                            std::size_t capacity);                                 \
    [[nodiscard]] bool decodePayload(const std::uint8_t* data, std::size_t n, Type& out);
RWP_PROTOCOL_CODEC(HelloMsg)
RWP_PROTOCOL_CODEC(IdentityMsg)
RWP_PROTOCOL_CODEC(HeartbeatMsg)
RWP_PROTOCOL_CODEC(LogMsg)
RWP_PROTOCOL_CODEC(TelemetryMsg)
RWP_PROTOCOL_CODEC(StatsRequestMsg)
RWP_PROTOCOL_CODEC(StatsMsg)
RWP_PROTOCOL_CODEC(ParamGetMsg)
RWP_PROTOCOL_CODEC(ParamSetMsg)
RWP_PROTOCOL_CODEC(ParamValueMsg)
RWP_PROTOCOL_CODEC(ParamBatchMsg)
RWP_PROTOCOL_CODEC(ParamBatchAckMsg)
RWP_PROTOCOL_CODEC(ParamHashRequestMsg)
RWP_PROTOCOL_CODEC(ParamHashMsg)
RWP_PROTOCOL_CODEC(ModeSetMsg)
RWP_PROTOCOL_CODEC(ReferenceProgramMsg)
RWP_PROTOCOL_CODEC(ArmMsg)
RWP_PROTOCOL_CODEC(DisarmMsg)
RWP_PROTOCOL_CODEC(ClearFaultMsg)
RWP_PROTOCOL_CODEC(CommandAckMsg)
RWP_PROTOCOL_CODEC(PlantResetMsg)
RWP_PROTOCOL_CODEC(SaveParamsMsg)
RWP_PROTOCOL_CODEC(RestoreDefaultsMsg)
#undef RWP_PROTOCOL_CODEC

/// Canonical name of an id ("TELEMETRY"), "?" if unknown.
[[nodiscard]] const char* messageName(MsgId id);

} // namespace rwp::protocol
