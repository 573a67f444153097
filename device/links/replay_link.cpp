#include "device/links/replay_link.hpp"

#include "core/protocol/version.hpp"
#include "device/links/texts.hpp"

#include <QFile>
#include <QFileInfo>

#include <algorithm>
#include <cmath>

namespace rwp::links {

namespace {
constexpr int kTickMs = 15; ///< playback timer period [ms]
} // namespace

ReplayLink::ReplayLink(const QString& csvPath, QObject* parent) : Link(parent), m_path(csvPath) {
    m_timer.setTimerType(Qt::PreciseTimer);
    connect(&m_timer, &QTimer::timeout, this, &ReplayLink::tick);
}

ReplayLink::~ReplayLink() { m_timer.stop(); }

QString ReplayLink::description() const {
    return QStringLiteral("replay %1").arg(QFileInfo(m_path).fileName());
}

bool ReplayLink::load(QString* error) {
    recording::CsvError err;
    recording::Recording rec;
    if (!recording::parseRecordingFile(QFile::encodeName(m_path).toStdString(), rec, err, true)) {
        const QString msg = QString::fromStdString(err.toString(m_path.toStdString()));
        if (error != nullptr) {
            *error = msg;
        }
        m_loaded = false;
        return false;
    }
    m_rec = std::move(rec);
    m_loaded = true;
    return true;
}

double ReplayLink::startTime() const {
    return m_rec.samples.empty() ? 0.0 : m_rec.samples.front().t_s;
}

double ReplayLink::endTime() const {
    return m_rec.samples.empty() ? 0.0 : m_rec.samples.back().t_s;
}

void ReplayLink::open() {
    if (m_timer.isActive()) {
        return;
    }
    setState(LinkState::Connecting, QStringLiteral("reading %1").arg(m_path));
    QString error;
    if (!m_loaded && !load(&error)) {
        setState(LinkState::Disconnected, QStringLiteral("refused: %1").arg(error));
        return;
    }
    FirmwareIdentity id;
    id.valid = true;
    const QString fw = QString::fromStdString(m_rec.meta("firmware"));
    id.name = fw.isEmpty() ? QStringLiteral("recording") : fw.section(QLatin1Char(' '), 0, 0);
    const QStringList v = QString::fromStdString(m_rec.meta("firmware_version")).split(QLatin1Char('.'));
    id.major = v.value(0).toInt();
    id.minor = v.value(1).toInt();
    id.patch = v.value(2).toInt();
    id.protocolVersion =
        static_cast<std::uint16_t>(QString::fromStdString(m_rec.meta("protocol_version")).toUInt());
    id.paramCount = static_cast<std::uint16_t>(protocol::kParamCount);
    id.schemaHash = QString::fromStdString(m_rec.meta("schema_hash")).toUInt(nullptr, 16);
    id.paramHash = QString::fromStdString(m_rec.meta("param_hash")).toUInt(nullptr, 16);
    setIdentity(id);
    for (const auto& p : m_rec.initialParams) {
        const protocol::ParamInfo* info = protocol::findParamByName(p.first.c_str());
        if (info != nullptr) {
            setParamValue(static_cast<std::uint16_t>(info->id), p.second, 0, -1.0);
        }
    }
    m_next = 0;
    m_nextParam = 0;
    m_position = startTime();
    m_wallBase = m_position;
    m_clock.start();
    setState(LinkState::Connected,
             QStringLiteral("replaying %1 (%2 samples, %3 s)")
                 .arg(QFileInfo(m_path).fileName())
                 .arg(m_rec.samples.size())
                 .arg(endTime() - startTime(), 0, 'f', 1));
    m_timer.start(kTickMs);
}

void ReplayLink::close() {
    m_timer.stop();
    setState(LinkState::Disconnected, QStringLiteral("closed"));
}

void ReplayLink::setSpeed(double factor) {
    if (!(factor > 0.0) || !std::isfinite(factor)) {
        return;
    }
    m_wallBase = m_position;
    m_clock.restart();
    m_speed = factor;
}

void ReplayLink::pause() {
    m_paused = true;
}

void ReplayLink::resume() {
    m_paused = false;
    m_wallBase = m_position;
    m_clock.restart();
}

void ReplayLink::seek(double t_s) {
    const double t = std::clamp(t_s, startTime(), endTime());
    const auto it = std::lower_bound(m_rec.samples.begin(), m_rec.samples.end(), t,
                                     [](const recording::Sample& s, double v) { return s.t_s < v; });
    m_next = static_cast<std::size_t>(it - m_rec.samples.begin());
    m_position = t;
    m_wallBase = t;
    m_clock.restart();
    // parameters in force at t: the initial ones, then every change before t
    for (const auto& p : m_rec.initialParams) {
        const protocol::ParamInfo* info = protocol::findParamByName(p.first.c_str());
        if (info != nullptr) {
            setParamValue(static_cast<std::uint16_t>(info->id), p.second, 0, -1.0);
        }
    }
    m_nextParam = 0;
    publishParamsAt(t);
}

void ReplayLink::publishParamsAt(double t_s) {
    while (m_nextParam < m_rec.params.size() && m_rec.params[m_nextParam].t_s <= t_s) {
        const recording::ParamEvent& e = m_rec.params[m_nextParam];
        const protocol::ParamInfo* info = protocol::findParamByName(e.name.c_str());
        if (info != nullptr) {
            setParamValue(static_cast<std::uint16_t>(info->id), e.value,
                          static_cast<std::uint16_t>(m_nextParam + 1), e.t_s);
        }
        ++m_nextParam;
    }
}

void ReplayLink::emitUpTo(double t_s) {
    recording::SampleBatch batch;
    while (m_next < m_rec.samples.size() && m_rec.samples[m_next].t_s <= t_s) {
        const recording::Sample& s = m_rec.samples[m_next];
        if (!batch.isEmpty() && m_nextParam < m_rec.params.size() &&
            m_rec.params[m_nextParam].t_s <= s.t_s) {
            // a parameter change inside the batch: deliver in order
            emit samplesReady(batch);
            batch.clear();
        }
        publishParamsAt(s.t_s);
        batch.push_back(s);
        ++m_next;
    }
    m_position = t_s;
    if (!batch.isEmpty()) {
        setLastSampleTime(batch.back().t_s);
        LinkStats st = stats();
        st.samples += static_cast<std::uint64_t>(batch.size());
        st.framesReceived += static_cast<std::uint64_t>(batch.size());
        st.framesPerSecond = 1000.0 / kTickMs * static_cast<double>(batch.size());
        st.loopTimeUs = batch.back().loopTimeUs;
        st.loopTimeMaxUs = std::max(st.loopTimeMaxUs, static_cast<double>(batch.back().loopTimeMaxUs));
        setStats(st);
        emit samplesReady(batch);
    }
}

void ReplayLink::tick() {
    if (m_paused) {
        return;
    }
    const double target = m_wallBase + static_cast<double>(m_clock.elapsed()) * 1e-3 * m_speed;
    emitUpTo(target);
    if (m_next >= m_rec.samples.size()) {
        m_timer.stop();
        setState(LinkState::Disconnected, QStringLiteral("end of recording"));
        emit finished();
    }
}

void ReplayLink::playToEnd() {
    emitUpTo(endTime());
    if (m_timer.isActive()) {
        m_timer.stop();
        setState(LinkState::Disconnected, QStringLiteral("end of recording"));
        emit finished();
    }
}

void ReplayLink::refuse(std::uint32_t id, Command c) {
    refuseCommandLater(id, c, protocol::CommandResult::Unsupported,
                       QStringLiteral("refused: a recording is read-only"));
}

std::uint32_t ReplayLink::writeParams(const ParamGroupWrite& group) {
    const std::uint32_t id = nextRequestId();
    ParamWriteResult r;
    r.requestId = id;
    r.message = QStringLiteral("refused: a recording is read-only");
    for (const ParamWrite& w : group) {
        ParamResult pr;
        pr.id = w.id;
        pr.requested = w.value;
        pr.status = protocol::ParamStatus::NotAllowedInState;
        pr.error = r.message;
        r.results.push_back(pr);
    }
    QMetaObject::invokeMethod(this, [this, id, r] { emit paramWriteFinished(id, r); },
                              Qt::QueuedConnection);
    return id;
}

void ReplayLink::refreshParams() {}

std::uint32_t ReplayLink::setMode(protocol::ControlMode) {
    const std::uint32_t id = nextRequestId();
    refuse(id, Command::SetMode);
    return id;
}
std::uint32_t ReplayLink::setReference(const ReferenceProgram&) {
    const std::uint32_t id = nextRequestId();
    refuse(id, Command::SetReference);
    return id;
}
std::uint32_t ReplayLink::arm() {
    const std::uint32_t id = nextRequestId();
    refuse(id, Command::Arm);
    return id;
}
std::uint32_t ReplayLink::disarm() {
    const std::uint32_t id = nextRequestId();
    refuse(id, Command::Disarm);
    return id;
}
std::uint32_t ReplayLink::clearFault(std::uint32_t) {
    const std::uint32_t id = nextRequestId();
    refuse(id, Command::ClearFault);
    return id;
}

} // namespace rwp::links
