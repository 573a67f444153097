// rwpctl's shared pieces (support.hpp).
#include "app/rwpctl/support.hpp"

#include "core/platform/platform.hpp"
#include "core/protocol/params.hpp"
#include "device/recording/csv_writer.hpp"
#include "device/links/link_recording.hpp"
#include "device/lab/experiment.hpp"
#include "device/lab/experiment_report.hpp"
#include "device/recording/recorder.hpp"
#include "device/links/serial_link.hpp"
#include "device/links/serial_transport.hpp"
#include "device/links/simulated_link.hpp"

#include <QCoreApplication>
#include <QDir>
#include <QElapsedTimer>
#include <QFile>
#include <QFileInfo>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QSocketNotifier>
#include <QTimer>

#include <atomic>
#include <chrono>
#include <thread>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <functional>
#include <memory>
#include <optional>
#include <utility>

namespace rwp::ctl {

bool interrupted() { return platform::stopRequest() != 0; }

QString signalName() { return QString::fromLatin1(platform::stopRequestName()); }

/// Runs the event loop until pred() (or a signal, or timeoutMs < 0 never). @return pred()
bool waitFor(const std::function<bool()>& pred, int timeoutMs, bool stopOnSignal) {
    QElapsedTimer t;
    t.start();
    while (!pred()) {
        if ((stopOnSignal && interrupted()) || (timeoutMs >= 0 && t.elapsed() > timeoutMs)) {
            return pred();
        }
        QCoreApplication::processEvents(QEventLoop::AllEvents, 5);
        if (!pred()) {
            std::this_thread::sleep_for(std::chrono::milliseconds(1));
        }
    }
    return true;
}

/// Shortest decimal text of a float that reads back to it.
QString fnum(float v) { return QString::fromStdString(recording::formatCsvNumber(v)); }

double jnum(float v) { return fnum(v).toDouble(); }

QString paramName(std::uint16_t id) {
    const protocol::ParamInfo* info = protocol::findParam(id);
    return info != nullptr ? QString::fromLatin1(info->name) : QString::number(id);
}

QString stateName(protocol::SupervisorState s) {
    switch (s) {
    case protocol::SupervisorState::Armed:
        return QStringLiteral("armed");
    case protocol::SupervisorState::FaultLatched:
        return QStringLiteral("fault_latched");
    case protocol::SupervisorState::Disarmed:
        break;
    }
    return QStringLiteral("disarmed");
}

QString modeName(protocol::ControlMode m) {
    switch (m) {
    case protocol::ControlMode::LqrContinuousCbf:
        return QStringLiteral("ccbf");
    case protocol::ControlMode::LqrDiscreteCbf:
        return QStringLiteral("dcbf");
    case protocol::ControlMode::LqrOnly:
        break;
    }
    return QStringLiteral("lqr");
}

QString faultList(std::uint32_t f) {
    QStringList names;
    for (unsigned b = 0; b < protocol::fault::kCount; ++b) {
        if ((f & (1u << b)) != 0) {
            names << QString::fromLatin1(protocol::fault::kNames[b]);
        }
    }
    return names.isEmpty() ? QStringLiteral("none") : names.join(QLatin1Char(','));
}

QJsonArray faultArray(std::uint32_t f) {
    QJsonArray a;
    for (unsigned b = 0; b < protocol::fault::kCount; ++b) {
        if ((f & (1u << b)) != 0) {
            a.append(QString::fromLatin1(protocol::fault::kNames[b]));
        }
    }
    return a;
}

const char* const kUsage =
    "usage: rwpctl (--port P | --demo [--speed F]) [--json] [--timeout S] COMMAND\n"
    "commands:\n"
    "  info                          firmware identity, board state, link statistics\n"
    "  get [NAME...]                 parameter values read back from the board (all by default)\n"
    "  set NAME=VALUE...             one atomic write; prints the values in force\n"
    "  mode lqr|ccbf|dcbf            set the control mode\n"
    "  arm [--seconds S]             arm (and stay connected S seconds of board time)\n"
    "  disarm                        disarm\n"
    "  clear-fault [NAME...]         clear latched faults (all, or the named ones: link_lost,\n"
    "                                pendulum_fallen, wheel_overspeed, ...)\n"
    "  record FILE.csv --seconds S   record S seconds of board time\n"
    "  experiment FILE --out DIR     run an experiment (docs/experiments.md), recordings and\n"
    "             [--instructor F]   report.html / report.pdf in DIR; F locks parameters;\n"
    "             [--student NAME]   NAME on the report\n"
    "  flash [FILE.hex] [--loader P] write the Teensy image (default: the packaged one) and check\n"
    "                                the board that comes back (rwpctl flash --help)\n"
    "exit codes: 0 ok, 2 usage, 3 link, 4 file I/O, 5 refused, 6 aborted (docs/rwpctl.md)\n";

namespace {

double positiveNumber(const QString& opt, const QString& v, bool allowZero) {
    bool ok = false;
    const double d = v.toDouble(&ok);
    if (!ok || !std::isfinite(d) || d < 0.0 || (!allowZero && d == 0.0)) {
        throw UsageError{QStringLiteral("%1 takes a %2 number, got '%3'")
                             .arg(opt, allowZero ? QStringLiteral("non-negative") : QStringLiteral("positive"), v)};
    }
    return d;
}

} // namespace

Options parseArgs(const QStringList& argv) {
    Options o;
    auto value = [&](int& i) -> QString {
        if (i + 1 >= argv.size()) {
            throw UsageError{QStringLiteral("%1 needs a value").arg(argv[i])};
        }
        return argv[++i];
    };
    for (int i = 1; i < argv.size(); ++i) {
        const QString& a = argv[i];
        if (a == QStringLiteral("--port")) {
            o.port = value(i);
        } else if (a == QStringLiteral("--demo")) {
            o.demo = true;
        } else if (a == QStringLiteral("--json")) {
            o.json = true;
        } else if (a == QStringLiteral("--speed")) {
            o.speed = positiveNumber(a, value(i), false);
        } else if (a == QStringLiteral("--timeout")) {
            o.timeoutS = positiveNumber(a, value(i), false);
        } else if (a == QStringLiteral("--instructor")) {
            o.instructor = value(i);
        } else if (a == QStringLiteral("--student")) {
            o.student = value(i);
        } else if (a == QStringLiteral("--out")) {
            o.out = value(i);
        } else if (a == QStringLiteral("--seconds")) {
            o.seconds = positiveNumber(a, value(i), true);
        } else if (a == QStringLiteral("-h") || a == QStringLiteral("--help")) {
            o.command = QStringLiteral("help");
            return o;
        } else if (a.startsWith(QStringLiteral("--"))) {
            throw UsageError{QStringLiteral("unknown option %1").arg(a)};
        } else if (o.command.isEmpty()) {
            o.command = a;
        } else {
            o.args << a;
        }
    }
    if (o.command.isEmpty()) {
        throw UsageError{QStringLiteral("no command")};
    }
    static const QStringList kCommands = {QStringLiteral("info"),   QStringLiteral("get"),
                                          QStringLiteral("set"),    QStringLiteral("mode"),
                                          QStringLiteral("arm"),    QStringLiteral("disarm"),
                                          QStringLiteral("record"), QStringLiteral("experiment"),
                                          QStringLiteral("clear-fault")};
    if (!kCommands.contains(o.command)) {
        throw UsageError{QStringLiteral("unknown command '%1'").arg(o.command)};
    }
    if (o.demo == !o.port.isEmpty()) {
        throw UsageError{QStringLiteral("give exactly one of --port P and --demo")};
    }
    if (!o.demo && o.speed != 1.0) {
        throw UsageError{QStringLiteral("--speed is for --demo")};
    }
    auto noArgs = [&] {
        if (!o.args.isEmpty()) {
            throw UsageError{QStringLiteral("%1 takes no arguments, got '%2'").arg(o.command, o.args.join(QLatin1Char(' ')))};
        }
    };
    if (o.command == QStringLiteral("info") || o.command == QStringLiteral("disarm") ||
        o.command == QStringLiteral("arm")) {
        noArgs();
    } else if (o.command == QStringLiteral("set") && o.args.isEmpty()) {
        throw UsageError{QStringLiteral("set needs NAME=VALUE")};
    } else if (o.command == QStringLiteral("mode") && o.args.size() != 1) {
        throw UsageError{QStringLiteral("mode takes one of lqr, ccbf, dcbf")};
    } else if (o.command == QStringLiteral("record")) {
        if (o.args.size() != 1 || o.seconds <= 0.0) {
            throw UsageError{QStringLiteral("record FILE.csv --seconds S (S > 0)")};
        }
    } else if (o.command == QStringLiteral("experiment")) {
        if (o.args.size() != 1 || o.out.isEmpty()) {
            throw UsageError{QStringLiteral("experiment FILE --out DIR")};
        }
    }
    if (o.seconds >= 0.0 && o.command != QStringLiteral("record") && o.command != QStringLiteral("arm")) {
        throw UsageError{QStringLiteral("--seconds is for record and arm")};
    }
    if (!o.out.isEmpty() && o.command != QStringLiteral("experiment")) {
        throw UsageError{QStringLiteral("--out is for experiment")};
    }
    return o;
}

std::unique_ptr<Link> makeLink(const Options& o) {
    if (o.demo) {
        links::SimulatedLinkOptions s;
        s.applyScenario = false; // a freshly booted board: defaults, disarmed, nothing queued
        s.autoArm = false;
        s.speed = o.speed;
        return std::make_unique<links::SimulatedLink>(s);
    }
    return std::make_unique<links::SerialLink>(o.port);
}

int connectLink(Link& link, const BoardWatch& watch, const Options& o, Output& out) {
    link.open();
    const int ms = static_cast<int>(o.timeoutS * 1000.0);
    waitFor([&] {
        const LinkState s = link.state();
        return s == LinkState::Connected || s == LinkState::VersionMismatch;
    }, ms);
    if (interrupted()) {
        out.error(QStringLiteral("interrupted (%1) while connecting").arg(signalName()));
        return kExitAborted;
    }
    if (link.state() != LinkState::Connected) {
        out.error(QStringLiteral("cannot connect to %1: %2 (%3)")
                      .arg(link.description(), link.stateReason(),
                           QString::fromLatin1(links::toString(link.state()))));
        return kExitLink;
    }
    // the session reads every parameter back after the handshake; wait for them and a sample
    if (!waitFor([&] { return link.paramValues().complete() && watch.have; }, ms)) {
        if (interrupted()) {
            return kExitAborted;
        }
        out.error(QStringLiteral("connected to %1, but the parameter readback / telemetry did not "
                                 "come within %2 s").arg(link.description()).arg(o.timeoutS));
        return kExitLink;
    }
    return kExitOk;
}

/// Waits for a command's outcome; nullopt on a lost link / signal / timeout.
std::optional<links::CommandOutcome> waitCommand(Link& link, std::uint32_t id, int ms) {
    std::optional<links::CommandOutcome> result;
    const QMetaObject::Connection c = QObject::connect(
        &link, &Link::commandFinished, [&](std::uint32_t rid, const links::CommandOutcome& oc) {
            if (rid == id) {
                result = oc;
            }
        });
    waitFor([&] { return result.has_value() || link.state() != LinkState::Connected; }, ms);
    QObject::disconnect(c);
    return result;
}

int commandExit(const std::optional<links::CommandOutcome>& oc) {
    if (!oc || oc->timedOut) {
        return kExitLink;
    }
    return oc->ok() ? kExitOk : kExitRefused;
}

QStringList lockedFromInstructor(const Options& o, Output& out, int& code) {
    QStringList locked;
    code = kExitOk;
    if (!o.instructor.isEmpty()) {
        QString why;
        if (!lab::loadInstructorFile(o.instructor, locked, &why)) {
            out.error(why);
            code = kExitUsage;
        }
    }
    return locked;
}

/// The link's own counters over the command (frames received, lost by sequence gap, rejected).
QJsonObject statsJson(const links::LinkStats& st) {
    QJsonObject js;
    js.insert(QStringLiteral("frames_received"), static_cast<double>(st.framesReceived));
    js.insert(QStringLiteral("samples"), static_cast<double>(st.samples));
    js.insert(QStringLiteral("lost_by_seq_gap"), static_cast<double>(st.lostBySeqGap));
    js.insert(QStringLiteral("bad_frames"), static_cast<double>(st.badFrames));
    return js;
}

/// "telemetry: 9000 frames received, 1000 lost, 990 rejected" (counts of this command).
QString statsLine(const links::LinkStats& a, const links::LinkStats& b) {
    return QStringLiteral("telemetry: %1 frames received, %2 lost by sequence gap, %3 rejected")
        .arg(b.framesReceived - a.framesReceived)
        .arg(b.lostBySeqGap - a.lostBySeqGap)
        .arg(b.badFrames - a.badFrames);
}

/// A recording's summary (the recorder's: what the file holds and misses).
QJsonObject summaryJson(const recording::RecordingSummary& s) {
    QJsonObject j;
    j.insert(QStringLiteral("samples"), static_cast<double>(s.samples));
    j.insert(QStringLiteral("frames_received"), static_cast<double>(s.framesReceived));
    j.insert(QStringLiteral("frames_lost"), static_cast<double>(s.framesLost));
    j.insert(QStringLiteral("frames_rejected"), static_cast<double>(s.framesRejected));
    j.insert(QStringLiteral("queue_dropped"), static_cast<double>(s.queueDropped));
    j.insert(QStringLiteral("coverage"), s.coverage());
    j.insert(QStringLiteral("write_failed"), s.writeFailed);
    // what the file on disk holds: its first and last sample, its empty (gap) rows
    j.insert(QStringLiteral("first_t_s"), s.samples > 0 ? QJsonValue(s.firstT) : QJsonValue());
    j.insert(QStringLiteral("last_t_s"), s.samples > 0 ? QJsonValue(s.lastT) : QJsonValue());
    j.insert(QStringLiteral("gap_rows"), static_cast<double>(s.linkGaps + s.queueGaps + s.linkDowns));
    j.insert(QStringLiteral("link_downs"), static_cast<double>(s.linkDowns));
    j.insert(QStringLiteral("missing_frames"), static_cast<double>(s.missingFrames));
    j.insert(QStringLiteral("unwritten"), static_cast<double>(s.unwritten));
    return j;
}

links::LinkStats diffStats(const links::LinkStats& a, const links::LinkStats& b) {
    links::LinkStats d = b;
    d.framesReceived = b.framesReceived - a.framesReceived;
    d.samples = b.samples - a.samples;
    d.lostBySeqGap = b.lostBySeqGap - a.lostBySeqGap;
    d.badFrames = b.badFrames - a.badFrames;
    return d;
}

/// A link's reason as rwpctl reports it: rwpctl does not reconnect (it exits), so the link's
/// "; reconnecting" is not so here.
QString withoutReconnecting(QString why) {
    why.remove(QStringLiteral("; reconnecting"));
    why.remove(QStringLiteral(" (retrying)"));
    return why;
}

} // namespace rwp::ctl
