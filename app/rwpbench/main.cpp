// rwpbench: the lab-bench GUI for the reaction wheel pendulum.
//   rwpbench                      offers the ports found and the offline demo
//   rwpbench --demo               the simulated plant
//   rwpbench --port /dev/pts/3    a Teensy or a PTY of rwp-fw-sil / rwp-fw-qemu
//   rwpbench --replay run.csv     a recording
//   rwpbench --demo --record run.csv --quit-after 10   a scripted recording, no interaction
#include "ui/app_options.hpp"
#include "ui/main_window.hpp"

#include <QApplication>
#include <QIcon>

#include <clocale>
#include <cstdio>

int main(int argc, char** argv) {
    QApplication::setHighDpiScaleFactorRoundingPolicy(Qt::HighDpiScaleFactorRoundingPolicy::PassThrough);
    QApplication app(argc, argv);
    QApplication::setOrganizationName(QStringLiteral("rwp"));
    QApplication::setApplicationName(QStringLiteral("rwpbench"));
    QApplication::setApplicationDisplayName(QStringLiteral("RWP Bench"));
    QApplication::setApplicationVersion(QStringLiteral(RWP_APP_VERSION_MAIN));
    QApplication::setDesktopFileName(QStringLiteral("rwpbench"));
    std::setlocale(LC_NUMERIC, "C"); // numbers in files and fields use '.'

    QString error;
    bool exitOk = false;
    const std::optional<rwp::ui::AppOptions> options =
        rwp::ui::parseAppOptions(QApplication::arguments(), &error, &exitOk);
    if (!options) {
        std::fprintf(exitOk ? stdout : stderr, "%s\n", qPrintable(error));
        return exitOk ? 0 : 1;
    }
    rwp::ui::MainWindow w(*options);
    w.show();
    return QApplication::exec();
}
