#pragma once
/// The host server: the thread side of the firmware application (poll()).
///
/// poll() runs in THREAD CONTEXT (main loop / loop()), preempted by the tick. It encodes the
/// telemetry samples the tick handed over (telemetry_ring.hpp), decodes host frames and hands
/// each to the handler its message id has in the dispatch table (route()). Queries (HELLO,
/// HEARTBEAT, PARAM_GET, PARAM_HASH_REQUEST, STATS_REQUEST) are answered directly; parameter
/// writes go to the parameter service (param_service.hpp), which builds the new configuration;
/// commands and configurations are posted to the control loop's mailbox (mailbox.hpp) and
/// answered once the tick has applied them. While a request is in flight poll stops reading.
///
/// Retries: a request with a non-zero token whose payload repeats the last answered one is
/// not applied again; the cached answer is sent again (the answer cache below).
///
/// Transmit: only poll queues frames, whole, into the HAL's transmit buffer; a frame that does
/// not fit is dropped and counted (STATS.tx_dropped) and consumes no sequence number.

#include "core/protocol/frame.hpp"
#include "core/protocol/messages.hpp"
#include "firmware/app/control_loop.hpp"
#include "firmware/app/firmware_config.hpp"
#include "firmware/app/param_service.hpp"
#include "firmware/hal/hal.hpp"

#include <cstddef>
#include <cstdint>

namespace rwp::fw {

class HostServer {
public:
    HostServer(Hal& hal, const FirmwareConfig& config, ControlLoop& loop, ParamService& params)
        : m_hal(hal), m_fwConfig(config), m_loop(loop), m_params(params) {}

    /// Background task. THREAD CONTEXT; never blocks.
    void poll();

    [[nodiscard]] std::uint32_t framesSent() const { return m_framesSent; }
    /// Frames dropped whole at the transmit buffer plus telemetry samples dropped at the ring.
    [[nodiscard]] std::uint32_t txDropped() const { return m_txDropped + m_loop.telemetry().overruns(); }
    [[nodiscard]] const protocol::DecoderStats& rxStats() const { return m_decoder.stats(); }

    /// One row of the dispatch table: the handler of a host message, and where its u16 token
    /// is (retry detection; -1: a query, answered every time).
    using Handler = void (*)(HostServer&, const protocol::FrameView&);
    struct Route {
        protocol::MsgId id;
        std::int8_t tokenOffset;
        Handler handle;
    };
    /// The row of id, or nullptr: every id the message table lets a host send has one.
    [[nodiscard]] static const Route* route(protocol::MsgId id);

private:
    void flushTelemetry();
    void handleFrame(const protocol::FrameView& f);
    /// Retry detection: true if f repeats the last answered request (same id, non-zero token,
    /// same payload); the cached answer has then been sent again.
    bool answerRetry(const protocol::FrameView& f, const Route* r);
    /// Post the request being filled in the mailbox slot (kind, the message to answer, token;
    /// other fields set before), with the change flags of a configuration.
    void postRequest(RequestKind kind, protocol::MsgId replyTo, std::uint16_t token);
    /// The tick has applied the request: commit, answer.
    void finishRequest();
    /// Decode f as Msg; a payload the message decoder refuses is counted (STATS.rx_bad_payload).
    template <typename Msg> bool decode(const protocol::FrameView& f, Msg& m);

    // handlers (the dispatch table, host_server.cpp)
    static void onHello(HostServer& s, const protocol::FrameView& f);
    static void onHeartbeat(HostServer& s, const protocol::FrameView& f);
    static void onStatsRequest(HostServer& s, const protocol::FrameView& f);
    static void onParamGet(HostServer& s, const protocol::FrameView& f);
    static void onParamSet(HostServer& s, const protocol::FrameView& f);
    static void onParamBatch(HostServer& s, const protocol::FrameView& f);
    static void onParamHashRequest(HostServer& s, const protocol::FrameView& f);
    static void onModeSet(HostServer& s, const protocol::FrameView& f);
    static void onReferenceProgram(HostServer& s, const protocol::FrameView& f);
    static void onArmOrDisarm(HostServer& s, const protocol::FrameView& f);
    static void onClearFault(HostServer& s, const protocol::FrameView& f);
    static void onPlantReset(HostServer& s, const protocol::FrameView& f);
    static void onSaveParams(HostServer& s, const protocol::FrameView& f);
    static void onRestoreDefaults(HostServer& s, const protocol::FrameView& f);
    static const Route kRoutes[];

    // answers
    void sendParamValue(std::uint16_t id, std::uint16_t token, protocol::ParamStatus status,
                        std::uint32_t tick);
    /// COMMAND_ACK now (tick, state, faults and mode as they are): refusals and poll's answers.
    void answerCommand(protocol::MsgId command, std::uint16_t token, protocol::CommandResult result);
    /// Encode and queue from thread context (masks the tick while it holds the sequence).
    template <typename Msg> void sendFromPoll(const Msg& m);
    /// Encode a payload into a frame and queue it whole or count it as dropped.
    bool queueFrame(protocol::MsgId id, const std::uint8_t* payload, std::size_t len);

    Hal& m_hal;
    FirmwareConfig m_fwConfig;
    ControlLoop& m_loop;
    ParamService& m_params;

    protocol::FrameDecoder m_decoder{};
    protocol::SeqTracker m_rxSeq{};
    std::uint8_t m_rxBuf[64] = {};
    std::size_t m_rxPos = 0;
    std::size_t m_rxLen = 0;
    std::uint8_t m_pollTx[protocol::kMaxWireFrame] = {};
    std::uint8_t m_payload[protocol::kMaxPayload] = {};
    std::uint32_t m_rxNotHost = 0;    ///< frames with a firmware-to-host id (ignored)
    std::uint32_t m_rxBadPayload = 0; ///< payloads refused by the message decoder
    // transmit side (telemetry is encoded here too)
    protocol::SeqCounter m_txSeq{};
    std::uint32_t m_framesSent = 0;
    std::uint32_t m_txDropped = 0;
    /// The last answered request and its answer (idempotent retries).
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
