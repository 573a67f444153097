#include "ui/session.hpp"

#include "device/recording/csv_reader.hpp"
#include "device/links/link_recording.hpp"
#include "device/links/replay_link.hpp"
#include "device/links/serial_link.hpp"
#include "device/links/simulated_link.hpp"
#include "ui/plain_words.hpp"

#include <QDateTime>
#include <QDir>
#include <QFile>
#include <QFileInfo>

#include <algorithm>

namespace rwp::ui {

QString humanBytes(std::uint64_t b) {
    if (b < 1024) {
        return QStringLiteral("%1 B").arg(b);
    }
    if (b < 1024 * 1024) {
        return QStringLiteral("%1 KiB").arg(static_cast<double>(b) / 1024.0, 0, 'f', 1);
    }
    return QStringLiteral("%1 MiB").arg(static_cast<double>(b) / (1024.0 * 1024.0), 0, 'f', 2);
}

QString Session::appVersion() { return QStringLiteral("rwpbench %1").arg(QStringLiteral(RWP_APP_VERSION)); }

Session::Session(QObject* parent) : QObject(parent) {
    connect(&m_recorder, &recording::Recorder::writeError, this,
            [this](const QString& m) { emit message(tr("recording: %1").arg(m), true); });
}

Session::~Session() {
    if (m_recorder.isRecording()) {
        (void)stopRecording();
    }
    m_recorder.detach();
    if (m_link != nullptr) {
        m_link->close();
    }
}

// ------------------------------------------------------------------------------------------
// Links
// ------------------------------------------------------------------------------------------

void Session::startDemo() {
    links::SimulatedLinkOptions o;
    o.speed = m_demoSpeed;
    if (m_demoAlpha0) {
        o.alpha0 = *m_demoAlpha0;
    }
    setLink(new links::SimulatedLink(o));
}

QString Session::connectPort(const QString& path) {
    const QString p = path.trimmed();
    if (p.isEmpty()) {
        emit message(tr("no port given"), true);
        return {};
    }
    // A discovered port reconnects by USB identity; any other path as is.
    for (const links::PortInfo& info : links::discoverPorts()) {
        if (info.path == p || QFileInfo(info.path).fileName() == p) {
            setLink(new links::SerialLink(info));
            return info.path;
        }
    }
    setLink(new links::SerialLink(p));
    return p;
}

bool Session::openReplay(const QString& path, QString* error) {
    auto* r = new links::ReplayLink(path);
    QString why;
    if (!r->load(&why)) {
        delete r;
        if (why.isEmpty()) {
            why = tr("%1: cannot be read").arg(path);
        }
        emit message(tr("cannot open the recording %1").arg(why), true);
        if (error != nullptr) {
            *error = why;
        }
        return false;
    }
    setLink(r);
    return true;
}

void Session::setLink(links::Link* link) {
    if (m_recorder.isRecording()) {
        (void)stopRecording();
    }
    if (m_link != nullptr) {
        links::Link* old = m_link;
        m_recorder.detach();
        old->disconnect(this);
        old->close();
        old->deleteLater();
    }
    m_link = link;
    m_history.clear();
    m_haveSample = false;
    m_latest = recording::Sample{};
    m_faults = 0;
    m_second = SecondAggregates{};
    if (link == nullptr) {
        emit linkChanged(nullptr);
        emit linkStateChanged(links::LinkState::Disconnected, tr("no link"));
        return;
    }
    link->setParent(this);
    connect(link, &links::Link::stateChanged, this, &Session::linkStateChanged);
    connect(link, &links::Link::identityChanged, this, &Session::identityChanged);
    connect(link, &links::Link::samplesReady, this, &Session::onSamples);
    connect(link, &links::Link::commandFinished, this, &Session::onCommandFinished);
    connect(link, &links::Link::boardReplaced, this, &Session::onBoardReplaced);
    connect(link, &links::Link::logMessage, this, [this](int level, const QString& text) {
        emit message(tr("firmware: %1").arg(text), level >= 2);
    });
    emit linkChanged(link);
    emit message(tr("link: %1").arg(link->description()), false);
    emit identityChanged(link->identity());
    link->open();
    emit linkStateChanged(link->state(), link->stateReason());
}

void Session::disconnectLink() {
    if (m_link != nullptr) {
        if (m_recorder.isRecording()) {
            (void)stopRecording();
        }
        m_link->close();
    }
}

bool Session::canCommand() const {
    return m_link != nullptr && m_link->kind() != links::LinkKind::Replay &&
           m_link->state() == links::LinkState::Connected;
}

bool Session::isOpen(links::LinkKind kind) const {
    return m_link != nullptr && m_link->kind() == kind && m_link->state() != links::LinkState::Disconnected;
}

void Session::onSamples(const recording::SampleBatch& batch) {
    if (batch.isEmpty()) {
        return;
    }
    if (m_history.appendAll(batch)) {
        emit message(tr("the source's clock restarted: plot history cleared"), false);
    }
    if (m_recorder.isRecording()) {
        m_summary.addAll(batch);
    }
    for (const recording::Sample& s : batch) {
        m_second.qpIterations += s.qpIterations;
        m_second.qpMax = std::max(m_second.qpMax, static_cast<int>(s.qpIterations));
        m_second.loopMaxUs = std::max(m_second.loopMaxUs, static_cast<int>(s.loopTimeUs));
    }
    m_second.samples += static_cast<std::uint64_t>(batch.size());
    m_latest = batch.back();
    m_haveSample = true;
}

void Session::onCommandFinished(std::uint32_t id, const links::CommandOutcome& o) {
    if ((o.command == links::Command::Arm || o.command == links::Command::Disarm ||
         o.command == links::Command::ClearFault) &&
        !o.timedOut) {
        m_supervisor = o.state;
        m_faults = o.faults;
    }
    emit commandFinished(id, o);
}

void Session::onBoardReplaced(const QString& why) {
    // Emitted before the new board's first sample: the file ends at the loss (its last mark is
    // the '# link_lost'), '# aborted <why>' says why, and the window says so.
    m_haveSample = false; // the state shown is the new board's, from its first sample on
    m_supervisorStale = true;
    if (!m_recorder.isRecording()) {
        emit message(tr("after the link loss: %1").arg(why), true);
        emit boardReplaced(why, QString());
        return;
    }
    m_recorder.noteSourceReplaced(why); // (idempotent) nothing of the new board goes in
    const QString path = m_recorder.path();
    (void)stopRecording();
    emit message(tr("recording %1 ended at the link loss, nothing after it appended: %2. Start a new recording "
                    "for this board.")
                     .arg(path, why),
                 true);
    emit boardReplaced(why, path);
}

bool Session::syncSupervisorFromLatest() {
    if (!m_haveSample) {
        return false;
    }
    const bool changed = m_supervisorStale || m_latest.supervisor != m_supervisor || m_latest.faults != m_faults;
    m_supervisorStale = false;
    m_supervisor = m_latest.supervisor;
    m_faults = m_latest.faults;
    return changed;
}

SecondAggregates Session::takeSecond() {
    const SecondAggregates s = m_second;
    m_second = SecondAggregates{};
    return s;
}

// ------------------------------------------------------------------------------------------
// Recording and export
// ------------------------------------------------------------------------------------------

QString Session::automaticRecordingPath() const {
    protocol::ControlMode mode = m_latest.mode;
    if (!m_haveSample && m_link != nullptr) {
        const std::optional<float> v = m_link->paramValues().value(protocol::ParamId::Mode);
        mode = static_cast<protocol::ControlMode>(static_cast<std::uint8_t>(v.value_or(0.0f)));
    }
    const QString base = QStringLiteral("rwp-%1-%2")
                             .arg(QDateTime::currentDateTime().toString(QStringLiteral("yyyyMMdd-HHmmss")),
                                  modeSlug(mode));
    QString path = QDir(m_recordFolder).filePath(base + QStringLiteral(".csv"));
    for (int i = 2; QFileInfo::exists(path) || QFileInfo::exists(path + QStringLiteral(".part")); ++i) {
        path = QDir(m_recordFolder).filePath(QStringLiteral("%1-%2.csv").arg(base).arg(i));
    }
    return path;
}

bool Session::startRecording(const QString& requested, QString* error) {
    auto fail = [&](const QString& e) {
        emit message(tr("recording not started: %1").arg(e), true);
        if (error != nullptr) {
            *error = e;
        }
        return false;
    };
    if (m_link == nullptr) {
        return fail(tr("nothing to record: not connected"));
    }
    if (isRecording()) {
        return true;
    }
    QString path = requested;
    if (path.isEmpty()) {
        if (!QDir().mkpath(m_recordFolder)) {
            return fail(tr("cannot create the recording folder %1").arg(m_recordFolder));
        }
        path = automaticRecordingPath();
    } else {
        (void)QDir().mkpath(QFileInfo(path).absolutePath());
    }
    recording::RecordingMetadata md = links::recordingMetadata(*m_link);
    md.appVersion = appVersion();
    links::followLink(m_recorder, *m_link);
    QString why;
    if (!m_recorder.start(path, md, &why)) {
        m_recorder.detach();
        return fail(why);
    }
    m_summary.reset();
    emit message(tr("recording to %1").arg(path), false);
    emit recordingStarted(path);
    return true;
}

bool Session::stopRecording(QString* error) {
    if (!isRecording()) {
        return true;
    }
    const QString path = m_recorder.path();
    QString why;
    const bool ok = m_recorder.stop(&why);
    m_recorder.detach();
    m_lastSummary = m_summary;
    if (m_recorder.summary().writeFailed) {
        // a write error: the run summary describes the file as it is on disk (issue 24)
        recording::Recording onDisk;
        recording::CsvError ce;
        if (recording::parseRecordingFile(QFile::encodeName(path).toStdString(), onDisk, ce, true)) {
            m_lastSummary.reset();
            m_lastSummary.addAll(onDisk.samples);
        }
    }
    m_lastRecordingPath = path;
    if (!ok) {
        emit message(tr("recording %1 failed: %2").arg(path, why), true);
        if (error != nullptr) {
            *error = why;
        }
    } else {
        const qint64 size = QFileInfo(path).size();
        emit message(tr("recorded %1 (%2 samples, %3)")
                         .arg(path)
                         .arg(m_recorder.samplesWritten())
                         .arg(humanBytes(size > 0 ? static_cast<std::uint64_t>(size) : 0)),
                     false);
    }
    emit recordingStopped(path, ok, why);
    return ok;
}

bool Session::exportCsv(const QString& path, double t0, double t1, const QString& what, QString* error,
                        std::uint64_t* written) {
    auto fail = [&](const QString& e) {
        if (error != nullptr) {
            *error = e;
        }
        return false;
    };
    if (m_history.empty()) {
        return fail(tr("nothing to export yet"));
    }
    std::uint64_t first = 0;
    std::uint64_t end = 0;
    m_history.indexRange(t0, t1, &first, &end);
    // The recorder is the one writer of the format: a private one, queue large enough that
    // nothing is dropped, no hold-back (no parameter readbacks can arrive late here).
    recording::RecorderOptions ro;
    ro.holdbackMs = 0;
    ro.queueCapacity = static_cast<std::size_t>(end - first) + 16;
    recording::Recorder rec(ro);
    recording::RecordingMetadata md;
    if (m_link != nullptr) {
        md = links::recordingMetadata(*m_link);
    }
    md.appVersion = appVersion();
    md.extra.push_back({QStringLiteral("export"), what});
    md.extra.push_back({QStringLiteral("export_t0_s"), QString::number(t0, 'f', 6)});
    md.extra.push_back({QStringLiteral("export_t1_s"), QString::number(t1, 'f', 6)});
    QString why;
    if (!rec.start(path, md, &why)) {
        return fail(why);
    }
    const recording::SampleStore& store = m_history.store();
    for (std::uint64_t i = first; i < end; ++i) {
        rec.append(store.at(i));
    }
    if (!rec.stop(&why)) {
        return fail(why);
    }
    if (rec.samplesDropped() > 0) {
        return fail(tr("%1 samples were dropped while writing %2").arg(rec.samplesDropped()).arg(path));
    }
    if (written != nullptr) {
        *written = rec.samplesWritten();
    }
    emit message(tr("exported %1 samples (%2 ... %3 s) to %4")
                     .arg(rec.samplesWritten())
                     .arg(t0, 0, 'f', 3)
                     .arg(t1, 0, 'f', 3)
                     .arg(path),
                 false);
    return true;
}

} // namespace rwp::ui
