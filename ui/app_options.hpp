#pragma once
/// Command line of rwpbench (also used by the GUI tests and the benchmark to start the real
/// main window the way a user would).

#include "core/protocol/faults.hpp"

#include <QSize>
#include <QString>
#include <QStringList>

#include <optional>

namespace rwp::ui {

struct AppOptions {
    bool demo = false;          ///< --demo: start on the simulated plant
    QString port;               ///< --port PATH: connect to a serial port or PTY
    QString replay;             ///< --replay FILE.csv: open a recording
    QString record;             ///< --record FILE.csv: record from the first sample on
    double quitAfter = -1.0;    ///< --quit-after S: stop (recording) and quit after S seconds [s]
    double windowSeconds = -1.0; ///< --window S: plot window length [s]
    std::optional<bool> degrees; ///< --units deg|rad
    std::optional<protocol::ControlMode> mode; ///< --mode lqr|ccbf|dcbf: switch after connecting
    QString tab;                ///< --tab signals|phase
    QString screenshot;         ///< --screenshot FILE.png: grab the window, then quit
    double screenshotAfter = 6.0; ///< --screenshot-after S [s]
    QSize size;                 ///< --size WxH of the main window
    double speed = 1.0;         ///< --speed F: simulated seconds per second (demo)
    bool noSettings = false;    ///< --no-settings: neither read nor write QSettings
    bool guide = false;         ///< --guide: open the in-app guide (a --screenshot then shows it)
};

/// Parses arguments (argv[0] included). @return nullopt with *error (or *helpText for --help /
/// --version, *exitOk = true) when the program should exit.
[[nodiscard]] std::optional<AppOptions> parseAppOptions(const QStringList& args, QString* error,
                                                       bool* exitOk);

} // namespace rwp::ui
