// rwpbench: the lab-bench GUI for the reaction wheel pendulum.
//   rwpbench                      offers the ports found and the offline demo
//   rwpbench --demo               the simulated plant
//   rwpbench --port /dev/pts/3    a Teensy or a PTY of rwp-fw-sil / rwp-fw-qemu
//   rwpbench --replay run.csv     a recording
//   rwpbench --demo --record run.csv --quit-after 10   a scripted recording, no interaction
//   rwpbench --lang pt_BR         in Brazilian Portuguese (default: Help > Language, else the system locale)
// The arguments are parsed before any display is opened: --help, --version and a wrong
// argument answer on a terminal without X.
#include "core/platform/platform.hpp"
#include "scripted_run.hpp"
#include "ui/app_options.hpp"
#include "ui/language.hpp"
#include "ui/main_window.hpp"

#include <QApplication>
#include <QLocale>
#include <QMessageBox>
#include <QSettings>
#include <QStringList>

#include <clocale>
#include <cstdio>

int main(int argc, char** argv) {
    QCoreApplication::setOrganizationName(QStringLiteral("rwp"));
    QCoreApplication::setApplicationName(QStringLiteral("rwpbench"));
    QCoreApplication::setApplicationVersion(QStringLiteral(RWP_APP_VERSION_MAIN));
    QStringList args;
    for (int i = 0; i < argc; ++i) {
        args << QString::fromLocal8Bit(argv[i]);
    }
    QString error;
    bool exitOk = false;
    const std::optional<rwp::ui::AppOptions> options = rwp::ui::parseAppOptions(args, &error, &exitOk);
    if (!options) {
        std::fprintf(exitOk ? stdout : stderr, "%s\n", qPrintable(error));
        return exitOk ? 0 : 1;
    }

    QApplication::setHighDpiScaleFactorRoundingPolicy(Qt::HighDpiScaleFactorRoundingPolicy::PassThrough);
    QApplication app(argc, argv);
    QApplication::setApplicationDisplayName(QStringLiteral("RWP Bench"));
    QApplication::setDesktopFileName(QStringLiteral("rwpbench"));
    std::setlocale(LC_NUMERIC, "C"); // numbers in files and fields use '.'
    // The language, before any window exists: --lang, else Help > Language, else the system's.
    const QString lang = rwp::ui::chooseLanguage(
        options->lang, options->noSettings ? QString() : QSettings().value(QStringLiteral("language")).toString(),
        QLocale::system());
    if (!rwp::ui::installLanguage(lang)) {
        std::fprintf(stderr, "rwpbench: no translation for %s (looked for %s); English is used\n", qPrintable(lang),
                     rwp::platform::searchedFor("translations/rwpbench_" + lang.toStdString() + ".qm").c_str());
    }

    rwp::ui::MainWindow w(*options);
    rwp::app::ScriptedRun run(w, *options);
    const QString startupError = w.startupError();
    if (!startupError.isEmpty()) {
        std::fprintf(stderr, "rwpbench: %s\n", qPrintable(startupError));
        // Unattended, or no dialogs wanted: the reason is on stderr, the exit code says it.
        if (run.unattended() || !qEnvironmentVariableIsEmpty("RWP_NO_DIALOGS")) {
            return 2;
        }
        w.show();
        QMessageBox::warning(&w, QObject::tr("Cannot open recording"), startupError);
        // The start page keeps the reason on show; the user can pick another file.
    } else {
        w.show();
    }
    if (options->guide) {
        w.showHelp();
    }
    return QApplication::exec();
}
