// report_tool: writes DIR/report.html and DIR/report.pdf (device/report) for the recordings
// given. Exit 0 ok, 1 a recording cannot be read, 3 the report could not be written (the error
// in words on stderr). Used by the file-size-limit test.
#include "device/report/report.hpp"

#include <QGuiApplication>

#include <cstdio>

int main(int argc, char** argv) {
    QGuiApplication app(argc, argv);
    const QStringList args = app.arguments();
    if (args.size() < 4) {
        std::fprintf(stderr, "usage: report_tool DIR NAME FILE.csv...\n");
        return 2;
    }
    rwp::report::ReportInput in;
    in.studentName = args.at(2);
    for (qsizetype i = 3; i < args.size(); ++i) {
        rwp::report::ReportRun run;
        QString err;
        if (!rwp::report::loadReportRun(args.at(i), {}, run, &err)) {
            std::fprintf(stderr, "report_tool: %s\n", qPrintable(err));
            return 1;
        }
        in.runs.push_back(std::move(run));
    }
    const QString dir = args.at(1);
    const rwp::report::ReportResult r = rwp::report::writeReport(
        in, dir + QStringLiteral("/report.html"), dir + QStringLiteral("/report.pdf"));
    if (!r.ok()) {
        std::fprintf(stderr, "report_tool: %s\n", qPrintable(r.message));
        return 3;
    }
    std::printf("%s\n%s\n", qPrintable(r.htmlPath), qPrintable(r.pdfPath));
    return 0;
}
