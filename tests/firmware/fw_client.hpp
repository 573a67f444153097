#pragma once
/// Test-side helpers for the firmware integration tests: start a firmware process that prints
/// `serial: /dev/pts/N` (rwp-fw-sil, rwp-fw-qemu), and a small termios client that speaks
/// core/protocol over that PTY. Host-only test code (allocates, uses std::chrono).

#include "core/protocol/frame.hpp"
#include "core/protocol/messages.hpp"

#include <sys/types.h>

#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace rwp::fwtest {

using Clock = std::chrono::steady_clock;

/// A child process whose first stdout line is `serial: <path>`. SIGTERM + wait on destruction.
class FirmwareProcess {
public:
    FirmwareProcess() = default;
    ~FirmwareProcess();
    FirmwareProcess(const FirmwareProcess&) = delete;
    FirmwareProcess& operator=(const FirmwareProcess&) = delete;

    /// Start argv[0] with its arguments and wait up to timeout for the serial line.
    /// @return false (with error()) if it did not start or did not announce a PTY
    bool start(const std::vector<std::string>& argv, std::chrono::milliseconds timeout);
    /// SIGTERM and wait (bounded); SIGKILL if it does not stop. @return exit status or -1
    int stop();
    [[nodiscard]] const std::string& serialPath() const { return m_serial; }
    [[nodiscard]] const std::string& error() const { return m_error; }
    [[nodiscard]] pid_t pid() const { return m_pid; }

private:
    pid_t m_pid = -1;
    int m_stdout = -1;
    std::string m_serial;
    std::string m_error;
};

/// One received frame, copied out of the decoder.
struct Frame {
    protocol::MsgId id = protocol::MsgId::Invalid;
    std::uint16_t seq = 0;
    std::vector<std::uint8_t> payload;
    Clock::time_point received;
};

/// Blocking-with-timeout client over a raw termios port.
class FwClient {
public:
    FwClient() = default;
    ~FwClient();
    FwClient(const FwClient&) = delete;
    FwClient& operator=(const FwClient&) = delete;

    bool open(const std::string& path);
    void close();

    /// Encode and write one message (blocking until written).
    template <typename Msg> bool send(const Msg& m) {
        std::uint8_t payload[protocol::kMaxPayload];
        const std::size_t n = protocol::encodePayload(m, payload, sizeof payload);
        return n != 0 && sendRaw(Msg::kId, payload, n);
    }
    bool sendRaw(protocol::MsgId id, const std::uint8_t* payload, std::size_t n);
    /// Write arbitrary bytes (garbage, partial frames).
    bool writeBytes(const std::uint8_t* data, std::size_t n);

    /// Read what is available for up to `for` (at least one read attempt).
    void pump(std::chrono::milliseconds forDuration);

    /// Wait for a frame of message type Msg that satisfies pred; frames of other types are kept
    /// in the backlog (telemetry goes to the telemetry log, never to the backlog).
    template <typename Msg>
    std::optional<Msg> waitFor(std::chrono::milliseconds timeout,
                               const std::function<bool(const Msg&)>& pred = nullptr) {
        const auto deadline = Clock::now() + timeout;
        for (;;) {
            for (auto it = m_backlog.begin(); it != m_backlog.end(); ++it) {
                if (it->id != Msg::kId) {
                    continue;
                }
                Msg m;
                if (protocol::decodePayload(it->payload.data(), it->payload.size(), m) &&
                    (!pred || pred(m))) {
                    m_backlog.erase(it);
                    return m;
                }
            }
            if (Clock::now() >= deadline) {
                return std::nullopt;
            }
            pump(std::chrono::milliseconds(5));
        }
    }

    /// Send HELLO and wait for IDENTITY with the same nonce.
    std::optional<protocol::IdentityMsg> handshake(std::chrono::milliseconds timeout);
    /// Send a heartbeat every `period` for `duration`, pumping in between. @return last reply
    std::optional<protocol::HeartbeatMsg> heartbeatFor(std::chrono::milliseconds duration,
                                                       std::chrono::milliseconds period =
                                                           std::chrono::milliseconds(20));

    /// Telemetry received so far (decoded), in arrival order.
    [[nodiscard]] const std::vector<protocol::TelemetryMsg>& telemetry() const { return m_telemetry; }
    void clearTelemetry() { m_telemetry.clear(); }
    [[nodiscard]] std::uint32_t telemetrySeqGaps() const { return m_seqTelemetryGaps; }
    [[nodiscard]] const protocol::DecoderStats& decoderStats() const { return m_decoder.stats(); }

private:
    int m_fd = -1;
    protocol::FrameDecoder m_decoder;
    protocol::SeqCounter m_txSeq;
    std::deque<Frame> m_backlog;
    std::vector<protocol::TelemetryMsg> m_telemetry;
    std::uint32_t m_seqTelemetryGaps = 0;
    std::uint32_t m_nonce = 0x5EED0000u;
    std::uint32_t m_lastHeartbeatUs = 0;
};

} // namespace rwp::fwtest
