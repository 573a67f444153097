// rwpctl's runs: record (a recording of S seconds of board time) and experiment (a plan from
// a file, its recordings, report and results file) (docs/rwpctl.md).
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

QJsonObject variablesJson(const QVector<QPair<QString, double>>& vars) {
    QJsonObject o;
    for (const auto& [n, v] : vars) {
        o.insert(n, v);
    }
    return o;
}

} // namespace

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

} // namespace rwp::ctl
