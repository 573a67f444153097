// ProtocolSession (protocol_session.hpp): the connection (transport events, handshake, the
// same-board check), the service tick, statistics and telemetry. The requests (parameter
// writes and readbacks, commands, retries, timeouts) are in protocol_session_requests.cpp.
#include "device/links/protocol_session.hpp"

#include "device/links/task_queue.hpp"
#include "device/links/texts.hpp"

#include <QDateTime>
#include <QThread>

#include <algorithm>
#include <cstring>

namespace rwp::links {

using protocol::MsgId;

recording::Sample sampleFromTelemetry(const protocol::TelemetryMsg& m) {
    recording::Sample s;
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
    s.alphaMeasured = m.alphaMeasured;
    s.alphaDotMeasured = m.alphaDotMeasured;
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

ProtocolSession::ProtocolSession(const SessionOptions& options,
                                 std::unique_ptr<ByteTransport> transport)
    : m_o(options), m_transport(std::move(transport)) {
    m_rng = options.nonceSeed != 0
                ? options.nonceSeed
                : static_cast<std::uint32_t>(QDateTime::currentMSecsSinceEpoch()) | 1U;
    m_batch.reserve(64);
}

ProtocolSession::~ProtocolSession() = default;

void ProtocolSession::drainInbox() {
    if (inbox != nullptr) {
        inbox->runAll();
    }
}

void ProtocolSession::start() {
    m_transport->start(*this);
    emit running();
}

void ProtocolSession::shutdown() {
    failAll(QStringLiteral("link closed"));
    m_stopped = true;
    m_open = false;
    m_transport->stop();
    thread()->quit();
    if (inbox != nullptr) {
        inbox->sync(); // last access of this object in the worker thread
    }
}

void ProtocolSession::setState(LinkState s, const QString& reason) {
    if (s == m_state && reason == m_reason) {
        return;
    }
    m_state = s;
    m_reason = reason;
    emit stateChanged(s, reason);
}

void ProtocolSession::dropConnection(LinkState next, const QString& reason, bool reconnect) {
    rememberBoard();
    m_open = false;
    flushBatch();
    failAll(reason);
    setState(next, reason);
    if (reconnect) {
        m_wasLost = true;
    }
    m_transport->disconnect(reconnect);
}

void ProtocolSession::transportOpened(const QString& where) {
    if (m_stopped) {
        return;
    }
    m_open = true;
    m_where = where;
    m_decoder.reset();
    m_rxSeq.resync();
    m_lostSinceSample = 0; // a new connection: nothing is missing yet
    m_badAtLastSample = m_stats.badFrames;
    m_helloAttempts = 0;
    m_last.valid = nowUs();
    m_lastEchoFw = 0;
    setState(LinkState::Handshaking, QStringLiteral("%1 open, waiting for IDENTITY").arg(where));
    sendHello();
}

void ProtocolSession::transportWaiting(const QString& reason) {
    if (!m_stopped) {
        setState(LinkState::Connecting, reason);
    }
}

void ProtocolSession::transportFailed(const QString& reason) {
    if (m_stopped) {
        return;
    }
    rememberBoard();
    m_open = false;
    flushBatch();
    failAll(reason);
    m_wasLost = true;
    setState(LinkState::Lost, reason);
}

void ProtocolSession::bytesReceived(const std::uint8_t* data, std::size_t n) {
    if (!m_open) {
        return;
    }
    m_stats.bytesReceived += n;
    const auto before = m_decoder.stats().rejected();
    m_decoder.feed(data, n, [this](const protocol::FrameView& f) { handleFrame(f); });
    m_stats.badFrames += m_decoder.stats().rejected() - before;
}

void ProtocolSession::sendHello() {
    protocol::HelloMsg h;
    h.protocolVersion = protocol::kProtocolVersion;
    m_rng ^= m_rng << 13; // xorshift32: a fresh nonce per HELLO
    m_rng ^= m_rng >> 17;
    m_rng ^= m_rng << 5;
    m_nonce = m_rng;
    h.nonce = m_nonce;
    ++m_helloAttempts;
    m_last.hello = nowUs();
    (void)send(h);
}

bool ProtocolSession::writeFrame(const std::uint8_t* frame, std::size_t n) {
    if (!m_transport->write(frame, n)) {
        ++m_stats.writeDropped; // dropped whole; the sequence number is not consumed
        return false;
    }
    m_txSeq.advance();
    return true;
}

void ProtocolSession::requestStats() {
    protocol::StatsRequestMsg m;
    m.token = nextToken();
    (void)send(m);
    m_last.stats = nowUs();
}

void ProtocolSession::service() {
    if (m_stopped) {
        return;
    }
    const std::uint64_t now = nowUs();
    if (m_open && now - m_last.heartbeat >= ms(m_o.heartbeatIntervalMs)) {
        protocol::HeartbeatMsg hb;
        hb.timeUs = static_cast<std::uint32_t>(now);
        if (hb.timeUs == 0) {
            hb.timeUs = 1;
        }
        hb.echoUs = m_lastEchoFw;
        (void)send(hb);
        m_last.heartbeat = now;
    }
    if (m_state == LinkState::Handshaking && m_open) {
        if (now - m_last.hello >= ms(m_o.handshakeTimeoutMs)) {
            if (m_helloAttempts >= m_o.handshakeAttempts) {
                dropConnection(LinkState::Connecting,
                               QStringLiteral("no IDENTITY from %1 after %2 HELLOs (retrying)")
                                   .arg(m_where)
                                   .arg(m_helloAttempts),
                               true);
            } else {
                sendHello();
            }
        }
    } else if (m_state == LinkState::Connected && m_open) {
        if (now - m_last.valid > ms(m_o.livenessTimeoutMs)) {
            dropConnection(LinkState::Lost,
                           QStringLiteral("no valid frame from %1 for %2 ms; reconnecting")
                               .arg(m_where)
                               .arg((now - m_last.valid) / 1000U),
                           true);
        } else {
            checkTimeouts();
            if (m_hashToken != 0 && now - m_hashSentUs >= ms(m_o.requestTimeoutMs)) {
                if (m_hashAttempts <= m_o.requestRetries) {
                    requestBootFlag();
                } else {
                    m_hashToken = 0; // the boot flag stays unknown
                }
            }
            if (now - m_last.stats >= ms(m_o.statsIntervalMs)) {
                requestStats();
            }
        }
    }
    if (now - m_last.publish >= 100000U) {
        publishStats();
    }
}

void ProtocolSession::flushSamples() { flushBatch(); }

/// Statistics for the polling GUI (every 100 ms of the session clock, never per frame).
void ProtocolSession::publishStats() {
    const std::uint64_t now = nowUs();
    m_rateWindow.push_back({now, m_rateCount});
    m_rateCount = 0;
    while (!m_rateWindow.empty() && m_rateWindow.front().first + 1000000U <= now) {
        m_rateWindow.pop_front();
    }
    std::uint64_t n = 0;
    for (const auto& e : m_rateWindow) {
        n += e.second;
    }
    m_stats.framesPerSecond = static_cast<double>(n);
    m_stats.lastFrameAgeMs =
        m_stats.framesReceived > 0 ? static_cast<double>(now - m_last.valid) * 1e-3 : -1.0;
    m_stats.readOverflows = m_transport->readOverflows();
    m_last.publish = now;
    emit stats(m_stats);
}

double ProtocolSession::tickToTime(std::uint32_t tick) const {
    if (!m_haveLastSample) {
        return -1.0;
    }
    const auto dt = static_cast<std::int32_t>(tick - m_lastSample.tick);
    return m_lastSample.t_s + static_cast<double>(dt) * m_periodS;
}

void ProtocolSession::handleFrame(const protocol::FrameView& f) {
    ++m_stats.framesReceived;
    m_last.valid = nowUs();
    const std::uint32_t lost = m_rxSeq.update(f.seq);
    m_stats.lostBySeqGap += lost;
    m_lostSinceSample += lost; // the next telemetry sample says so (Sample::lostBefore)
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
                const double rtt = static_cast<double>(static_cast<std::uint32_t>(nowUs()) - m.echoUs) * 1e-3;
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
            m_stats.firmware = m;
            m_stats.haveFirmwareStats = true;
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
    case MsgId::ParamHash: {
        protocol::ParamHashMsg m;
        if (protocol::decodeMessage(f, m)) {
            onParamHash(m);
        }
        break;
    }
    default:
        break;
    }
}

void ProtocolSession::onIdentity(const protocol::IdentityMsg& m) {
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
                                     m_where);
        id.valid = false;
        emit identity(id);
        // refused: no reconnect (the same firmware would be refused again)
        dropConnection(LinkState::VersionMismatch, why, false);
        return;
    }
    const bool sameFirmware = id.name == m_before.identity.name && id.major == m_before.identity.major &&
                              id.minor == m_before.identity.minor && id.patch == m_before.identity.patch &&
                              id.target == m_before.identity.target &&
                              id.schemaHash == m_before.identity.schemaHash;
    const bool reconnect = m_wasLost && m_before.valid;
    m_identity = id;
    emit identity(id);
    m_checkBootOnFirstSample = false;
    if (reconnect && !sameFirmware) {
        m_before.valid = false;
        emit boardReplaced(QStringLiteral("another firmware answered on %1 after the link loss (%2, was %3)")
                               .arg(m_where, id.summary(), m_before.identity.summary()));
    } else if (reconnect) {
        m_checkBootOnFirstSample = true;
    }
    // a board that rebooted (or another one) behind a reconnect: the values it has now are
    // read back with the time of its first sample, so a recording shows what changed
    m_refreshOnFirstSample = m_wasLost;
    m_epochKnown = false;
    if (m_wasLost) {
        ++m_stats.reconnects;
        m_wasLost = false;
    }
    m_haveLastSample = false;
    setState(LinkState::Connected,
             QStringLiteral("connected to %1 on %2").arg(id.summary(), m_where));
    if (!m_refreshOnFirstSample) {
        refresh(); // (after a reconnect the first sample reads them back with its time)
    }
    requestStats();
    m_hashAttempts = 0;
    requestBootFlag();
    pump();
}

/// PARAM_HASH_REQUEST once after the handshake (resent a few times if unanswered): its answer
/// carries the boot flag, which goes into the identity.
void ProtocolSession::requestBootFlag() {
    protocol::ParamHashRequestMsg m;
    m_hashToken = nextToken();
    m.token = m_hashToken;
    ++m_hashAttempts;
    m_hashSentUs = nowUs();
    (void)send(m);
}

void ProtocolSession::onParamHash(const protocol::ParamHashMsg& m) {
    if (m_hashToken == 0 || m.token != m_hashToken || m_state != LinkState::Connected) {
        return;
    }
    m_hashToken = 0;
    if (static_cast<std::uint8_t>(m.bootParams) >= protocol::kBootParamsCount) {
        return;
    }
    m_identity.bootParams = m.bootParams;
    emit identity(m_identity);
}

void ProtocolSession::rememberBoard() {
    if (m_state == LinkState::Connected && m_haveLastSample) {
        m_before.valid = true;
        m_before.identity = m_identity;
        m_before.lastT_s = m_lastSample.t_s;
        m_before.atUs = m_last.valid;
    }
}

/// The board's clock counts from its boot. The same boot of the same board has run on while
/// the link was down: its clock advanced by no more than the time that passed here (less if it
/// stalled). A clock that went back is a reboot (or another board, up for less time); one that
/// ran ahead of the time that passed is another board (up for longer).
void ProtocolSession::checkSameBoot(const recording::Sample& s) {
    m_checkBootOnFirstSample = false;
    const double wall = static_cast<double>(nowUs() - m_before.atUs) * 1e-6;
    const double board = s.t_s - m_before.lastT_s;
    QString why;
    if (board < 0.0) {
        why = QStringLiteral("the board on %1 counts from t = %2 s again (it was at %3 s before the link loss): it "
                             "rebooted, or another board answered")
                  .arg(m_where)
                  .arg(s.t_s, 0, 'f', 3)
                  .arg(m_before.lastT_s, 0, 'f', 3);
    } else if (board > 1.0 + 1.1 * wall) {
        why = QStringLiteral("the board on %1 is at t = %2 s, %3 s after its last sample, though only %4 s passed: "
                             "another board answered")
                  .arg(m_where)
                  .arg(s.t_s, 0, 'f', 3)
                  .arg(board, 0, 'f', 3)
                  .arg(wall, 0, 'f', 3);
    }
    if (!why.isEmpty()) {
        m_before.valid = false;
        emit boardReplaced(why);
    }
}

void ProtocolSession::onTelemetry(const protocol::TelemetryMsg& m) {
    recording::Sample s = sampleFromTelemetry(m);
    if (m_checkBootOnFirstSample) {
        checkSameBoot(s); // before this sample goes anywhere
    }
    // what the link lost or refused since the previous sample, so a recording can mark the hole
    s.lostBefore = static_cast<std::uint32_t>(std::min<std::uint64_t>(m_lostSinceSample, 0xFFFFFFFFu));
    s.rejectedBefore = static_cast<std::uint32_t>(
        std::min<std::uint64_t>(m_stats.badFrames - m_badAtLastSample, 0xFFFFFFFFu));
    s.gap = s.lostBefore > 0;
    m_lostSinceSample = 0;
    m_badAtLastSample = m_stats.badFrames;
    if (m_haveLastSample && s.tick != m_lastSample.tick) {
        const auto dticks = static_cast<std::int32_t>(s.tick - m_lastSample.tick);
        if (dticks > 0) {
            m_periodS = (s.t_s - m_lastSample.t_s) / dticks;
        }
    }
    m_lastSample = s;
    m_haveLastSample = true;
    // param_epoch counts every change applied on the board, whoever asked: a change we did not
    // make (another client on the port, a reboot) is read back and published with this time
    if (!m_epochKnown) {
        m_epochKnown = true;
        m_epoch = m.paramEpoch;
        if (m_refreshOnFirstSample) {
            m_refreshOnFirstSample = false;
            scheduleRefresh(s.t_s);
        }
    } else if (m.paramEpoch != m_epoch) {
        m_epoch = m.paramEpoch;
        scheduleRefresh(s.t_s);
    }
    m_stats.loopTimeUs = m.loopTimeUs;
    m_stats.loopTimeMaxUs = std::max(m_stats.loopTimeMaxUs, static_cast<double>(m.loopTimeMaxUs));
    ++m_stats.samples;
    ++m_rateCount;
    m_batch.push_back(s);
}

} // namespace rwp::links
