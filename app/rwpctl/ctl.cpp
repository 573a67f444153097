#include "app/rwpctl/ctl.hpp"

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

namespace {

using links::Link;
using links::LinkState;

// ---------------------------------------------------------------------------------------------
// Signals (core/platform): SIGINT / SIGTERM / SIGHUP set a flag and wake the event loop.

bool interrupted() { return platform::stopRequest() != 0; }

QString signalName() { return QString::fromLatin1(platform::stopRequestName()); }

/// Runs the event loop until pred() (or a signal, or timeoutMs < 0 never). @return pred()
bool waitFor(const std::function<bool()>& pred, int timeoutMs, bool stopOnSignal = true) {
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

// ---------------------------------------------------------------------------------------------
// Output.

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

// ---------------------------------------------------------------------------------------------
// Arguments.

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

const char* kUsage =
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

struct UsageError {
    QString message;
};

double positiveNumber(const QString& opt, const QString& v, bool allowZero) {
    bool ok = false;
    const double d = v.toDouble(&ok);
    if (!ok || !std::isfinite(d) || d < 0.0 || (!allowZero && d == 0.0)) {
        throw UsageError{QStringLiteral("%1 takes a %2 number, got '%3'")
                             .arg(opt, allowZero ? QStringLiteral("non-negative") : QStringLiteral("positive"), v)};
    }
    return d;
}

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

// ---------------------------------------------------------------------------------------------
// The link.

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

// ---------------------------------------------------------------------------------------------
// Commands.

int cmdInfo(Link& link, const BoardWatch& w, Output& out) {
    // the session publishes its counters every 100 ms of its clock
    waitFor([&] { return link.stats().framesReceived > 0; }, 1000);
    const links::FirmwareIdentity id = link.identity();
    const links::LinkStats st = link.stats();
    const recording::ParamTable params = link.paramValues();
    const auto mode = params.value(protocol::ParamId::Mode);
    out.line(QStringLiteral("firmware: %1").arg(id.summary()));
    out.line(QStringLiteral("target: %1").arg(id.targetName()));
    out.line(QStringLiteral("version: %1").arg(id.versionString()));
    out.line(QStringLiteral("protocol: v%1, schema 0x%2").arg(id.protocolVersion).arg(id.schemaHash, 8, 16, QLatin1Char('0')));
    out.line(QStringLiteral("params: %1, hash 0x%2, at boot: %3").arg(id.paramCount).arg(params.hash(), 8, 16, QLatin1Char('0')).arg(id.bootParamsText()));
    out.line(QStringLiteral("link: %1 (%2)").arg(link.description(), QString::fromLatin1(links::toString(link.state()))));
    out.line(QStringLiteral("state: %1").arg(stateName(w.last.supervisor)));
    out.line(QStringLiteral("mode: %1").arg(modeName(static_cast<protocol::ControlMode>(static_cast<int>(mode.value_or(0.0f))))));
    out.line(QStringLiteral("faults: %1").arg(faultList(w.last.faults)));
    out.line(QStringLiteral("time: %1 s").arg(w.last.t_s, 0, 'f', 3));
    out.line(QStringLiteral("frames: %1 received, %2 lost by sequence gap, %3 rejected (bad CRC/length)")
                 .arg(st.framesReceived).arg(st.lostBySeqGap).arg(st.badFrames));
    QJsonObject fw;
    fw.insert(QStringLiteral("name"), id.name);
    fw.insert(QStringLiteral("version"), id.versionString());
    fw.insert(QStringLiteral("target"), id.targetName());
    fw.insert(QStringLiteral("protocol_version"), id.protocolVersion);
    fw.insert(QStringLiteral("schema_hash"), QStringLiteral("0x%1").arg(id.schemaHash, 8, 16, QLatin1Char('0')));
    fw.insert(QStringLiteral("param_count"), id.paramCount);
    fw.insert(QStringLiteral("param_hash"), QStringLiteral("0x%1").arg(params.hash(), 8, 16, QLatin1Char('0')));
    fw.insert(QStringLiteral("boot_params"), id.bootParamsText());
    fw.insert(QStringLiteral("summary"), id.summary());
    out.obj.insert(QStringLiteral("firmware"), fw);
    out.obj.insert(QStringLiteral("link"), link.description());
    out.obj.insert(QStringLiteral("link_state"), QString::fromLatin1(links::toString(link.state())));
    out.obj.insert(QStringLiteral("state"), stateName(w.last.supervisor));
    out.obj.insert(QStringLiteral("mode"), modeName(static_cast<protocol::ControlMode>(static_cast<int>(mode.value_or(0.0f)))));
    out.obj.insert(QStringLiteral("faults"), faultArray(w.last.faults));
    out.obj.insert(QStringLiteral("time_s"), w.last.t_s);
    QJsonObject js;
    js.insert(QStringLiteral("frames_received"), static_cast<double>(st.framesReceived));
    js.insert(QStringLiteral("lost_by_seq_gap"), static_cast<double>(st.lostBySeqGap));
    js.insert(QStringLiteral("bad_frames"), static_cast<double>(st.badFrames));
    js.insert(QStringLiteral("frames_per_second"), st.framesPerSecond);
    js.insert(QStringLiteral("rtt_ms"), st.rttMs);
    // the firmware's own counters (STATS): what the board received from us, first thing to read
    // when a cable is bad
    waitFor([&] { return link.stats().haveFirmwareStats; }, 1500);
    const links::LinkStats fst = link.stats();
    if (fst.haveFirmwareStats) {
        const protocol::StatsMsg& f = fst.firmware;
        const std::pair<const char*, std::uint32_t> counters[] = {
            {"frames_sent", f.framesSent},       {"tx_dropped", f.txDropped},
            {"rx_ok", f.rxOk},                   {"rx_bad_crc", f.rxBadCrc},
            {"rx_bad_length", f.rxBadLength},    {"rx_unknown_id", f.rxUnknownId},
            {"rx_overflow", f.rxOverflow},       {"rx_cobs_error", f.rxCobsError},
            {"rx_seq_lost", f.rxSeqLost},        {"rx_runts", f.rxRunts},
            {"rx_seq_repeated", f.rxSeqRepeated}, {"rx_not_host", f.rxNotHost},
            {"rx_bad_payload", f.rxBadPayload},  {"loop_overruns", f.loopOverruns},
            {"telemetry_decimation", f.telemetryDecimation}, {"tick", f.tick},
        };
        QJsonObject fj;
        QStringList words;
        for (const auto& [name, value] : counters) {
            fj.insert(QString::fromLatin1(name), static_cast<double>(value));
            words << QStringLiteral("%1=%2").arg(QString::fromLatin1(name)).arg(value);
        }
        out.line(QStringLiteral("firmware STATS: %1").arg(words.join(QLatin1Char(' '))));
        out.obj.insert(QStringLiteral("firmware_stats"), fj);
    } else {
        out.line(QStringLiteral("firmware STATS: no answer"));
        out.obj.insert(QStringLiteral("firmware_stats"), QJsonValue());
    }
    out.obj.insert(QStringLiteral("stats"), js);
    return kExitOk;
}

int cmdGet(Link& link, const Options& o, Output& out) {
    std::vector<const protocol::ParamInfo*> which;
    for (const QString& n : o.args) {
        const protocol::ParamInfo* info = protocol::findParamByName(n.toStdString().c_str());
        if (info == nullptr) {
            out.error(QStringLiteral("unknown parameter '%1'").arg(n));
            return kExitUsage;
        }
        which.push_back(info);
    }
    if (which.empty()) {
        for (const protocol::ParamInfo& p : protocol::kParamTable) {
            which.push_back(&p);
        }
    }
    const recording::ParamTable t = link.paramValues();
    QJsonObject params;
    for (const protocol::ParamInfo* p : which) {
        const auto v = t.value(p->id);
        if (!v) {
            out.error(QStringLiteral("%1: no readback").arg(QString::fromLatin1(p->name)));
            return kExitLink;
        }
        out.line(QStringLiteral("%1=%2").arg(QString::fromLatin1(p->name), fnum(*v)));
        params.insert(QString::fromLatin1(p->name), jnum(*v));
    }
    out.obj.insert(QStringLiteral("params"), params);
    return kExitOk;
}

int cmdSet(Link& link, const Options& o, Output& out) {
    links::ParamGroupWrite group;
    int code = kExitOk;
    const QStringList locked = lockedFromInstructor(o, out, code);
    if (code != kExitOk) {
        return code;
    }
    for (const QString& a : o.args) {
        const qsizetype eq = a.indexOf(QLatin1Char('='));
        if (eq <= 0) {
            out.error(QStringLiteral("expected NAME=VALUE, got '%1'").arg(a));
            return kExitUsage;
        }
        const QString name = a.left(eq);
        const protocol::ParamInfo* info = protocol::findParamByName(name.toStdString().c_str());
        if (info == nullptr) {
            out.error(QStringLiteral("unknown parameter '%1'").arg(name));
            return kExitUsage;
        }
        bool ok = false;
        const float v = a.mid(eq + 1).toFloat(&ok);
        if (!ok) {
            out.error(QStringLiteral("%1: '%2' is not a number").arg(name, a.mid(eq + 1)));
            return kExitUsage;
        }
        for (const links::ParamWrite& w : group) {
            if (w.id == static_cast<std::uint16_t>(info->id)) {
                out.error(QStringLiteral("%1 given twice").arg(name));
                return kExitUsage;
            }
        }
        if (locked.contains(name)) {
            out.error(QStringLiteral("refused, nothing sent: %1 is locked by the instructor (%2)").arg(name, o.instructor));
            return kExitRefused;
        }
        group.push_back({static_cast<std::uint16_t>(info->id), v});
    }
    if (group.size() > protocol::kMaxBatchEntries) {
        out.error(QStringLiteral("at most %1 parameters at once").arg(protocol::kMaxBatchEntries));
        return kExitUsage;
    }
    std::optional<links::ParamWriteResult> result;
    const std::uint32_t id = link.writeParams(group);
    QObject::connect(&link, &Link::paramWriteFinished, [&](std::uint32_t rid, const links::ParamWriteResult& r) {
        if (rid == id) {
            result = r;
        }
    });
    waitFor([&] { return result.has_value() || link.state() != LinkState::Connected; }, 10000);
    if (!result) {
        out.error(interrupted() ? QStringLiteral("interrupted (%1)").arg(signalName())
                                : QStringLiteral("no answer: %1").arg(link.stateReason()));
        return interrupted() ? kExitAborted : kExitLink;
    }
    QJsonObject params;
    for (const links::ParamResult& p : result->results) {
        const QString n = paramName(p.id);
        if (p.haveInForce) {
            out.line(QStringLiteral("%1=%2%3").arg(n, fnum(p.inForce),
                                                   p.ok() ? QString() : QStringLiteral("  (refused: %1)").arg(p.error)));
            params.insert(n, jnum(p.inForce));
        } else {
            out.line(QStringLiteral("%1=?  (no readback)").arg(n));
            params.insert(n, QJsonValue());
        }
    }
    out.obj.insert(QStringLiteral("params"), params);
    out.obj.insert(QStringLiteral("message"), result->message);
    if (result->timedOut) {
        out.error(result->message);
        return kExitLink;
    }
    if (!result->ok) {
        out.error(QStringLiteral("refused: %1").arg(result->message));
        return kExitRefused;
    }
    return kExitOk;
}

int reportOutcome(const std::optional<links::CommandOutcome>& oc, Output& out, const QString& what) {
    if (!oc) {
        out.error(interrupted() ? QStringLiteral("interrupted (%1)").arg(signalName())
                                : QStringLiteral("%1: no answer (link lost)").arg(what));
        return interrupted() ? kExitAborted : kExitLink;
    }
    out.line(QStringLiteral("state=%1").arg(stateName(oc->state)));
    out.line(QStringLiteral("mode=%1").arg(modeName(oc->mode)));
    out.line(QStringLiteral("faults=%1").arg(faultList(oc->faults)));
    out.obj.insert(QStringLiteral("state"), stateName(oc->state));
    out.obj.insert(QStringLiteral("mode"), modeName(oc->mode));
    out.obj.insert(QStringLiteral("faults"), faultArray(oc->faults));
    out.obj.insert(QStringLiteral("message"), oc->message);
    const int code = commandExit(oc);
    if (code != kExitOk) {
        out.error(QStringLiteral("%1: %2").arg(what, oc->message));
    }
    return code;
}

int cmdMode(Link& link, const Options& o, Output& out) {
    const QString m = o.args.front();
    protocol::ControlMode mode = protocol::ControlMode::LqrOnly;
    if (m == QStringLiteral("lqr")) {
        mode = protocol::ControlMode::LqrOnly;
    } else if (m == QStringLiteral("ccbf")) {
        mode = protocol::ControlMode::LqrContinuousCbf;
    } else if (m == QStringLiteral("dcbf")) {
        mode = protocol::ControlMode::LqrDiscreteCbf;
    } else {
        out.error(QStringLiteral("mode is lqr, ccbf or dcbf, got '%1'").arg(m));
        return kExitUsage;
    }
    return reportOutcome(waitCommand(link, link.setMode(mode), 10000), out, QStringLiteral("mode"));
}

int cmdClearFault(Link& link, const BoardWatch& w, const Options& o, Output& out) {
    std::uint32_t mask = 0;
    for (const QString& n : o.args) {
        bool found = false;
        for (unsigned b = 0; b < protocol::fault::kCount; ++b) {
            if (n == QString::fromLatin1(protocol::fault::kNames[b])) {
                mask |= 1u << b;
                found = true;
            }
        }
        if (!found) {
            QStringList all;
            for (const char* k : protocol::fault::kNames) {
                all << QString::fromLatin1(k);
            }
            out.error(QStringLiteral("unknown fault '%1' (faults: %2)").arg(n, all.join(QStringLiteral(", "))));
            return kExitUsage;
        }
    }
    if (o.args.isEmpty()) {
        mask = protocol::fault::kAllDefined;
    }
    const std::optional<links::CommandOutcome> oc = waitCommand(link, link.clearFault(mask), 10000);
    if (oc && oc->result == protocol::CommandResult::FaultActive) {
        // the firmware names the conditions still present in the answer's fault flags
        out.obj.insert(QStringLiteral("still_present"), faultArray(oc->faults));
    }
    (void)w;
    return reportOutcome(oc, out, QStringLiteral("clear-fault"));
}

int cmdDisarm(Link& link, Output& out) {
    return reportOutcome(waitCommand(link, link.disarm(), 10000), out, QStringLiteral("disarm"));
}

int cmdArm(Link& link, const BoardWatch& w, const Options& o, Output& out) {
    QElapsedTimer t;
    t.start();
    std::optional<links::CommandOutcome> oc;
    for (;;) {
        oc = waitCommand(link, link.arm(), 10000);
        if (!oc || oc->result != protocol::CommandResult::LinkNotHealthy || t.elapsed() > 3000 || interrupted()) {
            break;
        }
        waitFor([] { return false; }, 100);
    }
    int code = reportOutcome(oc, out, QStringLiteral("arm"));
    if (code != kExitOk || o.seconds <= 0.0) {
        return code;
    }
    const double until = w.last.t_s + o.seconds;
    waitFor([&] {
        return w.last.t_s >= until || w.last.supervisor != protocol::SupervisorState::Armed ||
               link.state() != LinkState::Connected;
    }, -1);
    if (interrupted()) {
        (void)waitCommand(link, link.disarm(), 2000);
        out.error(QStringLiteral("interrupted (%1): disarmed").arg(signalName()));
        return kExitAborted;
    }
    if (w.last.supervisor != protocol::SupervisorState::Armed || link.state() != LinkState::Connected) {
        out.error(QStringLiteral("the board left the armed state at t = %1 s (faults: %2)")
                      .arg(w.last.t_s, 0, 'f', 3).arg(faultList(w.last.faults)));
        out.obj.insert(QStringLiteral("state"), stateName(w.last.supervisor));
        out.obj.insert(QStringLiteral("faults"), faultArray(w.last.faults));
        return kExitAborted;
    }
    out.line(QStringLiteral("held armed for %1 s of board time").arg(o.seconds));
    return kExitOk;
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

int cmdRecord(Link& link, const BoardWatch& w, const Options& o, Output& out) {
    const QString path = o.args.front();
    if (!path.endsWith(QStringLiteral(".csv"))) {
        out.error(QStringLiteral("the recording's name must end in .csv: %1").arg(path));
        return kExitUsage;
    }
    recording::Recorder rec;
    QString writeError;
    QObject::connect(&rec, &recording::Recorder::writeError, [&](const QString& m) { writeError = m; });
    links::followLink(rec, link);
    const links::LinkStats before = link.stats();
    QString why;
    if (!rec.start(path, links::recordingMetadata(link), &why)) {
        out.error(why);
        return kExitIo;
    }
    const double until = w.last.t_s + o.seconds;
    waitFor([&] { return w.last.t_s >= until || !writeError.isEmpty() || link.state() != LinkState::Connected; }, -1);
    const bool lost = link.state() != LinkState::Connected;
    const QString lostWhy = withoutReconnecting(link.stateReason());
    // cut short (a signal, a lost link): the file says so ('# aborted'), like an experiment's
    const QString cut = interrupted() ? QStringLiteral("interrupted (%1)").arg(signalName())
                        : lost        ? QStringLiteral("the link was lost: %1").arg(lostWhy)
                                      : QString();
    const bool stopped = cut.isEmpty() ? rec.stop(&why) : rec.stopAborted(cut, &why);
    rec.detach();
    const links::LinkStats after = link.stats();
    const recording::RecordingSummary sum = rec.summary();
    out.line(QStringLiteral("recorded %1: %2").arg(path, QString::fromStdString(sum.toText())));
    out.obj.insert(QStringLiteral("file"), path);
    out.obj.insert(QStringLiteral("rows"), static_cast<double>(rec.samplesWritten()));
    out.obj.insert(QStringLiteral("recording"), summaryJson(sum));
    out.obj.insert(QStringLiteral("telemetry"), statsJson(diffStats(before, after)));
    if (!writeError.isEmpty() || !stopped) {
        out.error(QStringLiteral("writing %1 failed: %2 (the rows before the failure are kept)")
                      .arg(path, writeError.isEmpty() ? why : writeError));
        return kExitIo;
    }
    if (interrupted()) {
        out.error(QStringLiteral("interrupted (%1): recording closed with its rows so far").arg(signalName()));
        return kExitAborted;
    }
    if (lost) {
        out.error(QStringLiteral("the link was lost: %1 (recording closed with its rows so far)").arg(lostWhy));
        return kExitAborted;
    }
    return kExitOk;
}

QJsonObject variablesJson(const QVector<QPair<QString, double>>& vars) {
    QJsonObject o;
    for (const auto& [n, v] : vars) {
        o.insert(n, v);
    }
    return o;
}

int cmdExperiment(Link& link, const Options& o, Output& out, const lab::Experiment& exp,
                  const QStringList& locked, ResultFile& resultFile) {
    lab::ExperimentRunner runner(link);
    lab::ExperimentRunnerOptions ro;
    ro.outputDir = o.out;
    ro.locked = locked;
    ro.appVersion = QCoreApplication::applicationVersion();
    QJsonArray steps;
    for (int i = 0; i < exp.steps.size(); ++i) {
        QJsonObject s;
        s.insert(QStringLiteral("index"), i + 1);
        s.insert(QStringLiteral("text"), exp.steps[i].text());
        s.insert(QStringLiteral("line"), exp.steps[i].line);
        s.insert(QStringLiteral("where"), exp.steps[i].where);
        s.insert(QStringLiteral("done"), false);
        steps.append(s);
    }
    const int n = static_cast<int>(exp.steps.size());
    QObject::connect(&runner, &lab::ExperimentRunner::stepStarted, [&](int i, const QString& text) {
        out.line(QStringLiteral("[%1/%2] %3").arg(i + 1).arg(n).arg(text));
    });
    QObject::connect(&runner, &lab::ExperimentRunner::stepFinished, [&](int i, bool ok, const QString& msg) {
        out.line(QStringLiteral("        %1 %2").arg(ok ? QStringLiteral("ok:") : QStringLiteral("FAILED:"),
                                                    withoutReconnecting(msg)));
        if (i >= 0 && i < steps.size()) {
            QJsonObject s = steps[i].toObject();
            s.insert(QStringLiteral("done"), true);
            s.insert(QStringLiteral("ok"), ok);
            s.insert(QStringLiteral("message"), withoutReconnecting(msg));
            steps[i] = s;
        }
    });
    QObject::connect(&runner, &lab::ExperimentRunner::aborting, [&](const QString& why) {
        out.line(QStringLiteral("ABORTING: %1 (disarming)").arg(withoutReconnecting(why)));
    });
    bool done = false;
    QObject::connect(&runner, &lab::ExperimentRunner::finished, [&](const lab::ExperimentResult&) { done = true; });
    const links::LinkStats before = link.stats();
    QString why;
    if (!runner.start(exp, ro, &why)) {
        out.error(why);
        return runner.result().refused && why.startsWith(QStringLiteral("refused")) ? kExitRefused
               : link.state() != LinkState::Connected                                  ? kExitLink
                                                                                      : kExitIo;
    }
    bool stopSent = false;
    waitFor([&] {
        if (interrupted() && !stopSent) {
            stopSent = true;
            runner.stop(QStringLiteral("interrupted (%1)").arg(signalName()));
        }
        return done;
    }, -1, false);
    const lab::ExperimentResult& r = runner.result();
    const links::LinkStats after = link.stats();

    QJsonArray recs;
    for (const lab::ExperimentRecording& rec : r.recordings) {
        out.line(QStringLiteral("recording %1 (%2): %3").arg(rec.path,
                     rec.complete ? QStringLiteral("complete")
                                  : QStringLiteral("closed by the abort with its rows so far"),
                     rec.summaryText));
        QJsonObject j;
        j.insert(QStringLiteral("file"), QFileInfo(rec.path).fileName());
        j.insert(QStringLiteral("path"), rec.path);
        j.insert(QStringLiteral("complete"), rec.complete);
        j.insert(QStringLiteral("rows"), static_cast<double>(rec.samples));
        j.insert(QStringLiteral("variables"), variablesJson(rec.variables));
        j.insert(QStringLiteral("summary"), summaryJson(rec.summary));
        j.insert(QStringLiteral("summary_text"), rec.summaryText);
        if (!rec.error.isEmpty()) {
            j.insert(QStringLiteral("error"), rec.error);
        }
        recs.append(j);
    }
    out.line(statsLine(before, after));
    out.line(QStringLiteral("result: %1; board %2").arg(withoutReconnecting(r.message),
        r.disarmConfirmed ? QStringLiteral("disarmed (read back)")
                          : QStringLiteral("not confirmed disarmed (link lost: the board disarms itself "
                                           "after its link timeout)")));
    QJsonObject summary;
    summary.insert(QStringLiteral("experiment"), exp.name);
    summary.insert(QStringLiteral("title"), exp.title);
    summary.insert(QStringLiteral("source"), exp.sourcePath);
    summary.insert(QStringLiteral("link"), link.description());
    summary.insert(QStringLiteral("firmware"), link.identity().summary());
    summary.insert(QStringLiteral("completed"), r.ok);
    summary.insert(QStringLiteral("aborted"), r.aborted);
    summary.insert(QStringLiteral("message"), withoutReconnecting(r.message));
    summary.insert(QStringLiteral("disarm_confirmed"), r.disarmConfirmed);
    summary.insert(QStringLiteral("faults"), faultArray(r.faults));
    summary.insert(QStringLiteral("steps"), steps);
    summary.insert(QStringLiteral("recordings"), recs);
    summary.insert(QStringLiteral("telemetry"), statsJson(diffStats(before, after)));
    summary.insert(QStringLiteral("elapsed_wall_s"), r.elapsedWall_s);
    for (auto it = summary.begin(); it != summary.end(); ++it) {
        out.obj.insert(it.key(), it.value());
    }
    int code = kExitOk;
    // the report, from what was recorded (also after an abort: the rows so far), one run at a
    // time; never after a signal (SIGINT / SIGTERM / SIGHUP end the run at once)
    lab::ExperimentReportRequest req;
    req.outputDir = o.out;
    req.experiment = exp;
    req.result = r;
    req.identity = link.identity();
    req.linkDescription = link.description();
    req.appVersion = QCoreApplication::applicationVersion();
    req.studentName = o.student;
    req.cancelled = [] { return interrupted(); };
    QString reportWhy;
    QStringList written;
    QString reportNote;
    if (interrupted()) {
        reportNote = QStringLiteral("none (interrupted by %1)").arg(signalName());
    } else if (r.recordings.isEmpty()) {
        reportNote = QStringLiteral("none (nothing was recorded)");
    } else if (!lab::writeExperimentReport(req, &written, &reportWhy)) {
        if (interrupted()) {
            reportNote = QStringLiteral("none (interrupted by %1)").arg(signalName());
        } else {
            out.error(QStringLiteral("report not written: %1").arg(reportWhy));
            code = kExitIo;
        }
    }
    if (!reportNote.isEmpty()) {
        out.line(QStringLiteral("report: %1").arg(reportNote));
        summary.insert(QStringLiteral("report_note"), reportNote);
    }
    for (const QString& w : written) {
        out.line(QStringLiteral("report: %1").arg(w));
    }
    out.obj.insert(QStringLiteral("report"), QJsonArray::fromStringList(written));
    summary.insert(QStringLiteral("report"), QJsonArray::fromStringList(written));
    summary.insert(QStringLiteral("interrupted"), interrupted());
    {
        QString jsonWhy;
        if (!resultFile.commit(QJsonDocument(summary).toJson(QJsonDocument::Indented), &jsonWhy)) {
            out.error(jsonWhy);
            code = kExitIo;
        }
    }
    if (interrupted()) {
        out.error(QStringLiteral("interrupted (%1): %2").arg(signalName(), r.aborted ? r.message : QStringLiteral("the run had ended; no report")));
        return kExitAborted;
    }
    if (r.aborted) {
        out.error(QStringLiteral("experiment aborted: %1").arg(withoutReconnecting(r.message)));
        for (const lab::ExperimentRecording& rec : r.recordings) {
            if (!rec.writeOk) {
                return kExitIo; // the abort came from a write error (disk full, file-size limit)
            }
        }
        return kExitAborted;
    }
    if (!r.ok) {
        return kExitRefused;
    }
    return code;
}

} // namespace

int run(const QStringList& argv) {
    Options o;
    try {
        o = parseArgs(argv);
    } catch (const UsageError& e) {
        std::fprintf(stderr, "rwpctl: %s\n%s", e.message.toUtf8().constData(), kUsage);
        return kExitUsage;
    }
    if (o.command == QStringLiteral("help")) {
        std::fputs(kUsage, stdout);
        return kExitOk;
    }
    Output out(o.json);
    out.obj.insert(QStringLiteral("command"), o.command);

    // everything that can be refused without a board is checked before connecting
    lab::Experiment exp;
    QStringList locked;
    if (o.command == QStringLiteral("experiment")) {
        lab::ExperimentError err;
        if (!lab::loadExperimentFile(o.args.front(), exp, err)) {
            out.error(err.toString());
            return out.finish(kExitUsage);
        }
        int code = kExitOk;
        locked = lockedFromInstructor(o, out, code);
        if (code != kExitOk) {
            return out.finish(code);
        }
        QStringList all = exp.locked;
        all << locked;
        const QStringList v = lab::lockedViolations(exp, all);
        if (!v.isEmpty()) {
            out.error(QStringLiteral("refused, nothing sent: ") + v.join(QStringLiteral("; ")));
            return out.finish(kExitRefused);
        }
    }

    // the results file's directory exists and takes a file before anything is sent
    std::unique_ptr<ResultFile> resultFile;
    if (o.command == QStringLiteral("experiment")) {
        if (!QDir().mkpath(o.out)) {
            out.error(QStringLiteral("cannot create the output directory %1").arg(o.out));
            return out.finish(kExitIo);
        }
        resultFile = std::make_unique<ResultFile>(QDir(o.out).filePath(QStringLiteral("experiment.json")));
        QString why;
        if (!resultFile->open(&why)) {
            out.error(why);
            return out.finish(kExitIo);
        }
    }

    platform::installStopHandler();
    std::unique_ptr<QSocketNotifier> notifier;
    if (platform::stopWakeFd() >= 0) { // wakes the event loop at once (POSIX)
        notifier = std::make_unique<QSocketNotifier>(platform::stopWakeFd(), QSocketNotifier::Read);
        QObject::connect(notifier.get(), &QSocketNotifier::activated, [] { platform::drainStopWake(); });
    }

    // one client per port (docs/device.md "A second client"): refused at once, in words
    QString holder;
    if (!o.port.isEmpty() && links::serialPortInUse(o.port, &holder)) {
        out.error(QStringLiteral("cannot connect to %1: %2, by %3").arg(o.port, QString::fromLatin1(links::kPortInUse), holder));
        return out.finish(kExitLink);
    }
    std::unique_ptr<Link> link = makeLink(o);
    BoardWatch watch(*link);
    int code = connectLink(*link, watch, o, out);
    if (code == kExitOk) {
        if (o.command == QStringLiteral("info")) {
            code = cmdInfo(*link, watch, out);
        } else if (o.command == QStringLiteral("get")) {
            code = cmdGet(*link, o, out);
        } else if (o.command == QStringLiteral("set")) {
            code = cmdSet(*link, o, out);
        } else if (o.command == QStringLiteral("mode")) {
            code = cmdMode(*link, o, out);
        } else if (o.command == QStringLiteral("arm")) {
            code = cmdArm(*link, watch, o, out);
        } else if (o.command == QStringLiteral("disarm")) {
            code = cmdDisarm(*link, out);
        } else if (o.command == QStringLiteral("clear-fault")) {
            code = cmdClearFault(*link, watch, o, out);
        } else if (o.command == QStringLiteral("record")) {
            code = cmdRecord(*link, watch, o, out);
        } else if (o.command == QStringLiteral("experiment")) {
            code = cmdExperiment(*link, o, out, exp, locked, *resultFile);
        }
    }
    link->close();
    return out.finish(code);
}

} // namespace rwp::ctl
