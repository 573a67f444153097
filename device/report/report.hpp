#pragma once
/// The lab report: one self-contained HTML file (figures as inline SVG drawn here, the metrics
/// tables, every parameter, the firmware identity and versions, the date, the student/group
/// name) and a PDF of the same content (QTextDocument + QPdfWriter: Qt Gui, no Widgets; works
/// with QT_QPA_PLATFORM=offscreen). Library rwp_report (device/report/).
///
/// Typical use (rwpctl after an experiment, the GUI from selected recordings):
///   rwp::report::ReportInput in;
///   in.studentName = "Group 3";
///   for (const QString& f : files) {
///       rwp::report::ReportRun run;
///       QString err;
///       if (!rwp::report::loadReportRun(f, {}, run, &err)) { ... }
///       in.runs.push_back(std::move(run));
///   }
///   const rwp::report::ReportResult r = rwp::report::writeReport(in, dir + "/report.html",
///                                                                dir + "/report.pdf");
///   if (!r.ok()) { print r.message; exit non-zero }

#include "core/metrics/metrics.hpp"
#include "device/recording/csv_reader.hpp"

#include <QString>
#include <QVector>

#include <functional>
#include <utility>
#include <vector>

namespace rwp::report {

/// One recording (bench or simulated) in the report.
struct ReportRun {
    QString label;                   ///< legend / table heading (default: the file name)
    QString path;                    ///< where it came from
    recording::Recording recording;
    metrics::Report metrics;
};

struct ReportInput {
    QString title = QStringLiteral("Reaction wheel pendulum: lab report");
    QString studentName;             ///< student or group name (shown at the top)
    QString date;                    ///< e.g. "2026-12-16 18:30 UTC"; empty: now (UTC)
    /// Firmware identity in words; empty: the first run's '# firmware' metadata.
    QString firmwareIdentity;
    /// Further identity lines (app version, protocol, schema hash, ...); the runs' own
    /// metadata is listed as well.
    QVector<QPair<QString, QString>> versions;
    /// Parameters to list; empty: every '# param_initial' of every run (one column per run).
    QVector<QPair<QString, QString>> parameters;
    QString notes;                   ///< free text (the experiment file, remarks)
    std::vector<ReportRun> runs;
};

enum class ReportStatus {
    Ok,
    NoRuns,          ///< nothing to report
    HtmlWriteFailed, ///< the HTML file could not be written (message says why: disk full, ...)
    PdfWriteFailed,  ///< the PDF could not be written
    RunUnreadable,   ///< a run of a ReportSource could not be read (message: file:line: what)
    Cancelled,       ///< ReportSource::cancelled said stop: nothing was written
};

struct ReportResult {
    ReportStatus status = ReportStatus::Ok;
    QString message;   ///< in words; empty when ok
    QString htmlPath;  ///< written (complete) files
    QString pdfPath;
    [[nodiscard]] bool ok() const { return status == ReportStatus::Ok; }
};

/// Read a recording and compute its metrics (options from metricsOptionsFor(recording, base)).
/// @return false with *error (file:line: what) if the file cannot be read
[[nodiscard]] bool loadReportRun(const QString& csvPath, const metrics::Options& base,
                                 ReportRun& out, QString* error = nullptr);

/// The whole report as one HTML document (inline SVG figures, no external resource).
[[nodiscard]] QString renderHtml(const ReportInput& input);

/// Where the runs of a streamed report come from: count runs, loaded one at a time by load(i)
/// (and dropped once written), so the memory of writeReport(header, source, ...) does not grow
/// with the number of runs (only each run's label and initial parameters are kept, for the
/// parameter table). cancelled (optional) is asked before each run: true stops, nothing is left.
struct ReportSource {
    std::size_t count = 0;
    std::function<bool(std::size_t index, ReportRun& out, QString* error)> load;
    std::function<bool()> cancelled;
};

/// The report of header (its runs are ignored) with the runs of source, streamed: the HTML and
/// the PDF are written as the runs are loaded (NAME.part, renamed when complete).
[[nodiscard]] ReportResult writeReport(const ReportInput& header, const ReportSource& source,
                                       const QString& htmlPath, const QString& pdfPath);

/// Write htmlPath and, unless pdfPath is empty, pdfPath. A write error (full disk, file-size
/// limit) is returned in words; a file that could not be completed is removed, never left half.
[[nodiscard]] ReportResult writeReport(const ReportInput& input, const QString& htmlPath,
                                       const QString& pdfPath);

} // namespace rwp::report
