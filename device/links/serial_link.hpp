#pragma once
/// SerialLink: the link to real firmware (a Teensy over USB serial, or rwp-fw-sil / rwp-fw-qemu
/// through a PTY): the ProtocolSession (protocol_session.hpp: handshake, heartbeat, liveness,
/// requests with readback and retries, statistics) over a SerialTransport
/// (serial_transport.hpp: the port, reconnects, bounded buffers), in the SessionLink thread
/// facade (session_link.hpp). docs/device.md describes the behaviour.

#include "device/links/serial_transport.hpp"
#include "device/links/session_link.hpp"

#include <QString>

namespace rwp::links {

class SerialTransport;

/// Tunables of a SerialLink; the defaults are the documented behaviour.
struct SerialLinkOptions {
    qint32 baudRate = 115200;       ///< ignored by USB CDC and PTYs, set anyway
    int heartbeatIntervalMs = 50;   ///< HEARTBEAT period [ms] (firmware wants >= 10 Hz)
    int livenessTimeoutMs = 250;    ///< no valid frame for this long = Lost [ms]
    int handshakeTimeoutMs = 300;   ///< per HELLO attempt [ms]
    int reconnectIntervalMs = 200;  ///< retry period while Connecting [ms]
    bool autoReconnect = true;
    int requestTimeoutMs = 300;     ///< parameter / command answer timeout per attempt [ms]
    int requestRetries = 3;         ///< retries after the first attempt
    int statsIntervalMs = 500;      ///< STATS_REQUEST period and stats() refresh [ms]
    qint64 readBufferBytes = 1 << 20;   ///< QSerialPort read buffer bound [bytes]
    qint64 writeBacklogBytes = 64 * 1024; ///< queued-but-unwritten bound [bytes]
    int joinTimeoutMs = 1000;       ///< bounded wait for the worker thread on close [ms]
};

class SerialLink final : public SessionLink {
    Q_OBJECT
public:
    /// @param portPath "/dev/ttyACM0", "ttyACM0", a PTY or a symlink to one
    explicit SerialLink(const QString& portPath, const SerialLinkOptions& options = {},
                        QObject* parent = nullptr);
    /// A port from discoverPorts(): reconnects by its VID/PID/serial number.
    explicit SerialLink(const PortInfo& port, const SerialLinkOptions& options = {},
                        QObject* parent = nullptr);
    ~SerialLink() override;

    [[nodiscard]] LinkKind kind() const override { return LinkKind::Serial; }
    [[nodiscard]] QString description() const override;
    [[nodiscard]] const SerialLinkOptions& options() const { return m_options; }

    /// Use another path from the next (re)connect on (e.g. a restarted PTY's new name).
    void setPortPath(const QString& path);

protected:
    [[nodiscard]] std::unique_ptr<ByteTransport> makeTransport() override;

private:
    SerialLinkOptions m_options;
    PortInfo m_port;
    SerialTransport* m_transport = nullptr; ///< owned by the session; used in its thread only
};

} // namespace rwp::links
