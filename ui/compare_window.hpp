#pragma once
/// CompareWindow (File > Compare...): any number of recordings or simulated runs, and
/// optionally the live session, on shared time axes: alpha (with +-alpha_max), the barrier and
/// u, each run in its own colour and dash pattern (compareRunStyle), aligned at t = 0 or at the
/// first reference pulse. The legend names each run and the parameters in which the runs differ;
/// under the plots, the runs' metrics (core/metrics) side by side.

#include "ui/compare_runs.hpp"
#include "ui/units.hpp"

#include <QTimer>
#include <QWidget>

#include <vector>

class QCheckBox;
class QComboBox;
class QCustomPlot;
class QLabel;
class QListWidget;
class QPushButton;
class QTableWidget;

namespace rwp::ui {

class Session;

class CompareWindow final : public QWidget {
    Q_OBJECT
public:
    /// live: the session that "Include the live session" takes its run from (may be nullptr).
    explicit CompareWindow(Session* live = nullptr, QWidget* parent = nullptr);
    ~CompareWindow() override;

    /// Add a recording. @return false with *error (the window lists nothing new)
    bool addFile(const QString& path, QString* error = nullptr);
    /// Remove run i (a file; the live session goes with setIncludeLive(false)).
    void removeRun(int i);
    void setIncludeLive(bool on);
    [[nodiscard]] bool includesLive() const;
    void setAlignment(CompareAlign align);
    [[nodiscard]] CompareAlign alignment() const { return m_align; }
    void setAngleUnit(AngleUnit u);

    /// Runs shown, files first then the live session.
    [[nodiscard]] const std::vector<CompareRun>& runs() const { return m_shown; }
    /// Legend text of run i ("name: gamma=5").
    [[nodiscard]] QString legendText(int i) const;
    [[nodiscard]] QStringList differing() const { return m_differing; }
    [[nodiscard]] QCustomPlot* plot() const { return m_plot; }
    /// The metrics of the runs side by side: one column per run, one row per metric (whole
    /// run, then each pulse's peak, overshoot and settling time).
    [[nodiscard]] QTableWidget* metricsTable() const { return m_metrics; }
    /// Rebuild the plot from the runs now.
    void rebuild();
    /// Save the plots (PNG/PDF by extension). @return false + *error
    bool savePlot(const QString& path, QString* error = nullptr);

signals:
    /// Something for the main window's log.
    void message(const QString& text, bool error);

private:
    void addFilesDialog();
    void updateList();
    void updateMetrics();

    Session* m_live = nullptr;
    std::vector<CompareRun> m_files;
    std::vector<CompareRun> m_shown;
    QStringList m_differing;
    CompareAlign m_align = CompareAlign::Start;
    AngleUnit m_unit = AngleUnit::Radian;
    QString m_lastFolder;
    QListWidget* m_list = nullptr;
    QCheckBox* m_liveBox = nullptr;
    QComboBox* m_alignBox = nullptr;
    QPushButton* m_remove = nullptr;
    QLabel* m_note = nullptr;
    QCustomPlot* m_plot = nullptr;
    QTableWidget* m_metrics = nullptr;
    QTimer m_liveTimer; ///< re-reads the live session while it is shown (1 Hz)
};

} // namespace rwp::ui
