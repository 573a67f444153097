#include "device/lab/experiment_report.hpp"

#include "device/report/report.hpp"

#include <QDir>
#include <QFileInfo>

namespace rwp::lab {

bool writeExperimentReport(const ExperimentReportRequest& request, QStringList* written, QString* error) {
    report::ReportInput in;
    in.title = !request.title.isEmpty()            ? request.title
               : !request.experiment.title.isEmpty() ? request.experiment.title
                                                     : request.experiment.name;
    in.studentName = request.studentName;
    in.firmwareIdentity = request.identity.valid ? request.identity.summary() : QString();
    in.versions.push_back({QStringLiteral("rwpctl"), request.appVersion});
    if (request.identity.valid) {
        in.versions.push_back({QStringLiteral("firmware version"), request.identity.versionString()});
        in.versions.push_back({QStringLiteral("firmware target"), request.identity.targetName()});
        in.versions.push_back({QStringLiteral("protocol"), QString::number(request.identity.protocolVersion)});
        in.versions.push_back({QStringLiteral("schema hash"),
                               QStringLiteral("0x%1").arg(request.identity.schemaHash, 8, 16, QLatin1Char('0'))});
    }
    in.versions.push_back({QStringLiteral("link"), request.linkDescription});
    in.versions.push_back({QStringLiteral("experiment"), request.experiment.sourcePath.isEmpty()
                                                              ? request.experiment.name
                                                              : request.experiment.sourcePath});
    const ExperimentResult& r = request.result;
    QString notes = request.experiment.description;
    notes += QStringLiteral("\n\nResult: %1. ").arg(r.message);
    notes += r.disarmConfirmed ? QStringLiteral("The board was disarmed at the end (read back).")
                               : QStringLiteral("The disarm at the end was not confirmed (link lost; the "
                                                "board disarms itself after its link timeout).");
    for (const ExperimentRecording& rec : r.recordings) {
        if (!rec.complete) {
            notes += QStringLiteral("\n%1 was closed by the abort: it holds the rows recorded so far.")
                         .arg(QFileInfo(rec.path).fileName());
        }
    }
    in.notes = notes;
    // one run at a time: the memory does not grow with the number of recordings
    report::ReportSource source;
    source.count = static_cast<std::size_t>(r.recordings.size());
    source.load = [&r](std::size_t i, report::ReportRun& run, QString* why) {
        const ExperimentRecording& rec = r.recordings[static_cast<qsizetype>(i)];
        if (!report::loadReportRun(rec.path, {}, run, why)) {
            return false;
        }
        QStringList vars;
        for (const auto& [name, value] : rec.variables) {
            vars << QStringLiteral("%1 = %2").arg(name, QString::number(value, 'g', 7));
        }
        if (!vars.isEmpty()) {
            run.label = vars.join(QStringLiteral(", "));
        }
        return true;
    };
    source.cancelled = request.cancelled;
    const QDir dir(request.outputDir);
    const report::ReportResult res = report::writeReport(in, source, dir.filePath(QStringLiteral("report.html")),
                                                         dir.filePath(QStringLiteral("report.pdf")));
    if (written != nullptr) {
        written->clear();
        if (!res.htmlPath.isEmpty()) {
            *written << res.htmlPath;
        }
        if (!res.pdfPath.isEmpty()) {
            *written << res.pdfPath;
        }
    }
    if (!res.ok()) {
        if (error != nullptr) {
            *error = res.message;
        }
        return false;
    }
    return true;
}

} // namespace rwp::lab
