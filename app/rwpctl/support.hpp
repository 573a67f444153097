#pragma once
// Internal to rwpctl: what its commands share. The signals and the event loop, the output
// (text or one JSON object), the arguments, opening the link and waiting for answers, the
// link's counters in JSON, and the results file. The commands themselves are in
// cmd_board.cpp (info, get, set, mode, arm, disarm, clear-fault) and cmd_run.cpp (record,
// experiment); ctl.cpp picks one.

#include "app/rwpctl/ctl.hpp"

#include "core/platform/platform.hpp"
#include "core/protocol/params.hpp"
#include "device/lab/experiment.hpp"
#include "device/links/link.hpp"
#include "device/recording/csv_format.hpp"

#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QString>
#include <QStringList>

#include <cstdio>
#include <cstring>
#include <functional>
#include <memory>
#include <optional>
#include <utility>

namespace rwp::ctl {

using links::Link;
using links::LinkState;

/// What a command prints: lines on stdout (text), or one JSON object at the end (--json).
class Output {
public:
    explicit Output(bool json) : m_json(json) {}
    void line(const QString& s) {
        if (!m_json) {
            std::fprintf(stdout, "%s\n", s.toUtf8().constData());
            std::fflush(stdout);
        }
    }
    void error(const QString& s) {
        std::fprintf(stderr, "rwpctl: %s\n", s.toUtf8().constData());
        std::fflush(stderr);
        if (!m_json || !obj.contains(QStringLiteral("error"))) {
            obj.insert(QStringLiteral("error"), s);
        }
    }
    int finish(int code) {
        if (m_json) {
            obj.insert(QStringLiteral("ok"), code == kExitOk);
            obj.insert(QStringLiteral("exit_code"), code);
            std::fprintf(stdout, "%s\n", QJsonDocument(obj).toJson(QJsonDocument::Indented).constData());
            std::fflush(stdout);
        }
        return code;
    }
    [[nodiscard]] bool json() const { return m_json; }
    QJsonObject obj;

private:
    bool m_json;
};

struct Options {
    QString port;
    bool demo = false;
    bool json = false;
    double speed = 1.0;
    double timeoutS = 5.0;
    QString instructor;
    QString student;
    QString out;
    double seconds = -1.0;
    QString command;
    QStringList args;
};

struct UsageError {
    QString message;
};

/// Board state from the telemetry.
struct BoardWatch {
    explicit BoardWatch(Link& link) {
        QObject::connect(&link, &Link::samplesReady, [this](const recording::SampleBatch& b) {
            if (!b.isEmpty()) {
                last = b.back();
                have = true;
                samples += static_cast<std::uint64_t>(b.size());
            }
        });
    }
    recording::Sample last;
    bool have = false;
    std::uint64_t samples = 0;
};

/// A results file written like a recording: NAME.part first, renamed when complete (a full
/// disk leaves no half file). open() early, so a directory that cannot take it is found before
/// the run; commit() at the end.
class ResultFile {
public:
    explicit ResultFile(QString path) : m_path(std::move(path)), m_file(QFile::encodeName(m_path).toStdString()) {}
    bool open(QString* error) {
        if (!m_file.open()) {
            *error = QStringLiteral("cannot create %1: %2").arg(QString::fromStdString(m_file.partPath()),
                                                                QString::fromLocal8Bit(std::strerror(m_file.error())));
            return false;
        }
        return true;
    }
    bool commit(const QByteArray& bytes, QString* error) {
        if (!m_file.write(bytes.constData(), static_cast<std::size_t>(bytes.size())) || !m_file.commit()) {
            *error = QStringLiteral("cannot write %1: %2 (not written; the recordings are kept)")
                         .arg(m_path, QString::fromLocal8Bit(std::strerror(m_file.error())));
            m_file.discard();
            return false;
        }
        return true;
    }
    void discard() { m_file.discard(); }

private:
    QString m_path;
    platform::PartFile m_file;
};

[[nodiscard]] bool interrupted();

[[nodiscard]] QString signalName();

/// Runs the event loop until pred() (or a signal, or timeoutMs < 0 never). @return pred()
bool waitFor(const std::function<bool()>& pred, int timeoutMs, bool stopOnSignal = true);

/// Shortest decimal text of a float that reads back to it.
[[nodiscard]] QString fnum(float v);

[[nodiscard]] double jnum(float v);

[[nodiscard]] QString paramName(std::uint16_t id);

[[nodiscard]] QString stateName(protocol::SupervisorState s);

[[nodiscard]] QString modeName(protocol::ControlMode m);

[[nodiscard]] QString faultList(std::uint32_t f);

[[nodiscard]] QJsonArray faultArray(std::uint32_t f);

/// The usage text (rwpctl --help).
extern const char* const kUsage;

[[nodiscard]] Options parseArgs(const QStringList& argv);

[[nodiscard]] std::unique_ptr<Link> makeLink(const Options& o);

[[nodiscard]] int connectLink(Link& link, const BoardWatch& watch, const Options& o, Output& out);

/// Waits for a command's outcome; nullopt on a lost link / signal / timeout.
[[nodiscard]] std::optional<links::CommandOutcome> waitCommand(Link& link, std::uint32_t id, int ms);

[[nodiscard]] int commandExit(const std::optional<links::CommandOutcome>& oc);

[[nodiscard]] QStringList lockedFromInstructor(const Options& o, Output& out, int& code);

/// The link's own counters over the command (frames received, lost by sequence gap, rejected).
[[nodiscard]] QJsonObject statsJson(const links::LinkStats& st);

/// "telemetry: 9000 frames received, 1000 lost, 990 rejected" (counts of this command).
[[nodiscard]] QString statsLine(const links::LinkStats& a, const links::LinkStats& b);

/// A recording's summary (the recorder's: what the file holds and misses).
[[nodiscard]] QJsonObject summaryJson(const recording::RecordingSummary& s);

[[nodiscard]] links::LinkStats diffStats(const links::LinkStats& a, const links::LinkStats& b);

/// A link's reason as rwpctl reports it: rwpctl does not reconnect (it exits), so the link's
/// "; reconnecting" is not so here.
[[nodiscard]] QString withoutReconnecting(QString why);

// The commands (cmd_board.cpp, cmd_run.cpp). Each returns an ExitCode.
[[nodiscard]] int cmdInfo(Link& link, const BoardWatch& w, Output& out);
[[nodiscard]] int cmdGet(Link& link, const Options& o, Output& out);
[[nodiscard]] int cmdSet(Link& link, const Options& o, Output& out);
[[nodiscard]] int cmdMode(Link& link, const Options& o, Output& out);
[[nodiscard]] int cmdClearFault(Link& link, const BoardWatch& w, const Options& o, Output& out);
[[nodiscard]] int cmdDisarm(Link& link, Output& out);
[[nodiscard]] int cmdArm(Link& link, const BoardWatch& w, const Options& o, Output& out);
[[nodiscard]] int cmdRecord(Link& link, const BoardWatch& w, const Options& o, Output& out);
[[nodiscard]] int cmdExperiment(Link& link, const Options& o, Output& out, const lab::Experiment& exp,
                                const QStringList& locked, ResultFile& resultFile);

} // namespace rwp::ctl
