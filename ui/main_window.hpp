#pragma once
/// The rwpbench main window: it assembles the parts and connects them. The Session owns the
/// link, recorder and plot history; the ConnectionBar, SafetyBar, StatusStats and StartPage
/// show them; SignalPlots, PhasePortrait and the ControlPanel are the views and the editor.
/// Data path (conventions 8-9): Link::samplesReady appends to the bounded PlotHistory (in the
/// Session); a frame timer at the display's rate (at most 60 Hz) replots once from it, only
/// when samples arrived or the view changed; the link's statistics are polled at 1 Hz. The
/// window sees only links::Link, never a serial port. Scripted runs (--record, --quit-after,
/// --screenshot) are driven from app/rwpbench.

#include "device/links/link.hpp"
#include "ui/app_options.hpp"
#include "ui/plot_history.hpp"
#include "ui/run_summary.hpp"
#include "ui/session.hpp"
#include "ui/units.hpp"

#include <QElapsedTimer>
#include <QMainWindow>
#include <QTimer>

#include <cstdint>
#include <vector>

class QLabel;
class QMenu;
class QPlainTextEdit;
class QPushButton;
class QStackedWidget;
class QTabWidget;

namespace rwp::ui {

class ConnectionBar;
class ElidedLabel;
class HelpBrowser;
class ControlPanel;
class PhasePortrait;
class SafetyBar;
class SignalPlots;
class StartPage;
class StatusStats;

/// Frame timing collected by the plot timer (benchmark and status).
struct FrameStats {
    std::vector<double> replotMs; ///< one per replot since the last reset [ms]
    std::uint64_t frames = 0;     ///< replots done
    double maxTickGapMs = 0.0;    ///< longest gap between two plot-timer ticks [ms]
    void reset() { *this = FrameStats(); }
};

class MainWindow final : public QMainWindow {
    Q_OBJECT
public:
    explicit MainWindow(const AppOptions& options = {}, QWidget* parent = nullptr);
    ~MainWindow() override;

    [[nodiscard]] Session* session() const { return m_session; }

    // --- links (forwarded to the session) ---
    void startDemo();
    void connectPort(const QString& path);
    /// Open a recording. @return false (reason logged, on the start page, and in a dialog
    /// when dialogs are allowed) if it cannot be parsed
    bool openReplay(const QString& path, QString* error = nullptr);
    /// Use this link (takes ownership; tests inject configured SimulatedLinks).
    void setLink(links::Link* link);
    void disconnectLink();
    [[nodiscard]] links::Link* link() const { return m_session->link(); }
    /// What went wrong with the link asked for on the command line ("" if nothing).
    [[nodiscard]] QString startupError() const { return m_startupError; }
    /// Show a problem prominently: log, status bar, start page, and a dialog if allowed.
    void reportProblem(const QString& title, const QString& text);

    // --- recording / export ---
    bool startRecording(const QString& path = {});
    bool stopRecording();
    [[nodiscard]] bool isRecording() const { return m_session->isRecording(); }
    [[nodiscard]] QString recordingFolder() const { return m_session->recordingFolder(); }
    void setRecordingFolder(const QString& dir) { m_session->setRecordingFolder(dir); }
    [[nodiscard]] QString automaticRecordingPath() const { return m_session->automaticRecordingPath(); }
    [[nodiscard]] const RunSummary& lastRunSummary() const { return m_session->lastRunSummary(); }
    [[nodiscard]] QString lastRecordingPath() const { return m_session->lastRecordingPath(); }
    /// Export the visible window (or everything) of the session as CSV. @return false + *error
    bool exportCsv(const QString& path, bool visibleOnly, QString* error = nullptr);
    bool savePlots(const QString& path, QString* error = nullptr);
    /// The run summary dialog after a recording stops (off in scripted runs and tests).
    void setSummaryDialogs(bool on) { m_summaryDialogs = on; }

    // --- view ---
    void setAngleUnit(AngleUnit u);
    [[nodiscard]] AngleUnit angleUnit() const { return m_unit; }
    void setWindowLength(double seconds);
    void showPhasePortrait(bool phase);

    // --- widgets for tests and the benchmark ---
    [[nodiscard]] SignalPlots* signalPlots() const { return m_plots; }
    [[nodiscard]] PhasePortrait* phasePortrait() const { return m_phase; }
    [[nodiscard]] ControlPanel* controlPanel() const { return m_control; }
    [[nodiscard]] ConnectionBar* connectionBar() const { return m_connBar; }
    [[nodiscard]] SafetyBar* safetyBar() const { return m_safetyBar; }
    [[nodiscard]] StartPage* startPage() const { return m_start; }
    [[nodiscard]] const PlotHistory& history() const { return m_session->history(); }
    [[nodiscard]] PlotHistory& history() { return m_session->history(); }
    [[nodiscard]] QPushButton* stopButton() const;
    [[nodiscard]] QLabel* identityLabel() const;
    [[nodiscard]] QLabel* linkStateLabel() const;
    [[nodiscard]] QLabel* supervisorLabel() const;
    [[nodiscard]] QLabel* faultLabel() const;
    [[nodiscard]] QLabel* recordLabel() const;
    [[nodiscard]] QLabel* statusLabel(const QString& key) const;
    /// The status bar's message (the first line of the latest log line, elided to the room it
    /// has; the whole message in its tooltip and in the log).
    [[nodiscard]] ElidedLabel* statusMessageLabel() const { return m_statusMessage; }
    [[nodiscard]] FrameStats& frameStats() { return m_frames; }
    [[nodiscard]] const recording::Sample& latest() const { return m_session->latest(); }
    [[nodiscard]] protocol::SupervisorState supervisorState() const { return m_session->supervisor(); }
    /// Plot frames per second the timer runs at [Hz] (the display's rate, at most 60).
    [[nodiscard]] double plotFrameRate() const { return m_frameRateHz; }
    /// Refresh the visible plot now (tests, screenshots).
    void refreshNow();
    /// The guide (F1), at a section ("" = top).
    void showHelp(const QString& anchor = {});
    /// The guide's window (nullptr before it was first opened).
    [[nodiscard]] HelpBrowser* helpBrowser() const { return m_help; }

public slots:
    /// Disarm at once (STOP button, Esc).
    void emergencyStop();
    void arm();
    void disarm();
    void clearFault();
    void refreshPorts();
    /// Board > Update firmware...: disarms, lets go of the port, runs the firmware dialog, and
    /// connects again to the same port afterwards.
    void updateFirmware();

signals:
    /// A recording was stopped and summarized.
    void recordingFinished(const QString& path);

protected:
    void closeEvent(QCloseEvent* e) override;
    /// Esc anywhere in this window (even in a text field) is STOP.
    bool eventFilter(QObject* watched, QEvent* event) override;

private:
    void buildUi();
    void buildMenus();        // main_window_menus.cpp
    void buildLanguageMenu(QMenu* help);
    [[nodiscard]] static QString shortcutTable();
    void connectSession();
    void onLinkChanged(links::Link* link);
    void onLinkState(links::LinkState state, const QString& reason);
    void onIdentity(const links::FirmwareIdentity& id);
    void onCommandFinished(std::uint32_t id, const links::CommandOutcome& o);
    void onRecordingStopped(const QString& path, bool ok);
    void onParamInForce(protocol::ParamId id, float value);
    void onPlotTick();
    void scheduleFrame();
    void onStatsTick();
    void updateRecordInfo();
    void updateSupervisor();
    void updateConnection();
    void log(const QString& text, bool error = false);
    void loadSettings();
    void saveSettings();
    void applyStartupOptions();
    void chooseRecordingFolder();
    void openRecordingDialog();
    void exportDialog(bool visibleOnly);
    void savePlotsDialog();
    void showRunSummary();
    [[nodiscard]] bool dialogsAllowed() const;

    AppOptions m_options;
    Session* m_session = nullptr;
    QString m_exportFolder;
    QString m_startupError;
    AngleUnit m_unit = AngleUnit::Radian;
    bool m_startupDone = false;
    bool m_boardSeen = false;
    QString m_filterNotice; ///< the safety bar's notice in force
    void updateFilterNotice(); ///< this link was connected once (a loss then hides the board's state)
    bool m_summaryDialogs = true;

    QTimer m_plotTimer;
    QTimer m_statsTimer;
    QElapsedTimer m_tickClock;
    QElapsedTimer m_frameClock;
    double m_frameRateHz = 60.0;
    double m_nextFrameMs = 0.0; ///< deadline of the next frame on m_frameClock [ms]
    FrameStats m_frames;

    // parts
    ConnectionBar* m_connBar = nullptr;
    SafetyBar* m_safetyBar = nullptr;
    StatusStats* m_stats = nullptr;
    StartPage* m_start = nullptr;
    QStackedWidget* m_stack = nullptr;
    QStackedWidget* m_dockStack = nullptr; ///< "no link" note or the control panel
    QTabWidget* m_tabs = nullptr;
    SignalPlots* m_plots = nullptr;
    PhasePortrait* m_phase = nullptr;
    ControlPanel* m_control = nullptr;
    QPlainTextEdit* m_log = nullptr;
    ElidedLabel* m_statusMessage = nullptr;
    QTimer m_statusClear;
    HelpBrowser* m_help = nullptr;
};

/// Loads the icons and style sheet of resources/rwpbench.qrc (static library: call once).
void initResources();

} // namespace rwp::ui
