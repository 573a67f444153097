#pragma once
/// The rwpbench main window: connection bar, safety bar (STOP, arm, disarm, clear fault,
/// supervisor state and faults in words), the live signal plots and the phase portrait, the
/// control panel, recording and export, and a status bar with the link statistics.
/// Data path (conventions 8-9): Link::samplesReady appends to the bounded PlotHistory; a 40 Hz
/// timer replots once from it; the link's statistics are polled at 1 Hz. The window sees only
/// device::Link, never a serial port.

#include "device/link.hpp"
#include "device/recorder.hpp"
#include "ui/app_options.hpp"
#include "ui/plot_history.hpp"
#include "ui/run_summary.hpp"
#include "ui/units.hpp"

#include <QElapsedTimer>
#include <QMainWindow>
#include <QPointer>
#include <QTimer>

#include <cstdint>
#include <memory>
#include <vector>

class QAction;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QListWidget;
class QPlainTextEdit;
class QPushButton;
class QStackedWidget;
class QTabWidget;
class QToolButton;

namespace rwp::ui {

class ControlPanel;
class PhasePortrait;
class SignalPlots;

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

    // --- links ---
    /// Start the offline demo (a SimulatedLink with the paper's scenario).
    void startDemo();
    /// Connect to a serial port / PTY path.
    void connectPort(const QString& path);
    /// Open a recording for replay. @return false (message shown) if it cannot be parsed
    bool openReplay(const QString& path);
    /// Use this link (takes ownership; tests inject configured SimulatedLinks).
    void setLink(device::Link* link);
    void disconnectLink();
    [[nodiscard]] device::Link* link() const { return m_link; }

    // --- recording / export ---
    /// Start recording into path, or an automatic name in the folder if path is empty.
    bool startRecording(const QString& path = {});
    /// Stop, rename .part -> .csv, show the run summary. @return false on a write error
    bool stopRecording();
    [[nodiscard]] bool isRecording() const;
    [[nodiscard]] QString recordingFolder() const { return m_recordFolder; }
    void setRecordingFolder(const QString& dir);
    /// Automatic file name in the folder: rwp-YYYYMMDD-HHMMSS-<mode>.csv.
    [[nodiscard]] QString automaticRecordingPath() const;
    [[nodiscard]] const RunSummary& lastRunSummary() const { return m_lastSummary; }
    [[nodiscard]] QString lastRecordingPath() const { return m_lastRecordingPath; }
    /// Export [t0, t1] (or everything) of the session as CSV. @return false + *error
    bool exportCsv(const QString& path, bool visibleOnly, QString* error = nullptr);
    bool savePlots(const QString& path, QString* error = nullptr);

    // --- view ---
    void setAngleUnit(AngleUnit u);
    [[nodiscard]] AngleUnit angleUnit() const { return m_unit; }
    void setWindowLength(double seconds);
    void showPhasePortrait(bool phase);

    // --- widgets for tests and the benchmark ---
    [[nodiscard]] SignalPlots* signalPlots() const { return m_plots; }
    [[nodiscard]] PhasePortrait* phasePortrait() const { return m_phase; }
    [[nodiscard]] ControlPanel* controlPanel() const { return m_control; }
    [[nodiscard]] const PlotHistory& history() const { return m_history; }
    [[nodiscard]] PlotHistory& history() { return m_history; }
    [[nodiscard]] QPushButton* stopButton() const { return m_stop; }
    [[nodiscard]] QLabel* identityLabel() const { return m_identity; }
    [[nodiscard]] QLabel* linkStateLabel() const { return m_statePill; }
    [[nodiscard]] QLabel* supervisorLabel() const { return m_supervisorPill; }
    [[nodiscard]] QLabel* faultLabel() const { return m_faultText; }
    [[nodiscard]] QLabel* recordLabel() const { return m_recordInfo; }
    [[nodiscard]] QLabel* statusLabel(const QString& key) const;
    [[nodiscard]] FrameStats& frameStats() { return m_frames; }
    /// The newest sample (default-constructed before any).
    [[nodiscard]] const device::Sample& latest() const { return m_latest; }
    /// Supervisor state from the newest telemetry / command answer.
    [[nodiscard]] protocol::SupervisorState supervisorState() const { return m_supervisor; }
    /// Plot timer period [ms] (25 = 40 Hz).
    [[nodiscard]] int plotIntervalMs() const { return m_plotTimer.interval(); }
    /// Refresh the visible plot now (tests).
    void refreshNow();

public slots:
    /// Disarm at once (STOP button, Esc).
    void emergencyStop();
    void arm();
    void disarm();
    void clearFault();
    void refreshPorts();

signals:
    /// A recording was stopped and summarized.
    void recordingFinished(const QString& path);

protected:
    void closeEvent(QCloseEvent* e) override;
    /// Esc anywhere in this window (even in a text field) is STOP.
    bool eventFilter(QObject* watched, QEvent* event) override;

private:
    void buildUi();
    void buildMenus();
    void buildStatusBar();
    QWidget* buildWelcome();
    void onLinkState(device::LinkState state, const QString& reason);
    void onIdentity(const device::FirmwareIdentity& id);
    void onSamples(const device::SampleBatch& batch);
    void onCommandFinished(std::uint32_t id, const device::CommandOutcome& o);
    void onParamInForce(protocol::ParamId id, float value);
    void onPlotTick();
    void onStatsTick();
    void updateRecordInfo();
    void updateSupervisor();
    void updateConnectionButtons();
    void log(const QString& text, bool error = false);
    void loadSettings();
    void saveSettings();
    void applyStartupOptions();
    void chooseRecordingFolder();
    void exportDialog(bool visibleOnly);
    void savePlotsDialog();
    void showRunSummary();

    AppOptions m_options;
    PlotHistory m_history;
    device::Link* m_link = nullptr; ///< owned (child of this window)
    device::Recorder m_recorder;
    RunSummary m_summary;
    RunSummary m_lastSummary;
    QString m_lastRecordingPath;
    QString m_recordFolder;
    QString m_exportFolder;
    AngleUnit m_unit = AngleUnit::Radian;
    device::Sample m_latest;
    bool m_haveSample = false;
    protocol::SupervisorState m_supervisor = protocol::SupervisorState::Disarmed;
    std::uint32_t m_faults = 0;
    bool m_startupDone = false;

    // per-second telemetry aggregates for the status bar
    std::uint64_t m_secSamples = 0;
    std::uint64_t m_secQpIter = 0;
    int m_secQpMax = 0;
    int m_secLoopMax = 0;

    QTimer m_plotTimer;
    QTimer m_statsTimer;
    QElapsedTimer m_tickClock;
    FrameStats m_frames;

    // widgets
    QStackedWidget* m_stack = nullptr;
    QTabWidget* m_tabs = nullptr;
    SignalPlots* m_plots = nullptr;
    PhasePortrait* m_phase = nullptr;
    ControlPanel* m_control = nullptr;
    QListWidget* m_welcomePorts = nullptr;
    QComboBox* m_portCombo = nullptr;
    QPushButton* m_connect = nullptr;
    QPushButton* m_demo = nullptr;
    QLabel* m_statePill = nullptr;
    QLabel* m_identity = nullptr;
    QPushButton* m_stop = nullptr;
    QPushButton* m_arm = nullptr;
    QPushButton* m_disarm = nullptr;
    QPushButton* m_clear = nullptr;
    QLabel* m_supervisorPill = nullptr;
    QLabel* m_faultText = nullptr;
    QPushButton* m_record = nullptr;
    QLabel* m_recordInfo = nullptr;
    QToolButton* m_live = nullptr;
    QDoubleSpinBox* m_windowSpin = nullptr;
    QComboBox* m_unitCombo = nullptr;
    QPlainTextEdit* m_log = nullptr;
    QAction* m_demoMenu = nullptr;
    QVector<QPair<QString, QLabel*>> m_statusLabels;
};

/// Loads the icons and style sheet of resources/rwpbench.qrc (static library: call once).
void initResources();

} // namespace rwp::ui
