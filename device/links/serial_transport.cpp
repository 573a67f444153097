#include "device/links/serial_transport.hpp"

#include "device/links/port_diagnosis.hpp"

#include <QDir>
#include <QFile>
#include <QLockFile>
#include <QFileInfo>
#include <QObject>
#include <QSerialPortInfo>
#include <QTimer>

#include <algorithm>

namespace rwp::links {

bool serialPortInUse(const QString& path, QString* holder) {
    // the lock file QSerialPort takes on open (UUCP style, LCK..<name>, in the first writable
    // lock directory, else the temporary directory), held by a live process
    QString dir;
    for (const char* d : {"/var/lock", "/etc/locks", "/var/spool/locks", "/var/spool/uucp"}) {
        const QFileInfo fi(QString::fromLatin1(d));
        if (fi.isDir() && fi.isWritable()) {
            dir = fi.filePath();
            break;
        }
    }
    if (dir.isEmpty()) {
        dir = QDir::tempPath();
    }
    QString name = QFileInfo(path).isSymLink() ? QFileInfo(path).symLinkTarget() : path;
    if (name.startsWith(QStringLiteral("/dev/"))) {
        name = name.mid(5);
    }
    name.replace(QLatin1Char('/'), QLatin1Char('_'));
    QLockFile lock(dir + QStringLiteral("/LCK..") + name);
    if (lock.tryLock(0)) {
        lock.unlock(); // free: leave it to the client that opens it
        return false;
    }
    if (lock.error() != QLockFile::LockFailedError) {
        return false; // no lock directory we may use: nothing to tell
    }
    if (holder != nullptr) {
        qint64 pid = 0;
        QString host;
        QString app;
        *holder = lock.getLockInfo(&pid, &host, &app)
                      ? QStringLiteral("%1 (pid %2)").arg(app.isEmpty() ? QStringLiteral("a process") : app).arg(pid)
                      : QStringLiteral("another process");
    }
    return true;
}

SerialTransport::SerialTransport(const SerialTransportOptions& options, const PortInfo& port)
    : m_o(options), m_portInfo(port) {
    m_clock.start();
}

SerialTransport::~SerialTransport() { delete m_context; }

void SerialTransport::setPath(const QString& path) {
    m_portInfo = PortInfo{};
    m_portInfo.path = path;
}

std::uint64_t SerialTransport::nowUs() const {
    return static_cast<std::uint64_t>(m_clock.nsecsElapsed() / 1000);
}

void SerialTransport::start(TransportEvents& events) {
    m_events = &events;
    m_context = new QObject();
    m_port = new QSerialPort(m_context);
    QObject::connect(m_port, &QSerialPort::readyRead, m_context, [this] { onReadyRead(); });
    QObject::connect(m_port, &QSerialPort::errorOccurred, m_context,
                     [this](QSerialPort::SerialPortError e) { onError(e); });
    m_service = new QTimer(m_context);
    m_service->setTimerType(Qt::PreciseTimer);
    QObject::connect(m_service, &QTimer::timeout, m_context, [this] { m_events->service(); });
    m_reconnect = new QTimer(m_context);
    m_reconnect->setSingleShot(true);
    QObject::connect(m_reconnect, &QTimer::timeout, m_context, [this] { tryOpen(); });
    m_service->start(std::max(1, m_o.serviceIntervalMs));
    tryOpen();
}

void SerialTransport::stop() {
    if (m_service != nullptr) {
        m_service->stop();
    }
    if (m_reconnect != nullptr) {
        m_reconnect->stop();
    }
    closePort();
    delete m_context; // the port and the timers with it
    m_context = nullptr;
    m_port = nullptr;
    m_service = nullptr;
    m_reconnect = nullptr;
    m_events = nullptr;
}

void SerialTransport::disconnect(bool reconnect) {
    closePort();
    if (reconnect) {
        scheduleReconnect();
    }
}

/// The path to open now: a USB device is looked up by VID/PID/serial number (it may come back
/// under another name); anything else is used as given.
QString SerialTransport::resolvePath() const {
    if (m_portInfo.vendorId != 0 && !m_portInfo.serialNumber.isEmpty()) {
        const QList<QSerialPortInfo> ports = QSerialPortInfo::availablePorts();
        for (const QSerialPortInfo& p : ports) {
            if (p.hasVendorIdentifier() && p.vendorIdentifier() == m_portInfo.vendorId &&
                p.hasProductIdentifier() && p.productIdentifier() == m_portInfo.productId &&
                p.serialNumber() == m_portInfo.serialNumber) {
                return p.systemLocation();
            }
        }
        return {};
    }
    return m_portInfo.path;
}

void SerialTransport::tryOpen() {
    if (m_port == nullptr || m_port->isOpen() || m_events == nullptr) {
        return;
    }
    const QString path = resolvePath();
    if (path.isEmpty()) {
        m_events->transportWaiting(QStringLiteral("waiting for USB device %1:%2 serial %3")
                                       .arg(m_portInfo.vendorId, 4, 16, QLatin1Char('0'))
                                       .arg(m_portInfo.productId, 4, 16, QLatin1Char('0'))
                                       .arg(m_portInfo.serialNumber));
        scheduleReconnect();
        return;
    }
    // QSerialPort resolves a bare name under /dev; a symlink is opened through (its target may
    // change between attempts, which is what a restarted PTY needs).
    QString target = path;
    const QFileInfo fi(path);
    if (fi.isSymLink()) {
        target = fi.symLinkTarget();
    }
    m_port->setPortName(target);
    // One client per port (docs/device.md "A second client"): QSerialPort takes an exclusive
    // flock() on the device, so a second client's open fails; it is told so in words.
    if (!m_port->open(QIODevice::ReadWrite)) {
        // another client of ours (its lock file names it), else what the system can tell
        QString holder;
        m_events->transportWaiting(
            serialPortInUse(target, &holder)
                ? QStringLiteral("cannot open %1: %2, by %3 (retrying)").arg(path, QString::fromLatin1(kPortInUse), holder)
                : QStringLiteral("%1 (retrying)")
                      .arg(describeOpenFailure(path, target, m_port->error(), m_port->errorString())));
        m_port->clearError();
        scheduleReconnect();
        return;
    }
    m_port->setReadBufferSize(m_o.readBufferBytes);
    (void)m_port->setBaudRate(m_o.baudRate);
    (void)m_port->setDataBits(QSerialPort::Data8);
    (void)m_port->setParity(QSerialPort::NoParity);
    (void)m_port->setStopBits(QSerialPort::OneStop);
    (void)m_port->setFlowControl(QSerialPort::NoFlowControl);
    m_openPath = path;
    m_events->transportOpened(path);
}

void SerialTransport::scheduleReconnect() {
    if (m_reconnect != nullptr && m_o.autoReconnect) {
        m_reconnect->start(std::max(10, m_o.reconnectIntervalMs));
    }
}

void SerialTransport::closePort() {
    if (m_port != nullptr && m_port->isOpen()) {
        m_port->close();
    }
    if (m_port != nullptr) {
        m_port->clearError();
    }
}

bool SerialTransport::write(const std::uint8_t* data, std::size_t n) {
    if (m_port == nullptr || !m_port->isOpen()) {
        return false;
    }
    if (m_port->bytesToWrite() + static_cast<qint64>(n) > m_o.writeBacklogBytes) {
        return false;
    }
    return m_port->write(reinterpret_cast<const char*>(data), static_cast<qint64>(n)) ==
           static_cast<qint64>(n);
}

void SerialTransport::onReadyRead() {
    if (m_port == nullptr || m_events == nullptr) {
        return;
    }
    const QByteArray data = m_port->readAll();
    m_events->bytesReceived(reinterpret_cast<const std::uint8_t*>(data.constData()),
                            static_cast<std::size_t>(data.size()));
    m_events->flushSamples(); // the batch of this read chunk
}

void SerialTransport::onError(QSerialPort::SerialPortError e) {
    if (e == QSerialPort::NoError || m_port == nullptr || m_events == nullptr) {
        return;
    }
    if ((e == QSerialPort::ResourceError || e == QSerialPort::PermissionError ||
         e == QSerialPort::DeviceNotFoundError) &&
        m_port->isOpen()) {
        const QString qtText = m_port->errorString();
        const QString dev = m_port->portName().startsWith(QLatin1Char('/')) ? m_port->portName() : m_openPath;
        closePort();
        // a port that vanished (unplugged, the board's program ended: a PTY's node goes with its
        // last user) is said so, not by the errno the last read happened to get (issue 23)
        const QString why = !QFileInfo::exists(dev) || !QFileInfo::exists(m_openPath)
                                ? QStringLiteral("%1 is gone: unplugged, or the board's program ended").arg(m_openPath)
                                : QStringLiteral("%1: %2").arg(m_openPath, qtText);
        m_events->transportFailed(QStringLiteral("port failed (%1); reconnecting").arg(why));
        scheduleReconnect();
    }
}

} // namespace rwp::links
