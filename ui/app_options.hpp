#pragma once
/// Command line of rwpbench (also used by the GUI tests and the benchmark to start the real
/// main window the way a user would).

#include "core/protocol/faults.hpp"
#include "core/protocol/params.hpp"

#include <QSize>
#include <QString>
#include <QStringList>

#include <optional>
#include <utility>
#include <vector>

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
    std::optional<double> demoAlpha0; ///< --demo-alpha0 RAD: the demo pendulum's start angle [rad]
    bool noSettings = false;    ///< --no-settings: neither read nor write QSettings
    bool guide = false;         ///< --guide: open the in-app guide (a --screenshot then shows it)
    /// --set NAME=VALUE (repeatable): once connected, edit these fields and Apply all, as a
    /// user would (SI units of the parameter table; the board may still refuse).
    std::vector<std::pair<protocol::ParamId, float>> params;
    QString lang;               ///< --lang en|pt_BR ("" = saved choice, else the system locale)
};

/// Parses arguments (argv[0] included). @return nullopt with *error (or *helpText for --help /
/// --version, *exitOk = true) when the program should exit.
[[nodiscard]] std::optional<AppOptions> parseAppOptions(const QStringList& args, QString* error,
                                                       bool* exitOk);

} // namespace rwp::ui
