#pragma once
/// LabTools: the teaching-lab workflow attached to the main window (issue 12): the replay
/// transport bar, the A/B cursors on the time plots with their readout, File > Compare..., and
/// the "Measurements" dock under the plots. It hooks itself into the window's menus and
/// session from outside (MainWindow only creates it), so the window's own code stays as it is.

#include "ui/units.hpp"

#include <QObject>
#include <QPointer>
#include <QTimer>

class QAction;
class QDockWidget;
class QLabel;
class QMenu;
class QTabWidget;
class QTableWidget;

namespace rwp::device {
class Link;
} // namespace rwp::device

namespace rwp::ui {

class AbCursors;
class CompareWindow;
class MainWindow;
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

private:
    void hookMenus();
    void onLinkChanged(device::Link* link);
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
    QTimer m_readoutTimer;
};

} // namespace rwp::ui
