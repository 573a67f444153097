// The lab report (device/report): HTML with inline SVG figures, metrics tables, every parameter,
// identity, date and name; a PDF of the same content (read back with pdftotext).
#include "device/report/report.hpp"

#include "device/recording/csv_writer.hpp"

#include <QFile>
#include <QGuiApplication>
#include <QTemporaryDir>
#include <QXmlStreamReader>

#include <gtest/gtest.h>

#include <utility>

#include <cmath>
#include <cstdio>
#include <string>

#include <sys/wait.h>

using namespace rwp;

namespace {

/// A recording with two reference pulses and a first-order response; gamma as given.
QString writeRecording(const QTemporaryDir& dir, const QString& name, float gamma) {
    std::string f = std::string(recording::kCsvMagic) + "\n# firmware=rwp-fw 0.1.0 (test board)\n"
                    "# app_version=0.1.0\n# protocol_version=1\n# mode=lqr+ccbf\n";
    f += "# param_initial gamma=" + recording::formatCsvNumber(gamma) + "\n";
    f += "# param_initial alpha_max=0.087\n# param_initial u_max=1\n";
    f += recording::kCsvHeader;
    f += '\n';
    double alpha = 0.0;
    for (int k = 0; k <= 4000; ++k) {
        recording::Sample s;
        s.t_s = 0.001 * k;
        s.alphaRef = (k >= 1000 && k < 1500) ? 0.05f : (k >= 2500 && k < 3000) ? -0.05f : 0.0f;
        s.alpha = static_cast<float>(alpha);
        s.barrier = static_cast<float>(0.087 * 0.087 - alpha * alpha);
        s.u = static_cast<float>(0.5 * (static_cast<double>(s.alphaRef) - alpha));
        s.uNom = s.u;
        recording::appendCsvRow(f, s, recording::kDefaultSupplyVoltage);
        alpha += (static_cast<double>(s.alphaRef) - alpha) * 0.02;
    }
    const QString path = dir.filePath(name);
    QFile out(path);
    EXPECT_TRUE(out.open(QIODevice::WriteOnly));
    out.write(f.data(), static_cast<qint64>(f.size()));
    return path;
}

std::string readAll(const QString& p) {
    QFile f(p);
    return f.open(QIODevice::ReadOnly) ? f.readAll().toStdString() : std::string();
}

std::string pdfText(const QString& pdf) {
    const std::string cmd = "pdftotext -layout '" + pdf.toStdString() + "' - 2>&1";
    std::FILE* p = ::popen(cmd.c_str(), "r");
    if (p == nullptr) {
        return {};
    }
    std::string text;
    char buf[4096];
    std::size_t n = 0;
    while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) {
        text.append(buf, n);
    }
    (void)::pclose(p);
    // the PDF font sets "fi" and "fl" as ligatures, which pdftotext gives back as one character
    for (const auto& [lig, letters] : {std::pair<std::string, std::string>{"\xEF\xAC\x81", "fi"},
                                       std::pair<std::string, std::string>{"\xEF\xAC\x82", "fl"}}) {
        for (std::size_t at = text.find(lig); at != std::string::npos; at = text.find(lig, at)) {
            text.replace(at, lig.size(), letters);
        }
    }
    return text;
}

std::size_t count(const std::string& hay, const std::string& needle) {
    std::size_t n = 0;
    for (std::size_t pos = hay.find(needle); pos != std::string::npos;
         pos = hay.find(needle, pos + needle.size())) {
        ++n;
    }
    return n;
}

} // namespace

TEST(Report, HtmlAndPdfHoldFiguresTablesParametersIdentityDateAndName) {
    QTemporaryDir dir;
    std::vector<report::ReportRun> runs;
    for (const auto& [name, gamma] : {std::pair{QStringLiteral("gamma_5.csv"), 5.0f},
                                      std::pair{QStringLiteral("gamma_55.csv"), 55.0f}}) {
        report::ReportRun run;
        QString err;
        ASSERT_TRUE(report::loadReportRun(writeRecording(dir, name, gamma), {}, run, &err))
            << err.toStdString();
        EXPECT_EQ(run.metrics.pulses.size(), 2u);
        runs.push_back(std::move(run));
    }
    report::ReportInput in;
    in.studentName = QStringLiteral("Group 3: Ada & Grace");
    in.date = QStringLiteral("2026-12-16");
    in.versions.push_back({QStringLiteral("Host app"), QStringLiteral("rwpbench 0.1.0")});
    in.runs = std::move(runs);
    const QString html = dir.filePath(QStringLiteral("report.html"));
    const QString pdf = dir.filePath(QStringLiteral("report.pdf"));
    const report::ReportResult r = report::writeReport(in, html, pdf);
    ASSERT_TRUE(r.ok()) << r.message.toStdString();
    EXPECT_EQ(r.htmlPath, html);
    EXPECT_EQ(r.pdfPath, pdf);

    const std::string h = readAll(html);
    EXPECT_NE(h.find("Group 3: Ada &amp; Grace"), std::string::npos); // escaped
    EXPECT_NE(h.find("2026-12-16"), std::string::npos);
    EXPECT_NE(h.find("rwp-fw 0.1.0 (test board)"), std::string::npos);
    EXPECT_NE(h.find("rwpbench 0.1.0"), std::string::npos);
    EXPECT_EQ(count(h, "<svg "), 2u);          // one figure per run, inline
    EXPECT_GE(count(h, "<polyline"), 10u);
    // each figure is well-formed SVG
    for (std::size_t pos = h.find("<svg "); pos != std::string::npos; pos = h.find("<svg ", pos + 1)) {
        const std::size_t end = h.find("</svg>", pos);
        ASSERT_NE(end, std::string::npos);
        QXmlStreamReader xml(QByteArray::fromStdString(h.substr(pos, end + 6 - pos)));
        while (!xml.atEnd()) {
            xml.readNext();
        }
        EXPECT_FALSE(xml.hasError()) << xml.errorString().toStdString();
    }
    EXPECT_EQ(h.find("src=\"http"), std::string::npos); // self-contained
    EXPECT_EQ(h.find("<img"), std::string::npos);
    // metrics: per run one table, a column per pulse and one for the whole run
    EXPECT_EQ(count(h, "<tr><th>metric</th><th>pulse 1</th><th>pulse 2</th><th><b>run</b></th></tr>"), 2u);
    EXPECT_EQ(count(h, "<tr><td>peak |alpha| [mrad]</td>"), 2u);
    // every parameter, and the one that differs between the runs is marked
    EXPECT_NE(h.find("<td><b>gamma</b></td><td>5</td><td>55</td>"), std::string::npos);
    EXPECT_NE(h.find("<td>alpha_max</td><td>0.087</td><td>0.087</td>"), std::string::npos);

    const std::string t = pdfText(pdf);
    ASSERT_FALSE(t.empty()) << "pdftotext (poppler-utils) gave nothing";
    for (const char* needle : {"Group 3: Ada & Grace", "2026-12-16", "rwp-fw 0.1.0 (test board)",
                               "Run 1: gamma_5", "Run 2: gamma_55", "Metrics (band 5.00 mrad", "Parameters",
                               "alpha_max", "u_max",
                               // the metric names read whole in the PDF (not cut into syllables)
                               "peak |alpha| [mrad]", "margin to alpha_max [mrad]", "settling [ms]",
                               "time saturated [ms]", "filter active [ms]"}) {
        EXPECT_NE(t.find(needle), std::string::npos) << needle;
    }
}

TEST(Report, RefusesNoRunsAndSaysWhyAFileCannotBeWritten) {
    report::ReportInput in;
    EXPECT_EQ(report::writeReport(in, QStringLiteral("/tmp/x.html"), QString()).status,
              report::ReportStatus::NoRuns);
    QTemporaryDir dir;
    report::ReportRun run;
    ASSERT_TRUE(report::loadReportRun(writeRecording(dir, QStringLiteral("a.csv"), 1.0f), {}, run));
    in.runs.push_back(run);
    const report::ReportResult r = report::writeReport(
        in, dir.filePath(QStringLiteral("no/such/dir/report.html")), QString());
    EXPECT_EQ(r.status, report::ReportStatus::HtmlWriteFailed);
    EXPECT_NE(r.message.indexOf(QStringLiteral("No such file or directory")), -1)
        << r.message.toStdString();
    QString err;
    EXPECT_FALSE(report::loadReportRun(dir.filePath(QStringLiteral("missing.csv")), {}, run, &err));
    EXPECT_NE(err.indexOf(QStringLiteral("cannot open")), -1) << err.toStdString();
}

int main(int argc, char** argv) {
    qputenv("QT_QPA_PLATFORM", "offscreen");
    QGuiApplication app(argc, argv);
    ::testing::InitGoogleTest(&argc, argv);
    return RUN_ALL_TESTS();
}
