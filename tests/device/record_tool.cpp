// record_tool: records the SimulatedLink demo at 1 kHz to FILE.csv until killed (or for
// --seconds S, then stops cleanly). Prints "recording <path>" once the first samples are queued.
// Used by the kill -9 test and the file-size-limit test (exit 3 with the error in words when a
// write failed; the run summary on stdout).
#include "device/recording/recorder.hpp"
#include "device/links/link_recording.hpp"
#include "device/links/serial_link.hpp"
#include "device/links/simulated_link.hpp"

#include <QCoreApplication>
#include <QTimer>

#include <cstdio>
#include <memory>

int main(int argc, char** argv) {
    QCoreApplication app(argc, argv);
    const QStringList args = app.arguments();
    if (args.size() < 2) {
        std::fprintf(stderr, "usage: record_tool FILE.csv [--seconds S] [--ideal] [--port PTY]\n");
        return 2;
    }
    const QString path = args.at(1);
    double seconds = 0.0;
    const qsizetype si = args.indexOf(QStringLiteral("--seconds"));
    if (si > 0 && si + 1 < args.size()) {
        seconds = args.at(si + 1).toDouble();
    }
    // --port PTY: a firmware process (rwp-fw-sil) over SerialLink; else the simulated board
    const qsizetype pi = args.indexOf(QStringLiteral("--port"));
    std::unique_ptr<rwp::links::Link> owned;
    if (pi > 0 && pi + 1 < args.size()) {
        owned = std::make_unique<rwp::links::SerialLink>(args.at(pi + 1));
    } else {
        rwp::links::SimulatedLinkOptions options;
        options.ideal = args.contains(QStringLiteral("--ideal"));
        owned = std::make_unique<rwp::links::SimulatedLink>(options);
    }
    rwp::links::Link& link = *owned;
    rwp::recording::Recorder rec;
    link.open();
    QString err;
    if (!rec.start(path, rwp::links::recordingMetadata(link), &err)) {
        std::fprintf(stderr, "record_tool: %s\n", qPrintable(err));
        return 1;
    }
    rwp::links::followLink(rec, link);
    bool announced = false;
    QObject::connect(&link, &rwp::links::Link::samplesReady, [&](const rwp::recording::SampleBatch& b) {
        if (!announced && !b.isEmpty()) {
            announced = true;
            std::printf("recording %s t0=%.6f\n", qPrintable(path), b.front().t_s);
            std::fflush(stdout);
        }
    });
    int status = 0;
    auto finish = [&] {
        link.close();
        QString stopError;
        const bool ok = rec.stop(&stopError);
        const rwp::recording::RecordingSummary sum = rec.summary();
        std::printf("summary: %s\n", sum.toText().c_str());
        // the same numbers for a script (they describe the file on disk)
        std::printf("counts: samples=%llu first_t=%.17g last_t=%.17g gap_rows=%llu\n",
                    static_cast<unsigned long long>(sum.samples), sum.firstT, sum.lastT,
                    static_cast<unsigned long long>(sum.linkGaps + sum.queueGaps + sum.linkDowns));
        if (!ok || rec.writeFailed()) {
            std::fprintf(stderr, "record_tool: %s\n",
                         qPrintable(rec.writeFailed() ? rec.lastError() : stopError));
            status = 3;
        }
        std::fflush(stdout);
        app.quit();
    };
    // a write error ends the recording at once (the rows so far stay in the file)
    QObject::connect(&rec, &rwp::recording::Recorder::writeError, &app,
                     [&](const QString&) { finish(); });
    if (seconds > 0.0) {
        QTimer::singleShot(static_cast<int>(seconds * 1000.0), &app, [&] {
            if (rec.isRecording()) {
                finish();
            }
        });
    }
    const int rc = app.exec();
    return status != 0 ? status : rc;
}
