/// rwpctl: the board from a shell, Python or MATLAB (docs/rwpctl.md). Qt Core (+ Gui for the
/// report's PDF, offscreen; no Widgets): a
/// device::Link (SerialLink on --port, SimulatedLink for --demo), one command, the board's
/// readback printed (text or --json), a documented exit code.
///
///   rwpctl (--port P | --demo) [--json] info | get [NAME...] | set NAME=VALUE... |
///          mode lqr|ccbf|dcbf | arm [--seconds S] | disarm | record FILE --seconds S |
///          experiment FILE --out DIR [--instructor FILE]
///
/// Killing rwpctl stops the heartbeat: the board disarms itself through its link timeout
/// (link_lost). SIGINT / SIGTERM first stop what runs (disarm, recording closed), then exit 6.

#include "app/rwpctl/ctl.hpp"

#include <QCoreApplication>
#include <QGuiApplication>

#include <cstring>
#include <memory>

int main(int argc, char** argv) {
    // Qt Gui only for the report's PDF (QTextDocument + QPdfWriter) after an experiment, never a
    // window: the offscreen platform, so rwpctl runs without a display (ssh, CI, cron). Every
    // other command is Qt Core only.
    bool report = false;
    for (int i = 1; i < argc; ++i) {
        report = report || std::strcmp(argv[i], "experiment") == 0;
    }
    std::unique_ptr<QCoreApplication> app;
    if (report) {
        if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) {
            qputenv("QT_QPA_PLATFORM", "offscreen");
        }
        app = std::make_unique<QGuiApplication>(argc, argv);
    } else {
        app = std::make_unique<QCoreApplication>(argc, argv);
    }
    QCoreApplication::setApplicationName(QStringLiteral("rwpctl"));
    QCoreApplication::setApplicationVersion(QStringLiteral(RWP_APP_VERSION_CTL));
    return rwp::ctl::run(QCoreApplication::arguments());
}
