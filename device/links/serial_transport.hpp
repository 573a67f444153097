#pragma once
/// SerialTransport: a ByteTransport over QSerialPort (a Teensy's USB serial, or the PTY of
/// rwp-fw-sil / rwp-fw-qemu). Opens the port (a USB device is found again by VID/PID/serial
/// number even under another name, a plain path or symlink is retried as is), retries every
/// reconnectIntervalMs while it cannot, bounds the read buffer and the write backlog, reports a
/// port error (ResourceError: unplugged) as a failure, and calls the session's service() every
/// few milliseconds of the wall clock and after every read.

#include "device/links/byte_transport.hpp"
#include "device/links/link.hpp"

#include <QElapsedTimer>
#include <QSerialPort>

class QObject;
class QTimer;

namespace rwp::links {

/// The words of a port held by another client ("the port is in use by another client").
inline constexpr const char* kPortInUse =
    "the port is in use by another client (one client per port: docs/device.md)";
/// True when another live process holds the port (the UUCP lock file LCK..<name> that
/// QSerialPort takes on open): the second-client policy is "refused". holder: "rwpctl (pid 42)".
[[nodiscard]] bool serialPortInUse(const QString& path, QString* holder = nullptr);

struct SerialTransportOptions {
    qint32 baudRate = 115200;             ///< ignored by USB CDC and PTYs, set anyway
    int reconnectIntervalMs = 200;        ///< retry period while the port cannot be opened [ms]
    bool autoReconnect = true;
    int serviceIntervalMs = 10;           ///< session timer period [ms]
    qint64 readBufferBytes = 1 << 20;     ///< QSerialPort read buffer bound [bytes]
    qint64 writeBacklogBytes = 64 * 1024; ///< queued-but-unwritten bound [bytes]
};

class SerialTransport final : public ByteTransport {
public:
    SerialTransport(const SerialTransportOptions& options, const PortInfo& port);
    ~SerialTransport() override;

    /// Use another path from the next (re)connect on (worker thread).
    void setPath(const QString& path);

    void start(TransportEvents& events) override;
    void stop() override;
    void disconnect(bool reconnect) override;
    [[nodiscard]] bool write(const std::uint8_t* data, std::size_t n) override;
    [[nodiscard]] std::uint64_t nowUs() const override;

private:
    [[nodiscard]] QString resolvePath() const;
    void tryOpen();
    void scheduleReconnect();
    void closePort();
    void onReadyRead();
    void onError(QSerialPort::SerialPortError e);

    SerialTransportOptions m_o;
    PortInfo m_portInfo;
    TransportEvents* m_events = nullptr;
    QObject* m_context = nullptr; ///< parent of the port and the timers, in the worker thread
    QSerialPort* m_port = nullptr;
    QTimer* m_service = nullptr;
    QTimer* m_reconnect = nullptr;
    QElapsedTimer m_clock;
    QString m_openPath;
};

} // namespace rwp::links
