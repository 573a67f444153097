#include "device/links/serial_link.hpp"

#include <algorithm>

namespace rwp::links {

namespace {

SessionOptions sessionOptions(const SerialLinkOptions& o) {
    SessionOptions s;
    s.heartbeatIntervalMs = o.heartbeatIntervalMs;
    s.livenessTimeoutMs = o.livenessTimeoutMs;
    s.handshakeTimeoutMs = o.handshakeTimeoutMs;
    s.requestTimeoutMs = o.requestTimeoutMs;
    s.requestRetries = o.requestRetries;
    s.statsIntervalMs = o.statsIntervalMs;
    return s;
}

} // namespace

SerialLink::SerialLink(const QString& portPath, const SerialLinkOptions& options, QObject* parent)
    : SessionLink(sessionOptions(options), options.joinTimeoutMs, parent), m_options(options) {
    m_port.path = portPath;
}

SerialLink::SerialLink(const PortInfo& port, const SerialLinkOptions& options, QObject* parent)
    : SessionLink(sessionOptions(options), options.joinTimeoutMs, parent), m_options(options),
      m_port(port) {}

SerialLink::~SerialLink() { close(); }

QString SerialLink::description() const {
    if (!m_port.description.isEmpty()) {
        return QStringLiteral("%1 (%2)").arg(m_port.path, m_port.description);
    }
    return m_port.path;
}

std::unique_ptr<ByteTransport> SerialLink::makeTransport() {
    SerialTransportOptions t;
    t.baudRate = m_options.baudRate;
    t.reconnectIntervalMs = m_options.reconnectIntervalMs;
    t.autoReconnect = m_options.autoReconnect;
    t.serviceIntervalMs = std::max(1, std::min(10, m_options.heartbeatIntervalMs));
    t.readBufferBytes = m_options.readBufferBytes;
    t.writeBacklogBytes = m_options.writeBacklogBytes;
    auto transport = std::make_unique<SerialTransport>(t, m_port);
    m_transport = transport.get();
    return transport;
}

void SerialLink::setPortPath(const QString& path) {
    m_port = PortInfo{};
    m_port.path = path;
    SerialTransport* t = m_transport;
    if (running() && t != nullptr) {
        postToWorker([t, path] { t->setPath(path); });
    }
}

} // namespace rwp::links
