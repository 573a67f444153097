#pragma once
/// The byte pipe under a ProtocolSession: a serial port (SerialTransport) or the in-process
/// simulated board (SimulatedLink's loopback). A transport carries bytes and reports what
/// happened to its line; it knows nothing of frames or messages (protocol_session.hpp does).
///
/// Threading: created in the Link's thread, then used only in the session's worker thread:
/// start() is called there (create ports and timers there), every other call is made there,
/// and every TransportEvents call is made there.

#include <QString>

#include <cstddef>
#include <cstdint>

namespace rwp::links {

/// What a transport tells its session (implemented by ProtocolSession).
class TransportEvents {
public:
    /// The line is open (again): the session starts a handshake.
    virtual void transportOpened(const QString& where) = 0;
    /// Not open yet (no device, cannot open): the session shows Connecting with the reason.
    virtual void transportWaiting(const QString& reason) = 0;
    /// The open line failed (device unplugged, I/O error): the session fails its requests and
    /// shows Lost; the transport reconnects on its own.
    virtual void transportFailed(const QString& reason) = 0;
    /// Bytes received, in order.
    virtual void bytesReceived(const std::uint8_t* data, std::size_t n) = 0;
    /// Run the session's timers (heartbeat, handshake and request retries, liveness,
    /// statistics) against nowUs(). A transport calls it every few milliseconds of its clock.
    virtual void service() = 0;
    /// Deliver the telemetry collected so far as one batch (after a read chunk, after a
    /// simulated pacing tick): batches, never one signal per sample.
    virtual void flushSamples() = 0;

protected:
    ~TransportEvents() = default;
};

class ByteTransport {
public:
    ByteTransport() = default;
    ByteTransport(const ByteTransport&) = delete;
    ByteTransport& operator=(const ByteTransport&) = delete;
    virtual ~ByteTransport() = default;

    /// Begin (worker thread): open the line, or report transportWaiting and keep trying.
    virtual void start(TransportEvents& events) = 0;
    /// Stop for good (worker thread, before destruction): close, no more events.
    virtual void stop() = 0;
    /// The session gives up on this connection (liveness, handshake, version mismatch): close
    /// the line; with reconnect, open it again after the reconnect interval (transportOpened).
    virtual void disconnect(bool reconnect) = 0;
    /// Queue bytes for sending: all of them or none (backlog full, line closed).
    [[nodiscard]] virtual bool write(const std::uint8_t* data, std::size_t n) = 0;
    /// The session's clock [us]: the wall clock for a port, the simulation's for the loopback.
    [[nodiscard]] virtual std::uint64_t nowUs() const = 0;
    /// Read chunks the transport had to discard (bounded read buffer).
    [[nodiscard]] virtual std::uint64_t readOverflows() const { return 0; }
};

} // namespace rwp::links
