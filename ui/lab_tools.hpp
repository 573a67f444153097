#pragma once
/// LabTools: the teaching-lab workflow attached to the main window (issue 12): the replay
/// transport bar, the A/B cursors on the time plots with their readout, File > Compare..., and
/// the "Measurements" dock under the plots. It hooks itself into the window's menus and
/// session from outside (MainWindow only creates it), so the window's own code stays as it is.

#include "core/metrics/metrics.hpp"
#include "device/links/link.hpp"
#include "ui/units.hpp"

#include <QObject>
#include <QPointer>
#include <QTimer>

#include <memory>

class QAction;
class QDockWidget;
class QLabel;
class QMenu;
class QTabWidget;
class QTableWidget;

namespace rwp::links {
class Link;
} // namespace rwp::links

namespace rwp::ui {

class AbCursors;
class CompareWindow;
class ExperimentDialog;
class MainWindow;
class MetricsTable;
class ReplayBar;

class LabTools final : public QObject {
    Q_OBJECT
public:
    explicit LabTools(MainWindow* window);
    ~LabTools() override;

    [[nodiscard]] ReplayBar* replayBar() const { return m_replay; }
    [[nodiscard]] AbCursors* cursors() const { return m_cursors; }
    [[nodiscard]] QTableWidget* cursorTable() const { return m_cursorTable; }
    [[nodiscard]] QLabel* cursorSummary() const { return m_cursorSummary; }
    [[nodiscard]] QDockWidget* measurementsDock() const { return m_dock; }
    [[nodiscard]] QAction* cursorsAction() const { return m_cursorsAction; }
    /// The Compare window (created on first use).
    CompareWindow* compareWindow();
    /// File > Compare...: the window, with a file dialog when it is empty and dialogs are allowed.
    void showCompare();
    /// Refresh the cursor readout now (a 5 Hz timer does it while the cursors are on).
    void updateReadout();

    /// The live pulse metrics under the plots (fed by the link's samples, incrementally).
    [[nodiscard]] MetricsTable* metricsTable() const { return m_metricsTable; }
    /// Show the metrics computed so far now (a 2 Hz timer does it).
    void updateMetrics();
    /// Export the live metrics table. @return false + *error
    bool exportMetrics(const QString& path, QString* error = nullptr);
    /// Start the metrics again (new link, seek, clock restart).
    void resetMetrics();

    /// Experiment > Run...: the dialog (created on first use).
    ExperimentDialog* experimentDialog();
    /// File > Report from recordings...: HTML + PDF next to each other (pdf = html with .pdf).
    /// @return false with *message in words; on success *message names the files
    bool writeReportFromFiles(const QStringList& csvFiles, const QString& htmlPath, const QString& student,
                              QString* message = nullptr);

private:
    void hookMenus();
    void onLinkChanged(links::Link* link);
    void onSamples(const recording::SampleBatch& batch);
    void reportDialog();
    [[nodiscard]] AngleUnit unit() const;

    MainWindow* m_window = nullptr;
    ReplayBar* m_replay = nullptr;
    AbCursors* m_cursors = nullptr;
    QDockWidget* m_dock = nullptr;
    QTabWidget* m_tabs = nullptr;
    QTableWidget* m_cursorTable = nullptr;
    QLabel* m_cursorSummary = nullptr;
    QAction* m_cursorsAction = nullptr;
    QPointer<CompareWindow> m_compare;
    QPointer<ExperimentDialog> m_experiment;
    QTimer m_readoutTimer;
    MetricsTable* m_metricsTable = nullptr;
    QLabel* m_metricsNote = nullptr;
    std::unique_ptr<metrics::Analyzer> m_analyzer;
    double m_lastMetricsT = -1e300; ///< newest sample fed to the analyzer [s]
    bool m_metricsDirty = false;
    QTimer m_metricsTimer;
    QPointer<links::Link> m_link;
};

} // namespace rwp::ui
