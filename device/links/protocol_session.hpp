#pragma once
/// ProtocolSession: the host side of the wire protocol (docs/protocol.md), the one client every
/// firmware-backed link uses (SerialLink over a serial port, SimulatedLink over the in-process
/// board). It runs in the link's worker thread over a ByteTransport and does:
///  - handshake: HELLO -> IDENTITY (nonce checked); a protocol or schema mismatch is refused
///    (VersionMismatch, the reason names both sides) and not retried;
///  - heartbeat every heartbeatIntervalMs (keeps the firmware's link failsafe quiet); the echo
///    gives the round-trip time;
///  - liveness: no valid frame for livenessTimeoutMs -> Lost, the transport reconnects;
///  - requests one at a time (the firmware has a one-slot mailbox): parameter groups as
///    PARAM_BATCH then a PARAM_GET readback of every member, commands with their ACK; retries
///    after requestTimeoutMs, BUSY resent shortly; STOP (disarm) jumps the queue;
///  - statistics: frames, samples, bad frames (decoder), sequence gaps, round trip, the
///    firmware's STATS; published every 100 ms of the transport's clock.
/// Times are the transport's clock (ByteTransport::nowUs()), so a simulated board that runs
/// faster or slower than real time keeps its heartbeat and timeouts in its own time.

#include "core/protocol/protocol.hpp"
#include "device/links/byte_transport.hpp"
#include "device/links/link.hpp"

#include <QObject>

#include <deque>
#include <map>
#include <memory>
#include <optional>

namespace rwp::links {

class TaskQueue;

/// The Sample of a TELEMETRY frame (t_s = time_us / 1e6: the firmware's clock, not re-stamped).
[[nodiscard]] recording::Sample sampleFromTelemetry(const protocol::TelemetryMsg& m);

/// Tunables of a session; the defaults are the documented behaviour.
struct SessionOptions {
    int heartbeatIntervalMs = 50;  ///< HEARTBEAT period [ms] (firmware wants >= 10 Hz)
    int livenessTimeoutMs = 250;   ///< no valid frame for this long = Lost [ms]
    int handshakeTimeoutMs = 300;  ///< per HELLO attempt [ms]
    int handshakeAttempts = 3;     ///< HELLOs before the transport is reopened
    int requestTimeoutMs = 300;    ///< answer timeout per attempt [ms]
    int requestRetries = 3;        ///< retries after the first attempt
    int statsIntervalMs = 500;     ///< STATS_REQUEST period [ms]
    std::uint32_t nonceSeed = 0;   ///< 0: seeded from the wall clock
};

class ProtocolSession final : public QObject, public TransportEvents {
    Q_OBJECT
public:
    ProtocolSession(const SessionOptions& options, std::unique_ptr<ByteTransport> transport);
    ~ProtocolSession() override;

    /// Worker thread: start the transport. shutdown(): fail what is pending, stop it, quit the
    /// thread (the last thing this object does in it).
    void start();
    void shutdown();
    /// Runs the closures the link posted (see task_queue.hpp).
    Q_INVOKABLE void drainInbox();
    TaskQueue* inbox = nullptr;

    [[nodiscard]] ByteTransport& transport() { return *m_transport; }
    [[nodiscard]] LinkState state() const { return m_state; }

    // requests (worker thread)
    void writeParams(std::uint32_t requestId, const ParamGroupWrite& group);
    void command(std::uint32_t requestId, Command c, std::uint32_t arg,
                 const ReferenceProgram& program);
    /// PARAM_GET of every parameter (answers update the cache).
    void refresh();

    // TransportEvents
    void transportOpened(const QString& where) override;
    void transportWaiting(const QString& reason) override;
    void transportFailed(const QString& reason) override;
    void bytesReceived(const std::uint8_t* data, std::size_t n) override;
    void service() override;
    void flushSamples() override;

signals:
    /// start() has run: the worker thread's event loop is up (posts to it may begin).
    void running();
    void stateChanged(rwp::links::LinkState state, const QString& reason);
    void identity(const rwp::links::FirmwareIdentity& id);
    void samples(const rwp::recording::SampleBatch& batch);
    void stats(const rwp::links::LinkStats& s);
    void paramValue(std::uint16_t id, float value, std::uint16_t epoch, double t_s);
    void paramWriteDone(std::uint32_t requestId, const rwp::links::ParamWriteResult& r);
    void commandDone(std::uint32_t requestId, const rwp::links::CommandOutcome& o);
    void log(int level, const QString& text);
    /// After a reconnect the board is not the one (or not the boot) of before the loss: another
    /// firmware answered, or its clock went back (it rebooted, or another board took the path) or
    /// ran ahead of the time that passed (another board, up longer). Emitted before the first
    /// sample of the new board, so a recording can end before anything of it is appended.
    void boardReplaced(const QString& why);

private:
    struct Request {
        /// Refresh: PARAM_GET of the whole table after the board's param_epoch changed without a
        /// write of ours (another client, a reboot): the values that differ are published with
        /// the time of the first sample of the new epoch (atS).
        enum class Kind : std::uint8_t { Params, Command, Refresh } kind = Kind::Params;
        enum class Phase : std::uint8_t { Send, Readback } phase = Phase::Send;
        std::uint32_t requestId = 0;
        std::uint16_t token = 0;
        ParamGroupWrite group;
        ReferenceProgram program;
        Command command = Command::Arm;
        std::uint32_t arg = 0;
        int attempts = 0; ///< frames sent in this phase
        int totalAttempts = 0;
        std::uint64_t deadlineUs = 0;
        ParamWriteResult paramResult;
        std::map<std::uint16_t, bool> readbackPending; ///< id -> still waiting
        bool batchOk = false;
        CommandOutcome outcome; ///< SAVE_PARAMS / RESTORE_DEFAULTS: the ACK, held for the readback
        double atS = -1.0;      ///< Refresh: source time of the change [s]
    };

    [[nodiscard]] std::uint64_t nowUs() const { return m_transport->nowUs(); }
    [[nodiscard]] static std::uint64_t ms(int v) { return static_cast<std::uint64_t>(v) * 1000U; }
    void setState(LinkState s, const QString& reason);
    void dropConnection(LinkState next, const QString& reason, bool reconnect);
    void sendHello();
    template <typename Msg> bool send(const Msg& m);
    /// Writes one encoded frame (numbered m_txSeq.peek()); the sequence advances only if the
    /// transport took it.
    bool writeFrame(const std::uint8_t* frame, std::size_t n);
    void flushBatch();
    [[nodiscard]] double tickToTime(std::uint32_t tick) const;
    void handleFrame(const protocol::FrameView& f);
    void onIdentity(const protocol::IdentityMsg& m);
    void onTelemetry(const protocol::TelemetryMsg& m);
    void onParamValue(const protocol::ParamValueMsg& m);
    void onBatchAck(const protocol::ParamBatchAckMsg& m);
    void finishParams();
    void onCommandAck(const protocol::CommandAckMsg& m);
    void onParamHash(const protocol::ParamHashMsg& m);
    void requestBootFlag();
    /// Read every parameter back; the values that changed are published at source time t_s.
    void scheduleRefresh(double t_s);
    /// A command that changes the values in force: read back every parameter before it is done.
    void startCommandReadback();
    void enqueue(Request&& r, bool front);
    void pump();
    std::uint16_t nextToken();
    void sendCurrent();
    void checkTimeouts();
    void failRequest(Request& r, const QString& why, bool timedOut);
    void failAll(const QString& why);
    void requestStats();
    void publishStats();
    /// The link went down: remember what the board was, to check it after a reconnect.
    void rememberBoard();
    /// First sample after a reconnect: the same boot of the same board? (emits boardReplaced)
    void checkSameBoot(const recording::Sample& s);

    SessionOptions m_o;
    std::unique_ptr<ByteTransport> m_transport;
    bool m_open = false;
    QString m_where;
    LinkState m_state = LinkState::Disconnected;
    QString m_reason;
    bool m_wasLost = false;
    bool m_stopped = false;
    std::uint32_t m_rng = 1;

    protocol::FrameDecoder m_decoder;
    protocol::SeqTracker m_rxSeq;
    protocol::SeqCounter m_txSeq;
    std::uint32_t m_nonce = 0;
    int m_helloAttempts = 0;
    /// When (session clock [us]) the last HELLO, valid frame, STATS_REQUEST, HEARTBEAT and
    /// statistics publication happened.
    struct Times {
        std::uint64_t hello = 0, valid = 0, stats = 0, heartbeat = 0, publish = 0;
    } m_last;
    std::uint32_t m_lastEchoFw = 0;
    std::uint16_t m_token = 0;
    FirmwareIdentity m_identity;       ///< of the current connection
    std::uint16_t m_hashToken = 0;     ///< token of the PARAM_HASH_REQUEST for the boot flag
    int m_hashAttempts = 0;
    std::uint64_t m_hashSentUs = 0;

    recording::SampleBatch m_batch;
    recording::Sample m_lastSample{};
    bool m_haveLastSample = false;
    std::uint64_t m_lostSinceSample = 0;  ///< frames lost by sequence gap since the last sample
    std::uint64_t m_badAtLastSample = 0;  ///< m_stats.badFrames at the last sample
    double m_periodS = 0.001;
    bool m_epochKnown = false;       ///< m_epoch holds the epoch of this connection
    std::uint16_t m_epoch = 0;       ///< the param_epoch whose values the cache holds
    bool m_refreshOnFirstSample = false; ///< a reconnect: read back with the first sample's time
    /// The board before the last loss (docs/device.md "Same board, same boot").
    struct BoardBefore {
        bool valid = false;        ///< a connection with samples came before
        FirmwareIdentity identity; ///< its IDENTITY
        double lastT_s = 0.0;      ///< its last sample's time [s] (its clock since boot)
        std::uint64_t atUs = 0;    ///< session clock when that sample came [us]
    } m_before;
    bool m_checkBootOnFirstSample = false; ///< a reconnect to the same firmware: check its clock

    std::optional<Request> m_current;
    std::deque<Request> m_queue;

    LinkStats m_stats{};
    std::uint64_t m_rateCount = 0;
    std::deque<std::pair<std::uint64_t, std::uint64_t>> m_rateWindow;
};

template <typename Msg> bool ProtocolSession::send(const Msg& m) {
    if (!m_open) {
        return false;
    }
    std::uint8_t buf[protocol::kMaxWireFrame];
    const std::size_t n = protocol::encodeMessage(m, m_txSeq.peek(), buf, sizeof(buf));
    return n != 0 && writeFrame(buf, n);
}

} // namespace rwp::links
