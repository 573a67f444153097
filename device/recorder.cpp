#include "device/recorder.hpp"

#include "core/control/types.hpp"
#include "core/platform/platform.hpp"
#include "core/protocol/version.hpp"
#include "device/csv_format.hpp"

#include <QDateTime>
#include <QFile>

#include <algorithm>
#include <cmath>

#include <cerrno>
#include <chrono>
#include <cstring>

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
    m_stateConn = connect(link, &Link::stateChanged, this, [this](LinkState st, const QString& why) {
        noteLinkState(st == LinkState::Connected, why);
    });
    m_replacedConn = connect(link, &Link::boardReplaced, this, [this](const QString& why) { noteSourceReplaced(why); });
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
    disconnect(m_samplesConn);
    disconnect(m_paramConn);
    disconnect(m_stateConn);
    disconnect(m_replacedConn);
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

void Recorder::writerLoop() {
    struct Held {
        Item item;
        Clock::time_point arrived;
    };
    /// A row in the buffer not yet on disk: where it ends and what it counts.
    struct RowMark {
        std::size_t end = 0;      ///< offset in buf just after its '\n'
        double t_s = 0.0;
        enum class Kind : std::uint8_t { SampleRow, QueueGap, LinkGap, LinkDown } kind = Kind::SampleRow;
        std::uint64_t lost = 0;     ///< frames the link lost before this sample
        std::uint64_t rejected = 0; ///< frames it refused before this sample
    };
    std::deque<Held> held;         // samples and gaps waiting out the hold-back
    std::vector<Item> params;      // parameter events not written yet, by time
    std::vector<RowMark> marks;    // rows in buf
    std::string buf;
    buf.reserve(1 << 16);
    const auto flushEvery = std::chrono::milliseconds(m_options.flushIntervalMs);
    const auto syncEvery = std::chrono::milliseconds(m_options.syncIntervalMs);
    const auto holdback = std::chrono::milliseconds(m_options.holdbackMs);
    auto lastFlush = Clock::now();
    auto lastSync = Clock::now();
    bool failed = false;
    bool haveDiskSample = false;   // a sample row is on disk (m_firstT is set)
    std::uint64_t fileOffset = m_bytesWritten.load();

    auto writeParamLine = [&](const Item& p) {
        const protocol::ParamInfo* info = protocol::findParam(p.id);
        appendCsvParam(buf, p.t_s, info != nullptr ? info->name : ("id" + std::to_string(p.id)),
                       p.value);
    };
    double lastT = -1.0;
    bool havePrevSample = false;
    double prevSampleT = 0.0;
    protocol::SupervisorState prevSupervisor = protocol::SupervisorState::Disarmed;
    bool linkDown = false;           // a '# link_lost' is written, no '# link_restored' yet
    Clock::time_point downSince{};
    double downS = 0.0;              // finished outages [s]
    // frames that would have come during an outage of d seconds: the rate received while the
    // link was up (samples per wall second, set at each loss)
    double rate = 0.0;
    double upWall = 0.0;            // wall seconds with a link, up to the last loss
    std::uint64_t upSamples = 0;    // samples received in them
    Clock::time_point upSince = m_startWall;
    auto expectedFrames = [&](double d) -> std::uint64_t {
        return static_cast<std::uint64_t>(std::llround(std::max(0.0, d) * rate));
    };
    auto emitLinkUp = [&](double t_s, Clock::time_point wall) {
        const double d = std::chrono::duration<double>(wall - downSince).count();
        downS += d;
        m_missing += expectedFrames(d);
        {
            const std::lock_guard<std::mutex> lock(m_mutex);
            m_linkDownS = downS;
        }
        appendCsvLinkRestored(buf, t_s, d);
        linkDown = false;
        upSince = wall;
    };
    auto emitItem = [&](const Item& it) {
        if (it.kind == Item::Kind::LinkDown) {
            if (!linkDown) {
                const double at = havePrevSample ? prevSampleT : std::max(0.0, it.t_s);
                appendCsvLinkLost(buf, at, it.text, kCsvMeasuredColumns);
                marks.push_back({buf.size(), at, RowMark::Kind::LinkDown});
                linkDown = true;
                downSince = it.wall;
                upWall += std::chrono::duration<double>(it.wall - upSince).count();
                upSamples = it.dropped;
                rate = upWall > 0.0 ? static_cast<double>(upSamples) / upWall : 0.0;
            }
            return;
        }
        if (it.kind == Item::Kind::LinkUp) {
            return; // written with the first sample after it (its time is that sample's)
        }
        if (it.t_s < lastT && lastT >= 0.0) {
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
            marks.push_back({buf.size(), it.t_s, RowMark::Kind::QueueGap});
        } else {
            RowMark row;
            if (havePrevSample) { // before the first sample it is not a hole of this file
                // (after a source restart the span would run backwards: counted, not marked)
                if (it.sample.lostBefore > 0 && it.sample.t_s >= prevSampleT && !linkDown) {
                    appendCsvLinkGap(buf, prevSampleT, it.sample.t_s, it.sample.lostBefore,
                                     kCsvMeasuredColumns);
                    marks.push_back({buf.size(), prevSampleT, RowMark::Kind::LinkGap});
                }
                row.lost = it.sample.lostBefore;
                row.rejected = it.sample.rejectedBefore;
            }
            if (!havePrevSample || it.sample.supervisor != prevSupervisor) {
                // the supervisor state is not a column: a line where it changes (a replay of
                // a disarmed run must not show ARMED)
                appendCsvSupervisor(buf, it.sample.t_s, it.sample.supervisor);
                prevSupervisor = it.sample.supervisor;
            }
            appendCsvRowMeasured(buf, it.sample, m_supplyVoltage);
            row.end = buf.size();
            row.t_s = it.sample.t_s;
            marks.push_back(row);
            havePrevSample = true;
            prevSampleT = it.sample.t_s;
        }
    };
    // rows of marks[0, n) are on disk now: count them
    auto commit = [&](std::size_t n) {
        std::uint64_t samples = 0;
        std::uint64_t lost = 0;
        std::uint64_t rejected = 0;
        std::uint64_t gaps = 0;
        std::uint64_t linkGaps = 0;
        std::uint64_t downs = 0;
        double first = 0.0;
        double last = 0.0;
        bool any = false;
        for (std::size_t i = 0; i < n; ++i) {
            const RowMark& m = marks[i];
            switch (m.kind) {
            case RowMark::Kind::SampleRow:
                if (!any) {
                    first = m.t_s;
                }
                any = true;
                last = m.t_s;
                ++samples;
                lost += m.lost;
                rejected += m.rejected;
                break;
            case RowMark::Kind::QueueGap:
                ++gaps;
                break;
            case RowMark::Kind::LinkGap:
                ++gaps;
                ++linkGaps;
                break;
            case RowMark::Kind::LinkDown:
                ++gaps;
                ++downs;
                break;
            }
        }
        m_framesLost += lost;
        m_framesRejected += rejected;
        m_gapRows += gaps;
        m_linkGaps += linkGaps;
        m_linkDowns += downs;
        if (any) {
            const std::lock_guard<std::mutex> lock(m_mutex);
            if (!haveDiskSample) {
                m_firstT = first;
            }
            m_lastT = last;
        }
        haveDiskSample = haveDiskSample || any;
        m_samplesWritten += samples;
        // the samples of the rows that did not make it are not in the file
        for (std::size_t i = n; i < marks.size(); ++i) {
            if (failed && marks[i].kind == RowMark::Kind::SampleRow) {
                ++m_unwritten;
            }
        }
        marks.clear();
    };
    auto flush = [&]() {
        if (!buf.empty() && !failed) {
            std::size_t written = 0;
            if (!platform::writeAll(m_fd, buf.data(), buf.size(), &written)) {
                failed = true;
                const int e = errno;
                // the file ends with the last complete line (a full disk can take half a row):
                // what a reader finds is then exactly what the summary counts
                const std::size_t nl = written == 0 ? std::string::npos : buf.rfind('\n', written - 1);
                const std::size_t keep = nl == std::string::npos ? 0 : nl + 1;
                if (keep != written) {
                    (void)platform::truncateFile(m_fd, static_cast<std::uint64_t>(fileOffset + keep));
                }
                fileOffset += keep;
                m_bytesWritten += keep;
                std::size_t n = 0;
                while (n < marks.size() && marks[n].end <= keep) {
                    ++n;
                }
                commit(n);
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
                fileOffset += buf.size();
                m_bytesWritten += buf.size();
                commit(marks.size());
            }
        } else if (failed) {
            commit(0); // nothing of it reaches the file
        }
        marks.clear();
        buf.clear();
        lastFlush = Clock::now();
    };

    bool haveEnd = false;  // setEndTime: samples queued before it and after its time are dropped
    double endT = 0.0;
    bool sealed = false; // noteSourceReplaced came (read with the queue)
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
            sealed = m_sealed;
            haveEnd = m_haveEnd;
            endT = m_endT;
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
            Held& h = held.front();
            if (h.item.kind == Item::Kind::LinkUp && sealed) {
                held.pop_front(); // the link came back to another board: not this file's link
                continue;
            }
            if (h.item.kind == Item::Kind::LinkUp && linkDown) {
                // '# link_restored' goes before the first sample after it
                auto next = std::find_if(held.begin(), held.end(), [](const Held& x) {
                    return x.item.kind == Item::Kind::SampleItem;
                });
                if (next == held.end() && !stopping) {
                    break; // wait for that sample
                }
                emitLinkUp(next != held.end() ? next->item.t_s : prevSampleT, h.item.wall);
            }
            if (!(haveEnd && (h.item.kind == Item::Kind::SampleItem || h.item.kind == Item::Kind::Gap) &&
                  h.item.t_s > endT)) {
                emitItem(h.item);
            }
            held.pop_front();
        }
        if (stopping) {
            for (const Item& p : params) {
                writeParamLine(p);
            }
            params.clear();
            if (linkDown) { // still without a link at the end
                const double d = std::chrono::duration<double>(Clock::now() - downSince).count();
                downS += d;
                m_missing += expectedFrames(d);
                const std::lock_guard<std::mutex> lock(m_mutex);
                m_linkDownS = downS;
            }
            // the footer counts what is on disk plus the rows written with it
            RecordingSummary sum = summary();
            for (const RowMark& m : marks) {
                if (m.kind == RowMark::Kind::SampleRow) {
                    ++sum.samples;
                    ++sum.framesReceived;
                    sum.framesLost += m.lost;
                    sum.framesRejected += m.rejected;
                } else if (m.kind == RowMark::Kind::LinkDown) {
                    ++sum.linkDowns;
                }
            }
            std::string aborted;
            {
                const std::lock_guard<std::mutex> lock(m_mutex);
                aborted = m_abortReason;
            }
            if (!aborted.empty()) {
                appendCsvAborted(buf, aborted);
            }
            if (!failed) {
                appendCsvFooter(buf, sum);
            }
            flush();
            return;
        }
        if (now - lastFlush >= flushEvery || buf.size() > (1u << 20)) {
            flush();
        }
        if (now - lastSync >= syncEvery) {
            if (!failed) {
                (void)platform::syncFile(m_fd);
            }
            lastSync = Clock::now();
        }
    }
}

} // namespace rwp::device
