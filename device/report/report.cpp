#include "device/report/report.hpp"

#include "device/report/figure.hpp"

#include "core/platform/platform.hpp"
#include "device/recording/recording_metrics.hpp"

#include <QAbstractTextDocumentLayout>
#include <QDateTime>
#include <QFile>
#include <QFileInfo>
#include <QFont>
#include <QImage>
#include <QPainter>
#include <QPainterPath>
#include <QPdfWriter>
#include <QTextDocument>
#include <QUrl>

#include <algorithm>
#include <memory>
#include <utility>
#include <vector>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <limits>

namespace rwp::report {

using detail::esc;
using detail::image;
using detail::num;
using detail::runFigure;
using detail::svg;

namespace {

// ---------------------------------------------------------------------------------------------
// Tables
// ---------------------------------------------------------------------------------------------

QString fmtMs(double s) { return QString::number(s * 1e3, 'f', 1); }
QString fmtMrad(double r) { return QString::number(r * 1e3, 'f', 2); }

/// The metrics with one row per quantity and one column per pulse (and the whole run): the
/// names keep their words on an A4 page, however many quantities there are. More than
/// kPulsesPerTable pulses continue in another table of the same rows.
QString pulseTable(const metrics::Report& m) {
    constexpr std::size_t kPulsesPerTable = 8;
    struct Column {
        QString head;
        const metrics::IntervalMetrics* x;
        QString tOn, amp, over, settle;
    };
    std::vector<Column> cols;
    for (const metrics::PulseMetrics& p : m.pulses) {
        cols.push_back({QStringLiteral("pulse %1").arg(p.index), &p, QString::number(p.tOn, 'f', 3),
                        fmtMrad(p.amplitude), QString::number(100.0 * p.overshoot, 'f', 1),
                        p.settled ? fmtMs(p.settlingTime) : QStringLiteral("not settled")});
    }
    const Column run{QStringLiteral("run"), &m.run, QString::number(m.run.tStart, 'f', 3),
                     QStringLiteral("-"), QStringLiteral("-"), QStringLiteral("-")};
    using Cell = QString (*)(const Column&);
    const std::pair<const char*, Cell> rows[] = {
        {"start [s]", [](const Column& c) { return c.tOn; }},
        {"amplitude [mrad]", [](const Column& c) { return c.amp; }},
        {"peak |alpha| [mrad]", [](const Column& c) { return fmtMrad(c.x->peakAbsAlpha); }},
        {"margin to alpha_max [mrad]", [](const Column& c) { return fmtMrad(c.x->margin); }},
        {"overshoot [%]", [](const Column& c) { return c.over; }},
        {"settling [ms]", [](const Column& c) { return c.settle; }},
        {"min barrier", [](const Column& c) { return num(c.x->minBarrier, 4); }},
        {"time unsafe [ms]", [](const Column& c) { return fmtMs(c.x->timeUnsafe); }},
        {"peak |u| [duty]", [](const Column& c) { return num(c.x->peakAbsU, 3); }},
        {"time saturated [ms]", [](const Column& c) { return fmtMs(c.x->timeSaturated); }},
        {"filter active [ms]", [](const Column& c) { return fmtMs(c.x->timeFiltered); }},
        {"u steps while the filter acts: mean [duty]", [](const Column& c) { return num(c.x->duActiveMean, 3); }},
        {"u steps while the filter acts: p99 [duty]", [](const Column& c) { return num(c.x->duActiveP99, 3); }},
        {"u steps > 0.5 while the filter acts", [](const Column& c) { return QString::number(c.x->duActiveOver); }},
    };
    QString o;
    std::size_t from = 0;
    do {
        const std::size_t to = std::min(cols.size(), from + kPulsesPerTable);
        std::vector<const Column*> part;
        for (std::size_t i = from; i < to; ++i) {
            part.push_back(&cols[i]);
        }
        if (to == cols.size()) {
            part.push_back(&run);
        }
        o += QStringLiteral("<table border=\"1\" cellspacing=\"0\" cellpadding=\"3\">\n<tr><th>metric</th>");
        for (const Column* c : part) {
            o += QStringLiteral("<th>%1</th>").arg(c == &run ? QStringLiteral("<b>run</b>") : c->head);
        }
        o += QStringLiteral("</tr>\n");
        for (const auto& [name, cell] : rows) {
            o += QStringLiteral("<tr><td>%1</td>").arg(esc(QString::fromLatin1(name)));
            for (const Column* c : part) {
                o += QStringLiteral("<td align=\"right\">%1</td>").arg(cell(*c));
            }
            o += QStringLiteral("</tr>\n");
        }
        o += QStringLiteral("</table>\n");
        from = to;
    } while (from < cols.size());
    return o;
}

QString runLabel(const ReportRun& r) {
    return r.label.isEmpty() ? QFileInfo(r.path).fileName() : r.label;
}

/// What the parameter table needs of a run (kept for every run while the runs stream past).
struct RunDigest {
    QString label;
    std::vector<std::pair<std::string, float>> initialParams;
    [[nodiscard]] double initialParam(const std::string& name) const {
        for (const auto& p : initialParams) {
            if (p.first == name) {
                return static_cast<double>(p.second);
            }
        }
        return std::numeric_limits<double>::quiet_NaN();
    }
};

RunDigest digestOf(const ReportRun& r) { return RunDigest{runLabel(r), r.recording.initialParams}; }

QString paramsTable(const QVector<QPair<QString, QString>>& parameters, const std::vector<RunDigest>& runs) {
    QString o = QStringLiteral("<table border=\"1\" cellspacing=\"0\" cellpadding=\"3\">\n");
    if (!parameters.isEmpty()) {
        o += QStringLiteral("<tr><th>parameter</th><th>value</th></tr>\n");
        for (const auto& p : parameters) {
            o += QStringLiteral("<tr><td>%1</td><td>%2</td></tr>\n").arg(esc(p.first), esc(p.second));
        }
    } else {
        // every initial parameter, one column per run; a row differs -> highlighted
        QStringList names;
        for (const RunDigest& r : runs) {
            for (const auto& p : r.initialParams) {
                const QString n = QString::fromStdString(p.first);
                if (!names.contains(n)) {
                    names << n;
                }
            }
        }
        o += QStringLiteral("<tr><th>parameter</th>");
        for (const RunDigest& r : runs) {
            o += QStringLiteral("<th>%1</th>").arg(esc(r.label));
        }
        o += QStringLiteral("</tr>\n");
        for (const QString& n : names) {
            QStringList vals;
            for (const RunDigest& r : runs) {
                const double v = r.initialParam(n.toStdString());
                vals << (std::isfinite(v) ? QString::number(v, 'g', 7) : QStringLiteral("-"));
            }
            const bool differs = vals.size() > 1 && vals.count(vals.front()) != vals.size();
            o += differs ? QStringLiteral("<tr bgcolor=\"#fff3c4\"><td><b>%1</b></td>").arg(esc(n))
                         : QStringLiteral("<tr><td>%1</td>").arg(esc(n));
            for (const QString& v : vals) {
                o += QStringLiteral("<td>%1</td>").arg(v);
            }
            o += QStringLiteral("</tr>\n");
        }
    }
    o += QStringLiteral("</table>\n");
    return o;
}

/// The document in three parts, so that a report of many runs streams: the head (title, identity,
/// notes), one part per run, the tail (the parameter table). Figures are SVG (html) or
/// <img src="fig:N"> (the PDF's QTextDocument of that run).
QString headHtml(const ReportInput& in, const QString& firstRunFirmware, bool forPdf) {
    const QString date = !in.date.isEmpty()
                             ? in.date
                             : QDateTime::currentDateTimeUtc().toString(QStringLiteral("yyyy-MM-dd HH:mm 'UTC'"));
    QString firmware = in.firmwareIdentity;
    if (firmware.isEmpty()) {
        firmware = firstRunFirmware;
    }
    QString o;
    o += QStringLiteral("<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>%1</title>\n")
             .arg(esc(in.title));
    if (!forPdf) {
        o += QStringLiteral("<style>body{font-family:sans-serif;max-width:60em;margin:1em auto;}"
                            "table{border-collapse:collapse;font-size:90%;}th{background:#eee;}"
                            "td,th{padding:2px 6px;}</style>\n");
    }
    o += QStringLiteral("</head><body>\n<h1>%1</h1>\n").arg(esc(in.title));
    o += QStringLiteral("<table cellpadding=\"2\">\n<tr><td><b>Student / group</b></td><td>%1</td></tr>\n"
                        "<tr><td><b>Date</b></td><td>%2</td></tr>\n"
                        "<tr><td><b>Firmware</b></td><td>%3</td></tr>\n")
             .arg(esc(in.studentName.isEmpty() ? QStringLiteral("(not given)") : in.studentName),
                  esc(date), esc(firmware.isEmpty() ? QStringLiteral("(unknown)") : firmware));
    for (const auto& v : in.versions) {
        o += QStringLiteral("<tr><td><b>%1</b></td><td>%2</td></tr>\n").arg(esc(v.first), esc(v.second));
    }
    o += QStringLiteral("</table>\n");
    if (!in.notes.isEmpty()) {
        o += QStringLiteral("<p>%1</p>\n").arg(esc(in.notes));
    }
    return o;
}

QString runHtml(const ReportRun& r, int figNo, bool forPdf) {
    QString o;
    // in the PDF every run after the first starts a page (its own section): its facts, then its
    // metrics (a table that stays whole under its heading), then its figure (one image, moved
    // whole to the next page if it does not fit)
    o += QStringLiteral("<h2>Run %1: %2</h2>\n").arg(figNo).arg(esc(runLabel(r)));
    {
        const recording::Recording& rec = r.recording;
        auto m = [&rec](const char* k) { return esc(QString::fromStdString(rec.meta(k))); };
        o += QStringLiteral("<table cellpadding=\"2\">\n");
        const std::pair<QString, QString> rows[] = {
            {QStringLiteral("File"), esc(r.path)},
            {QStringLiteral("Mode"), m("mode")},
            {QStringLiteral("Link"), m("link_kind") + QStringLiteral(" ") + m("link")},
            {QStringLiteral("Firmware"), m("firmware")},
            {QStringLiteral("App version"), m("app") + QStringLiteral(" ") + m("app_version")},
            {QStringLiteral("Protocol / schema hash"),
             m("protocol_version") + QStringLiteral(" / ") + m("schema_hash")},
            {QStringLiteral("Parameter hash"), m("param_hash")},
            {QStringLiteral("Scenario"), m("scenario")},
            {QStringLiteral("Started"), m("start_time")},
            {QStringLiteral("Recording"), esc(QString::fromStdString(rec.summary().toText()))},
            {QStringLiteral("Aborted"),
             rec.aborted ? QStringLiteral("<b>yes</b>: %1").arg(esc(QString::fromStdString(rec.abortReason)))
                         : QString()},
        };
        for (const auto& row : rows) {
            if (row.second.trimmed().isEmpty() || row.second.trimmed() == QStringLiteral("/")) {
                continue;
            }
            o += QStringLiteral("<tr><td valign=\"top\"><b>%1</b></td><td>%2</td></tr>\n")
                     .arg(row.first, row.second);
        }
        o += QStringLiteral("</table>\n");
    }
    o += QStringLiteral("<h3>Metrics (band %1 mrad, alpha_max %2 mrad)</h3>\n")
             .arg(fmtMrad(r.metrics.options.band), fmtMrad(r.metrics.options.alphaMax));
    o += pulseTable(r.metrics);
    if (forPdf) {
        // sized so that a run's facts, metrics and figure share one A4 page (the height
        // follows the image's aspect)
        o += QStringLiteral("<p><img src=\"fig:%1\" width=\"380\"></p>\n").arg(figNo);
    } else {
        o += QStringLiteral("<figure>\n") + svg(runFigure(r)) +
             QStringLiteral("<figcaption>Figure %1: alpha with the reference and "
                            "&plusmn;alpha_max, the barrier, u and u_nom.</figcaption></figure>\n")
                 .arg(figNo);
    }
    return o;
}

QString tailHtml(const QVector<QPair<QString, QString>>& parameters, const std::vector<RunDigest>& runs) {
    return QStringLiteral("<h2>Parameters</h2>\n") + paramsTable(parameters, runs) +
           QStringLiteral("</body></html>\n");
}

/// A file written as PATH.part and renamed to PATH when complete (core/platform PartFile); a
/// write error (full disk, a file-size limit) is kept in words and the part file is removed,
/// never left half.
class PartFile {
public:
    explicit PartFile(QString path) : m_path(std::move(path)), m_file(QFile::encodeName(m_path).toStdString()) {}

    bool open() {
        if (!m_file.open()) {
            m_error = QStringLiteral("cannot create %1: %2").arg(m_path, QString::fromLocal8Bit(std::strerror(m_file.error())));
            return false;
        }
        return true;
    }
    bool write(const QByteArray& bytes) {
        if (!m_error.isEmpty()) {
            return false;
        }
        if (!m_file.write(bytes.constData(), static_cast<std::size_t>(bytes.size()))) {
            failWith(m_file.error());
            return false;
        }
        return true;
    }
    /// fsync, close, rename. @return false with error()
    bool commit() {
        if (!m_error.isEmpty()) {
            m_file.discard();
            return false;
        }
        if (!m_file.commit()) {
            failWith(m_file.error());
            return false;
        }
        return true;
    }
    void discard() { m_file.discard(); }
    void failWith(int e) {
        if (m_error.isEmpty()) {
            m_error = QStringLiteral("cannot write %1: %2 (the file was not written)")
                          .arg(m_path, QString::fromLocal8Bit(std::strerror(e)));
        }
    }
    [[nodiscard]] const QString& error() const { return m_error; }
    [[nodiscard]] const QString& path() const { return m_path; }

private:
    QString m_path;
    platform::PartFile m_file;
    QString m_error;
};

/// A QIODevice over a PartFile, for QPdfWriter: the PDF goes to the disk as it is produced
/// (nothing of it is held in memory), and a write error is the PartFile's.
class PartDevice final : public QIODevice {
public:
    explicit PartDevice(PartFile& file) : m_file(file) {}
    [[nodiscard]] bool isSequential() const override { return true; }

protected:
    qint64 readData(char*, qint64) override { return -1; }
    qint64 writeData(const char* data, qint64 n) override {
        return m_file.write(QByteArray::fromRawData(data, static_cast<qsizetype>(n))) ? n : -1;
    }

private:
    PartFile& m_file;
};

/// The PDF, one section at a time: each section (the head with the first run, each further run,
/// the parameters) is its own QTextDocument laid out on the writer's page and painted page by
/// page, so only one run's figure and text exist at a time.
class PdfSections {
public:
    PdfSections(QIODevice* device, const QString& title) : m_writer(device) {
        m_writer.setTitle(title);
        m_writer.setCreator(QStringLiteral("rwpbench"));
        m_writer.setPageSize(QPageSize(QPageSize::A4));
        m_writer.setResolution(150);
        m_writer.setPageMargins(QMarginsF(15, 15, 15, 15), QPageLayout::Millimeter);
        m_font = QFont(QStringLiteral("sans-serif"));
        m_font.setPointSizeF(8.5);
    }
    bool begin() { return m_painter.begin(&m_writer); }
    void section(const QString& html, const QImage* figure, int figNo) {
        QTextDocument doc;
        doc.setDefaultFont(m_font);
        doc.documentLayout()->setPaintDevice(&m_writer);
        const QSizeF page(m_writer.width(), m_writer.height());
        doc.setPageSize(page);
        if (figure != nullptr) {
            doc.addResource(QTextDocument::ImageResource, QUrl(QStringLiteral("fig:%1").arg(figNo)), *figure);
        }
        doc.setHtml(html);
        const int pages = doc.pageCount();
        for (int p = 0; p < pages; ++p) {
            if (!m_first) {
                (void)m_writer.newPage();
            }
            m_first = false;
            m_painter.save();
            const double top = p * page.height();
            m_painter.translate(0.0, -top);
            doc.drawContents(&m_painter, QRectF(0.0, top, page.width(), page.height()));
            m_painter.restore();
        }
    }
    bool end() { return m_painter.end(); }

private:
    QPdfWriter m_writer;
    QPainter m_painter;
    QFont m_font;
    bool m_first = true;
};

} // namespace

bool loadReportRun(const QString& csvPath, const metrics::Options& base, ReportRun& out,
                   QString* error) {
    recording::CsvError err;
    out = ReportRun{};
    out.path = csvPath;
    out.label = QFileInfo(csvPath).completeBaseName();
    if (!recording::parseRecordingFile(QFile::encodeName(csvPath).toStdString(), out.recording, err,
                                    true)) {
        if (error != nullptr) {
            *error = QString::fromStdString(err.toString(QFile::encodeName(csvPath).toStdString()));
        }
        return false;
    }
    out.metrics = recording::analyzeRecording(out.recording,
                                           recording::metricsOptionsFor(out.recording, base));
    return true;
}

QString renderHtml(const ReportInput& input) {
    QString o = headHtml(input,
                         input.runs.empty() ? QString()
                                            : QString::fromStdString(input.runs.front().recording.meta("firmware")),
                         false);
    std::vector<RunDigest> digests;
    int figNo = 0;
    for (const ReportRun& r : input.runs) {
        o += runHtml(r, ++figNo, false);
        digests.push_back(digestOf(r));
    }
    return o + tailHtml(input.parameters, digests);
}

ReportResult writeReport(const ReportInput& input, const QString& htmlPath, const QString& pdfPath) {
    ReportSource source;
    source.count = input.runs.size();
    source.load = [&input](std::size_t i, ReportRun& out, QString*) {
        out = input.runs[i];
        return true;
    };
    return writeReport(input, source, htmlPath, pdfPath);
}

ReportResult writeReport(const ReportInput& header, const ReportSource& source, const QString& htmlPath,
                         const QString& pdfPath) {
    ReportResult r;
    if (source.count == 0) {
        r.status = ReportStatus::NoRuns;
        r.message = QStringLiteral("no recording to report");
        return r;
    }
    PartFile html(htmlPath);
    if (!html.open()) {
        r.status = ReportStatus::HtmlWriteFailed;
        r.message = html.error();
        return r;
    }
    const bool wantPdf = !pdfPath.isEmpty();
    PartFile pdf(pdfPath);
    std::unique_ptr<PartDevice> pdfDevice;
    std::unique_ptr<PdfSections> pdfDoc;
    QString pdfError;
    if (wantPdf) {
        if (pdf.open()) {
            pdfDevice = std::make_unique<PartDevice>(pdf);
            pdfDevice->open(QIODevice::WriteOnly);
            pdfDoc = std::make_unique<PdfSections>(pdfDevice.get(), header.title);
            if (!pdfDoc->begin()) {
                pdfError = QStringLiteral("the PDF could not be rendered");
                pdfDoc.reset();
            }
        } else {
            pdfError = pdf.error();
        }
    }
    std::vector<RunDigest> digests;
    digests.reserve(source.count);
    QString pdfHead;
    for (std::size_t i = 0; i < source.count; ++i) {
        if (source.cancelled && source.cancelled()) {
            r.status = ReportStatus::Cancelled;
            r.message = QStringLiteral("the report was cancelled: nothing written");
            return r; // the part files are removed
        }
        ReportRun run;
        QString why;
        if (!source.load(i, run, &why)) {
            r.status = ReportStatus::RunUnreadable;
            r.message = why;
            return r;
        }
        const int figNo = static_cast<int>(i) + 1;
        if (i == 0) {
            const QString fw = QString::fromStdString(run.recording.meta("firmware"));
            (void)html.write(headHtml(header, fw, false).toUtf8());
            pdfHead = headHtml(header, fw, true);
        }
        (void)html.write(runHtml(run, figNo, false).toUtf8());
        if (!html.error().isEmpty()) {
            r.status = ReportStatus::HtmlWriteFailed;
            r.message = html.error();
            return r;
        }
        if (pdfDoc) {
            const QImage fig = image(runFigure(run), 2.0);
            pdfDoc->section((i == 0 ? pdfHead : QString()) + runHtml(run, figNo, true) +
                                QStringLiteral("</body></html>\n"),
                            &fig, figNo);
            if (!pdf.error().isEmpty()) {
                pdfDoc.reset(); // stop rendering: the PDF failed (the HTML goes on)
            }
        }
        digests.push_back(digestOf(run));
    }
    (void)html.write(tailHtml(header.parameters, digests).toUtf8());
    if (!html.commit()) {
        r.status = ReportStatus::HtmlWriteFailed;
        r.message = html.error();
        return r;
    }
    r.htmlPath = htmlPath;
    if (!wantPdf) {
        return r;
    }
    if (pdfDoc) {
        pdfDoc->section(QStringLiteral("<html><body>") + tailHtml(header.parameters, digests), nullptr, 0);
        if (!pdfDoc->end() && pdf.error().isEmpty() && pdfError.isEmpty()) {
            pdfError = QStringLiteral("the PDF could not be rendered");
        }
        pdfDoc.reset();
    }
    if (pdfDevice) {
        pdfDevice->close();
    }
    if (pdfError.isEmpty() && !pdf.commit()) {
        pdfError = pdf.error();
    }
    if (!pdfError.isEmpty() || !pdf.error().isEmpty()) {
        pdf.discard();
        r.status = ReportStatus::PdfWriteFailed;
        r.message = pdfError.isEmpty() ? pdf.error() : pdfError;
        return r;
    }
    r.pdfPath = pdfPath;
    return r;
}

} // namespace rwp::report
