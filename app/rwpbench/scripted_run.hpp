#pragma once
/// What rwpbench does on its own, from the command line: report a start-up link that fails
/// (stderr and the window), and the scripted runs: --record FILE from the first connection,
/// --quit-after S, --screenshot FILE after --screenshot-after S. Results go to stdout
/// ("recording: ...", "recorded: ... run summary: ...", "screenshot: ... saved"), failures to
/// stderr with the exit codes 2 (start-up link), 3 (recording not started), 4 (recording
/// failed), 5 (screenshot not saved), 6 (never connected), 7 (the link was lost during the
/// recording: the file marks the cut with '# link_lost', the footer counts the time without it).

#include "ui/app_options.hpp"

#include <QObject>

namespace rwp::ui {
class MainWindow;
}

namespace rwp::app {

class ScriptedRun final : public QObject {
    Q_OBJECT
public:
    ScriptedRun(ui::MainWindow& window, const ui::AppOptions& options);
    /// A run that must end by itself (--quit-after or --screenshot).
    [[nodiscard]] bool unattended() const { return m_unattended; }

private:
    void onConnected();
    void onStartupFailure(const QString& what);

    ui::MainWindow& m_window;
    ui::AppOptions m_options;
    bool m_unattended = false;
    bool m_connected = false;
    bool m_reported = false;
    bool m_linkLost = false;   ///< the link was lost while recording (exit 7)
    QString m_lostWhy;
    int m_readbackWaitMs = 0;  ///< waited so far for the parameter readback before --record
};

} // namespace rwp::app
