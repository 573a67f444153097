// rwpctl's board commands: info, get, set, mode, arm, disarm, clear-fault (docs/rwpctl.md).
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

namespace {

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

} // namespace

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

} // namespace rwp::ctl
