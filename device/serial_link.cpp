#include "device/serial_link.hpp"

#include "core/protocol/protocol.hpp"
#include "device/task_queue.hpp"
#include "device/texts.hpp"

#include <QDateTime>
#include <QElapsedTimer>
#include <QFileInfo>
#include <QMetaObject>
#include <QSerialPort>
#include <QSerialPortInfo>
#include <QTimer>

#include <algorithm>
#include <deque>
#include <map>
#include <cstring>
#include <optional>
#include <random>

namespace rwp::device {

using protocol::MsgId;

Sample sampleFromTelemetry(const protocol::TelemetryMsg& m) {
    Sample s;
    s.t_s = static_cast<double>(m.timeUs) * 1e-6;
    s.tick = m.tick;
    s.alpha = m.alpha;
    s.alphaDot = m.alphaDot;
    s.theta = m.theta;
    s.thetaDot = m.thetaDot;
    s.alphaRef = m.alphaRef;
    s.u = m.u;
    s.uNom = m.uNom;
    s.barrier = m.barrier;
    s.faults = m.faultFlags;
    s.loopTimeUs = m.loopTimeUs;
    s.loopTimeMaxUs = m.loopTimeMaxUs;
    s.paramEpoch = m.paramEpoch;
    s.mode = m.mode;
    s.qpStatus = m.qpStatus;
    s.supervisor = m.supervisorState;
    s.qpIterations = m.qpIterations;
    s.cbfActive = (m.flags & protocol::telemetry_flag::kConstraintActive) != 0;
    s.cbfEnabled = (m.flags & protocol::telemetry_flag::kCbfEnabled) != 0;
    s.referenceActive = (m.flags & protocol::telemetry_flag::kReferenceActive) != 0;
    return s;
}


/// Worker of a SerialLink. Lives in the link's QThread; its QSerialPort and timers are created
/// in start() (connected to QThread::started) and destroyed in shutdown(), on that thread.
class SerialWorker final : public QObject {
    Q_OBJECT
public:
    /// Runs the closures the link posted (see task_queue.hpp).
    Q_INVOKABLE void drainInbox() {
        if (m_inbox != nullptr) {
            m_inbox->runAll();
        }
    }
    TaskQueue* m_inbox = nullptr;

    SerialWorker(const SerialLinkOptions& o, const PortInfo& port) : m_o(o), m_portInfo(port) {}

    void start() {
        m_port = new QSerialPort(this);
        connect(m_port, &QSerialPort::readyRead, this, &SerialWorker::onReadyRead);
        connect(m_port, &QSerialPort::errorOccurred, this, &SerialWorker::onError);
        m_heartbeat = new QTimer(this);
        m_heartbeat->setTimerType(Qt::PreciseTimer);
        connect(m_heartbeat, &QTimer::timeout, this, &SerialWorker::onHeartbeat);
        m_reconnect = new QTimer(this);
        m_reconnect->setSingleShot(true);
        connect(m_reconnect, &QTimer::timeout, this, &SerialWorker::tryOpen);
        m_clock.start();
        m_heartbeat->start(std::max(5, std::min(m_o.heartbeatIntervalMs, 50)));
        m_rng.seed(static_cast<std::uint32_t>(QDateTime::currentMSecsSinceEpoch()));
        tryOpen();
    }

    void shutdown() {
        failAll(QStringLiteral("link closed"));
        if (m_heartbeat != nullptr) {
            m_heartbeat->stop();
        }
        if (m_reconnect != nullptr) {
            m_reconnect->stop();
        }
        if (m_port != nullptr) {
            if (m_port->isOpen()) {
                m_port->close();
            }
            delete m_port;
            m_port = nullptr;
        }
        delete m_heartbeat;
        m_heartbeat = nullptr;
        delete m_reconnect;
        m_reconnect = nullptr;
        thread()->quit();
        if (m_inbox != nullptr) {
            m_inbox->sync(); // last access of this object in the worker thread
        }
    }

    void setPath(const QString& path) {
        m_portInfo = PortInfo{};
        m_portInfo.path = path;
    }

    void writeParams(std::uint32_t requestId, const ParamGroupWrite& group) {
        Request r;
        r.kind = Request::Kind::Params;
        r.requestId = requestId;
        r.group = group;
        r.paramResult.requestId = requestId;
        if (group.isEmpty() || group.size() > protocol::kMaxBatchEntries) {
            r.paramResult.message = QStringLiteral("a group has 1..%1 parameters, not %2")
                                        .arg(protocol::kMaxBatchEntries)
                                        .arg(group.size());
            emit paramWriteDone(requestId, r.paramResult);
            return;
        }
        enqueue(std::move(r), false);
    }

    void command(std::uint32_t requestId, Command c, std::uint32_t arg,
                 const ReferenceProgram& program) {
        Request r;
        r.kind = Request::Kind::Command;
        r.requestId = requestId;
        r.command = c;
        r.arg = arg;
        r.program = program;
        enqueue(std::move(r), c == Command::Disarm);
    }

    void refresh() {
        if (m_state != LinkState::Connected) {
            return;
        }
        for (const protocol::ParamInfo& p : protocol::kParamTable) {
            protocol::ParamGetMsg m;
            m.id = static_cast<std::uint16_t>(p.id);
            m.token = 0;
            send(m);
        }
    }

signals:
    void stateChanged(rwp::device::LinkState state, const QString& reason);
    void identity(const rwp::device::FirmwareIdentity& id);
    void samples(const rwp::device::SampleBatch& batch);
    void stats(const rwp::device::LinkStats& s);
    void paramValue(std::uint16_t id, float value, std::uint16_t epoch, double t_s);
    void paramWriteDone(std::uint32_t requestId, const rwp::device::ParamWriteResult& r);
    void commandDone(std::uint32_t requestId, const rwp::device::CommandOutcome& o);
    void log(int level, const QString& text);

private:
    struct Request {
        enum class Kind : std::uint8_t { Params, Command } kind = Kind::Params;
        enum class Phase : std::uint8_t { Send, Readback } phase = Phase::Send;
        std::uint32_t requestId = 0;
        std::uint16_t token = 0;
        ParamGroupWrite group;
        ReferenceProgram program;
        Command command = Command::Arm;
        std::uint32_t arg = 0;
        int attempts = 0;      ///< frames sent in this phase
        int totalAttempts = 0;
        qint64 deadlineMs = 0;
        ParamWriteResult paramResult;
        std::map<std::uint16_t, bool> readbackPending; ///< id -> still waiting
        bool batchOk = false;
        std::uint32_t appliedTick = 0;
    };

    [[nodiscard]] qint64 nowMs() const { return m_clock.elapsed(); }
    [[nodiscard]] std::uint32_t nowUs() const {
        return static_cast<std::uint32_t>(m_clock.nsecsElapsed() / 1000);
    }

    void setState(LinkState s, const QString& reason) {
        if (s == m_state && reason == m_reason) {
            return;
        }
        m_state = s;
        m_reason = reason;
        emit stateChanged(s, reason);
    }

    QString portLabel() const {
        return m_portInfo.path.isEmpty() ? m_portInfo.serialNumber : m_portInfo.path;
    }

    /// The path to open now: a USB device is looked up by VID/PID/serial number (it may come
    /// back under another name); anything else is used as given.
    QString resolvePath() const {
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

    void tryOpen() {
        if (m_port == nullptr || m_port->isOpen()) {
            return;
        }
        const QString path = resolvePath();
        if (path.isEmpty()) {
            setState(LinkState::Connecting,
                     QStringLiteral("waiting for USB device %1:%2 serial %3")
                         .arg(m_portInfo.vendorId, 4, 16, QLatin1Char('0'))
                         .arg(m_portInfo.productId, 4, 16, QLatin1Char('0'))
                         .arg(m_portInfo.serialNumber));
            scheduleReconnect();
            return;
        }
        // QSerialPort resolves a bare name under /dev; a symlink is opened through (its target
        // may change between attempts, which is what a restarted PTY needs).
        QString target = path;
        const QFileInfo fi(path);
        if (fi.isSymLink()) {
            target = fi.symLinkTarget();
        }
        m_port->setPortName(target);
        if (!m_port->open(QIODevice::ReadWrite)) {
            setState(LinkState::Connecting,
                     QStringLiteral("cannot open %1: %2 (retrying)").arg(path, m_port->errorString()));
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
        m_decoder.reset();
        m_rxSeq.resync();
        m_helloAttempts = 0;
        m_lastValidMs = nowMs();
        m_lastEchoFw = 0;
        setState(LinkState::Handshaking, QStringLiteral("%1 open, waiting for IDENTITY").arg(path));
        sendHello();
    }

    void scheduleReconnect() {
        if (m_reconnect != nullptr && m_o.autoReconnect) {
            m_reconnect->start(std::max(10, m_o.reconnectIntervalMs));
        }
    }

    void closePort(LinkState next, const QString& reason, bool reconnect) {
        if (m_port != nullptr && m_port->isOpen()) {
            m_port->close();
        }
        if (m_port != nullptr) {
            m_port->clearError();
        }
        flushBatch();
        failAll(reason);
        setState(next, reason);
        if (reconnect) {
            m_wasLost = true;
            scheduleReconnect();
        }
    }

    void sendHello() {
        protocol::HelloMsg h;
        h.protocolVersion = protocol::kProtocolVersion;
        m_nonce = static_cast<std::uint32_t>(m_rng());
        h.nonce = m_nonce;
        ++m_helloAttempts;
        m_helloSentMs = nowMs();
        send(h);
    }

    template <typename Msg> bool send(const Msg& m) {
        if (m_port == nullptr || !m_port->isOpen()) {
            return false;
        }
        std::uint8_t buf[protocol::kMaxWireFrame];
        const std::size_t n = protocol::encodeMessage(m, m_txSeq.peek(), buf, sizeof(buf));
        if (n == 0) {
            return false;
        }
        if (m_port->bytesToWrite() + static_cast<qint64>(n) > m_o.writeBacklogBytes) {
            ++m_stats.writeDropped; // dropped whole; the sequence number is not consumed
            return false;
        }
        if (m_port->write(reinterpret_cast<const char*>(buf), static_cast<qint64>(n)) !=
            static_cast<qint64>(n)) {
            ++m_stats.writeDropped;
            return false;
        }
        m_txSeq.advance();
        return true;
    }

    void onError(QSerialPort::SerialPortError e) {
        if (e == QSerialPort::NoError || m_port == nullptr) {
            return;
        }
        if (e == QSerialPort::ResourceError || e == QSerialPort::PermissionError ||
            e == QSerialPort::DeviceNotFoundError) {
            if (m_port->isOpen()) {
                const QString why = QStringLiteral("%1: %2").arg(m_openPath, m_port->errorString());
                closePort(LinkState::Lost, QStringLiteral("port failed (%1); reconnecting").arg(why),
                          true);
            }
        }
    }

    void onReadyRead() {
        if (m_port == nullptr) {
            return;
        }
        const QByteArray data = m_port->readAll();
        m_stats.bytesReceived += static_cast<std::uint64_t>(data.size());
        const auto before = m_decoder.stats().rejected();
        m_decoder.feed(reinterpret_cast<const std::uint8_t*>(data.constData()),
                       static_cast<std::size_t>(data.size()),
                       [this](const protocol::FrameView& f) { handleFrame(f); });
        m_stats.badFrames += m_decoder.stats().rejected() - before;
        flushBatch();
    }

    void flushBatch() {
        if (!m_batch.isEmpty()) {
            // hand the buffer over instead of sharing it: the worker never writes into memory
            // the GUI thread may still be reading (Qt's detach check is a relaxed load)
            SampleBatch out;
            out.swap(m_batch);
            m_batch.reserve(64);
            emit samples(out);
        }
    }

    [[nodiscard]] double tickToTime(std::uint32_t tick) const {
        if (!m_haveLastSample) {
            return -1.0;
        }
        const auto dt = static_cast<std::int32_t>(tick - m_lastSample.tick);
        return m_lastSample.t_s + static_cast<double>(dt) * m_periodS;
    }

    void handleFrame(const protocol::FrameView& f) {
        ++m_stats.framesReceived;
        m_lastValidMs = nowMs();
        const std::uint32_t lost = m_rxSeq.update(f.seq);
        m_stats.lostBySeqGap += lost;
        m_stats.staleFrames = m_rxSeq.stale();
        switch (f.id) {
        case MsgId::Identity: {
            protocol::IdentityMsg m;
            if (protocol::decodeMessage(f, m)) {
                onIdentity(m);
            }
            break;
        }
        case MsgId::Telemetry: {
            protocol::TelemetryMsg m;
            if (protocol::decodeMessage(f, m) && m_state == LinkState::Connected) {
                onTelemetry(m);
            }
            break;
        }
        case MsgId::Heartbeat: {
            protocol::HeartbeatMsg m;
            if (protocol::decodeMessage(f, m)) {
                m_lastEchoFw = m.timeUs;
                if (m.echoUs != 0) {
                    const double rtt = static_cast<double>(nowUs() - m.echoUs) * 1e-3;
                    if (rtt >= 0.0 && rtt < 10000.0) {
                        m_stats.rttMs = rtt;
                        m_stats.rttMaxMs = std::max(m_stats.rttMaxMs, rtt);
                    }
                }
            }
            break;
        }
        case MsgId::Stats: {
            protocol::StatsMsg m;
            if (protocol::decodeMessage(f, m)) {
                m_stats.firmwareTxDropped = m.txDropped;
                m_stats.firmwareRxBad = std::uint64_t{m.rxBadCrc} + m.rxBadLength + m.rxUnknownId +
                                        m.rxOverflow + m.rxCobsError;
                m_stats.firmwareLoopOverruns = m.loopOverruns;
            }
            break;
        }
        case MsgId::Log: {
            protocol::LogMsg m;
            if (protocol::decodeMessage(f, m)) {
                emit log(static_cast<int>(m.level),
                         QString::fromLatin1(m.text.data(), m.textLength));
            }
            break;
        }
        case MsgId::ParamValue: {
            protocol::ParamValueMsg m;
            if (protocol::decodeMessage(f, m)) {
                onParamValue(m);
            }
            break;
        }
        case MsgId::ParamBatchAck: {
            protocol::ParamBatchAckMsg m;
            if (protocol::decodeMessage(f, m)) {
                onBatchAck(m);
            }
            break;
        }
        case MsgId::CommandAck: {
            protocol::CommandAckMsg m;
            if (protocol::decodeMessage(f, m)) {
                onCommandAck(m);
            }
            break;
        }
        default:
            break;
        }
    }

    void onIdentity(const protocol::IdentityMsg& m) {
        if (m_state != LinkState::Handshaking || m.nonce != m_nonce) {
            return;
        }
        FirmwareIdentity id;
        id.valid = true;
        std::size_t len = 0;
        while (len < m.name.size() && m.name[len] != '\0') {
            ++len;
        }
        id.name = QString::fromLatin1(m.name.data(), static_cast<qsizetype>(len));
        id.major = m.fwMajor;
        id.minor = m.fwMinor;
        id.patch = m.fwPatch;
        id.target = m.target;
        id.protocolVersion = m.protocolVersion;
        id.paramCount = m.paramCount;
        id.schemaHash = m.schemaHash;
        id.paramHash = m.paramHash;
        const protocol::CompatibilityReport rep = protocol::checkCompatible(m);
        if (!rep.ok()) {
            char buf[200];
            (void)protocol::formatCompatibility(rep, buf, sizeof(buf));
            const QString why = QStringLiteral("%1 (%2 %3 on %4)")
                                    .arg(QString::fromLatin1(buf), id.name, id.versionString(),
                                         m_openPath);
            id.valid = false;
            emit identity(id);
            // refused: no reconnect (the same firmware would be refused again)
            closePort(LinkState::VersionMismatch, why, false);
            return;
        }
        emit identity(id);
        if (m_wasLost) {
            ++m_stats.reconnects;
            m_wasLost = false;
        }
        m_haveLastSample = false;
        setState(LinkState::Connected,
                 QStringLiteral("connected to %1 on %2").arg(id.summary(), m_openPath));
        refresh();
        requestStats();
        pump();
    }

    void onTelemetry(const protocol::TelemetryMsg& m) {
        const Sample s = sampleFromTelemetry(m);
        if (m_haveLastSample && s.tick != m_lastSample.tick) {
            const auto dticks = static_cast<std::int32_t>(s.tick - m_lastSample.tick);
            if (dticks > 0) {
                m_periodS = (s.t_s - m_lastSample.t_s) / dticks;
            }
        }
        m_lastSample = s;
        m_haveLastSample = true;
        m_stats.loopTimeUs = m.loopTimeUs;
        m_stats.loopTimeMaxUs = std::max(m_stats.loopTimeMaxUs, static_cast<double>(m.loopTimeMaxUs));
        ++m_stats.samples;
        ++m_rateCount;
        m_batch.push_back(s);
    }

    void onParamValue(const protocol::ParamValueMsg& m) {
        const protocol::ParamInfo* info = protocol::findParam(m.id);
        const bool ownReadback = m_current && m_current->kind == Request::Kind::Params &&
                                 m_current->phase == Request::Phase::Readback &&
                                 m.token == m_current->token && m_current->batchOk;
        if (info != nullptr && !ownReadback) {
            // value in force (also when a write was refused: the old value stays); the readback
            // of an applied group is published by finishParams() with the time it took effect
            emit paramValue(m.id, m.value, m.paramEpoch, -1.0);
        }
        if (m_current && m_current->kind == Request::Kind::Params &&
            m_current->phase == Request::Phase::Readback && m.token == m_current->token) {
            auto it = m_current->readbackPending.find(m.id);
            if (it != m_current->readbackPending.end() && it->second) {
                it->second = false;
                for (ParamResult& r : m_current->paramResult.results) {
                    if (r.id == m.id) {
                        r.inForce = m.value;
                        r.haveInForce = true;
                        if (m.status != protocol::ParamStatus::Ok && r.status == protocol::ParamStatus::Ok) {
                            r.status = m.status;
                            r.error = paramStatusText(m.status, info);
                        }
                    }
                }
                const bool done = std::none_of(m_current->readbackPending.begin(),
                                               m_current->readbackPending.end(),
                                               [](const auto& kv) { return kv.second; });
                if (done) {
                    finishParams();
                }
            }
        }
    }

    void onBatchAck(const protocol::ParamBatchAckMsg& m) {
        if (!m_current || m_current->kind != Request::Kind::Params ||
            m_current->phase != Request::Phase::Send || m.token != m_current->token) {
            return;
        }
        Request& r = *m_current;
        if (m.status == protocol::ParamStatus::Busy && r.attempts <= m_o.requestRetries) {
            r.deadlineMs = nowMs() + 5; // the mailbox is busy for a tick: resend shortly
            return;
        }
        r.batchOk = m.status == protocol::ParamStatus::Ok;
        r.appliedTick = m.tick;
        ParamWriteResult& pr = r.paramResult;
        pr.results.clear();
        for (qsizetype i = 0; i < r.group.size(); ++i) {
            ParamResult x;
            x.id = r.group[i].id;
            x.requested = r.group[i].value;
            if (!r.batchOk) {
                const bool culprit = static_cast<std::size_t>(i) == m.failedIndex ||
                                     (m.failedIndex == 0xFF && x.id == m.failedId);
                x.status = culprit ? m.status : protocol::ParamStatus::BadBatch;
                x.error = paramStatusText(x.status, protocol::findParam(x.id));
            }
            pr.results.push_back(x);
        }
        if (r.batchOk) {
            pr.appliedAt_s = tickToTime(m.tick);
            pr.message = QStringLiteral("applied");
        } else {
            const protocol::ParamInfo* info = protocol::findParam(m.failedId);
            pr.message = QStringLiteral("%1: %2").arg(
                info != nullptr ? QString::fromLatin1(info->name)
                                : QStringLiteral("id %1").arg(m.failedId),
                paramStatusText(m.status, info));
        }
        // read back every parameter of the group: the values in force decide
        r.phase = Request::Phase::Readback;
        r.attempts = 0;
        r.readbackPending.clear();
        for (const ParamWrite& w : r.group) {
            if (protocol::findParam(w.id) != nullptr) {
                r.readbackPending[w.id] = true;
            }
        }
        if (r.readbackPending.empty()) {
            finishParams();
            return;
        }
        sendCurrent();
    }

    void finishParams() {
        Request r = std::move(*m_current);
        m_current.reset();
        ParamWriteResult& pr = r.paramResult;
        pr.attempts = r.totalAttempts;
        pr.ok = r.batchOk;
        for (ParamResult& x : pr.results) {
            if (r.batchOk && x.haveInForce && std::memcmp(&x.inForce, &x.requested, sizeof(float)) != 0 &&
                x.status == protocol::ParamStatus::Ok) {
                x.error = QStringLiteral("readback %1 differs from the requested %2")
                              .arg(static_cast<double>(x.inForce))
                              .arg(static_cast<double>(x.requested));
                pr.ok = false;
            }
            if (r.batchOk && x.haveInForce) {
                emit paramValue(x.id, x.inForce, m_lastSample.paramEpoch, pr.appliedAt_s);
            }
        }
        emit paramWriteDone(r.requestId, pr);
        pump();
    }

    void onCommandAck(const protocol::CommandAckMsg& m) {
        if (!m_current || m_current->kind != Request::Kind::Command || m.token != m_current->token) {
            return;
        }
        if (m.result == protocol::CommandResult::Busy &&
            m_current->attempts <= m_o.requestRetries) {
            m_current->deadlineMs = nowMs() + 5;
            return;
        }
        Request r = std::move(*m_current);
        m_current.reset();
        CommandOutcome o;
        o.requestId = r.requestId;
        o.command = r.command;
        o.result = m.result;
        o.attempts = r.totalAttempts;
        o.faults = m.faultFlags;
        o.state = m.state;
        o.mode = m.mode;
        o.at_s = tickToTime(m.tick);
        o.message = commandResultText(m.result);
        if (r.command == Command::SetMode && m.result == protocol::CommandResult::Ok) {
            emit paramValue(static_cast<std::uint16_t>(protocol::ParamId::Mode),
                            static_cast<float>(m.mode), m_lastSample.paramEpoch, o.at_s);
        }
        emit commandDone(r.requestId, o);
        pump();
    }

    void enqueue(Request&& r, bool front) {
        if (front) {
            m_queue.push_front(std::move(r));
        } else {
            m_queue.push_back(std::move(r));
        }
        pump();
    }

    /// Start the next request if none is in flight (the firmware has a one-slot mailbox).
    void pump() {
        if (m_current || m_queue.empty() || m_state != LinkState::Connected) {
            return;
        }
        m_current = std::move(m_queue.front());
        m_queue.pop_front();
        m_current->token = nextToken();
        m_current->phase = Request::Phase::Send;
        m_current->attempts = 0;
        sendCurrent();
    }

    std::uint16_t nextToken() {
        m_token = static_cast<std::uint16_t>(m_token + 1u);
        if (m_token == 0) {
            m_token = 1;
        }
        return m_token;
    }

    void sendCurrent() {
        Request& r = *m_current;
        ++r.attempts;
        ++r.totalAttempts;
        r.deadlineMs = nowMs() + m_o.requestTimeoutMs;
        if (r.kind == Request::Kind::Params) {
            if (r.phase == Request::Phase::Send) {
                protocol::ParamBatchMsg m;
                m.token = r.token;
                m.count = static_cast<std::uint8_t>(r.group.size());
                for (qsizetype i = 0; i < r.group.size(); ++i) {
                    m.entries[static_cast<std::size_t>(i)] = {r.group[i].id, r.group[i].value};
                }
                (void)send(m);
            } else {
                for (const auto& kv : r.readbackPending) {
                    if (kv.second) {
                        protocol::ParamGetMsg m;
                        m.id = kv.first;
                        m.token = r.token;
                        (void)send(m);
                    }
                }
            }
            return;
        }
        switch (r.command) {
        case Command::SetMode: {
            protocol::ModeSetMsg m;
            m.token = r.token;
            m.mode = static_cast<protocol::ControlMode>(r.arg);
            (void)send(m);
            break;
        }
        case Command::SetReference: {
            protocol::ReferenceProgramMsg m = r.program.toMessage();
            m.token = r.token;
            (void)send(m);
            break;
        }
        case Command::Arm: {
            protocol::ArmMsg m;
            m.token = r.token;
            (void)send(m);
            break;
        }
        case Command::Disarm: {
            protocol::DisarmMsg m;
            m.token = r.token;
            (void)send(m);
            break;
        }
        case Command::ClearFault: {
            protocol::ClearFaultMsg m;
            m.token = r.token;
            m.mask = r.arg;
            (void)send(m);
            break;
        }
        }
    }

    void checkTimeouts() {
        if (!m_current || nowMs() < m_current->deadlineMs) {
            return;
        }
        if (m_current->attempts <= m_o.requestRetries) {
            sendCurrent();
            return;
        }
        Request r = std::move(*m_current);
        m_current.reset();
        failRequest(r, QStringLiteral("no answer after %1 attempts").arg(r.totalAttempts), true);
        pump();
    }

    void failRequest(Request& r, const QString& why, bool timedOut) {
        if (r.kind == Request::Kind::Params) {
            ParamWriteResult& pr = r.paramResult;
            pr.requestId = r.requestId;
            pr.ok = false;
            pr.timedOut = timedOut;
            pr.attempts = r.totalAttempts;
            if (r.phase == Request::Phase::Readback && r.batchOk) {
                pr.message = QStringLiteral("applied, but %1 for the readback").arg(why);
            } else {
                pr.message = why;
            }
            if (pr.results.isEmpty()) {
                for (const ParamWrite& w : r.group) {
                    ParamResult x;
                    x.id = w.id;
                    x.requested = w.value;
                    x.status = protocol::ParamStatus::Ok;
                    x.error = why;
                    pr.results.push_back(x);
                }
            }
            for (ParamResult& x : pr.results) {
                if (!x.haveInForce && x.error.isEmpty()) {
                    x.error = QStringLiteral("no readback");
                }
            }
            emit paramWriteDone(r.requestId, pr);
        } else {
            CommandOutcome o;
            o.requestId = r.requestId;
            o.command = r.command;
            o.timedOut = timedOut;
            o.attempts = r.totalAttempts;
            o.result = protocol::CommandResult::NotAllowedInState;
            o.message = why;
            emit commandDone(r.requestId, o);
        }
    }

    void failAll(const QString& why) {
        if (m_current) {
            Request r = std::move(*m_current);
            m_current.reset();
            failRequest(r, why, false);
        }
        while (!m_queue.empty()) {
            Request r = std::move(m_queue.front());
            m_queue.pop_front();
            failRequest(r, why, false);
        }
    }

    void requestStats() {
        protocol::StatsRequestMsg m;
        m.token = nextToken();
        (void)send(m);
        m_lastStatsMs = nowMs();
    }

    void onHeartbeat() {
        const qint64 now = nowMs();
        const bool open = m_port != nullptr && m_port->isOpen();
        if (open) {
            protocol::HeartbeatMsg hb;
            hb.timeUs = nowUs();
            if (hb.timeUs == 0) {
                hb.timeUs = 1;
            }
            hb.echoUs = m_lastEchoFw;
            (void)send(hb);
        }
        if (m_state == LinkState::Handshaking && open) {
            if (now - m_helloSentMs >= m_o.handshakeTimeoutMs) {
                if (m_helloAttempts >= 3) {
                    closePort(LinkState::Connecting,
                              QStringLiteral("no IDENTITY from %1 after %2 HELLOs (retrying)")
                                  .arg(m_openPath)
                                  .arg(m_helloAttempts),
                              true);
                } else {
                    sendHello();
                }
            }
        } else if (m_state == LinkState::Connected && open) {
            if (now - m_lastValidMs > m_o.livenessTimeoutMs) {
                closePort(LinkState::Lost,
                          QStringLiteral("no valid frame from %1 for %2 ms; reconnecting")
                              .arg(m_openPath)
                              .arg(now - m_lastValidMs),
                          true);
            } else {
                checkTimeouts();
                if (now - m_lastStatsMs >= m_o.statsIntervalMs) {
                    requestStats();
                }
            }
        }
        // statistics for the polling GUI (a few times per second, never per frame)
        if (now - m_lastPublishMs >= 100) {
            m_rateWindow.push_back({now, m_rateCount});
            m_rateCount = 0;
            while (!m_rateWindow.empty() && m_rateWindow.front().first <= now - 1000) {
                m_rateWindow.pop_front();
            }
            std::uint64_t n = 0;
            for (const auto& e : m_rateWindow) {
                n += e.second;
            }
            m_stats.framesPerSecond = static_cast<double>(n);
            m_stats.lastFrameAgeMs = m_stats.framesReceived > 0
                                         ? static_cast<double>(now - m_lastValidMs)
                                         : -1.0;
            m_lastPublishMs = now;
            emit stats(m_stats);
        }
    }

    SerialLinkOptions m_o;
    PortInfo m_portInfo;
    QSerialPort* m_port = nullptr;
    QTimer* m_heartbeat = nullptr;
    QTimer* m_reconnect = nullptr;
    QElapsedTimer m_clock;
    std::mt19937 m_rng;
    QString m_openPath;
    LinkState m_state = LinkState::Disconnected;
    QString m_reason;
    bool m_wasLost = false;

    protocol::FrameDecoder m_decoder;
    protocol::SeqTracker m_rxSeq;
    protocol::SeqCounter m_txSeq;
    std::uint32_t m_nonce = 0;
    int m_helloAttempts = 0;
    qint64 m_helloSentMs = 0;
    qint64 m_lastValidMs = 0;
    qint64 m_lastStatsMs = 0;
    qint64 m_lastPublishMs = 0;
    std::uint32_t m_lastEchoFw = 0;
    std::uint16_t m_token = 0;

    SampleBatch m_batch;
    Sample m_lastSample{};
    bool m_haveLastSample = false;
    double m_periodS = 0.001;

    std::optional<Request> m_current;
    std::deque<Request> m_queue;

    LinkStats m_stats{};
    std::uint64_t m_rateCount = 0;
    std::deque<std::pair<qint64, std::uint64_t>> m_rateWindow;
};

// ---------------------------------------------------------------------------------------------

SerialLink::SerialLink(const QString& portPath, const SerialLinkOptions& options, QObject* parent)
    : Link(parent), m_options(options) {
    m_port.path = portPath;
}

SerialLink::SerialLink(const PortInfo& port, const SerialLinkOptions& options, QObject* parent)
    : Link(parent), m_options(options), m_port(port) {}

SerialLink::~SerialLink() { stopThread(); }

QString SerialLink::description() const {
    if (!m_port.description.isEmpty()) {
        return QStringLiteral("%1 (%2)").arg(m_port.path, m_port.description);
    }
    return m_port.path;
}

void SerialLink::open() {
    if (m_thread != nullptr) {
        return;
    }
    startThread();
}

void SerialLink::close() {
    stopThread();
    setState(LinkState::Disconnected, QStringLiteral("closed"));
}

void SerialLink::setPortPath(const QString& path) {
    m_port = PortInfo{};
    m_port.path = path;
    if (m_worker != nullptr) {
        SerialWorker* w = m_worker;
        m_toWorker->post([w, path] { w->setPath(path); }, w, "drainInbox");
    }
}

void SerialLink::startThread() {
    m_thread = new QThread();
    m_thread->setObjectName(QStringLiteral("rwp-serial"));
    m_toWorker = std::make_unique<TaskQueue>();
    m_toLink = std::make_unique<TaskQueue>();
    m_worker = new SerialWorker(m_options, m_port);
    m_worker->m_inbox = m_toWorker.get();
    m_worker->moveToThread(m_thread);
    // the QSerialPort and the timers are created in the worker's thread, in start()
    connect(m_thread, &QThread::started, m_worker, &SerialWorker::start);
    // Worker signals run these lambdas in the worker thread (direct); they hand the payload over
    // through m_toLink, which drainWorker() runs in this thread (task_queue.hpp).
    TaskQueue* q = m_toLink.get();
    connect(m_worker, &SerialWorker::stateChanged, m_worker,
            [this, q](LinkState s, const QString& why) {
                q->post([this, s, why] { onWorkerState(s, why); }, this, "drainWorker");
            }, Qt::DirectConnection);
    connect(m_worker, &SerialWorker::identity, m_worker,
            [this, q](const FirmwareIdentity& i) {
                q->post([this, i] { onWorkerIdentity(i); }, this, "drainWorker");
            }, Qt::DirectConnection);
    connect(m_worker, &SerialWorker::samples, m_worker,
            [this, q](const SampleBatch& b) {
                q->post([this, b] { onWorkerSamples(b); }, this, "drainWorker");
            }, Qt::DirectConnection);
    connect(m_worker, &SerialWorker::stats, m_worker,
            [this, q](const LinkStats& st) {
                q->post([this, st] { setStats(st); }, this, "drainWorker");
            }, Qt::DirectConnection);
    connect(m_worker, &SerialWorker::paramValue, m_worker,
            [this, q](std::uint16_t pid, float value, std::uint16_t e, double t) {
                q->post([this, pid, value, e, t] { onWorkerParam(pid, value, e, t); }, this, "drainWorker");
            }, Qt::DirectConnection);
    connect(m_worker, &SerialWorker::paramWriteDone, m_worker,
            [this, q](std::uint32_t rid, const ParamWriteResult& r) {
                q->post([this, rid, r] { onWorkerParamWrite(rid, r); }, this, "drainWorker");
            }, Qt::DirectConnection);
    connect(m_worker, &SerialWorker::commandDone, m_worker,
            [this, q](std::uint32_t rid, const CommandOutcome& o) {
                q->post([this, rid, o] { onWorkerCommand(rid, o); }, this, "drainWorker");
            }, Qt::DirectConnection);
    connect(m_worker, &SerialWorker::log, m_worker,
            [this, q](int level, const QString& text) {
                q->post([this, level, text] { onWorkerLog(level, text); }, this, "drainWorker");
            }, Qt::DirectConnection);
    setState(LinkState::Connecting, QStringLiteral("opening %1").arg(m_port.path));
    m_thread->start();
}

void SerialLink::stopThread() {
    if (m_thread == nullptr) {
        return;
    }
    SerialWorker* w = m_worker;
    m_toWorker->post([w] { w->shutdown(); }, w, "drainInbox");
    if (!m_thread->wait(static_cast<unsigned long>(m_options.joinTimeoutMs))) {
        qWarning("SerialLink: worker thread did not stop within %d ms", m_options.joinTimeoutMs);
        m_thread->quit();
        if (!m_thread->wait(static_cast<unsigned long>(m_options.joinTimeoutMs))) {
            // never block the GUI forever: leak the stuck thread rather than hang
            m_worker = nullptr;
            m_thread = nullptr;
            return;
        }
    }
    m_toWorker->sync(); // pairs with the worker's last action (see TaskQueue::sync)
    delete m_worker;
    m_worker = nullptr;
    delete m_thread;
    m_thread = nullptr;
    drainWorker(); // results still in flight (failed requests of close()) are delivered
    m_toWorker->clear();
}

void SerialLink::drainWorker() {
    if (m_toLink) {
        m_toLink->runAll();
    }
}

std::uint32_t SerialLink::writeParams(const ParamGroupWrite& group) {
    const std::uint32_t id = nextRequestId();
    if (m_worker == nullptr) {
        ParamWriteResult r;
        r.requestId = id;
        r.message = QStringLiteral("not connected");
        QMetaObject::invokeMethod(this, [this, id, r] { emit paramWriteFinished(id, r); },
                                  Qt::QueuedConnection);
        return id;
    }
    SerialWorker* w = m_worker;
    m_toWorker->post([w, id, group] { w->writeParams(id, group); }, w, "drainInbox");
    return id;
}

void SerialLink::refreshParams() {
    if (m_worker != nullptr) {
        SerialWorker* w = m_worker;
        m_toWorker->post([w] { w->refresh(); }, w, "drainInbox");
    }
}

namespace {
std::uint32_t serialCommand(SerialLink* self, SerialWorker* w, TaskQueue* q, std::uint32_t id, Command c,
                            std::uint32_t arg, const ReferenceProgram& prog) {
    if (w == nullptr) {
        CommandOutcome o;
        o.requestId = id;
        o.command = c;
        o.result = protocol::CommandResult::NotAllowedInState;
        o.message = QStringLiteral("not connected");
        QMetaObject::invokeMethod(self, [self, id, o] { emit self->commandFinished(id, o); },
                                  Qt::QueuedConnection);
        return id;
    }
    q->post([w, id, c, arg, prog] { w->command(id, c, arg, prog); }, w, "drainInbox");
    return id;
}
} // namespace

std::uint32_t SerialLink::setMode(protocol::ControlMode mode) {
    return serialCommand(this, m_worker, m_toWorker.get(), nextRequestId(), Command::SetMode,
                         static_cast<std::uint32_t>(mode), {});
}
std::uint32_t SerialLink::setReference(const ReferenceProgram& program) {
    return serialCommand(this, m_worker, m_toWorker.get(), nextRequestId(), Command::SetReference, 0, program);
}
std::uint32_t SerialLink::arm() {
    return serialCommand(this, m_worker, m_toWorker.get(), nextRequestId(), Command::Arm, 0, {});
}
std::uint32_t SerialLink::disarm() {
    return serialCommand(this, m_worker, m_toWorker.get(), nextRequestId(), Command::Disarm, 0, {});
}
std::uint32_t SerialLink::clearFault(std::uint32_t mask) {
    return serialCommand(this, m_worker, m_toWorker.get(), nextRequestId(), Command::ClearFault, mask, {});
}

void SerialLink::onWorkerState(LinkState state, const QString& reason) {
    if (m_worker == nullptr) {
        return;
    }
    setState(state, reason);
}

void SerialLink::onWorkerIdentity(const FirmwareIdentity& identity) { setIdentity(identity); }

void SerialLink::onWorkerSamples(const SampleBatch& batch) {
    if (m_worker == nullptr || batch.isEmpty()) {
        return;
    }
    setLastSampleTime(batch.back().t_s);
    emit samplesReady(batch);
}

void SerialLink::onWorkerParam(std::uint16_t id, float value, std::uint16_t epoch, double t_s) {
    setParamValue(id, value, epoch, t_s);
}

void SerialLink::onWorkerParamWrite(std::uint32_t requestId, const ParamWriteResult& r) {
    emit paramWriteFinished(requestId, r);
}

void SerialLink::onWorkerCommand(std::uint32_t requestId, const CommandOutcome& o) {
    emit commandFinished(requestId, o);
}

void SerialLink::onWorkerLog(int level, const QString& text) { emit logMessage(level, text); }

} // namespace rwp::device

#include "serial_link.moc"
