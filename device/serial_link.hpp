#pragma once
/// SerialLink: the link to real firmware (a Teensy over USB serial, or rwp-fw-sil / rwp-fw-qemu
/// through a PTY). QSerialPort lives on a worker QObject in its own QThread; the worker and its
/// port are created in a slot connected to QThread::started and destroyed on that thread.
///
/// Behaviour (docs/device.md):
///  - handshake: HELLO -> IDENTITY; a protocol or schema mismatch is refused (VersionMismatch,
///    the reason names both sides' versions) and the link stays closed until open() again;
///  - heartbeat every heartbeatIntervalMs from the worker thread (keeps the firmware's link
///    failsafe quiet); the echo gives the round-trip time;
///  - liveness: no valid frame for livenessTimeoutMs (250 ms) -> Lost (an unplugged port on
///    Linux can read 0 bytes without any error); QSerialPort::ResourceError -> close -> Lost;
///  - reconnect: after Lost it retries every reconnectIntervalMs; a USB device is found again by
///    VID/PID/serial number even under another port name, a plain path (PTY, symlink) is
///    retried as is (setPortPath() switches to another path);
///  - bounded read buffer and write backlog (frames are dropped whole and counted when full);
///  - sequence gaps of the firmware's frames are counted (LinkStats::lostBySeqGap).

#include "device/link.hpp"

#include <QString>
#include <QThread>

#include <memory>

namespace rwp::device {

class SerialWorker;
class TaskQueue;

/// The Sample of a TELEMETRY frame (t_s = time_us / 1e6: the firmware's clock, not re-stamped).
[[nodiscard]] Sample sampleFromTelemetry(const protocol::TelemetryMsg& m);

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

class SerialLink final : public Link {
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

    void open() override;
    void close() override;
    /// Use another path from the next (re)connect on (e.g. a restarted PTY's new name).
    void setPortPath(const QString& path);

    std::uint32_t writeParams(const ParamGroupWrite& group) override;
    void refreshParams() override;
    std::uint32_t setMode(protocol::ControlMode mode) override;
    std::uint32_t setReference(const ReferenceProgram& program) override;
    std::uint32_t arm() override;
    std::uint32_t disarm() override;
    std::uint32_t clearFault(std::uint32_t mask = 0xFFFFFFFFu) override;

private slots:
    /// Runs what the worker posted (see task_queue.hpp).
    void drainWorker();
    void onWorkerState(rwp::device::LinkState state, const QString& reason);
    void onWorkerIdentity(const rwp::device::FirmwareIdentity& identity);
    void onWorkerSamples(const rwp::device::SampleBatch& batch);
    void onWorkerParam(std::uint16_t id, float value, std::uint16_t epoch, double t_s);
    void onWorkerParamWrite(std::uint32_t requestId, const rwp::device::ParamWriteResult& r);
    void onWorkerCommand(std::uint32_t requestId, const rwp::device::CommandOutcome& o);
    void onWorkerLog(int level, const QString& text);

private:
    void startThread();
    void stopThread();

    SerialLinkOptions m_options;
    PortInfo m_port;
    QThread* m_thread = nullptr;
    SerialWorker* m_worker = nullptr;
    std::unique_ptr<TaskQueue> m_toWorker; ///< link -> worker closures
    std::unique_ptr<TaskQueue> m_toLink;   ///< worker -> link closures ///< lives in m_thread; created/destroyed there
};

} // namespace rwp::device
