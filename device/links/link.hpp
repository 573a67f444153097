#pragma once
/// The one interface the GUI sees: a link to a pendulum controller (a Teensy or a PTY via
/// SerialLink, the in-process SimulatedLink, or a ReplayLink of a recorded CSV).
///
/// Threading contract (conventions 7-9):
///  - A Link object lives in the thread that created it (normally the GUI thread). Its public
///    functions are called from that thread; the implementation talks to its own worker thread
///    only through queued signals / QMetaObject::invokeMethod(..., Qt::QueuedConnection).
///  - Every signal of Link is emitted in the Link's own thread, so a slot connected to it runs
///    there (direct or auto connection) and can touch GUI objects.
///  - Telemetry arrives in batches (samplesReady, one per read chunk or per simulated pacing
///    tick, typically 1-20 ms of data): never one signal per sample.
///  - state(), identity(), stats() and paramValues() are thread-safe getters (mutex); the GUI
///    polls stats() at about 1 Hz instead of receiving per-frame signals.
///  - Samples carry the source's time stamp (Sample::t_s); nothing re-stamps them.
///
/// Parameter writes complete only on readback: writeParams() returns a request id at once, and
/// paramWriteFinished(id, result) arrives when the firmware has answered with the values in force
/// (or refused with a reason), or after the last retry timed out. The host does not second-guess
/// the firmware: values are sent as given (the GUI validates as the user types with
/// protocol::validateValue) and the firmware's own validation decides.

#include "core/protocol/faults.hpp"
#include "core/protocol/messages.hpp"
#include "core/protocol/params.hpp"
#include "device/links/playback.hpp"
#include "device/recording/param_table.hpp"
#include "device/recording/sample_batch.hpp"

#include <QMetaType>
#include <QMutex>
#include <QObject>
#include <QString>
#include <QVector>

#include <array>
#include <cstdint>
#include <optional>

namespace rwp::links {

/// Connection state of a link.
enum class LinkState : std::uint8_t {
    Disconnected = 0,    ///< closed by the user (or never opened)
    Connecting = 1,      ///< opening the port / waiting for the device to come back
    Handshaking = 2,     ///< port open, HELLO sent, waiting for IDENTITY
    Connected = 3,       ///< handshake done, telemetry flowing
    VersionMismatch = 4, ///< the firmware speaks another protocol: refused (reason names both)
    Lost = 5,            ///< no valid frame for the liveness timeout, or the port failed;
                         ///< a SerialLink then reconnects on its own (-> Connecting)
};

/// Lower-case name ("connected", ...), static storage.
[[nodiscard]] const char* toString(LinkState s);

/// What is behind a link (recorded in the CSV metadata).
enum class LinkKind : std::uint8_t { Serial = 0, Simulated = 1, Replay = 2 };
[[nodiscard]] const char* toString(LinkKind k);

/// Who answered the handshake (IDENTITY), or the simulated/replayed equivalent.
struct FirmwareIdentity {
    bool valid = false;          ///< false until a handshake succeeded
    QString name;                ///< e.g. "rwp-fw"
    int major = 0;
    int minor = 0;
    int patch = 0;
    protocol::FirmwareTarget target = protocol::FirmwareTarget::Unknown;
    std::uint16_t protocolVersion = 0;
    std::uint16_t paramCount = 0;
    std::uint32_t schemaHash = 0;
    std::uint32_t paramHash = 0; ///< values hash at the handshake
    /// Where the board's parameters came from at boot (PARAM_HASH.boot_params, asked once after
    /// the handshake); empty until the answer came (or for a source without a board).
    std::optional<protocol::BootParams> bootParams;
    /// The boot flag in words ("parameters loaded from the board's memory", ...; "not known"
    /// while bootParams is empty).
    [[nodiscard]] QString bootParamsText() const;
    /// "1.2.3".
    [[nodiscard]] QString versionString() const;
    /// "teensy31", "qemu-mps2-an386", "host-sil", "simulated", "unknown".
    [[nodiscard]] QString targetName() const;
    /// One line for a status bar: "rwp-fw 0.1.0 (host-sil), protocol v1".
    [[nodiscard]] QString summary() const;
};

/// Link counters, polled by the GUI (about 1 Hz). Totals are since open() and survive reconnects.
struct LinkStats {
    double framesPerSecond = 0.0;   ///< telemetry frames per second over the last second [1/s]
    std::uint64_t framesReceived = 0; ///< valid frames of any kind
    std::uint64_t samples = 0;        ///< telemetry samples delivered
    std::uint64_t bytesReceived = 0;
    std::uint64_t badFrames = 0;      ///< CRC, length, COBS, unknown id, overflow (host decoder)
    std::uint64_t lostBySeqGap = 0;   ///< firmware frames missing by sequence gap
    std::uint64_t staleFrames = 0;    ///< duplicate / reordered sequence numbers
    std::uint64_t firmwareTxDropped = 0; ///< firmware frames dropped for lack of buffer (STATS)
    std::uint64_t firmwareRxBad = 0;  ///< bad frames the firmware received from us (STATS)
    std::uint64_t firmwareLoopOverruns = 0; ///< control steps that overran their period (STATS)
    std::uint64_t writeDropped = 0;   ///< host frames not sent because the write backlog was full
    std::uint64_t readOverflows = 0;  ///< read chunks discarded because the read buffer was full
    std::uint64_t reconnects = 0;     ///< successful reconnects after Lost
    double rttMs = -1.0;              ///< last heartbeat round-trip time [ms], -1 if unknown
    double rttMaxMs = -1.0;           ///< maximum round-trip time [ms]
    double loopTimeUs = 0.0;          ///< last control-step duration [us]
    double loopTimeMaxUs = 0.0;       ///< maximum control-step duration reported [us]
    double lastFrameAgeMs = -1.0;     ///< time since the last valid frame [ms], -1 if none
    protocol::StatsMsg firmware{};    ///< the firmware's last STATS answer, every counter
    bool haveFirmwareStats = false;   ///< a STATS answer has come on this link
};

/// One parameter of a write group.
struct ParamWrite {
    std::uint16_t id = 0; ///< protocol::ParamId value
    float value = 0.0f;   ///< in the table's unit
};
using ParamGroupWrite = QVector<ParamWrite>;

/// Outcome of one parameter of a group write.
struct ParamResult {
    std::uint16_t id = 0;
    float requested = 0.0f;
    float inForce = 0.0f;  ///< value actually in force after the write (readback) [table unit]
    bool haveInForce = false; ///< inForce is a readback (false if the readback never came)
    protocol::ParamStatus status = protocol::ParamStatus::Ok; ///< firmware's verdict
    QString error;         ///< empty when ok; otherwise the reason in words
    [[nodiscard]] bool ok() const { return status == protocol::ParamStatus::Ok && error.isEmpty(); }
};

/// Outcome of a writeParams() request.
struct ParamWriteResult {
    std::uint32_t requestId = 0;
    bool ok = false;       ///< every parameter applied and read back
    bool timedOut = false; ///< no answer after the last retry
    int attempts = 0;      ///< frames sent (1 + retries)
    double appliedAt_s = -1.0; ///< source time at which the group took effect [s], -1 if not
    std::uint32_t appliedTick = 0; ///< board tick at which the group took effect (0 if not)
    QString message;       ///< summary in words ("applied", "gamma: out of range [0.001, 1000]")
    QVector<ParamResult> results; ///< one per ParamWrite, in request order
};

/// Commands with a completion.
enum class Command : std::uint8_t {
    SetMode = 0,
    SetReference = 1,
    Arm = 2,
    Disarm = 3,
    ClearFault = 4,
    SaveParams = 5,      ///< store the values in force on the board (then every value is re-read)
    RestoreDefaults = 6, ///< defaults in force, stored record erased (then every value is re-read)
    PlantReset = 7,      ///< stand the virtual pendulum up (PLANT_RESET: simulated boards only)
};
[[nodiscard]] const char* toString(Command c);

/// Outcome of a command.
struct CommandOutcome {
    std::uint32_t requestId = 0;
    Command command = Command::Arm;
    protocol::CommandResult result = protocol::CommandResult::Ok;
    bool timedOut = false;
    int attempts = 0;
    std::uint32_t faults = 0; ///< fault flags after the command
    protocol::SupervisorState state = protocol::SupervisorState::Disarmed;
    protocol::ControlMode mode = protocol::ControlMode::LqrOnly;
    double at_s = -1.0;       ///< source time at which it took effect [s] (or of the refusal)
    std::uint32_t tick = 0;   ///< board tick at which it took effect (or was refused)
    QString message;          ///< "ok", or the reason in words
    [[nodiscard]] bool ok() const { return !timedOut && result == protocol::CommandResult::Ok; }
};

/// A reference program (alpha_ref); mirrors protocol::ReferenceProgramMsg. Either a pulse list or
/// the periodic form (not both). t = 0 is the tick at which the program takes effect.
struct ReferenceProgram {
    QVector<protocol::Pulse> pulses; ///< at most protocol::kMaxPulses; overlapping pulses add
    bool periodicEnabled = false;   ///< use the periodic form (pulses must be empty)
    bool periodicAlternate = false; ///< odd periodic pulses have -amplitude
    std::uint16_t periodicCount = 0; ///< number of periodic pulses, 0 = unbounded
    float periodicStart = 0.0f;     ///< first pulse [s]
    float periodicPeriod = 1.0f;    ///< [s], > width
    float periodicWidth = 0.0f;     ///< [s], > 0
    float periodicAmplitude = 0.0f; ///< [rad]
    /// The wire message (token left 0). Pulses beyond kMaxPulses are cut.
    [[nodiscard]] protocol::ReferenceProgramMsg toMessage() const;
    /// The program a wire message describes (the inverse of toMessage(); the token is dropped).
    [[nodiscard]] static ReferenceProgram fromMessage(const protocol::ReferenceProgramMsg& m);
    /// The paper's reference: periodic pulses of +-amplitude (alternating), width wide, every
    /// period from start, unbounded. The default demo reference (+-0.14 rad, 0.2 s, every 2 s).
    [[nodiscard]] static ReferenceProgram paperPeriodic(float amplitude = 0.14f,
                                                        float period = 2.0f, float width = 0.2f,
                                                        float start = 2.0f);
    /// The paper's simulation pulse train: +0.14, -0.14, +0.14, -0.14 rad at 2, 4, 6, 8 s.
    [[nodiscard]] static ReferenceProgram paperPulses();
};

/// The abstract link. See the file comment for the threading contract.
class Link : public QObject {
    Q_OBJECT
public:
    explicit Link(QObject* parent = nullptr);
    ~Link() override;
    Link(const Link&) = delete;
    Link& operator=(const Link&) = delete;

    [[nodiscard]] virtual LinkKind kind() const = 0;
    /// Where the link goes, for the GUI and the CSV metadata ("/dev/ttyACM0", "simulated plant").
    [[nodiscard]] virtual QString description() const = 0;

    /// Thread-safe getters.
    [[nodiscard]] LinkState state() const;
    [[nodiscard]] QString stateReason() const;
    [[nodiscard]] FirmwareIdentity identity() const;
    [[nodiscard]] LinkStats stats() const;
    [[nodiscard]] recording::ParamTable paramValues() const;
    /// Newest source time seen [s] (-1 before the first sample).
    [[nodiscard]] double lastSampleTime() const;

    /// Start connecting (asynchronous; watch stateChanged). Idempotent.
    virtual void open() = 0;
    /// Disconnect and stop reconnecting; pending requests finish as failed. Bounded: returns
    /// within about a second even if the worker is stuck.
    virtual void close() = 0;

    /// Write a group of parameters, applied atomically at one control tick by the firmware.
    /// At most protocol::kMaxBatchEntries entries, no id twice (else it fails at once).
    /// @return request id (never 0) of the paramWriteFinished that will follow
    virtual std::uint32_t writeParams(const ParamGroupWrite& group) = 0;
    /// Ask the source for every parameter value (updates paramValues(), paramValueChanged).
    virtual void refreshParams() = 0;
    /// @return request id of the commandFinished that will follow
    virtual std::uint32_t setMode(protocol::ControlMode mode) = 0;
    virtual std::uint32_t setReference(const ReferenceProgram& program) = 0;
    virtual std::uint32_t arm() = 0;
    /// Sent at once, ahead of anything queued (the STOP button).
    virtual std::uint32_t disarm() = 0;
    virtual std::uint32_t clearFault(std::uint32_t mask = 0xFFFFFFFFu) = 0;
    /// SAVE_PARAMS / RESTORE_DEFAULTS (refused by the firmware while armed). On success every
    /// parameter is read back before commandFinished, so paramValues() shows what the board holds.
    /// A link without a board (replay) refuses at once (unsupported).
    /// @return request id of the commandFinished that will follow
    virtual std::uint32_t saveParams();
    virtual std::uint32_t restoreDefaults();
    /// PLANT_RESET: a virtual board (the demo, rwp-fw-sil, rwp-fw-qemu) puts its pendulum back
    /// upright, held until the first drive; refused while armed (not_allowed_in_state) and by a
    /// real board (unsupported: a student stands it up). A link without a board refuses at once.
    /// @return request id of the commandFinished that will follow
    virtual std::uint32_t plantReset();

    /// Teaching controls (pause, step, speed, seek, plant reset) if this link offers them
    /// (simulated board, replay), else nullptr (a real board). Owned by the link.
    [[nodiscard]] virtual PlaybackControl* playback() { return nullptr; }

signals:
    /// The state changed; reason is a sentence for the user (a version mismatch names both
    /// protocol versions, a loss says why).
    void stateChanged(rwp::links::LinkState state, const QString& reason);
    void identityChanged(const rwp::links::FirmwareIdentity& identity);
    /// New telemetry, oldest first, time-stamped by the source.
    void samplesReady(const rwp::recording::SampleBatch& batch);
    void paramWriteFinished(std::uint32_t requestId, const rwp::links::ParamWriteResult& result);
    /// A readback changed the cached value in force. t_s: source time at which it took effect
    /// (-1 if unknown, e.g. a plain refresh).
    void paramValueChanged(std::uint16_t id, float value, double t_s);
    void commandFinished(std::uint32_t requestId, const rwp::links::CommandOutcome& outcome);
    /// A LOG message of the firmware, or a link event worth showing (level: protocol::LogLevel).
    void logMessage(int level, const QString& text);
    /// The board that answered after a reconnect is not the boot of the board before the loss
    /// (another firmware, a reboot, another board on the same path); why in words. Emitted
    /// before its first sample: what follows is another run (a Recorder attached to the link
    /// ends its file at the loss, docs/device.md "Same board, same boot").
    void boardReplaced(const QString& why);

protected:
    // For implementations; thread-safe. The set* functions emit the matching signal only when
    // called in the Link's thread (implementations call them there).
    void setState(LinkState s, const QString& reason);
    void setIdentity(const FirmwareIdentity& id);
    void setStats(const LinkStats& s);
    /// Updates the cache; emits paramValueChanged if the value changed (or was unknown).
    void setParamValue(std::uint16_t id, float value, std::uint16_t epoch, double t_s);
    void setLastSampleTime(double t_s);
    /// Next request id (never 0).
    [[nodiscard]] std::uint32_t nextRequestId();
    /// Finish a request at once, without asking anyone (not connected, read-only source): the
    /// signal is queued, so it still arrives after the caller got the id.
    void refuseCommandLater(std::uint32_t id, Command c, protocol::CommandResult result,
                            const QString& why);
    void refuseWriteLater(std::uint32_t id, const QString& why);

private:
    mutable QMutex m_mutex;
    LinkState m_state = LinkState::Disconnected;
    QString m_reason;
    FirmwareIdentity m_identity;
    LinkStats m_stats;
    recording::ParamTable m_params;
    double m_lastSampleTime = -1.0;
    std::uint32_t m_nextRequest = 1;
};

/// A serial port the user can pick.
struct PortInfo {
    QString path;        ///< "/dev/ttyACM0" (or a PTY path given by the user)
    QString description; ///< "Teensy 3.2 (USB serial 1234567)"
    std::uint16_t vendorId = 0;  ///< 0 if unknown
    std::uint16_t productId = 0;
    QString serialNumber;
    bool isTeensy = false; ///< USB VID 0x16C0 (PJRC)
};

/// PJRC's USB vendor id (every Teensy).
inline constexpr std::uint16_t kTeensyVendorId = 0x16C0;

/// Serial ports of this machine, Teensy ports (VID 0x16C0) first, then other USB serial ports,
/// then the rest; each group sorted by path. Any other path (a PTY) can still be given to
/// SerialLink directly.
[[nodiscard]] QVector<PortInfo> discoverPorts();

/// Registers the metatypes of this header for queued connections (idempotent; the Link
/// constructor calls it).
void registerMetaTypes();

} // namespace rwp::links

Q_DECLARE_METATYPE(rwp::links::LinkState)
Q_DECLARE_METATYPE(rwp::links::FirmwareIdentity)
Q_DECLARE_METATYPE(rwp::links::LinkStats)
Q_DECLARE_METATYPE(rwp::links::ParamWriteResult)
Q_DECLARE_METATYPE(rwp::links::CommandOutcome)
Q_DECLARE_METATYPE(rwp::links::ReferenceProgram)
Q_DECLARE_METATYPE(rwp::links::ParamGroupWrite)
