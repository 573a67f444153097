/// rwpctl: the board from a shell, Python or MATLAB (docs/rwpctl.md). Qt Core (+ Gui for the
/// report's PDF, offscreen; no Widgets): a
/// links::Link (SerialLink on --port, SimulatedLink for --demo), one command, the board's
/// readback printed (text or --json), a documented exit code.
///
///   rwpctl (--port P | --demo) [--json] info | get [NAME...] | set NAME=VALUE... |
///          mode lqr|ccbf|dcbf | arm [--seconds S] | disarm | record FILE --seconds S |
///          experiment FILE --out DIR [--instructor FILE]
///
/// Killing rwpctl stops the heartbeat: the board disarms itself through its link timeout
/// (link_lost). SIGINT / SIGTERM first stop what runs (disarm, recording closed), then exit 6.

#include "app/rwpctl/ctl.hpp"
#include "app/rwpctl/flash.hpp"

#include <QCoreApplication>
#include <QGuiApplication>

#include <cstring>
#include <memory>

namespace {

QtMessageHandler g_previous = nullptr;

/// The offscreen platform asks for XDG_RUNTIME_DIR, unset under ssh / cron / CI, and Qt says
/// so on stderr at every start; scripts read rwpctl's stderr, so that one line is dropped.
void messages(QtMsgType type, const QMessageLogContext& context, const QString& text) {
    if (text.startsWith(QStringLiteral("QStandardPaths: XDG_RUNTIME_DIR not set"))) {
        return;
    }
    if (g_previous != nullptr) {
        g_previous(type, context, text);
    }
}

} // namespace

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
        g_previous = qInstallMessageHandler(messages);
        app = std::make_unique<QGuiApplication>(argc, argv);
    } else {
        app = std::make_unique<QCoreApplication>(argc, argv);
    }
    QCoreApplication::setApplicationName(QStringLiteral("rwpctl"));
    QCoreApplication::setApplicationVersion(QStringLiteral(RWP_APP_VERSION_CTL));
    const QStringList args = QCoreApplication::arguments();
    if (rwp::ctl::isFlashCommand(args)) {
        return rwp::ctl::runFlash(args); // no link first: the board may be in its bootloader
    }
    return rwp::ctl::run(args);
}
