// record_tool: records the SimulatedLink demo at 1 kHz to FILE.csv until killed (or for
// --seconds S, then stops cleanly). Prints "recording <path>" once the first samples are queued.
// Used by the kill -9 test.
#include "device/recorder.hpp"
#include "device/simulated_link.hpp"

#include <QCoreApplication>
#include <QTimer>

#include <cstdio>

int main(int argc, char** argv) {
    QCoreApplication app(argc, argv);
    const QStringList args = app.arguments();
    if (args.size() < 2) {
        std::fprintf(stderr, "usage: record_tool FILE.csv [--seconds S] [--ideal]\n");
        return 2;
    }
    const QString path = args.at(1);
    double seconds = 0.0;
    const qsizetype si = args.indexOf(QStringLiteral("--seconds"));
    if (si > 0 && si + 1 < args.size()) {
        seconds = args.at(si + 1).toDouble();
    }
    rwp::device::SimulatedLinkOptions options;
    options.ideal = args.contains(QStringLiteral("--ideal"));
    rwp::device::SimulatedLink link(options);
    rwp::device::Recorder rec;
    link.open();
    QString err;
    if (!rec.start(path, rwp::device::RecordingMetadata::fromLink(link), &err)) {
        std::fprintf(stderr, "record_tool: %s\n", qPrintable(err));
        return 1;
    }
    rec.attach(&link);
    bool announced = false;
    QObject::connect(&link, &rwp::device::Link::samplesReady, [&](const rwp::device::SampleBatch& b) {
        if (!announced && !b.isEmpty()) {
            announced = true;
            std::printf("recording %s t0=%.6f\n", qPrintable(path), b.front().t_s);
            std::fflush(stdout);
        }
    });
    if (seconds > 0.0) {
        QTimer::singleShot(static_cast<int>(seconds * 1000.0), &app, [&] {
            link.close();
            (void)rec.stop();
            app.quit();
        });
    }
    return app.exec();
}
