#include "device/recorder.hpp"
#include "device/write_all.hpp"

#include "core/control/types.hpp"
#include "core/protocol/version.hpp"
#include "device/csv_format.hpp"

#include <QDateTime>
#include <QFile>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <fcntl.h>
#include <unistd.h>

namespace rwp::device {

namespace {

using Clock = std::chrono::steady_clock;

QString modeName(protocol::ControlMode m) {
    return QString::fromLatin1(control::toString(static_cast<control::Mode>(m)));
}

QString hex32(std::uint32_t v) {
    return QStringLiteral("0x%1").arg(v, 8, 16, QLatin1Char('0'));
}

} // namespace

RecordingMetadata RecordingMetadata::fromLink(const Link& link) {
    RecordingMetadata m;
    const FirmwareIdentity id = link.identity();
    m.firmware = id.summary();
    m.firmwareVersion = id.valid ? id.versionString() : QString();
    m.protocolVersion = id.valid ? id.protocolVersion : protocol::kProtocolVersion;
    m.schemaHash = id.valid ? id.schemaHash : protocol::kSchemaHash;
    m.params = link.paramValues();
    m.paramHash = m.params.hash();
    const std::optional<float> mode = m.params.value(protocol::ParamId::Mode);
    m.mode = modeName(static_cast<protocol::ControlMode>(
        static_cast<std::uint8_t>(mode.value_or(0.0f))));
    m.linkKind = QString::fromLatin1(toString(link.kind()));
    m.linkDescription = link.description();
    return m;
}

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
    (void)std::signal(SIGXFSZ, SIG_IGN);
    const QByteArray part = QFile::encodeName(path + QStringLiteral(".part"));
    const int fd = ::open(part.constData(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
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
    if (!writeAll(fd, head.data(), head.size()) || ::fsync(fd) != 0) {
        const QString msg = QString::fromLocal8Bit(std::strerror(errno));
        ::close(fd);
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
    }
    m_fd = fd;
    m_path = path;
    m_supplyVoltage = md.supplyVoltage;
    m_samplesWritten = 0;
    m_samplesDropped = 0;
    m_gapRows = 0;
    m_framesLost = 0;
    m_framesRejected = 0;
    m_linkGaps = 0;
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
    if (::fsync(m_fd) != 0 && ok) {
        err = std::strerror(errno);
        ok = false;
    }
    ::close(m_fd);
    m_fd = -1;
    const QByteArray part = QFile::encodeName(m_path + QStringLiteral(".part"));
    const QByteArray final = QFile::encodeName(m_path);
    // after a write error the rows written so far are still the recording: give it its name
    if (::rename(part.constData(), final.constData()) != 0 && ok) {
        err = std::strerror(errno);
        ok = false;
    }
    if (ok) {
        // make the rename durable too
        const QByteArray dir = QFile::encodeName(m_path.left(m_path.lastIndexOf(QLatin1Char('/')) + 1));
        const int dfd = ::open(dir.isEmpty() ? "." : dir.constData(), O_RDONLY | O_DIRECTORY);
        if (dfd >= 0) {
            (void)::fsync(dfd);
            ::close(dfd);
        }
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
    s.framesReceived = s.samples + s.queueDropped;
    s.framesLost = m_framesLost.load();
    s.framesRejected = m_framesRejected.load();
    s.linkGaps = m_linkGaps.load();
    s.queueGaps = m_gapRows.load() - s.linkGaps;
    const std::lock_guard<std::mutex> lock(m_mutex);
    s.firstT = m_firstT;
    s.lastT = m_lastT;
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

void Recorder::attach(Link* link) {
    detach();
    if (link == nullptr) {
        return;
    }
    m_samplesConn = connect(link, &Link::samplesReady, this,
                            [this](const SampleBatch& b) { append(b); });
    m_paramConn = connect(link, &Link::paramValueChanged, this,
                          [this](std::uint16_t id, float v, double t) {
                              if (t >= 0.0) {
                                  noteParam(t, id, v);
                              }
                          });
}

void Recorder::detach() {
    disconnect(m_samplesConn);
    disconnect(m_paramConn);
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
        if (!m_recording || m_stopRequested) {
            return;
        }
        for (const Sample& s : batch) {
            Item it;
            it.sample = s;
            it.t_s = s.t_s;
            pushLocked(std::move(it));
        }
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
        if (!m_recording || m_stopRequested) {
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

void Recorder::writerLoop() {
    struct Held {
        Item item;
        Clock::time_point arrived;
    };
    std::deque<Held> held;         // samples and gaps waiting out the hold-back
    std::vector<Item> params;      // parameter events not written yet, by time
    std::string buf;
    buf.reserve(1 << 16);
    const auto flushEvery = std::chrono::milliseconds(m_options.flushIntervalMs);
    const auto syncEvery = std::chrono::milliseconds(m_options.syncIntervalMs);
    const auto holdback = std::chrono::milliseconds(m_options.holdbackMs);
    auto lastFlush = Clock::now();
    auto lastSync = Clock::now();
    bool failed = false;

    auto writeParamLine = [&](const Item& p) {
        const protocol::ParamInfo* info = protocol::findParam(p.id);
        appendCsvParam(buf, p.t_s, info != nullptr ? info->name : ("id" + std::to_string(p.id)),
                       p.value);
    };
    double lastT = -1.0;
    bool havePrevSample = false;
    std::uint64_t rowsInBuffer = 0;
    double prevSampleT = 0.0;
    auto emitItem = [&](const Item& it) {
        if (lastT >= 0.0 && it.t_s < lastT) {
            // the source restarted (a reconnected firmware counts from 0 again): say so, so
            // that readers accept the jump back (csv_format.hpp "# source_restart")
            buf += "# source_restart previous_t_s=";
            buf += formatCsvNumber(lastT);
            buf += '\n';
            // parameter events of the previous source time base cannot be placed any more
            for (const Item& p : params) {
                if (p.t_s > lastT) {
                    break;
                }
                writeParamLine(p);
            }
            params.clear();
        }
        lastT = it.t_s;
        // parameter changes that took effect at or before this sample come first
        while (!params.empty() && params.front().t_s <= it.t_s) {
            writeParamLine(params.front());
            params.erase(params.begin());
        }
        if (it.kind == Item::Kind::Gap) {
            appendCsvGap(buf, it.t_s, it.dropped, kCsvMeasuredColumns);
            ++m_gapRows;
        } else {
            if (havePrevSample) { // before the first sample it is not a hole of this file
                // (after a source restart the span would run backwards: counted, not marked)
                if (it.sample.lostBefore > 0 && it.sample.t_s >= prevSampleT) {
                    appendCsvLinkGap(buf, prevSampleT, it.sample.t_s, it.sample.lostBefore,
                                     kCsvMeasuredColumns);
                    ++m_gapRows;
                    ++m_linkGaps;
                }
                m_framesLost += it.sample.lostBefore;
                m_framesRejected += it.sample.rejectedBefore;
            }
            appendCsvRowMeasured(buf, it.sample, m_supplyVoltage);
            ++rowsInBuffer; // counted in m_samplesWritten once they are on disk
            {
                const std::lock_guard<std::mutex> lock(m_mutex);
                if (!havePrevSample) {
                    m_firstT = it.sample.t_s;
                }
                m_lastT = it.sample.t_s;
            }
            havePrevSample = true;
            prevSampleT = it.sample.t_s;
        }
    };
    auto flush = [&]() {
        if (!buf.empty() && !failed) {
            if (!writeAll(m_fd, buf.data(), buf.size())) {
                failed = true;
                const int e = errno;
                std::string msg = "cannot write " + QFile::encodeName(m_path).toStdString() +
                                  ".part: " + std::strerror(e) +
                                  " (the recording stopped writing here; every row written "
                                  "before is kept)";
                {
                    const std::lock_guard<std::mutex> lock(m_mutex);
                    m_writeError = msg;
                }
                QMetaObject::invokeMethod(
                    this, [this, msg] { emit writeError(QString::fromStdString(msg)); },
                    Qt::QueuedConnection);
            } else {
                m_bytesWritten += buf.size();
                m_samplesWritten += rowsInBuffer;
            }
        }
        rowsInBuffer = 0;
        buf.clear();
        lastFlush = Clock::now();
    };

    for (;;) {
        std::deque<Item> incoming;
        bool stopping = false;
        // Poll every 10 ms instead of a timed condition-variable wait: libstdc++ implements timed
        // waits with pthread_cond_clockwait, which this toolchain's ThreadSanitizer does not
        // intercept (it then reports false races everywhere). 100 wake-ups per second cost nothing.
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
        {
            const std::lock_guard<std::mutex> lock(m_mutex);
            incoming.swap(m_queue);
            m_queuedSamples = 0;
            stopping = m_stopRequested;
        }
        const auto now = Clock::now();
        for (Item& it : incoming) {
            if (it.kind == Item::Kind::Param) {
                auto pos = params.begin();
                while (pos != params.end() && pos->t_s <= it.t_s) {
                    ++pos;
                }
                params.insert(pos, it);
            } else {
                held.push_back(Held{std::move(it), now});
            }
        }
        while (!held.empty() && (stopping || now - held.front().arrived >= holdback)) {
            emitItem(held.front().item);
            held.pop_front();
        }
        if (stopping) {
            for (const Item& p : params) {
                writeParamLine(p);
            }
            params.clear();
            RecordingSummary sum = summary();
            sum.samples += rowsInBuffer; // the rows about to be written with the footer
            sum.framesReceived += rowsInBuffer;
            std::string aborted;
            {
                const std::lock_guard<std::mutex> lock(m_mutex);
                aborted = m_abortReason;
            }
            if (!aborted.empty()) {
                appendCsvAborted(buf, aborted);
            }
            appendCsvFooter(buf, sum);
            flush();
            return;
        }
        if (now - lastFlush >= flushEvery || buf.size() > (1u << 20)) {
            flush();
        }
        if (now - lastSync >= syncEvery) {
            if (!failed) {
                (void)::fdatasync(m_fd);
            }
            lastSync = Clock::now();
        }
    }
}

} // namespace rwp::device
