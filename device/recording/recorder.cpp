#include "device/recording/recorder.hpp"

#include "core/platform/platform.hpp"
#include "core/protocol/version.hpp"
#include "device/recording/csv_writer.hpp"

#include <QDateTime>
#include <QFile>

#include <algorithm>
#include <cmath>

#include <cerrno>
#include <chrono>
#include <cstring>

namespace rwp::recording {

namespace {

using Clock = std::chrono::steady_clock;

QString hex32(std::uint32_t v) {
    return QStringLiteral("0x%1").arg(v, 8, 16, QLatin1Char('0'));
}

} // namespace

Recorder::Recorder(const RecorderOptions& options, QObject* parent)
    : QObject(parent), m_options(options) {
    registerMetaTypes();
}

Recorder::~Recorder() {
    detach();
    if (isRecording()) {
        (void)stop();
    }
}

bool Recorder::start(const QString& path, const RecordingMetadata& md, QString* error) {
    auto fail = [&](const QString& msg) {
        if (error != nullptr) {
            *error = msg;
        }
        return false;
    };
    if (isRecording()) {
        return fail(QStringLiteral("a recording is already running"));
    }
    if (!path.endsWith(QStringLiteral(".csv"))) {
        return fail(QStringLiteral("the file name must end in .csv: %1").arg(path));
    }
    // A file-size limit (ulimit -f) must make write() fail with EFBIG, reported in words, not
    // kill the process with SIGXFSZ.
    platform::reportFileSizeLimitAsError();
    const QByteArray part = QFile::encodeName(path + QStringLiteral(".part"));
    const int fd = platform::openForWrite(part.toStdString());
    if (fd < 0) {
        return fail(QStringLiteral("cannot create %1: %2")
                        .arg(QString::fromLocal8Bit(part), QString::fromLocal8Bit(std::strerror(errno))));
    }
    // Metadata and header, written and synced before the first sample: a file left by a killed
    // recorder always has them.
    std::string head;
    head += kCsvMagic;
    head += '\n';
    auto kv = [&head](const QString& k, const QString& v) {
        QString clean = v;
        clean.replace(QLatin1Char('\n'), QLatin1Char(' '));
        head += "# " + k.toStdString() + "=" + clean.toStdString() + "\n";
    };
    kv(QStringLiteral("app"), QStringLiteral("rwpbench"));
    kv(QStringLiteral("app_version"),
       md.appVersion.isEmpty() ? QStringLiteral(RWP_APP_VERSION) : md.appVersion);
    kv(QStringLiteral("firmware"), md.firmware);
    kv(QStringLiteral("firmware_version"), md.firmwareVersion);
    kv(QStringLiteral("protocol_version"), QString::number(md.protocolVersion));
    kv(QStringLiteral("schema_hash"), hex32(md.schemaHash));
    kv(QStringLiteral("param_hash"), hex32(md.paramHash));
    kv(QStringLiteral("mode"), md.mode);
    kv(QStringLiteral("start_time"), QDateTime::currentDateTimeUtc().toString(Qt::ISODateWithMs));
    kv(QStringLiteral("link_kind"), md.linkKind);
    kv(QStringLiteral("link"), md.linkDescription);
    kv(QStringLiteral("supply_voltage_V"), QString::number(md.supplyVoltage));
    {
        int known = 0;
        for (bool k : md.params.known) {
            known += k ? 1 : 0;
        }
        // how many of the param_initial values below are readbacks (the rest are defaults)
        kv(QStringLiteral("params_read_back"),
           QStringLiteral("%1/%2").arg(known).arg(protocol::kParamCount));
    }
    for (const auto& e : md.extra) {
        kv(e.first, e.second);
    }
    for (std::size_t i = 0; i < protocol::kParamCount; ++i) {
        const protocol::ParamInfo& info = protocol::kParamTable[i];
        if (!md.params.known[i]) {
            continue; // never read back: the file does not claim a value (params_read_back=N/47)
        }
        std::string line = "# param_initial ";
        line += info.name;
        line += '=';
        // shortest round-trip representation via the CSV writer's number format
        line += formatCsvNumber(md.params.values[i]);
        line += '\n';
        head += line;
    }
    head += kCsvHeader;
    head += ',';
    head += kCsvMeasuredHeader;
    head += '\n';
    if (!platform::writeAll(fd, head.data(), head.size()) || platform::syncFile(fd) != 0) {
        const QString msg = QString::fromLocal8Bit(std::strerror(errno));
        (void)platform::closeFile(fd);
        return fail(QStringLiteral("cannot write %1: %2").arg(QString::fromLocal8Bit(part), msg));
    }
    {
        const std::lock_guard<std::mutex> lock(m_mutex);
        m_queue.clear();
        m_queuedSamples = 0;
        m_pendingDropped = 0;
        m_stopRequested = false;
        m_recording = true;
        m_writeError.clear();
        m_abortReason.clear();
        m_firstT = 0.0;
        m_lastT = 0.0;
        m_linkDownS = 0.0;
        m_appendedT = -1.0;
        m_linkUp = true;
        m_sealed = false;
        m_haveEnd = false;
    }
    m_startWall = Clock::now();
    m_fd = fd;
    m_path = path;
    m_supplyVoltage = md.supplyVoltage;
    m_samplesWritten = 0;
    m_samplesDropped = 0;
    m_gapRows = 0;
    m_framesLost = 0;
    m_framesRejected = 0;
    m_linkGaps = 0;
    m_unwritten = 0;
    m_linkDowns = 0;
    m_missing = 0;
    m_appended = 0;
    m_bytesWritten = head.size();
    m_thread = std::thread([this] { writerLoop(); });
    return true;
}

bool Recorder::stopAborted(const QString& reason, QString* error) {
    {
        const std::lock_guard<std::mutex> lock(m_mutex);
        if (m_recording) {
            m_abortReason = reason.isEmpty() ? std::string("(no reason given)") : reason.toStdString();
        }
    }
    return stop(error);
}

bool Recorder::stop(QString* error) {
    {
        const std::lock_guard<std::mutex> lock(m_mutex);
        if (!m_recording) {
            return true;
        }
        if (m_pendingDropped > 0) { // a gap at the very end
            Item g;
            g.kind = Item::Kind::Gap;
            g.t_s = m_firstDroppedT;
            g.dropped = m_pendingDropped;
            m_pendingDropped = 0;
            m_queue.push_back(g);
        }
        m_stopRequested = true;
    }
    if (m_thread.joinable()) {
        m_thread.join();
    }
    std::string err;
    {
        const std::lock_guard<std::mutex> lock(m_mutex);
        m_recording = false;
        err = m_writeError;
    }
    bool ok = err.empty();
    if (const int e = platform::syncFile(m_fd); e != 0 && ok) {
        err = std::strerror(e);
        ok = false;
    }
    (void)platform::closeFile(m_fd);
    m_fd = -1;
    const QByteArray part = QFile::encodeName(m_path + QStringLiteral(".part"));
    const QByteArray final = QFile::encodeName(m_path);
    // after a write error the rows written so far are still the recording: give it its name
    if (const int e = platform::replaceFile(part.toStdString(), final.toStdString()); e != 0 && ok) {
        err = std::strerror(e);
        ok = false;
    }
    if (ok) {
        platform::syncFolderOf(final.toStdString()); // make the rename durable too
    }
    if (!ok && error != nullptr) {
        *error = QString::fromStdString(err);
    }
    return ok;
}

RecordingSummary Recorder::summary() const {
    RecordingSummary s;
    s.samples = m_samplesWritten.load();
    s.queueDropped = m_samplesDropped.load();
    s.unwritten = m_unwritten.load();
    s.framesReceived = s.samples + s.queueDropped + s.unwritten;
    s.framesLost = m_framesLost.load();
    s.framesRejected = m_framesRejected.load();
    s.linkGaps = m_linkGaps.load();
    s.linkDowns = m_linkDowns.load();
    s.queueGaps = m_gapRows.load() - s.linkGaps - s.linkDowns;
    s.missingFrames = m_missing.load();
    const std::lock_guard<std::mutex> lock(m_mutex);
    s.firstT = m_firstT;
    s.lastT = m_lastT;
    s.linkDownSeconds = m_linkDownS;
    s.writeFailed = !m_writeError.empty();
    s.writeError = m_writeError;
    return s;
}

bool Recorder::writeFailed() const {
    const std::lock_guard<std::mutex> lock(m_mutex);
    return !m_writeError.empty();
}

QString Recorder::lastError() const {
    const std::lock_guard<std::mutex> lock(m_mutex);
    return QString::fromStdString(m_writeError);
}

bool Recorder::isRecording() const {
    const std::lock_guard<std::mutex> lock(m_mutex);
    return m_recording;
}

void Recorder::follow(const QVector<QMetaObject::Connection>& connections) {
    detach();
    m_source = connections;
}

void Recorder::noteSourceReplaced(const QString& why) {
    const std::lock_guard<std::mutex> lock(m_mutex);
    if (!m_recording || m_stopRequested || m_sealed) {
        return;
    }
    m_sealed = true;
    m_abortReason = (QStringLiteral("the recording ends at the link loss: ") + why).simplified().toStdString();
}

bool Recorder::sourceReplaced() const {
    const std::lock_guard<std::mutex> lock(m_mutex);
    return m_sealed;
}

void Recorder::detach() {
    for (const QMetaObject::Connection& c : m_source) {
        disconnect(c);
    }
    m_source.clear();
}

void Recorder::setEndTime(double t_s) {
    const std::lock_guard<std::mutex> lock(m_mutex);
    m_endT = t_s;
    m_haveEnd = true;
}

void Recorder::noteLinkState(bool connected, const QString& why) {
    const std::lock_guard<std::mutex> lock(m_mutex);
    if (!m_recording || m_stopRequested || m_sealed || connected == m_linkUp) {
        return;
    }
    m_linkUp = connected;
    Item it;
    it.kind = connected ? Item::Kind::LinkUp : Item::Kind::LinkDown;
    it.t_s = m_appendedT;
    // what happened, not what the link does next: whether it came back is '# link_restored'
    QString what = why;
    what.remove(QStringLiteral("; reconnecting"));
    it.text = what.toStdString();
    it.wall = Clock::now();
    it.dropped = m_appended.load(); // samples so far: the rate before the loss
    m_queue.push_back(std::move(it));
}

void Recorder::pushLocked(Item&& item) {
    if (item.kind == Item::Kind::SampleItem) {
        if (m_queuedSamples >= m_options.queueCapacity) {
            if (m_pendingDropped == 0) {
                m_firstDroppedT = item.sample.t_s;
            }
            ++m_pendingDropped;
            ++m_samplesDropped;
            return;
        }
        if (m_pendingDropped > 0) {
            Item g;
            g.kind = Item::Kind::Gap;
            g.t_s = m_firstDroppedT;
            g.dropped = m_pendingDropped;
            m_pendingDropped = 0;
            m_queue.push_back(g);
        }
        ++m_queuedSamples;
    }
    m_queue.push_back(std::move(item));
}

void Recorder::append(const SampleBatch& batch) {
    {
        const std::lock_guard<std::mutex> lock(m_mutex);
        if (!m_recording || m_stopRequested || m_sealed) {
            return;
        }
        for (const Sample& s : batch) {
            if (m_haveEnd && s.t_s > m_endT) {
                continue; // after the end set by setEndTime
            }
            Item it;
            it.sample = s;
            it.t_s = s.t_s;
            pushLocked(std::move(it));
        }
        if (!batch.isEmpty()) {
            m_appendedT = batch.back().t_s;
        }
        m_appended += static_cast<std::uint64_t>(batch.size());
    }
}

void Recorder::append(const Sample& s) {
    SampleBatch b;
    b.push_back(s);
    append(b);
}

void Recorder::noteParam(double t_s, std::uint16_t id, float value) {
    {
        const std::lock_guard<std::mutex> lock(m_mutex);
        if (!m_recording || m_stopRequested || m_sealed) {
            return;
        }
        Item it;
        it.kind = Item::Kind::Param;
        it.t_s = t_s;
        it.id = id;
        it.value = value;
        m_queue.push_back(std::move(it));
    }
}

QString Recorder::path() const { return m_path; }

QString Recorder::currentFilePath() const {
    return isRecording() ? m_path + QStringLiteral(".part") : m_path;
}

} // namespace rwp::recording
